//! Rest states with a ball in a pocket's jaw become valid shot inputs, with every moved ball
//! at the nearest free point (checked against an independent grid search).
//!
//! `data/jaw_rest_states.json` holds the 16 rest states of the Sec. 4.7 study (settings
//! with-repositioning/human/d1 and fake-repositioning/human/d0, 1200 games per start) that the
//! old tidying (clamp onto the playing rectangle, push apart overlaps below 1 mm) left invalid:
//! the clamped ball landed 1.2-7.7 mm deep in a ball resting at the jaw, the next stroke was
//! refused and 3 games were abandoned. Written by
//! `experiments/pool_study/examples/pool_abort_dump.rs`.

use mimic_pool::{Ball, PoolError, TableGeometry, TableState, nearest_free_spot, tidy_rest_state, validate_state};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

#[derive(serde::Deserialize)]
struct Case {
    old_tidy_left: String,
    rest_state: TableState,
}

fn valid_or_scratch(g: &TableGeometry, s: &TableState) -> bool {
    matches!(validate_state(g, s), Ok(()) | Err(PoolError::CueBallPocketed))
}

/// Independent reference: the nearest feasible point of a `step` grid in a window around
/// `target` (a grid point is feasible when it is inside the rectangle and `2r` clear).
fn grid_nearest(g: &TableGeometry, s: &TableState, ball: usize, target: [f64; 2], half: f64, step: f64) -> Option<f64> {
    let r = g.ball_radius;
    let k = (half / step) as i64;
    let mut best: Option<f64> = None;
    for a in -k..=k {
        for b in -k..=k {
            let q = [target[0] + a as f64 * step, target[1] + b as f64 * step];
            let inside = q[0] >= r && q[0] <= g.length - r && q[1] >= r && q[1] <= g.width - r;
            let clear =
                s.balls.iter().enumerate().all(|(j, o)| j == ball || !o.on_table() || (o.pos[0] - q[0]).hypot(o.pos[1] - q[1]) >= 2.0 * r);
            if inside && clear {
                let d = (q[0] - target[0]).hypot(q[1] - target[1]);
                best = Some(best.map_or(d, |x: f64| x.min(d)));
            }
        }
    }
    best
}

#[test]
fn study_rest_states_with_a_ball_in_a_jaw_become_valid_with_minimal_moves() {
    let g = TableGeometry::default();
    let cases: Vec<Case> = serde_json::from_str(include_str!("data/jaw_rest_states.json")).unwrap();
    assert_eq!(cases.len(), 16);
    let step = 2e-4;
    for c in &cases {
        assert!(!valid_or_scratch(&g, &c.rest_state), "the recorded state is invalid as it stands");
        let mut tidied = c.rest_state;
        tidy_rest_state(&g, &mut tidied);
        assert!(
            valid_or_scratch(&g, &tidied),
            "still invalid ({:?}); the old tidying left: {}",
            validate_state(&g, &tidied),
            c.old_tidy_left
        );
        for (i, (before, after)) in c.rest_state.balls.iter().zip(&tidied.balls).enumerate() {
            assert_eq!(before.on_table(), after.on_table());
            if before.pos == after.pos {
                continue;
            }
            let moved = (after.pos[0] - before.pos[0]).hypot(after.pos[1] - before.pos[1]);
            // only the ball in the jaw moves (the rest state has no overlaps)
            let r = g.ball_radius;
            let [x, y] = before.pos;
            assert!(x < r || x > g.length - r || y < r || y > g.width - r, "ball {i} moved although it was in place");
            let reference = grid_nearest(&g, &c.rest_state, i, before.pos, 0.08, step).expect("a free grid point nearby");
            println!("ball {i}: moved {:.2} mm (grid {:.2} mm)", moved * 1e3, reference * 1e3);
            assert!(moved <= reference + 1e-6, "ball {i}: moved {moved:.6} m, the grid finds {reference:.6} m");
        }
    }
}

#[test]
fn the_nearest_free_spot_is_feasible_and_no_grid_point_is_nearer() {
    let g = TableGeometry::default();
    let r = g.ball_radius;
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let step = 5e-4;
    for trial in 0..60 {
        // a crowded patch: 15 balls dropped around one point, kept only where they fit
        let centre = [rng.random_range(0.1..g.length - 0.1), rng.random_range(0.1..g.width - 0.1)];
        let mut s = TableState::rack(&g);
        for k in 0..s.balls.len() {
            loop {
                let p = [
                    (centre[0] + rng.random_range(-0.15..0.15)).clamp(r, g.length - r),
                    (centre[1] + rng.random_range(-0.15..0.15)).clamp(r, g.width - r),
                ];
                let free = s.balls[..k].iter().all(|o| (o.pos[0] - p[0]).hypot(o.pos[1] - p[1]) >= 2.0 * r + 1e-6);
                if free {
                    s.balls[k] = Ball::at_rest(p);
                    break;
                }
            }
        }
        let target = [centre[0] + rng.random_range(-0.05..0.05), centre[1] + rng.random_range(-0.05..0.05)];
        let spot = nearest_free_spot(&g, &s, 0, target).expect("a free spot");
        let mut placed = s;
        placed.balls[0].pos = spot;
        assert!(valid_or_scratch(&g, &placed), "trial {trial}: {:?}", validate_state(&g, &placed));
        let d = (spot[0] - target[0]).hypot(spot[1] - target[1]);
        let reference = grid_nearest(&g, &s, 0, target, 0.12, step).expect("a free grid point");
        assert!(d <= reference + 1e-6, "trial {trial}: {d:.6} m, the grid finds {reference:.6} m");
    }
}

#[test]
fn a_valid_state_is_left_untouched_and_a_bad_target_has_no_spot() {
    let g = TableGeometry::default();
    let rack = TableState::rack(&g);
    let mut tidied = rack;
    tidy_rest_state(&g, &mut tidied);
    assert_eq!(tidied, rack);
    assert_eq!(nearest_free_spot(&g, &rack, 0, [f64::NAN, 0.5]), None);
}
