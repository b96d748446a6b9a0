//! Invariants over random shots (energy never grows, no overlap, balls stay on the table)
//! and typed errors for bad input.

use mimic_pool::{Ball, N_BALLS, PoolError, ShotSimulator, Stroke, TableState, ThesisPhysics, ball_energy};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn random_table(rng: &mut ChaCha8Rng, sim: &ThesisPhysics, n: usize) -> TableState {
    let g = *sim.geometry();
    let r = g.ball_radius;
    let mut s = TableState::cue_only([0.0, 0.0]);
    let mut placed: Vec<[f64; 2]> = Vec::new();
    for i in 0..=n {
        loop {
            let p = [rng.random_range(r..g.length - r), rng.random_range(r..g.width - r)];
            if placed.iter().all(|q| (p[0] - q[0]).hypot(p[1] - q[1]) >= 2.0 * r + 1e-6) {
                placed.push(p);
                s.balls[i] = Ball::at_rest(p);
                break;
            }
        }
    }
    s
}

#[test]
fn energy_never_grows_and_balls_never_overlap_over_random_shots() {
    let sim = ThesisPhysics::default();
    let g = *sim.geometry();
    let (m, r) = (g.ball_mass, g.ball_radius);
    let mut rng = ChaCha8Rng::seed_from_u64(8);
    let mut events = 0usize;
    for shot in 0..300 {
        let n = rng.random_range(1..=7);
        let s = random_table(&mut rng, &sim, n);
        let k = Stroke {
            impulse: rng.random_range(0.02..2.0),
            psi: rng.random_range(-3.2..3.2),
            alpha: rng.random_range(-0.6..0.6),
            beta: rng.random_range(-0.6..0.6),
            gamma: rng.random_range(1.0..std::f64::consts::FRAC_PI_2),
        };
        let mut last = f64::INFINITY;
        let mut worst: f64 = 0.0;
        let out = sim
            .simulate_observed(&s, &k, &mut |_, balls| {
                let e: f64 = balls.iter().map(|b| ball_energy(b, m, r)).sum();
                if last.is_finite() {
                    worst = worst.max(e - last);
                }
                last = e;
                for i in 0..N_BALLS {
                    for j in i + 1..N_BALLS {
                        let (a, b) = (&balls[i], &balls[j]);
                        if a.on_table() && b.on_table() {
                            let d = (a.pos[0] - b.pos[0]).hypot(a.pos[1] - b.pos[1]);
                            assert!(d > 2.0 * r - 1e-8, "shot {shot}: balls {i}, {j} overlap ({d})");
                        }
                    }
                }
            })
            .unwrap_or_else(|e| panic!("shot {shot}: {e}"));
        // Snapping onto rolling or rest may round; nothing physical may add energy.
        assert!(worst <= 1e-12, "shot {shot}: energy grew by {worst:e} J");
        events += out.events.len();
        for (i, b) in out.final_state.balls.iter().enumerate().filter(|(_, b)| b.on_table()) {
            let [x, y] = b.pos;
            assert!(x > r - 1e-8 && x < g.length - r + 1e-8 && y > r - 1e-8 && y < g.width - r + 1e-8, "shot {shot}: ball {i} at {x}, {y}");
        }
    }
    assert!(events > 300, "the random shots exercise contacts: {events} events");
}

#[test]
fn bad_input_gets_a_typed_error_naming_the_culprit() {
    let sim = ThesisPhysics::default();
    let g = *sim.geometry();
    let r = g.ball_radius;
    let ok = Stroke::centre(0.3, 0.0);
    let mut s = TableState::cue_only([1.0, 0.6]);
    s.balls[3] = Ball::at_rest([1.0 + r, 0.6]);
    assert!(matches!(sim.simulate(&s, &ok), Err(PoolError::Overlap { a: 0, b: 3, .. })));
    let s = TableState::cue_only([g.length + 0.1, 0.6]);
    assert!(matches!(sim.simulate(&s, &ok), Err(PoolError::OffTable { ball: 0, .. })));
    let mut s = TableState::cue_only([1.0, 0.6]);
    s.balls[5] = Ball::at_rest([f64::NAN, 0.3]);
    assert_eq!(sim.simulate(&s, &ok), Err(PoolError::NonFiniteState { ball: 5 }));
    let mut s = TableState::cue_only([1.0, 0.6]);
    s.balls[0] = Ball::pocketed([0.0, 0.0], mimic_pool::Pocket::TopLeft);
    s.balls[1] = Ball::at_rest([1.0, 0.6]);
    assert_eq!(sim.simulate(&s, &ok), Err(PoolError::CueBallPocketed));
    let s = TableState::cue_only([1.0, 0.6]);
    let nan = Stroke { psi: f64::NAN, ..ok };
    assert!(matches!(sim.simulate(&s, &nan), Err(PoolError::NonFiniteStroke { name: "psi", .. })));
    assert_eq!(sim.simulate(&s, &Stroke::centre(0.0, 0.0)), Err(PoolError::NonPositiveImpulse(0.0)));
    let miscue = Stroke { alpha: 1.6, ..ok };
    assert!(matches!(sim.simulate(&s, &miscue), Err(PoolError::MissCue { .. })));
    let up = Stroke { gamma: 2.0, ..ok };
    assert!(matches!(sim.simulate(&s, &up), Err(PoolError::StrokeOutOfRange { name: "gamma", .. })));
    let hard = Stroke::centre(5.0, 0.0);
    assert!(matches!(sim.simulate(&s, &hard), Err(PoolError::StrokeOutOfRange { name: "impulse", .. })));
    let tight = ThesisPhysics::default().with_max_events(5);
    assert_eq!(tight.simulate(&TableState::rack(&g), &Stroke::centre(1.5, 0.0)), Err(PoolError::EventBudget(5)));
    let bad = ThesisPhysics::default();
    assert!(matches!(bad.simulate_sampled(&s, &ok, 0.0, &mut |_, _| {}), Err(PoolError::InvalidParameter { name: "dt", .. })));
}

#[test]
fn samples_are_evenly_spaced_and_end_at_rest() {
    let sim = ThesisPhysics::default();
    let s = TableState::cue_only([0.5, 0.5]);
    let mut ts = Vec::new();
    let mut last = None;
    let out = sim
        .simulate_sampled(&s, &Stroke::centre(0.3, 0.4), 0.01, &mut |t, b| {
            ts.push(t);
            last = Some(b[0]);
        })
        .unwrap();
    assert!(ts.windows(2).all(|w| ((w[1] - w[0]) - 0.01).abs() < 1e-12));
    assert!(*ts.last().unwrap() >= out.duration);
    let b = last.unwrap();
    assert_eq!(b.vel, [0.0; 2]);
    assert_eq!(b.pos, out.final_state.balls[0].pos);
}
