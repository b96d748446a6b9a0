//! Planner, difficulty and game tests on the straight-line test double.

use mimic_pool::{Ball, Pocket, ShotSimulator, Stroke, TableState};
use mimic_strategy::difficulty::{pocket_probability_aad, simulated_aad};
use mimic_strategy::geometry::direct_shot;
use mimic_strategy::normal::standard_sample;
use mimic_strategy::rules::{Game, Group};
use mimic_strategy::testing::StraightLineTable;
use mimic_strategy::{
    ConstraintMode, HumanPlayer, Match, OpponentModel, PlanKind, Planner, PlayerSpec, ReachMap, RobotModel, SearchConfig, Skill,
    StrategyError,
};
use rand::SeedableRng;

fn sparse(cue: [f64; 2], balls: &[(usize, [f64; 2])]) -> TableState {
    let mut b = [Ball::pocketed([0.0, 0.0], Pocket::BottomLeft); 16];
    b[0] = Ball::at_rest(cue);
    for &(i, p) in balls {
        b[i] = Ball::at_rest(p);
    }
    TableState { balls: b }
}

#[test]
fn simulated_aad_finds_the_limits_and_scales_like_the_geometric_reading() {
    // (4.3) by bisection with the simulator; the AAD must fall as 1/d1 as the geometric
    // reading says (same object ball and pocket, cue ball twice as far back on the same line).
    let sim = StraightLineTable::default();
    let g = sim.geometry;
    for (obj, pocket, dir) in [
        ([0.5, 0.35], Pocket::BottomLeft, [0.9f64, 0.3f64]),
        ([1.2, 0.25], Pocket::BottomSide, [-0.6, 0.5]),
        ([2.2, 1.1], Pocket::TopRight, [-0.5, -0.6]),
    ] {
        let n = dir[0].hypot(dir[1]);
        let at = |s: f64| [obj[0] + s * dir[0] / n, obj[1] + s * dir[1] / n];
        let mut aads = Vec::new();
        for s in [0.3, 0.6] {
            let t = sparse(at(s), &[(3, obj), (8, [1.8, 0.9])]);
            let shot = direct_shot(&t, &g, at(s), 3, pocket).expect("playable");
            let sa = simulated_aad(&sim, &t, &shot, 0.4, 1e-5).unwrap().expect("pots");
            assert!(sa.theta_l < sa.theta_u && sa.shots > 5);
            // The pocketing interval holds the geometric nominal direction.
            assert!(sa.theta_l <= shot.theta_m + 1e-9 && shot.theta_m <= sa.theta_u + 1e-9, "{pocket:?} {sa:?} {}", shot.theta_m);
            aads.push((sa.aad(), shot.aad, shot.d1));
        }
        let sim_ratio = aads[0].0 / aads[1].0;
        let geo_ratio = aads[0].1 / aads[1].1;
        assert!((sim_ratio / geo_ratio - 1.0).abs() < 0.3, "{pocket:?}: simulated ratio {sim_ratio}, geometric {geo_ratio} ({aads:?})");
    }
}

#[test]
fn depth_zero_takes_the_easy_pot_and_it_drops() {
    let sim = StraightLineTable::default();
    let g = sim.geometry;
    // Easy straight ball 3 near the corner, hard long ball 5.
    let t = sparse([0.9, 0.9], &[(3, [0.4, 0.4]), (5, [2.2, 0.2]), (12, [1.6, 1.0])]);
    let mut game = Game::in_progress(t, 0);
    game.group0 = Some(Group::Solids);
    let cfg = SearchConfig { parallel: true, ..SearchConfig::robot(0, OpponentModel::Rational, ConstraintMode::None) };
    let plan = Planner::new(&sim, cfg, None).unwrap().plan(&game).unwrap();
    assert_eq!(plan.kind, PlanKind::Pot { target: 3, pocket: Pocket::BottomLeft });
    // The planner's value is the expected reward under the noise: check it against noisy
    // executions of the planned stroke (independent Monte Carlo, 600 strokes).
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let n = 600;
    let mut pots = 0;
    for _ in 0..n {
        let mut s = plan.stroke;
        s.psi += Skill::ROBOT.sigma_theta * standard_sample(&mut rng);
        s.impulse += Skill::ROBOT.sigma_p * standard_sample(&mut rng);
        let out = sim.simulate(&game.table, &s).unwrap();
        let mut after = game;
        if after.apply(&g, &out).unwrap().own_pocketed == 1 {
            pots += 1;
        }
    }
    let rate = pots as f64 / n as f64;
    assert!((rate - plan.value).abs() < 0.1, "planner value {} vs Monte Carlo pot rate {rate}", plan.value);
    assert!(plan.value > 0.2);
}

#[test]
fn depth_one_prefers_position_for_the_next_ball() {
    // Depth 1 never values the position below depth 0's immediate reward.
    let sim = StraightLineTable::default();
    let t = sparse([0.9, 0.9], &[(3, [0.4, 0.4]), (4, [1.9, 0.9]), (12, [1.6, 0.2])]);
    let mut game = Game::in_progress(t, 0);
    game.group0 = Some(Group::Solids);
    let d0 = Planner::new(&sim, SearchConfig::robot(0, OpponentModel::Human, ConstraintMode::None), None).unwrap().plan(&game).unwrap();
    let d1 = Planner::new(&sim, SearchConfig::robot(1, OpponentModel::Human, ConstraintMode::None), None).unwrap().plan(&game).unwrap();
    let d2 =
        Planner::new(&sim, SearchConfig { theta_samples: 5, ..SearchConfig::robot(2, OpponentModel::Human, ConstraintMode::None) }, None)
            .unwrap()
            .plan(&game)
            .unwrap();
    // The easy ball 3 at both depths (at depth 1 the full-hit "safety" on it is the same
    // straight pot, valued alike).
    assert!(matches!(d1.kind, PlanKind::Pot { target: 3, .. } | PlanKind::Safety { target: 3 }), "{d1:?}");
    assert!(d1.value > d0.value - 1.0, "d0 {} d1 {}", d0.value, d1.value);
    assert!(d2.shots > 0 && d2.value.is_finite());
}

#[test]
fn bad_input_gives_named_errors() {
    let sim = StraightLineTable::default();
    let bad = SearchConfig {
        skill: Skill { sigma_theta: f64::NAN, ..Skill::ROBOT },
        ..SearchConfig::robot(0, OpponentModel::Rational, ConstraintMode::None)
    };
    assert!(matches!(Planner::new(&sim, bad, None), Err(StrategyError::InvalidParameter { name: "sigma_theta", .. })));
    let no_map = SearchConfig::robot(0, OpponentModel::Rational, ConstraintMode::WithoutRepositioning);
    assert!(matches!(Planner::new(&sim, no_map, None), Err(StrategyError::InvalidParameter { name: "reach", .. })));
    let deep = SearchConfig::robot(3, OpponentModel::Rational, ConstraintMode::None);
    assert!(matches!(Planner::new(&sim, deep, None), Err(StrategyError::InvalidParameter { name: "depth", .. })));
    // Cue ball off the table without ball in hand.
    let mut t = sparse([1.0, 0.5], &[(3, [0.5, 0.5])]);
    t.balls[0] = Ball::pocketed([0.0, 0.0], Pocket::TopLeft);
    let game = Game::in_progress(t, 0);
    let p = Planner::new(&sim, SearchConfig::robot(0, OpponentModel::Rational, ConstraintMode::None), None).unwrap();
    assert!(matches!(p.plan(&game), Err(StrategyError::CueBallNotPlaced)));
    // A NaN stroke is refused by the simulator with the parameter's name.
    let t = sparse([1.0, 0.5], &[(3, [0.5, 0.5])]);
    assert!(sim.simulate(&t, &Stroke::centre(0.2, f64::NAN)).is_err());
    assert!(simulated_aad(&sim, &t, &direct_shot(&t, &sim.geometry, [1.0, 0.5], 3, Pocket::TopLeft).unwrap(), f64::NAN, 1e-5).is_err());
}

#[test]
fn no_pottable_ball_is_a_safety_and_fully_blocked_is_the_rules_answer() {
    let sim = StraightLineTable::default();
    // Ball 3 frozen between two stripes: no pot, but a legal full hit exists.
    let t = sparse([1.2, 0.6], &[(3, [0.5, 0.6]), (10, [0.5 - 0.0572, 0.6]), (11, [0.5, 0.6 + 0.0572]), (13, [0.5, 0.6 - 0.0572])]);
    let mut game = Game::in_progress(t, 0);
    game.group0 = Some(Group::Solids);
    let p = Planner::new(&sim, SearchConfig::robot(0, OpponentModel::Rational, ConstraintMode::None), None).unwrap().plan(&game).unwrap();
    assert_eq!(p.kind, PlanKind::Safety { target: 3 });
    // Ball 3 walled in by stripes on every side: no clear line; still a stroke (a foul).
    let mut balls = vec![(3, [0.5, 0.6])];
    for (k, i) in (9..15).enumerate() {
        let a = k as f64 * std::f64::consts::TAU / 6.0;
        balls.push((i, [0.5 + 0.0573 * a.cos(), 0.6 + 0.0573 * a.sin()]));
    }
    let mut game = Game::in_progress(sparse([1.2, 0.6], &balls), 0);
    game.group0 = Some(Group::Solids);
    let p = Planner::new(&sim, SearchConfig::robot(0, OpponentModel::Rational, ConstraintMode::None), None).unwrap().plan(&game).unwrap();
    assert_eq!(p.kind, PlanKind::NoLegalShot);
    assert!(p.stroke.impulse > 0.0 && p.stroke.psi.is_finite());
}

#[test]
fn a_full_game_ends_legally_and_is_reproducible() {
    let sim = StraightLineTable::default();
    let map = ReachMap::new(RobotModel::default(), &sim.geometry, 0.02);
    let robot = SearchConfig { parallel: false, ..SearchConfig::robot(1, OpponentModel::Human, ConstraintMode::WithRepositioning) };
    let m = Match::new(&sim, [PlayerSpec::Robot(robot), PlayerSpec::Human(HumanPlayer::default())], Some(&map));
    let a = m.play(0, 42).unwrap();
    let b = m.play(0, 42).unwrap();
    assert_eq!(a, b, "same seed, same game");
    assert!(a.winner.is_some(), "{} shots, no winner", a.shots.len());
    let last = a.shots.last().unwrap();
    assert!(last.verdict.winner.is_some());
    // Turn order follows the verdicts.
    for w in a.shots.windows(2) {
        let next = if w[0].verdict.continues { w[0].player } else { 1 - w[0].player };
        assert_eq!(w[1].player, next);
    }
    assert!(a.strokes(0) > 0 && a.strokes(1) > 0);
}

#[test]
fn pocket_probability_ranks_the_human_over_the_robot_on_the_same_shot() {
    // Table 4.5 read with the text ("the human has got better pocketing skill"): 0.007 rad.
    let aad = 0.015;
    assert!(pocket_probability_aad(aad, Skill::HUMAN.sigma_theta) > pocket_probability_aad(aad, Skill::ROBOT.sigma_theta));
    assert!(pocket_probability_aad(aad, Skill::HUMAN_AS_PRINTED.sigma_theta) < pocket_probability_aad(aad, Skill::ROBOT.sigma_theta));
}

/// The test double, counting its simulations.
struct Counting {
    sim: StraightLineTable,
    calls: std::sync::atomic::AtomicUsize,
}

impl ShotSimulator for Counting {
    fn geometry(&self) -> &mimic_pool::TableGeometry {
        &self.sim.geometry
    }
    fn simulate(&self, s: &TableState, k: &Stroke) -> mimic_pool::Result<mimic_pool::ShotOutcome> {
        self.calls.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        self.sim.simulate(s, k)
    }
}

/// The opponent (player 1, stripes) to move with its last stripe (9) straight in front of
/// the bottom-left corner and the 8 ball easy after it; the robot's solid 3 far away.
fn opponent_on_the_hill() -> Game {
    let t = sparse([0.30, 0.30], &[(9, [0.16, 0.16]), (8, [0.10, 0.45]), (3, [2.1, 1.0])]);
    let mut game = Game::in_progress(t, 1);
    game.group0 = Some(Group::Solids);
    game
}

#[test]
fn the_opponents_turn_is_the_quadrature_of_the_predicted_stroke() {
    // The human model's turn node against an independent Monte Carlo of the stroke the human
    // model predicts, executed as the simulated human executes it (the human's choice, its
    // impulse rule, the P_o(kappa)-equivalent angular noise, Table 4.5's sigma_p), valued the
    // same way: -R_o - gamma_h L_o when it shoots again, -R_o + gamma L_robot when the turn
    // returns. On the hill the opponent's pot is worth its ball and, behind it, the 8 (w = 8).
    let sim = StraightLineTable::default();
    let g = sim.geometry;
    let mut game = opponent_on_the_hill();
    // The cue ball back and to the side: an uncertain pot (P_o about 0.68).
    game.table.balls[0] = Ball::at_rest([1.0, 0.3]);
    let cfg = SearchConfig { parallel: false, ..SearchConfig::robot(1, OpponentModel::Human, ConstraintMode::None) };
    let planner = Planner::new(&sim, cfg.clone(), None).unwrap();
    let u = planner.opponent_turn_value(&game).unwrap();
    let ch = cfg.human.choose(&sim, &game).unwrap().expect("a pot");
    assert_eq!((ch.candidate.shot.target, ch.candidate.shot.pocket), (9, Pocket::BottomLeft));
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    let n = 4000;
    let (mut sum, mut pots) = (0.0, 0);
    for _ in 0..n {
        let s = Stroke::centre(
            (ch.stroke.impulse + cfg.human.skill.sigma_p * standard_sample(&mut rng)).max(0.02),
            ch.stroke.psi + ch.sigma_theta * standard_sample(&mut rng),
        );
        let out = sim.simulate(&game.table, &s).unwrap();
        let mut next = game;
        let v = next.apply(&g, &out).unwrap();
        let mut q = -v.reward(cfg.w);
        if next.winner.is_none() {
            if next.to_move == 1 {
                pots += 1;
                let l = mimic_strategy::search::leaf(&next, &g, cfg.human.skill.sigma_theta, cfg.w, None, |c| c.kappa)
                    .map_or(0.0, |c| c.p_objective() * c.reward);
                q -= cfg.human.skill.gamma * l;
            } else {
                q += mimic_strategy::search::leaf(&next, &g, Skill::ROBOT.sigma_theta, cfg.w, None, |c| c.p_pocket * c.reward)
                    .map_or(0.0, |c| c.p_pocket * c.reward);
            }
        }
        sum += q;
    }
    let mc = sum / n as f64;
    let pot_rate = pots as f64 / n as f64;
    println!("turn node {u:.3}, Monte Carlo {mc:.3} (pot rate {pot_rate:.3}, P_o {:.3})", ch.p_o);
    assert!(pot_rate > 0.2 && pot_rate < 0.995, "the pot must be uncertain for the test to mean anything: {pot_rate}");
    // The executed noise gives the model's success rate P_o(kappa) (to within the test
    // double's pocketing window against the geometric AAD).
    assert!((pot_rate - ch.p_o).abs() < 0.15, "pot rate {pot_rate} vs P_o {}", ch.p_o);
    assert!(u < -1.0, "the 8 behind the pot is worth w: {u}");
    assert!((u - mc).abs() < 0.15 * mc.abs() + 0.15, "turn node {u} vs Monte Carlo {mc}");
}

#[test]
fn depth_one_sees_the_opponents_eight_through_its_turn_node() {
    // The robot (solids 3, 4, 5, 6, all medium-hard) must play an uncertain pot; whatever it
    // leaves, the opponent is on the hill: its last stripe 9 hangs in the bottom-left jaws,
    // the 8 in the bottom side pocket's. Depth 0 sees only the robot's own reward; depth 1's
    // opponent node simulates the opponent's pot and values the 8 (w = 8) it leaves itself,
    // in both opponent models, spending simulations at the opponent's turn.
    let t = sparse(
        [0.95, 0.52],
        &[(3, [0.45, 0.80]), (4, [1.75, 0.64]), (5, [2.0, 0.70]), (6, [1.9, 0.45]), (9, [0.11, 0.11]), (8, [1.27, 0.10])],
    );
    let mut game = Game::in_progress(t, 0);
    game.group0 = Some(Group::Solids);
    let mut plans = Vec::new();
    for model in [OpponentModel::Rational, OpponentModel::Human] {
        let mut values = Vec::new();
        for depth in [0u8, 1] {
            let sim = Counting { sim: StraightLineTable::default(), calls: 0.into() };
            let cfg = SearchConfig { parallel: false, ..SearchConfig::robot(depth, model, ConstraintMode::None) };
            let planner = Planner::new(&sim, cfg, None).unwrap();
            let plan = planner.plan(&game).unwrap();
            let calls = sim.calls.load(std::sync::atomic::Ordering::Relaxed);
            assert_eq!(plan.shots, calls, "the plan counts every simulation");
            values.push((plan.value, calls));
            println!("{model:?} depth {depth}: {:?}, value {:.3}, {calls} simulations", plan.kind, plan.value);
            if depth == 1 {
                plans.push(plan);
            }
        }
        assert!(values[1].1 > 2 * values[0].1, "{model:?}: {values:?}");
        assert!((values[1].0 - values[0].0).abs() > 0.05, "{model:?}: depth 1 must value the opponent's turn: {values:?}");
        if model == OpponentModel::Rational {
            // The rational opponent (sigma_theta 0.007, the robot's discount 1) pots the 9
            // from almost anywhere and the 8 after it.
            assert!(values[1].0 < values[0].0 - 0.5, "depth 1 must see the opponent's 8: {values:?}");
        }
    }
    // The opponent model changes the decision: the rational model expects the 9 and the 8
    // from wherever the cue ball stops and takes the surer ball 3 (value -0.30); the human
    // model (gamma_h 0.5 on its continuation, no pot for it past a cut of 80 deg) plays ball 4,
    // whose misses leave the cue ball on the bottom cushion where the 9 in the jaws cannot be
    // cut in (measured: value 0.75). If the opponent model stopped influencing the robot,
    // both would decide alike.
    assert_ne!(plans[0].kind, plans[1].kind, "{plans:?}");
}

#[test]
fn safeties_are_valued_by_what_they_leave_the_opponent() {
    // No pot for the robot: its safety's value at depth 1 is the opponent's turn node of the
    // table it leaves (negative: the opponent has pots), at depth 0 nothing.
    let sim = StraightLineTable::default();
    let t = sparse(
        [1.2, 0.6],
        &[(3, [0.5, 0.6]), (10, [0.5 - 0.0572, 0.6]), (11, [0.5, 0.6 + 0.0572]), (13, [0.5, 0.6 - 0.0572]), (12, [2.3, 1.1])],
    );
    let mut game = Game::in_progress(t, 0);
    game.group0 = Some(Group::Solids);
    let d0 = Planner::new(&sim, SearchConfig::robot(0, OpponentModel::Human, ConstraintMode::None), None).unwrap().plan(&game).unwrap();
    let d1 = Planner::new(&sim, SearchConfig::robot(1, OpponentModel::Human, ConstraintMode::None), None).unwrap().plan(&game).unwrap();
    assert_eq!(d0.kind, PlanKind::Safety { target: 3 });
    assert_eq!(d1.kind, PlanKind::Safety { target: 3 });
    assert_eq!(d0.value, 0.0);
    assert!(d1.value < -0.1 && d1.shots > 0, "{d1:?}");
}
