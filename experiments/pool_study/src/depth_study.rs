//! Fig. 4.6 of the thesis: how often the planning depth (0, 1, 2) changes the decision
//! (object ball and pocket) on random table states, in two scenarios: without constraints
//! and human model (rational opponent), and with both (the robot's reach model "without
//! repositioning" and the human model). The thesis (Sec. 4.7, 200 states) finds most
//! decisions equal at every depth (105 of 200 in the first scenario, 77 in the second) and
//! "a varied search depth changes the decision only in about 20% of all cases".
//!
//! The thesis does not say how its "arbitrary pool states" are drawn. Here: the robot
//! (solids) to move with its group assigned, 1-7 solids, 1-7 stripes and the 8 placed
//! uniformly on the cloth (centres at least `r_B` + 1 mm from the cushions, 1 mm apart, and
//! clear of the pocket mouths), the cue ball likewise; no ball in hand. With a reach model the
//! cue ball is drawn only where the robot reaches some direction (theta_r > 0): our
//! bounding-box robot cannot play from the middle of the table at all, and states it cannot
//! play from would count as trivially "equal" (a safety at every depth).

use mimic_pool::{Ball, N_BALLS, Pocket, ShotSimulator, TableGeometry, TableState};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use mimic_strategy::Result;
use mimic_strategy::constraints::ReachMap;
use mimic_strategy::rules::{Game, Group};
use mimic_strategy::search::{PlanKind, Planner, SearchConfig};

/// The five regions of the three-set Venn diagram of the depth-0/1/2 decisions.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
pub struct DepthAgreement {
    /// All three depths decide the same.
    pub all_same: usize,
    /// Depths 0 and 1 agree, depth 2 differs.
    pub d01_only: usize,
    /// Depths 0 and 2 agree, depth 1 differs.
    pub d02_only: usize,
    /// Depths 1 and 2 agree, depth 0 differs.
    pub d12_only: usize,
    /// All three differ.
    pub all_differ: usize,
}

impl DepthAgreement {
    /// Adds one state's decisions.
    pub fn add(&mut self, d: [PlanKind; 3]) {
        match (d[0] == d[1], d[0] == d[2], d[1] == d[2]) {
            (true, true, _) => self.all_same += 1,
            (true, false, _) => self.d01_only += 1,
            (false, true, _) => self.d02_only += 1,
            (false, false, true) => self.d12_only += 1,
            (false, false, false) => self.all_differ += 1,
        }
    }
    /// States counted.
    pub fn total(&self) -> usize {
        self.all_same + self.d01_only + self.d02_only + self.d12_only + self.all_differ
    }
}

/// One scenario's result.
#[derive(Debug, Clone, serde::Serialize)]
pub struct DepthScenario {
    pub name: String,
    pub agreement: DepthAgreement,
    /// States where at least one depth planned a pot (else every depth plays safe).
    pub with_pot: usize,
    /// Decisions per state (depth 0, 1, 2).
    pub decisions: Vec<[PlanKind; 3]>,
    pub wall_s: f64,
}

/// A random mid-game table (see the module doc), seeded; the cue ball where `cue_ok` holds.
pub fn random_state(g: &TableGeometry, rng: &mut ChaCha8Rng, cue_ok: impl Fn([f64; 2]) -> bool) -> TableState {
    let r = g.ball_radius;
    let mut balls = [Ball::pocketed([0.0, 0.0], Pocket::BottomLeft); N_BALLS];
    let n_solids = rng.random_range(1..=7usize);
    let n_stripes = rng.random_range(1..=7usize);
    let mut ids: Vec<usize> = vec![0, 8];
    ids.extend(1..=n_solids);
    ids.extend(9..9 + n_stripes);
    let mut placed: Vec<[f64; 2]> = Vec::with_capacity(ids.len());
    let margin = r + 1e-3;
    let clear_of_mouths = |p: [f64; 2]| {
        Pocket::ALL.iter().all(|pk| {
            let c = pk.mouth_centre(g);
            let half = if matches!(pk, Pocket::BottomSide | Pocket::TopSide) { g.side_mouth } else { g.corner_mouth } / 2.0;
            (p[0] - c[0]).hypot(p[1] - c[1]) > half + 2.0 * r
        })
    };
    for &i in &ids {
        loop {
            let p = [rng.random_range(margin..g.length - margin), rng.random_range(margin..g.width - margin)];
            if clear_of_mouths(p) && (i != 0 || cue_ok(p)) && placed.iter().all(|q| (p[0] - q[0]).hypot(p[1] - q[1]) >= 2.0 * r + 1e-3) {
                placed.push(p);
                balls[i] = Ball::at_rest(p);
                break;
            }
        }
    }
    TableState { balls }
}

/// Plans each of `states` random states (seeded by `seed`) at depths 0, 1 and 2 with the
/// planner template `cfg` (its depth is set per run; it plans one state per thread) and
/// counts the agreement of the decisions.
pub fn depth_decisions<S: ShotSimulator + ?Sized>(
    sim: &S,
    reach: Option<&ReachMap>,
    cfg: &SearchConfig,
    name: &str,
    states: usize,
    seed: u64,
) -> Result<DepthScenario> {
    let t0 = std::time::Instant::now();
    let g = *sim.geometry();
    let decisions: Vec<Result<[PlanKind; 3]>> = (0..states)
        .into_par_iter()
        .map(|i| {
            let mut rng = ChaCha8Rng::seed_from_u64(seed ^ (i as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15));
            let table = random_state(&g, &mut rng, |p| reach.is_none_or(|m| m.theta_r(p) > 0.0));
            let mut game = Game::in_progress(table, 0);
            game.group0 = Some(Group::Solids);
            let mut out = [PlanKind::NoLegalShot; 3];
            for (d, slot) in out.iter_mut().enumerate() {
                let c = SearchConfig { depth: d as u8, parallel: false, ..cfg.clone() };
                *slot = Planner::new(sim, c, reach)?.plan(&game)?.kind;
            }
            Ok(out)
        })
        .collect();
    let mut res = DepthScenario {
        name: name.to_string(),
        agreement: DepthAgreement::default(),
        with_pot: 0,
        decisions: Vec::with_capacity(states),
        wall_s: 0.0,
    };
    for d in decisions {
        let d = d?;
        res.agreement.add(d);
        if d.iter().any(|k| matches!(k, PlanKind::Pot { .. })) {
            res.with_pot += 1;
        }
        res.decisions.push(d);
    }
    res.wall_s = t0.elapsed().as_secs_f64();
    Ok(res)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn venn_regions_partition_the_states() {
        let pot = |t, p| PlanKind::Pot { target: t, pocket: p };
        let (a, b, c) = (pot(1, Pocket::TopLeft), pot(2, Pocket::TopLeft), PlanKind::Safety { target: 3 });
        let mut v = DepthAgreement::default();
        for d in [[a, a, a], [a, a, b], [a, b, a], [b, a, a], [a, b, c], [c, c, c]] {
            v.add(d);
        }
        assert_eq!(v, DepthAgreement { all_same: 2, d01_only: 1, d02_only: 1, d12_only: 1, all_differ: 1 });
        assert_eq!(v.total(), 6);
    }

    #[test]
    fn random_states_are_valid_tables() {
        let g = TableGeometry::default();
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for _ in 0..200 {
            let s = random_state(&g, &mut rng, |p| p[0] < 0.5);
            assert!(s.balls[0].pos[0] < 0.5);
            mimic_pool::validate_state(&g, &s).unwrap();
            assert!(s.balls[8].on_table() && s.balls[0].on_table());
        }
    }
}
