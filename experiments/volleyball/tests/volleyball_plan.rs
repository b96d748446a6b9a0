//! The hit planner on synthetic flights: the plan meets the hit state and returns to rest,
//! stays inside the workspace everywhere (the hull certificate is sound), the avoidance
//! pushes a motion back inside a tightened workspace, refinements keep position and velocity
//! continuous, and unreachable throws are typed "no hit" answers. The arm's kinematics are
//! checked against mimic-kin's MJCF model of planar3.xml.

use mimic_volleyball::arm::Arm;
use mimic_volleyball::impact::{ImpactModel, Parabola};
use mimic_volleyball::spline::DIM;
use mimic_volleyball::{HitPlanner, NoHit, PlannerConfig};

#[path = "common/volleyball_scene.rs"]
mod scene;
use scene::{G, reference, repo, throw};

/// The scene with the impact model these tests were written for.
fn config() -> PlannerConfig {
    scene::config(ImpactModel { restitution: 0.1, stick: 0.5 })
}

fn sample(p: &HitPlanner, t: f64) -> ([f64; DIM], [f64; DIM]) {
    let (mut x, mut v, mut a) = ([0.0; DIM], [0.0; DIM], [0.0; DIM]);
    p.sample(t, &mut x, &mut v, &mut a);
    (x, v)
}

#[test]
fn plan_meets_the_hit_state_returns_to_rest_and_stays_inside() {
    let r = reference();
    let mut p = HitPlanner::new(config(), r.clone());
    let mut planned = 0;
    for angle in [70.0, 85.0, 100.0, 115.0] {
        for t in [0.6, 0.75] {
            let f = throw(-0.85, 0.15, angle, t);
            let rep = match p.plan(&f, 0.08, r.start()) {
                Ok(rep) => rep,
                Err(e) => panic!("angle {angle}, t {t}: {e}"),
            };
            planned += 1;
            let h = rep.target;
            let (x, v) = sample(&p, h.t_hit);
            for d in 0..DIM {
                assert!((x[d] - h.pose[d]).abs() < 1e-9 && (v[d] - h.vel[d]).abs() < 1e-7, "hit state {x:?} {v:?} vs {h:?}");
            }
            // the puck centre is one radius in front of the plate along the normal, on the circle
            assert!((h.puck[0].hypot(h.puck[1]) - 0.5).abs() < 1e-6);
            let map = *p.time_map().unwrap();
            let (end, vend) = sample(&p, map.t_end());
            let (start, _) = sample(&p, 0.08);
            for d in 0..DIM {
                // at rest (the reference's end velocity is a one-sided difference of 9-digit samples)
                assert!((end[d] - r.start()[d]).abs() < 1e-9 && vend[d].abs() < 1e-3, "{end:?} {vend:?}");
                assert!((start[d] - r.start()[d]).abs() < 1e-9);
            }
            // inside the workspace at every millisecond (the hull test is a certificate)
            let ws = config().workspace;
            let mut s = map.t_start;
            while s <= map.t_end() {
                let (x, _) = sample(&p, s);
                assert!(ws.contains([x[0], x[1]]), "outside at {s}: {x:?}");
                s += 0.001;
            }
            assert!(rep.avoidance.clearance >= 0.0 && rep.max_acc > 0.0);
        }
    }
    assert_eq!(planned, 8);
}

#[test]
fn avoidance_pushes_the_motion_back_inside_the_workspace() {
    // a hit far right (70 deg, x = 0.20): the unshifted deformation's hulls cross x = 0.33
    let r = reference();
    let f = throw(-0.85, 0.15, 70.0, 0.8);
    let mut cfg = config();
    cfg.max_iter = 0;
    let e = HitPlanner::new(cfg, r.clone()).plan(&f, 0.08, r.start()).unwrap_err();
    assert!(matches!(e, NoHit::Boundary { iterations: 0, .. }), "without shifts: {e}");
    let mut p = HitPlanner::new(config(), r.clone());
    let rep = p.plan(&f, 0.08, r.start()).expect("with shifts");
    assert!(rep.avoidance.iterations > 0 && rep.avoidance.clearance >= 0.0, "{rep:?}");
    let map = *p.time_map().unwrap();
    let ws = config().workspace;
    let mut s = map.t_start;
    while s <= map.t_end() {
        let (x, _) = sample(&p, s);
        assert!(ws.contains([x[0], x[1]]), "outside at {s}: {x:?}");
        s += 0.0005;
    }
    println!("hull crossing before: {e}; after {} rounds clearance {:.4} m", rep.avoidance.iterations, rep.avoidance.clearance);
}

#[test]
fn refinement_keeps_the_motion_continuous() {
    let r = reference();
    let mut p = HitPlanner::new(config(), r.clone());
    let f = throw(-0.85, 0.15, 95.0, 0.7);
    p.plan(&f, 0.08, r.start()).unwrap();
    let t_hit = p.time_map().unwrap().t_hit;
    // a refined estimate: slightly different velocity
    let g = Parabola { v0: [f.v0[0] + 0.03, f.v0[1] - 0.02], ..f };
    let now = 0.2;
    let (x0, v0) = sample(&p, now);
    let rep = p.refine(&g, now).expect("refines").expect("not frozen");
    let (x1, v1) = sample(&p, now);
    for d in 0..DIM {
        assert!((x0[d] - x1[d]).abs() < 1e-12 && (v0[d] - v1[d]).abs() < 1e-9, "jump at the replan");
    }
    assert_eq!(rep.target.t_hit, t_hit, "the hit time is kept");
    let (xh, _) = sample(&p, t_hit);
    assert!((xh[0] - rep.target.pose[0]).abs() < 1e-9, "the new hit pose is met");
    // frozen close to the hit
    assert_eq!(p.refine(&g, t_hit - 0.01).unwrap(), None);
}

#[test]
fn unreachable_throws_are_no_hit_answers() {
    let r = reference();
    let mut p = HitPlanner::new(config(), r.clone());
    // a smash: reaches the circle 0.22 s after launch, seen at 0.08 s
    let smash = throw(-0.85, 0.25, 95.0, 0.22);
    assert!(matches!(p.plan(&smash, 0.08, r.start()), Err(NoHit::TooLate { .. })));
    // thrown the other way
    let away = Parabola { t0: 0.0, p0: [-0.8, 0.3], v0: [-1.0, 1.0], g: G };
    assert!(matches!(p.plan(&away, 0.08, r.start()), Err(NoHit::NoCrossing { .. })));
    // the arm on its other elbow branch: the plate angles of the motion need joint 3 beyond
    // its range, which the IK check along the motion refuses
    let mut cfg = config();
    let d = Arm::default();
    cfg.arm = Arm::new([d.a1, d.a2, d.a3], -1.0, d.q_min, d.q_max).unwrap();
    let mut wide = HitPlanner::new(cfg, r.clone());
    let e = wide.plan(&throw(-0.85, 0.15, 95.0, 0.7), 0.08, r.start()).unwrap_err();
    assert!(matches!(e, NoHit::Kinematics { .. }), "{e}");
    assert!(!p.active(0.1) && !wide.active(0.1), "no plan is left behind");
}

#[test]
fn arm_kinematics_match_the_mjcf_model() {
    let model = mimic_kin::Model::from_file(repo().join("py-sims/models/planar3.xml")).expect("planar3.xml");
    let mut ws = model.workspace();
    let site = model.site_id("p3_ee").expect("site");
    let arm = Arm::default();
    for k in 0..50 {
        let q = [-1.0 + 0.04 * k as f64, 2.0 - 0.07 * k as f64, 0.5 * (k as f64 * 0.3).sin()];
        model.forward(&q, &mut ws).unwrap();
        let p = ws.site_position(site);
        let r = ws.site_rotation(site);
        let mine = arm.forward(&q);
        assert!((p[0] - mine[0]).abs() < 1e-12 && (p[1] - mine[1]).abs() < 1e-12, "{p:?} vs {mine:?}");
        assert!((r[(1, 0)].atan2(r[(0, 0)]) - mine[2].sin().atan2(mine[2].cos())).abs() < 1e-12);
        // inverse and Jacobian
        if let Ok(qi) = arm.inverse(&mine, 0.0) {
            let back = arm.forward(&qi);
            for d in 0..3 {
                assert!((back[d] - mine[d]).abs() < 1e-9);
            }
        }
        let j = arm.jacobian(&q);
        for c in 0..3 {
            let mut qp = q;
            qp[c] += 1e-7;
            let fp = arm.forward(&qp);
            for rr in 0..3 {
                assert!(((fp[rr] - mine[rr]) / 1e-7 - j[rr][c]).abs() < 1e-5);
            }
        }
    }
}

/// A serve that enters the robot's half low, inside the hit circle (it crosses the circle at
/// x = -0.36, outside the plate's workspace), and lands on the baseline at x = 0.05: the
/// thesis' circle has no acceptable crossing; the annulus extension (`inner`) hits it at the
/// earliest point at least `min_reach` ahead with `inner <= r <= rc`, and the plan meets it.
#[test]
fn a_throw_inside_the_circle_is_hit_in_the_annulus_and_refused_on_the_circle_alone() {
    let r = reference();
    let (x0, y0, x_land, t_land) = (-1.0, 0.3, 0.05, 0.9);
    let y_land = -0.018;
    let f = Parabola { t0: 0.0, p0: [x0, y0], v0: [(x_land - x0) / t_land, (y_land - y0 + 0.5 * G * t_land * t_land) / t_land], g: G };
    let mut circle = HitPlanner::new(config(), r.clone());
    assert!(matches!(circle.plan(&f, 0.08, r.start()), Err(NoHit::NoCrossing { .. })), "the circle alone refuses it");
    let mut cfg = config();
    cfg.inner = Some(0.3);
    let (min_reach, rc) = (cfg.min_reach, cfg.rc);
    let mut annulus = HitPlanner::new(cfg, r.clone());
    let rep = annulus.plan(&f, 0.08, r.start()).expect("the annulus extension plans a hit");
    let h = rep.target;
    let dist = h.puck[0].hypot(h.puck[1]);
    assert!((0.3..=rc).contains(&dist), "hit point at r = {dist}");
    assert!(h.t_hit - 0.08 >= min_reach - 1e-12 && h.t_hit < t_land, "t_hit {}", h.t_hit);
    let p = f.position(h.t_hit);
    assert!((p[0] - h.puck[0]).abs() < 1e-12 && (p[1] - h.puck[1]).abs() < 1e-12);
    // and the first_inside scan itself: earliest accepted time, None when nothing qualifies
    let t = f.first_inside([0.0, 0.0], 0.3, 0.5, 0.0, 2.0, 0.002, |_| true).unwrap();
    let q = f.position(t);
    assert!(q[0].hypot(q[1]) <= 0.5 && f.position(t - 0.002)[0].hypot(f.position(t - 0.002)[1]) > 0.5);
    assert!(f.first_inside([0.0, 0.0], 0.3, 0.5, 0.0, 2.0, 0.002, |_| false).is_none());
}
