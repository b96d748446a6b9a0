//! Physics checks of `ThesisPhysics` against closed-form results and the independent RK4
//! references of `common` (thesis App. C).

mod common;

use common::{M, R, RefBall};
use mimic_pool::{Ball, BallMotion, N_BALLS, Pocket, ShotEvent, ShotSimulator, Stroke, TableState, ThesisPhysics};

fn two_balls(cue: [f64; 2], object: [f64; 2]) -> TableState {
    let mut s = TableState::cue_only(cue);
    s.balls[1] = Ball::at_rest(object);
    s
}

/// States after every event.
fn trace(sim: &ThesisPhysics, s: &TableState, k: &Stroke) -> Vec<(f64, [Ball; N_BALLS])> {
    let mut out = Vec::new();
    sim.simulate_observed(s, k, &mut |t, b| out.push((t, *b))).unwrap();
    out
}

fn speed(b: &Ball) -> f64 {
    b.vel[0].hypot(b.vel[1])
}

#[test]
fn centre_hit_rolls_at_five_sevenths_after_the_analytic_sliding_distance() {
    let sim = ThesisPhysics::default();
    for v0 in [0.5, 1.5, 3.0] {
        let start = [0.3, 0.635];
        let tr = trace(&sim, &TableState::cue_only(start), &Stroke::centre(M * v0, 0.0));
        let (t_roll, b) = tr.iter().find(|(_, b)| b[0].motion == BallMotion::Rolling).unwrap();
        let b = b[0];
        // Centre hit: no spin, slip = v; sliding ends at 5/7 v0 (conservation of angular
        // momentum about the contact point), whatever the friction law.
        assert!((speed(&b) - 5.0 / 7.0 * v0).abs() < 1e-12, "v0 {v0}: {}", speed(&b));
        assert!(b.vel[1].abs() < 1e-15);
        let (rb, t_ref) = common::slide_until_rolling(RefBall { x: start[0], y: start[1], vx: v0, vy: 0.0, wx: 0.0, wy: 0.0 }, 1e-6);
        assert!((b.pos[0] - rb.x).abs() < 1e-6, "v0 {v0}: x {} vs RK4 {}", b.pos[0], rb.x);
        assert!((t_roll - t_ref).abs() < 1e-5, "v0 {v0}: t {t_roll} vs RK4 {t_ref}");
    }
}

#[test]
fn slow_shot_rests_where_the_rolling_law_says() {
    let sim = ThesisPhysics::default();
    let v0 = 0.5;
    let start = [0.3, 0.635];
    let out = sim.simulate(&TableState::cue_only(start), &Stroke::centre(M * v0, 0.0)).unwrap();
    assert!(out.events.is_empty());
    let (rb, t_slide) = common::slide_until_rolling(RefBall { x: start[0], y: start[1], vx: v0, vy: 0.0, wx: 0.0, wy: 0.0 }, 1e-6);
    let (_, s_roll, t_roll) = common::roll(rb.vx, f64::INFINITY, 1e-5);
    let x_ref = rb.x + s_roll;
    let x = out.final_state.balls[0].pos[0];
    assert!((x - x_ref).abs() < 1e-5, "rest at {x}, reference {x_ref}");
    assert!((out.duration - (t_slide + t_roll)).abs() < 1e-3, "{} vs {}", out.duration, t_slide + t_roll);
}

#[test]
fn natural_roll_stroke_starts_rolling_and_draw_comes_back() {
    let sim = ThesisPhysics::default();
    let s = TableState::cue_only([0.8, 0.635]);
    // sin(beta) = 2/5: the contact at 7/5 r_B above the cloth gives exact rolling.
    let k = Stroke { beta: 0.4f64.asin(), ..Stroke::centre(0.2, 0.0) };
    let tr = trace(&sim, &s, &k);
    assert_eq!(tr[0].1[0].motion, BallMotion::Rolling);
    // Strong backspin (draw) on a stop shot into a ball: the cue ball comes back.
    let s = two_balls([0.8, 0.635], [1.1, 0.635]);
    let k = Stroke { beta: -0.5, ..Stroke::centre(0.5, 0.0) };
    let out = sim.simulate(&s, &k).unwrap();
    assert!(out.final_state.balls[0].pos[0] < 1.1 - 2.0 * R - 0.05, "{:?}", out.final_state.balls[0]);
}

#[test]
fn head_on_centred_hit_transfers_speed_per_e_bb() {
    let sim = ThesisPhysics::default();
    let e = sim.params().e_bb;
    for (v0, gap) in [(1.0, 0.7), (2.0, 0.7), (1.0, 0.02)] {
        // gap 0.02 m: the cue ball still slides at contact (stun), 0.7 m: it rolls.
        let s = two_balls([0.5, 0.635], [0.5 + 2.0 * R + gap, 0.635]);
        let tr = trace(&sim, &s, &Stroke::centre(M * v0, 0.0));
        let (_, after) = tr.iter().zip(&tr[1..]).find_map(|(_, b)| (b.1[1].vel[0] > 0.0).then_some(b)).unwrap();
        let (c, o) = (after[0], after[1]);
        // Equal masses, normal impulse only: v_obj' / (v_cue' + v_obj') = (1 + e_bb) / 2.
        let ratio = o.vel[0] / (c.vel[0] + o.vel[0]);
        assert!((ratio - 0.5 * (1.0 + e)).abs() < 1e-12, "v0 {v0} gap {gap}: {ratio}");
        assert!(o.vel[1].abs() < 1e-12 && c.vel[1].abs() < 1e-12);
    }
}

#[test]
fn cushion_rebound_follows_the_regression_planes() {
    let sim = ThesisPhysics::default();
    for deg in [0.0f64, 15.0, 30.0, 45.0, 60.0, 75.0] {
        for v0 in [1.0, 2.0, 2.8] {
            let d = deg.to_radians();
            let (xc, dist) = (1.9, 1.15);
            let start = [xc - dist * d.sin(), R + dist * d.cos()];
            let psi = -std::f64::consts::FRAC_PI_2 + d;
            let tr = trace(&sim, &TableState::cue_only(start), &Stroke::centre(M * v0, psi));
            let i = tr.iter().position(|(_, b)| b[0].vel[1] > 0.0).expect("the ball reaches the cushion");
            let (t1, before) = tr[i - 1];
            let (tc, after) = tr[i];
            assert_eq!(before[0].motion, BallMotion::Rolling, "{deg} deg: rolls into the cushion");
            let (v_in, _, _) = common::roll(speed(&before[0]), tc - t1, 1e-5);
            let e = common::e_bc(v_in, d);
            let dv = common::delta_v(v_in, d);
            let out = after[0];
            let angle_out = out.vel[0].atan2(out.vel[1]);
            let angle_ref = (d.tan() / e).atan();
            assert!((angle_out - angle_ref).abs() < 1e-6, "{deg} deg {v_in}: {angle_out} vs {angle_ref}");
            assert!((speed(&out) - dv * v_in).abs() < 1e-6, "{deg} deg {v_in}: {} vs {}", speed(&out), dv * v_in);
        }
    }
}

#[test]
fn side_spin_decays_at_the_rate_of_c1() {
    let sim = ThesisPhysics::default();
    let p = *sim.params();
    let k = Stroke { alpha: 0.3, ..Stroke::centre(0.08, 0.0) };
    let tr = trace(&sim, &TableState::cue_only([0.4, 0.635]), &k);
    let w0 = tr[0].1[0].spin[2];
    // omega_z = |p| r_B sin(alpha) / Theta for a level stroke.
    let w_ref = 0.08 * R * 0.3f64.sin() / (0.4 * M * R * R);
    assert!((w0 - w_ref).abs() < 1e-9 * w_ref, "{w0} vs {w_ref}");
    // (C.1): |d omega_z/dt| = 2/(3 Theta) m g rho lambda_sa = 5 g rho lambda_sa / (3 r_B^2).
    let rate = 5.0 * 9.81 * p.rho * 0.2014 / (3.0 * R * R);
    let (t_out, _) = tr.iter().find(|(t, b)| *t > 0.0 && b[0].spin[2] == 0.0).unwrap();
    assert!((t_out - w0 / rate).abs() < 1e-9, "{t_out} vs {}", w0 / rate);
}

#[test]
fn balls_drop_into_side_and_corner_pockets_and_bounce_off_cushions() {
    let sim = ThesisPhysics::default();
    let g = *sim.geometry();
    let pocketed = |s: TableState, k: Stroke| {
        let out = sim.simulate(&s, &k).unwrap();
        out.pocketed().next().map(|(_, p)| p)
    };
    let centre = [0.5 * g.length, 0.5 * g.width];
    let down = -std::f64::consts::FRAC_PI_2;
    assert_eq!(pocketed(TableState::cue_only(centre), Stroke::centre(0.3, down)), Some(Pocket::BottomSide));
    let psi = (-(0.5 * g.width)).atan2(-(0.25 * g.length));
    let s = TableState::cue_only([0.25 * g.length, 0.5 * g.width]);
    assert_eq!(pocketed(s, Stroke::centre(0.3, psi)), Some(Pocket::BottomLeft));
    // Straight down at x = 0.7: cushion, no pocket.
    let out = sim.simulate(&TableState::cue_only([0.7, 0.6]), &Stroke::centre(0.2, down)).unwrap();
    assert!(out.pocketed().next().is_none());
    assert!(matches!(out.events[0], ShotEvent::Cushion { ball: 0, .. }));
    // Object ball cut into the top-right corner pocket.
    let target = [g.length - 0.3, g.width - 0.3];
    let dir = [g.length - target[0], g.width - target[1]];
    let n = dir[0].hypot(dir[1]);
    let ghost = [target[0] - 2.0 * R * dir[0] / n, target[1] - 2.0 * R * dir[1] / n];
    let cue = [1.4, 0.9];
    let psi = (ghost[1] - cue[1]).atan2(ghost[0] - cue[0]);
    let out = sim.simulate(&two_balls(cue, target), &Stroke::centre(0.4, psi)).unwrap();
    assert_eq!(out.first_hit(), Some(1));
    assert_eq!(out.pocketed().next(), Some((1, Pocket::TopRight)));
}

#[test]
fn break_leaves_no_overlap_and_is_deterministic_across_threads() {
    let sim = ThesisPhysics::default();
    let g = *sim.geometry();
    let rack = TableState::rack(&g);
    let stroke = Stroke::centre(1.6, 0.002);
    let first = sim.simulate(&rack, &stroke).unwrap();
    assert!(first.events.len() > 25, "{}", first.events.len());
    let mut moved = 0;
    for (i, b) in first.final_state.balls.iter().enumerate() {
        if b.on_table() {
            assert!(b.pos[0] > R - 1e-9 && b.pos[0] < g.length - R + 1e-9, "{i} {:?}", b.pos);
            assert!(b.pos[1] > R - 1e-9 && b.pos[1] < g.width - R + 1e-9, "{i} {:?}", b.pos);
            assert_eq!(b.motion, BallMotion::Stationary);
        }
        let p0 = rack.balls[i].pos;
        if (b.pos[0] - p0[0]).hypot(b.pos[1] - p0[1]) > 0.1 {
            moved += 1;
        }
        for (j, c) in first.final_state.balls.iter().enumerate().skip(i + 1) {
            if b.on_table() && c.on_table() {
                let d = (b.pos[0] - c.pos[0]).hypot(b.pos[1] - c.pos[1]);
                assert!(d > 2.0 * R - 1e-9, "balls {i} {j} overlap: {d}");
            }
        }
    }
    // Pairwise instantaneous collisions pass most of the momentum along the rack's lines to
    // its back corners (see docs/pool-physics.md), so fewer balls move far than in a real
    // break; still, the rack must open.
    assert!(moved >= 5, "a break opens the rack: {moved} balls moved > 10 cm");
    let again: Vec<_> = std::thread::scope(|sc| {
        let h: Vec<_> = (0..4).map(|_| sc.spawn(|| sim.simulate(&rack, &stroke).unwrap())).collect();
        h.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for o in again {
        assert_eq!(o, first);
    }
}
