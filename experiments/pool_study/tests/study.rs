//! CI-sized Sec. 4.7 study on the thesis physics: the robot without kinematic constraints wins
//! significantly more often than the robot that cannot reposition (Fig. 4.7's largest effect,
//! p < 0.05 over 30 games each), every game finishes, and the human model's choices give back
//! its gamma_h.

use mimic_pool::{ShotSimulator, ThesisPhysics};
use mimic_pool_study::study::{Setting, StudyConfig, run_setting};
use mimic_strategy::human::percent_correct;
use mimic_strategy::stats::welch_t_bernoulli;
use mimic_strategy::{ConstraintMode, HumanPlayer, OpponentModel, ReachMap, RobotModel, SearchConfig};

#[test]
fn constraints_cost_the_robot_games_on_the_thesis_physics() {
    let sim = ThesisPhysics::default();
    let reach = ReachMap::new(RobotModel::default(), sim.geometry(), 0.02);
    let cfg = StudyConfig {
        games_per_start: 15,
        seed: 7,
        robot: SearchConfig::robot(1, OpponentModel::Rational, ConstraintMode::None),
        human: HumanPlayer::default(),
        max_shots: 150,
    };
    let free =
        run_setting(&sim, &reach, &cfg, Setting { constraints: ConstraintMode::None, human_model: false, depth: 1 }, 0, None).unwrap();
    let bound = run_setting(
        &sim,
        &reach,
        &cfg,
        Setting { constraints: ConstraintMode::WithoutRepositioning, human_model: false, depth: 1 },
        1,
        None,
    )
    .unwrap();
    for r in [&free, &bound] {
        assert_eq!(r.games, 30);
        // A game is abandoned when the physics refuses an executed stroke (its event budget);
        // since resting contacts are resolved (pool-physics.md) none is.
        assert_eq!(r.aborted, 0, "{}: simulator refused strokes in {} games: {:?}", r.name, r.aborted, r.abort_reasons);
        assert!(r.unfinished <= 4, "{}: {} games unfinished", r.name, r.unfinished);
        assert_eq!(r.robot_wins + r.human_wins + r.unfinished, r.games);
    }
    let t = welch_t_bernoulli(free.robot_wins, free.games, bound.robot_wins, bound.games);
    assert!(
        free.robot_wins > bound.robot_wins && t.p_value < 0.05,
        "without constraints {} vs without repositioning {} of 30, p = {:.3}",
        free.robot_wins,
        bound.robot_wins,
        t.p_value
    );
    // The robot pots more per stroke when it can reach everything.
    let rate = |r: &mimic_pool_study::study::SettingResult| r.robot_successful as f64 / r.robot_strokes as f64;
    assert!(rate(&free) > rate(&bound));
    // The human's recorded choices are best explained near its own gamma_h = 0.5.
    let psi_true = percent_correct(&free.choices, 0.5).unwrap();
    let psi_zero = percent_correct(&free.choices, 0.0).unwrap();
    assert!(psi_true >= psi_zero && psi_true > 0.99, "Psi(0.5) = {psi_true}, Psi(0) = {psi_zero}");
}

#[test]
fn planning_depth_rarely_changes_the_decision_fig_4_6() {
    // Fig. 4.6, CI size (16 random states, no constraints, rational opponent model): as in
    // the thesis ("most of the planned strokes ... are similar regardless of the search
    // depth"), the states where depths 0, 1 and 2 all pick the same ball and pocket are the
    // largest region, and the regions partition the states. (200 states: 126 all same, 74
    // changed = 37 %, thesis "about 20 %"; docs/pool.md.)
    let sim = ThesisPhysics::default();
    let cfg = SearchConfig::robot(0, OpponentModel::Rational, ConstraintMode::None);
    let r = mimic_pool_study::depth_study::depth_decisions(&sim, None, &cfg, "no-constraints", 16, 46).unwrap();
    let a = r.agreement;
    assert_eq!(a.total(), 16);
    assert!(r.with_pot >= 14, "random states with a pot: {}", r.with_pot);
    let others = [a.d01_only, a.d02_only, a.d12_only, a.all_differ];
    assert!(others.iter().all(|&o| a.all_same > o) && a.all_same >= 8, "{a:?}");
    // Deterministic: the same seed gives the same decisions.
    let again = mimic_pool_study::depth_study::depth_decisions(&sim, None, &cfg, "no-constraints", 16, 46).unwrap();
    assert_eq!(r.decisions, again.decisions);
}

/// The thesis physics, counting its simulations.
struct Counting {
    sim: ThesisPhysics,
    calls: std::sync::atomic::AtomicUsize,
}

impl ShotSimulator for Counting {
    fn geometry(&self) -> &mimic_pool::TableGeometry {
        self.sim.geometry()
    }
    fn simulate(&self, s: &mimic_pool::TableState, k: &mimic_pool::Stroke) -> mimic_pool::Result<mimic_pool::ShotOutcome> {
        self.calls.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        self.sim.simulate(s, k)
    }
}

#[test]
fn a_depth_two_robot_plays_full_games_on_the_thesis_physics() {
    // Depth 2 (the opponent's reply searched) end to end: two games, each player breaking
    // once, finish with a winner and no simulator refusal; per robot stroke they cost more
    // than twice the simulations of depth 1 on the same seeds.
    let mut per_stroke = Vec::new();
    for depth in [1u8, 2] {
        let sim = Counting { sim: ThesisPhysics::default(), calls: 0.into() };
        let reach = ReachMap::new(RobotModel::default(), sim.geometry(), 0.02);
        let cfg = StudyConfig {
            games_per_start: 1,
            seed: 5,
            robot: SearchConfig::robot(depth, OpponentModel::Human, ConstraintMode::None),
            human: HumanPlayer::default(),
            max_shots: 150,
        };
        let r = run_setting(&sim, &reach, &cfg, Setting { constraints: ConstraintMode::None, human_model: true, depth }, 0, None).unwrap();
        assert_eq!(r.games, 2);
        assert_eq!(r.aborted, 0, "{:?}", r.abort_reasons);
        assert_eq!(r.unfinished, 0);
        per_stroke.push(sim.calls.load(std::sync::atomic::Ordering::Relaxed) as f64 / r.robot_strokes.max(1) as f64);
    }
    println!(
        "simulations per robot stroke (all players' simulations included): depth 1 {:.0}, depth 2 {:.0}",
        per_stroke[0], per_stroke[1]
    );
    assert!(per_stroke[1] > 2.0 * per_stroke[0], "{per_stroke:?}");
}

#[test]
fn table_4_5_reading_matches_the_objective_difficulty() {
    // Table 4.5 prints the human's sigma_theta as 0.07 rad; the text says the human is the
    // better potter. The human's measured objective difficulty P_o(kappa) = 0.36 kappa + 0.27
    // (Sec. 4.6) decides it: over every direct pot of 200 random Fig. 4.6 tables, the pocket
    // probability (4.5) with 0.007 rad is close to P_o on average, 0.07 rad far below it, and
    // the per-shot sigma_theta that reproduces P_o has its median near 0.007.
    let g = mimic_pool::TableGeometry::default();
    let states = mimic_pool_study::decision_change::fig46_states(&g, None, 200, 46);
    let (mut po, mut p007, mut p07, mut sig) = (0.0, 0.0, 0.0, Vec::new());
    let mut cands = Vec::new();
    for s in &states {
        mimic_strategy::candidates::direct_candidates(s, &g, s.table.balls[0].pos, 0.007, 8.0, None, &mut cands);
        for c in &cands {
            po += c.p_objective();
            p007 += mimic_strategy::difficulty::pocket_probability_aad(c.shot.aad, 0.007);
            p07 += mimic_strategy::difficulty::pocket_probability_aad(c.shot.aad, 0.07);
            sig.push(mimic_strategy::human::equivalent_sigma_theta(c.shot.aad, c.p_objective()));
        }
    }
    let n = sig.len() as f64;
    sig.sort_by(f64::total_cmp);
    let median = sig[sig.len() / 2];
    println!("{n} shots: mean P_o {:.3}, P(0.007) {:.3}, P(0.07) {:.3}, median equivalent sigma {median:.4}", po / n, p007 / n, p07 / n);
    assert!(n > 500.0);
    assert!((p007 - po).abs() < 0.5 * (p07 - po).abs(), "P_o {po}, 0.007: {p007}, 0.07: {p07}");
    assert!(median > 0.002 && median < 0.015, "median equivalent sigma {median}");
}

#[test]
fn the_opponent_model_changes_the_robots_decisions_on_fig_4_6_states() {
    // The two arms of Fig. 4.7 (rational opponent vs human model, everything else equal) on
    // a few Fig. 4.6 states on the thesis physics: some decisions differ. This fails if the
    // opponent model stops influencing the robot (before issue 19: 1 of 40 states at depth 1).
    let sim = ThesisPhysics::default();
    let states = mimic_pool_study::decision_change::fig46_states(sim.geometry(), None, 16, 46);
    let a = SearchConfig::robot(1, OpponentModel::Rational, ConstraintMode::None);
    let b = SearchConfig::robot(1, OpponentModel::Human, ConstraintMode::None);
    let r = mimic_pool_study::decision_change::compare_arms(&sim, None, &a, &b, &states).unwrap();
    println!("changed {} of {} (stroke only {}), mean |dV| {:.3}", r.changed, r.states, r.stroke_changed, r.mean_abs_value_diff);
    assert_eq!(r.states, 16);
    assert!(r.changed >= 1, "{r:?}");
    assert!(r.mean_abs_value_diff > 0.02, "{r:?}");
    // Deterministic for the seed.
    let again = mimic_pool_study::decision_change::compare_arms(&sim, None, &a, &b, &states).unwrap();
    assert_eq!(r, again);
}
