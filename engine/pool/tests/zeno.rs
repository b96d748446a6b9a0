//! Regression: shots from the strategist's games that used to exhaust the event budget
//! (20,000 events) with pressing ball-ball contacts (a bouncing-ball Zeno sequence with
//! `e_bb = 0.95`, and a zero-time loop at a grazing contact of zero normal speed). With the
//! resting-contact rule (`RESTING_SPEED`, `CONTACT_GAP`) each settles in a few hundred
//! events, the energy never grows and the rest state is valid for the next shot.
//!
//! The states were written by `experiments/pool_study/examples/pool_abort_dump.rs` from the study
//! before the fix; the file holds them as JSON (parsing reproduces the failing values).

use mimic_pool::{N_BALLS, POSITION_TOL, ShotEvent, ShotSimulator, Stroke, TableState, ThesisPhysics, ball_energy, validate_state};

#[derive(serde::Deserialize)]
struct Case {
    note: String,
    state: TableState,
    stroke: Stroke,
}

fn cases() -> Vec<Case> {
    serde_json::from_str(include_str!("data/zeno_shots.json")).expect("valid json")
}

#[test]
fn shots_that_used_to_exhaust_the_event_budget_settle() {
    let sim = ThesisPhysics::default();
    let g = *sim.geometry();
    let (m, r) = (g.ball_mass, g.ball_radius);
    let cases = cases();
    assert_eq!(cases.len(), 5);
    for c in &cases {
        let mut events = 0usize;
        let mut last = f64::INFINITY;
        let mut worst_rise: f64 = 0.0;
        let mut worst_overlap: f64 = 0.0;
        let out = sim
            .simulate_observed(&c.state, &c.stroke, &mut |_, balls| {
                events += 1;
                let e: f64 = balls.iter().map(|b| ball_energy(b, m, r)).sum();
                if last.is_finite() {
                    worst_rise = worst_rise.max(e - last);
                }
                last = e;
                for i in 0..N_BALLS {
                    for j in i + 1..N_BALLS {
                        let (a, b) = (&balls[i], &balls[j]);
                        if a.on_table() && b.on_table() {
                            let d = (a.pos[0] - b.pos[0]).hypot(a.pos[1] - b.pos[1]);
                            worst_overlap = worst_overlap.max(2.0 * r - d);
                        }
                    }
                }
            })
            .unwrap_or_else(|e| panic!("{}: {e}", c.note));
        // Measured after the fix: 127 to 508 events (see the print); the old code hit 20,000.
        println!("{}: {events} events, {:.3} s, energy rise {worst_rise:.1e} J, overlap {worst_overlap:.1e} m", c.note, out.duration);
        assert!(events < 4_000, "{}: {events} events", c.note);
        assert!(worst_rise <= 1e-12, "{}: energy grew by {worst_rise} J", c.note);
        assert!(worst_overlap < POSITION_TOL, "{}: overlap {worst_overlap} m", c.note);
        validate_state(&g, &out.final_state).unwrap_or_else(|e| panic!("{}: rest state {e}", c.note));
        let contacts = out.events.iter().filter(|e| matches!(e, ShotEvent::BallBall { .. })).count();
        assert!(contacts > 0, "{}: no contact", c.note);
    }
}

#[test]
fn a_slow_pressing_contact_is_inelastic_and_a_fast_one_keeps_e_bb() {
    // Head-on centred hits of a rolling cue ball on a resting ball 1 nm away: the struck ball
    // takes (1 + e)/2 of the speed (the normal impulse acts on the centres; rolling spin
    // has no normal component at the contact), e = e_bb above RESTING_SPEED and 0 below.
    let sim = ThesisPhysics::default();
    let g = *sim.geometry();
    let r = g.ball_radius;
    for (v0, e) in [(0.5, 0.95), (0.5 * mimic_pool::RESTING_SPEED, 0.0)] {
        let mut s = TableState::cue_only([0.8, 0.635]);
        s.balls[1] = mimic_pool::Ball::at_rest([0.8 + 2.0 * r + 1e-9, 0.635]);
        // A level cue with sin(beta) = 2/5: the ball starts rolling; the observer's second
        // call is right after the first contact.
        let stroke = Stroke { impulse: g.ball_mass * v0, psi: 0.0, alpha: 0.0, beta: (0.4f64).asin(), gamma: std::f64::consts::FRAC_PI_2 };
        let mut after = None;
        let mut n = 0;
        sim.simulate_observed(&s, &stroke, &mut |_, b| {
            n += 1;
            if n == 2 {
                after = Some(*b);
            }
        })
        .expect("settles");
        let b = after.expect("a contact");
        let ratio = b[1].vel[0] / v0;
        assert!((ratio - 0.5 * (1.0 + e)).abs() < 1e-5, "v0 {v0}: object takes {ratio}, expected {}", 0.5 * (1.0 + e));
        if e == 0.0 {
            let gap = b[1].pos[0] - b[0].pos[0] - 2.0 * r;
            assert!((gap - mimic_pool::CONTACT_GAP).abs() < 1e-9, "resting gap {gap}");
        }
    }
}

#[test]
fn random_strokes_into_racks_and_touching_clusters_always_settle() {
    // 1000 seeded shots: every other one into the 8-ball rack (0.1 mm gaps), the rest into a
    // straight row of 3-6 touching balls (1 nm gaps) at a random place and angle, with random
    // impulse (0.05-1.5 N s), side/top spin and elevation. Before the resting-contact rule
    // such clusters were where the event budget ran out; now none may, and no shot needs
    // more than 5,000 events (measured: at most ~3,900 in 4,000 such shots).
    use rand::{Rng, SeedableRng};
    let sim = ThesisPhysics::default();
    let g = *sim.geometry();
    let r = g.ball_radius;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(99);
    let mut worst = 0usize;
    for i in 0..1000 {
        let mut s = TableState::rack(&g);
        if i % 2 == 1 {
            s = TableState::cue_only([0.3, 0.3]);
            let k = rng.random_range(3..=6);
            let c = [rng.random_range(0.9..1.9), rng.random_range(0.35..0.9)];
            let a: f64 = rng.random_range(0.0..std::f64::consts::TAU);
            for j in 0..k {
                let t = j as f64 * 2.0 * r * (1.0 + 1e-9);
                s.balls[1 + j] = mimic_pool::Ball::at_rest([c[0] + t * a.cos(), c[1] + t * a.sin()]);
            }
        }
        let cue = [rng.random_range(0.1..0.5), rng.random_range(0.1..1.17)];
        s.balls[0] = mimic_pool::Ball::at_rest(cue);
        if validate_state(&g, &s).is_err() {
            continue; // a row that leaves the cloth or meets the cue ball
        }
        let target = s.balls[1].pos;
        let psi = (target[1] - cue[1]).atan2(target[0] - cue[0]) + rng.random_range(-0.05..0.05);
        let k = Stroke {
            impulse: rng.random_range(0.05..1.5),
            psi,
            alpha: rng.random_range(-0.5..0.5),
            beta: rng.random_range(-0.5..0.5),
            gamma: rng.random_range(1.2..std::f64::consts::FRAC_PI_2),
        };
        let mut events = 0usize;
        let out = sim.simulate_observed(&s, &k, &mut |_, _| events += 1).unwrap_or_else(|e| panic!("shot {i}: {e}"));
        // No two balls at rest overlap beyond the validation tolerance (what the 1 um shifts
        // of resting contacts could break). Balls may rest in a pocket's jaws, beyond the
        // cushion line; the table units and the rules tidy those (`mimic_pool::tidy_rest_state`).
        let on: Vec<[f64; 2]> = out.final_state.balls.iter().filter(|b| b.on_table()).map(|b| b.pos).collect();
        for (n, p) in on.iter().enumerate() {
            for q in &on[n + 1..] {
                let d = (p[0] - q[0]).hypot(p[1] - q[1]);
                assert!(d > 2.0 * r - POSITION_TOL, "shot {i}: balls at {p:?} and {q:?} overlap by {}", 2.0 * r - d);
            }
        }
        worst = worst.max(events);
    }
    assert!(worst < 5_000, "{worst} events");
}
