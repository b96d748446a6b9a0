//! The impact model of App. A ((A.1), the circle, the outgoing parabola, (A.2)) against its
//! own invariants: the flights pass the points they were solved for, the forward map of the
//! hit reproduces the asked-for velocity, bad cases are typed "no hit" answers.

use mimic_volleyball::NoHit;
use mimic_volleyball::impact::{ImpactModel, Parabola, outgoing_velocity};

const G: f64 = 2.539;

#[test]
fn circle_crossing_lies_on_the_circle_and_is_the_earliest_accepted() {
    // from the left, over the net, falling into the robot's half
    let f = Parabola { t0: 0.0, p0: [-0.85, 0.15], v0: [1.4, 1.3], g: G };
    let t = f.circle_crossing([0.0, 0.0], 0.5, 0.0, 2.0, 0.002, |_| true).expect("crosses");
    let p = f.position(t);
    assert!((p[0].hypot(p[1]) - 0.5).abs() < 1e-9, "on the circle: |p| = {}", p[0].hypot(p[1]));
    // a dense independent scan finds no earlier crossing
    let first = (0..200_000).map(|k| k as f64 * 1e-5).find(|&s| {
        let q = f.position(s);
        q[0].hypot(q[1]) < 0.5
    });
    assert!((first.unwrap() - t).abs() < 2e-5, "scan {first:?} vs {t}");
    // rejecting the first crossing gives a later one, rejecting all gives none
    let later = f.circle_crossing([0.0, 0.0], 0.5, 0.0, 2.0, 0.002, |q| q[0] > 0.3);
    assert!(later.is_none_or(|s| s > t));
    assert_eq!(f.circle_crossing([0.0, 0.0], 0.5, 0.0, 2.0, 0.002, |_| false), None);
    // a flight that never comes near
    let far = Parabola { t0: 0.0, p0: [-1.0, 0.7], v0: [-1.0, 0.0], g: G };
    assert_eq!(far.circle_crossing([0.0, 0.0], 0.5, 0.0, 2.0, 0.002, |_| true), None);
}

#[test]
fn outgoing_flight_passes_both_waypoints() {
    for hit in [[0.0, 0.5], [-0.2, 0.45], [0.3, 0.4]] {
        let (w1, w2) = ([-0.40, 0.34], [-0.80, 0.0]);
        let (v, t1, t2) = outgoing_velocity(hit, w1, w2, G).expect("exists");
        assert!(0.0 < t1 && t1 < t2 && v[0] < 0.0);
        let f = Parabola { t0: 0.0, p0: hit, v0: v, g: G };
        for (w, t) in [(w1, t1), (w2, t2)] {
            let p = f.position(t);
            assert!((p[0] - w[0]).abs() < 1e-12 && (p[1] - w[1]).abs() < 1e-12, "{p:?} vs {w:?}");
        }
    }
    // waypoints on both sides of the hit, or a line that needs an upward "gravity"
    assert!(matches!(outgoing_velocity([0.0, 0.5], [-0.4, 0.3], [0.4, 0.1], G), Err(NoHit::NoOutgoingParabola { .. })));
    assert!(matches!(outgoing_velocity([0.0, 0.5], [-0.4, 0.4], [-0.8, 0.4], G), Err(NoHit::NoOutgoingParabola { .. })));
}

#[test]
fn plate_state_reproduces_the_outgoing_velocity_for_any_restitution_and_stick() {
    let v_in = [1.1, -0.9];
    let v_out = [-1.7, -0.45];
    for eps in [0.0, 0.1, 0.5, 1.0] {
        for stick in [0.0, 1.0 / 3.0, 0.5, 1.0] {
            let m = ImpactModel { restitution: eps, stick };
            let h = m.plate_state(v_in, v_out).expect("solvable");
            let back = m.outgoing(v_in, &h);
            assert!((back[0] - v_out[0]).abs() < 1e-12 && (back[1] - v_out[1]).abs() < 1e-12, "eps {eps} stick {stick}: {back:?}");
            // the plate moves along its normal, towards the puck's side
            let n = h.normal;
            assert!((h.w[0] * n[1] - h.w[1] * n[0]).abs() < 1e-12);
            assert!((n[0].hypot(n[1]) - 1.0).abs() < 1e-12 && (h.psi.cos() - n[0]).abs() < 1e-12);
        }
    }
    // the thesis' model (full stick): the plate normal is the outgoing direction
    let h = ImpactModel { restitution: 0.3, stick: 1.0 }.plate_state(v_in, v_out).unwrap();
    let s = v_out[0].hypot(v_out[1]);
    assert!((h.normal[0] - v_out[0] / s).abs() < 1e-12 && (h.normal[1] - v_out[1] / s).abs() < 1e-12);
}

#[test]
fn a_puck_flying_away_faster_than_the_plate_can_push_is_no_approach() {
    // incoming already faster along the outgoing direction than asked for
    let m = ImpactModel { restitution: 0.5, stick: 1.0 };
    let r = m.plate_state([-3.0, 0.0], [-1.0, 0.0]);
    assert!(matches!(r, Err(NoHit::NoApproach { .. })), "{r:?}");
    assert_eq!(r.unwrap_err().code(), 3);
}
