//! `ThesisPhysics::pooltool_matched()` (pooltool's ball physics on the thesis' event engine)
//! against closed-form results of the laws it is matched to, typed in here from their
//! sources (pooltool 0.6.0 defaults `u_s` = 0.2, `u_r` = 0.01, `u_sp` = 10/9 * 2/5 r_B,
//! `e_b` = 0.95, Alciatore's ball-ball friction, Han (2005) cushions with `e_c` = 0.85,
//! `f_c` = 0.2 and the nose at 0.64 ball diameters), sharing no code with the simulator. The
//! agreement with pooltool itself, shot by shot, is `benches/peers/pool_vs_pooltool.py`.

use mimic_pool::{
    Ball, BallMotion, ContactModels, CushionModel, N_BALLS, PoolError, ShotSimulator, Stroke, TableGeometry, TableState, ThesisParams,
    ThesisPhysics, ball_energy,
};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const G: f64 = 9.81;
const R: f64 = 0.028575;
const M: f64 = 0.17;
const U_S: f64 = 0.2;
const U_R: f64 = 0.01;
const E_B: f64 = 0.95;
/// pooltool's spin deceleration `5 u_sp g / (2 r_B)` with `u_sp = (10 * 2/5 / 9) r_B`.
const SPIN_DECEL: f64 = 5.0 * (10.0 * 0.4 / 9.0) * G / 2.0;

fn speed(b: &Ball) -> f64 {
    b.vel[0].hypot(b.vel[1])
}

/// States after every event.
fn trace(sim: &ThesisPhysics, s: &TableState, k: &Stroke) -> Vec<(f64, [Ball; N_BALLS])> {
    let mut out = Vec::new();
    sim.simulate_observed(s, k, &mut |t, b| out.push((t, *b))).unwrap();
    out
}

#[test]
fn the_thesis_calibration_stays_the_default() {
    let sim = ThesisPhysics::default();
    assert_eq!(*sim.params(), ThesisParams::default());
    assert_eq!(*sim.contact_models(), ContactModels::default());
    let m = ThesisPhysics::pooltool_matched();
    assert_eq!(*m.params(), ThesisParams::pooltool_matched());
    assert_eq!(*m.contact_models(), ContactModels::pooltool());
}

#[test]
fn a_rolling_ball_stops_after_v2_over_2_mu_r_g() {
    let sim = ThesisPhysics::pooltool_matched();
    for v0 in [0.2, 0.4, 0.6] {
        // sin(beta) = 2/5: natural roll from the stroke on, no sliding phase.
        let k = Stroke { beta: 0.4f64.asin(), ..Stroke::centre(M * v0, 0.0) };
        let start = [0.1, 0.635];
        let out = sim.simulate(&TableState::cue_only(start), &k).unwrap();
        assert!(out.events.is_empty(), "v0 {v0}: {:?}", out.events);
        let d = out.final_state.balls[0].pos[0] - start[0];
        let d_ref = v0 * v0 / (2.0 * U_R * G);
        assert!((d - d_ref).abs() < 1e-9, "v0 {v0}: rolled {d} m, v^2/(2 mu_r g) = {d_ref} m");
        assert!((out.duration - v0 / (U_R * G)).abs() < 1e-9, "v0 {v0}: {} s", out.duration);
    }
}

#[test]
fn a_stun_shot_rolls_at_five_sevenths_after_the_constant_friction_sliding_distance() {
    let sim = ThesisPhysics::pooltool_matched();
    for v0 in [0.5, 1.5, 2.5] {
        let start = [0.1, 0.635];
        let tr = trace(&sim, &TableState::cue_only(start), &Stroke::centre(M * v0, 0.0));
        let (t_roll, b) = tr.iter().find(|(_, b)| b[0].motion == BallMotion::Rolling).unwrap();
        let b = b[0];
        // Constant sliding friction u_s m g: the slip v - r omega falls at 7/2 u_s g, so
        // sliding ends at t = 2 v0 / (7 u_s g), at 5/7 v0, after v0 t - u_s g t^2 / 2
        // = 12 v0^2 / (49 u_s g).
        let t_ref = 2.0 * v0 / (7.0 * U_S * G);
        assert!((t_roll - t_ref).abs() < 1e-12, "v0 {v0}: rolls at {t_roll} s, reference {t_ref} s");
        assert!((speed(&b) - 5.0 / 7.0 * v0).abs() < 1e-12, "v0 {v0}: {}", speed(&b));
        let x_ref = start[0] + 12.0 * v0 * v0 / (49.0 * U_S * G);
        assert!((b.pos[0] - x_ref).abs() < 1e-12, "v0 {v0}: x {} vs {x_ref}", b.pos[0]);
        // ... then rolls (5/7 v0)^2 / (2 u_r g) farther (the longest shot stays short of the rail).
        let out = sim.simulate(&TableState::cue_only(start), &Stroke::centre(M * v0, 0.0)).unwrap();
        let v1 = 5.0 / 7.0 * v0;
        let rest_ref = x_ref + v1 * v1 / (2.0 * U_R * G);
        if rest_ref < 2.54 - R {
            let x = out.final_state.balls[0].pos[0];
            assert!((x - rest_ref).abs() < 1e-9, "v0 {v0}: rests at {x}, reference {rest_ref}");
        }
    }
}

#[test]
fn side_spin_decays_at_pooltools_rate() {
    let sim = ThesisPhysics::pooltool_matched();
    let k = Stroke { alpha: 0.3, ..Stroke::centre(0.08, 0.0) };
    let tr = trace(&sim, &TableState::cue_only([0.4, 0.635]), &k);
    let w0 = tr[0].1[0].spin[2];
    let (t_out, _) = tr.iter().find(|(t, b)| *t > 0.0 && b[0].spin[2] == 0.0).unwrap();
    assert!((t_out - w0 / SPIN_DECEL).abs() < 1e-9, "{t_out} vs {}", w0 / SPIN_DECEL);
}

#[test]
fn a_straight_hit_transfers_the_restitution_and_the_alciatore_spin() {
    let sim = ThesisPhysics::pooltool_matched();
    for (v0, gap) in [(0.6, 0.3), (1.2, 0.5), (2.0, 0.9)] {
        let mut s = TableState::cue_only([0.4, 0.635]);
        s.balls[1] = Ball::at_rest([0.4 + 2.0 * R + gap, 0.635]);
        let k = Stroke { beta: 0.4f64.asin(), ..Stroke::centre(M * v0, 0.0) };
        let tr = trace(&sim, &s, &k);
        let (_, after) = tr.iter().find(|(_, b)| b[1].vel[0] > 0.0).unwrap();
        let (c, o) = (after[0], after[1]);
        // The cue ball rolled `gap` at the deceleration u_r g.
        let v = (v0 * v0 - 2.0 * U_R * G * gap).sqrt();
        // Normal: equal masses, restitution e_b.
        assert!((o.vel[0] - 0.5 * (1.0 + E_B) * v).abs() < 1e-9, "v {v}: object {}", o.vel[0]);
        assert!((c.vel[0] - 0.5 * (1.0 - E_B) * v).abs() < 1e-9, "v {v}: cue {}", c.vel[0]);
        assert!(o.vel[1].abs() < 1e-12 && c.vel[1].abs() < 1e-12);
        // Tangential: the rolling cue ball's contact point moves down at v against the object
        // ball's. Friction mu = 0.009951 + 0.108 exp(-1.088 v) (Alciatore TP A-14) changes each
        // ball's contact velocity by mu e_b v vertically (pooltool scales it with the separation
        // speed), which only spins: the object ball gets omega_y = -5/2 mu e_b v / r_B (draw).
        let mu = 0.009951 + 0.108 * (-1.088 * v).exp();
        let w_ref = -2.5 * mu * E_B * v / R;
        assert!((o.spin[1] - w_ref).abs() < 1e-9 * w_ref.abs(), "v {v}: omega_y {} vs {w_ref}", o.spin[1]);
        assert!(o.spin[0].abs() < 1e-12 && o.spin[2].abs() < 1e-12);
        assert!((c.spin[1] - (v / R + w_ref)).abs() < 1e-9 * w_ref.abs(), "v {v}: cue omega_y {}", c.spin[1]);
    }
}

/// Han (2005) for a rolling ball meeting the cushion head-on at speed v, worked out by hand:
/// the nose touches at theta = asin(h / r_B - 1) above the equator; the contact point slips up
/// the cushion at s = v (1 + sin theta) (centre velocity plus the rolling spin), the normal
/// impulse per unit mass is P = (1 + e_c) v cos theta. If s / (7/2) > f_c P the ball slides
/// through the impact and the friction impulse is f_c P, else the one that stops the slip,
/// s / (7/2). The centre leaves at v' = v - (P cos theta + F sin theta) with F the friction
/// impulse per unit mass (both along the inward normal's opposite).
fn han_head_on(v: f64, e: f64, f: f64, h: f64) -> f64 {
    let st = h / R - 1.0;
    let ct = (1.0 - st * st).sqrt();
    let s = v * (1.0 + st);
    let p = (1.0 + e) * v * ct;
    let friction = if s / 3.5 > f * p { f * p } else { s / 3.5 };
    v - (p * ct + friction * st)
}

#[test]
fn a_head_on_cushion_hit_rebounds_as_han_2005_says() {
    let h = 0.64 * 2.0 * R;
    for (e, f) in [(0.85, 0.2), (0.85, 0.5), (0.6, 0.1)] {
        let models =
            ContactModels { cushion: CushionModel::Han2005 { height: h, restitution: e, friction: f }, ..ContactModels::pooltool() };
        let sim =
            ThesisPhysics::new(TableGeometry::default(), ThesisParams::pooltool_matched()).unwrap().with_contact_models(models).unwrap();
        for v0 in [0.8, 1.5] {
            // Natural roll straight down onto the bottom cushion (y = 0).
            let k = Stroke { beta: 0.4f64.asin(), ..Stroke::centre(M * v0, -std::f64::consts::FRAC_PI_2) };
            let start = [0.9, 0.7];
            let tr = trace(&sim, &TableState::cue_only(start), &k);
            let i = tr.iter().position(|(_, b)| b[0].vel[1] > 0.0).expect("the ball reaches the cushion");
            let out = tr[i].1[0];
            let v = (v0 * v0 - 2.0 * U_R * G * (start[1] - R)).sqrt();
            let v_ref = -han_head_on(v, e, f, h);
            assert!((out.vel[1] - v_ref).abs() < 1e-9, "e {e} f {f} v {v}: rebound {} vs {v_ref}", out.vel[1]);
            assert!(out.vel[0].abs() < 1e-12 && out.spin[2].abs() < 1e-12, "{out:?}");
        }
    }
}

#[test]
fn energy_never_grows_with_pooltools_contacts() {
    let sim = ThesisPhysics::pooltool_matched();
    let g = *sim.geometry();
    let (m, r) = (g.ball_mass, g.ball_radius);
    let mut rng = ChaCha8Rng::seed_from_u64(19);
    for shot in 0..150 {
        let mut s = TableState::cue_only([0.0, 0.0]);
        let mut placed: Vec<[f64; 2]> = Vec::new();
        for i in 0..=rng.random_range(1..=6) {
            loop {
                let p = [rng.random_range(r..g.length - r), rng.random_range(r..g.width - r)];
                if placed.iter().all(|q| (p[0] - q[0]).hypot(p[1] - q[1]) >= 2.0 * r + 1e-6) {
                    placed.push(p);
                    s.balls[i] = Ball::at_rest(p);
                    break;
                }
            }
        }
        let k = Stroke {
            impulse: rng.random_range(0.02..1.5),
            psi: rng.random_range(-3.2..3.2),
            alpha: rng.random_range(-0.6..0.6),
            beta: rng.random_range(-0.6..0.6),
            gamma: rng.random_range(1.0..std::f64::consts::FRAC_PI_2),
        };
        let mut last = f64::INFINITY;
        let mut worst: f64 = 0.0;
        sim.simulate_observed(&s, &k, &mut |_, balls| {
            let e: f64 = balls.iter().map(|b| ball_energy(b, m, r)).sum();
            if last.is_finite() {
                worst = worst.max(e - last);
            }
            last = e;
        })
        .unwrap_or_else(|e| panic!("shot {shot}: {e}"));
        assert!(worst <= 1e-12, "shot {shot}: energy grew by {worst:e} J");
    }
}

#[test]
fn bad_contact_models_are_refused_by_name() {
    let sim = || ThesisPhysics::new(TableGeometry::default(), ThesisParams::pooltool_matched()).unwrap();
    let han = |height, restitution, friction| ContactModels {
        cushion: CushionModel::Han2005 { height, restitution, friction },
        ..ContactModels::pooltool()
    };
    let err = |m: ContactModels| sim().with_contact_models(m).unwrap_err();
    assert!(matches!(err(han(0.5 * R, 0.85, 0.2)), PoolError::InvalidParameter { name: "cushion.height", .. }));
    assert!(matches!(err(han(1.28 * R, 1.2, 0.2)), PoolError::InvalidParameter { name: "cushion.restitution", .. }));
    assert!(matches!(err(han(1.28 * R, 0.85, f64::NAN)), PoolError::InvalidParameter { name: "cushion.friction", .. }));
}
