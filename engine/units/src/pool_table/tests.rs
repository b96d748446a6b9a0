//! The table unit hands the next stroke a valid state even when a ball comes to rest in a
//! pocket jaw next to another ball (`jaw_shots.json`: three (state, stroke) pairs of the
//! Sec. 4.7 study whose rest states the old clamp-only tidying left overlapping).

use super::*;
use mimic_cosim::{Duration, Params};
use mimic_pool::{PoolError, validate_state};

#[derive(serde::Deserialize)]
struct JawShot {
    note: String,
    state: TableState,
    stroke: Stroke,
}

#[test]
fn a_ball_resting_in_a_jaw_next_to_another_leaves_a_valid_table() {
    let shots: Vec<JawShot> = serde_json::from_str(include_str!("jaw_shots.json")).unwrap();
    assert_eq!(shots.len(), 3);
    for (k, shot) in shots.iter().enumerate() {
        let mut table = build_table(&Params::from_pairs(&[])).unwrap();
        table.enter_initialization(&InitConfig::at(Time(0))).unwrap();
        table.exit_initialization().unwrap();
        let g = *table.sim.geometry();
        // the physics' own rest state has a ball beyond the cushion line
        let raw = table.sim.simulate(&shot.state, &shot.stroke).unwrap().final_state;
        assert!(
            matches!(validate_state(&g, &raw), Err(PoolError::OffTable { .. })),
            "case {k}: the raw rest state is expected off the table ({})",
            shot.note
        );
        table.publish(&shot.state);
        let d = table.desc.clone();
        let vr = |n: &str| d.by_name(n).unwrap().vr;
        let s = shot.stroke;
        table
            .set_f64(&[vr("impulse"), vr("psi"), vr("alpha"), vr("beta"), vr("gamma")], &[s.impulse, s.psi, s.alpha, s.beta, s.gamma])
            .unwrap();
        table.set_i64(&[vr("shoot")], &[1]).unwrap();
        table.do_step(Time(0), Duration(100_000_000)).unwrap();
        let rest = table.table();
        assert!(
            matches!(validate_state(&g, &rest), Ok(()) | Err(PoolError::CueBallPocketed)),
            "case {k}: {:?} ({})",
            validate_state(&g, &rest),
            shot.note
        );
        // and the balls the physics left in place stay exactly there
        let moved = raw.balls.iter().zip(&rest.balls).filter(|(a, b)| a.on_table() && a.pos != b.pos).count();
        assert_eq!(moved, 1, "case {k}: only the ball in the jaw moves");
    }
}
