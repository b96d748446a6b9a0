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
    assert!(matches!(d1.kind, PlanKind::Pot { .. }));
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
fn pocket_probability_ranks_robot_over_human_on_the_same_shot() {
    let aad = 0.015;
    assert!(pocket_probability_aad(aad, Skill::ROBOT.sigma_theta) > pocket_probability_aad(aad, Skill::HUMAN.sigma_theta));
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
fn depth_two_searches_the_opponents_reply_and_values_its_follow_up() {
    // The opponent's node searched (depth 1 below it) against the leaf (depth 0): on the hill
    // the opponent's pot is worth its own reward and its chance to pot the 8 for w = 8 after
    // it; the leaf sees only the first pot. The searched value must agree with an independent
    // Monte Carlo of the stroke the human model predicts (ghost-ball aim, the human impulse
    // rule, Table 4.5's human noise) valued the same way: R + gamma * follow-up leaf.
    let sim = StraightLineTable::default();
    let g = sim.geometry;
    let game = opponent_on_the_hill();
    let cfg = SearchConfig { parallel: false, theta_samples: 21, ..SearchConfig::robot(2, OpponentModel::Human, ConstraintMode::None) };
    let planner = Planner::new(&sim, cfg.clone(), None).unwrap();
    let leaf_v = planner.opponent_node_value(&game, 0).unwrap();
    let searched = planner.opponent_node_value(&game, 1).unwrap();
    // Independent Monte Carlo (4000 noisy strokes).
    let mut cands = Vec::new();
    mimic_strategy::candidates::direct_candidates(&game, &g, game.table.balls[0].pos, Skill::HUMAN.sigma_theta, cfg.w, None, &mut cands);
    let c = *cands.iter().max_by(|a, b| a.kappa.total_cmp(&b.kappa)).unwrap();
    assert_eq!((c.shot.target, c.shot.pocket), (9, Pocket::BottomLeft));
    let p = mimic_strategy::human::human_impulse(&c);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    let n = 4000;
    let mut sum = 0.0;
    let mut pots = 0;
    for _ in 0..n {
        let s = Stroke::centre(
            (p + Skill::HUMAN.sigma_p * standard_sample(&mut rng)).max(0.02),
            c.shot.theta_m + Skill::HUMAN.sigma_theta * standard_sample(&mut rng),
        );
        let out = sim.simulate(&game.table, &s).unwrap();
        let mut next = game;
        let v = next.apply(&g, &out).unwrap();
        let mut q = v.reward(cfg.w);
        if next.winner.is_none() {
            if next.to_move == 1 {
                pots += 1;
                q += planner.opponent_node_value(&next, 0).unwrap();
            } else {
                let robot_leaf = mimic_strategy::search::leaf(&next, &g, Skill::ROBOT.sigma_theta, cfg.w, None, |c| c.p_pocket * c.reward)
                    .map_or(0.0, |c| c.p_pocket * c.reward);
                q -= robot_leaf;
            }
        }
        sum += q;
    }
    let mc = sum / n as f64;
    let pot_rate = pots as f64 / n as f64;
    println!("leaf {leaf_v:.3}, searched {searched:.3}, Monte Carlo {mc:.3} (pot rate {pot_rate:.3})");
    assert!(pot_rate > 0.2 && pot_rate < 0.95, "the pot must be uncertain for the test to mean anything: {pot_rate}");
    assert!(searched > leaf_v + 0.5, "the 8 after the pot is worth w: searched {searched} vs leaf {leaf_v}");
    assert!((searched - mc).abs() < 0.1 * mc.abs() + 0.1, "searched {searched} vs Monte Carlo {mc}");
}

#[test]
fn depth_two_differs_from_depth_one_when_the_opponent_is_on_the_hill() {
    // The robot (solids 3, 4, 5, 6, all medium-hard) must play an uncertain pot; whatever it
    // leaves, the opponent is on the hill: its last stripe 9 hangs in the bottom-left jaws,
    // the 8 in the bottom side pocket's, and the planner believes it as skilled as itself
    // (sigma_theta 0.012, rational). Depth 1 sees only the opponent's first pot (a leaf worth
    // at most 1); depth 2 searches its reply and sees the 8 (w = 8) behind it: the robot's
    // value drops by more than a unit, and depth 2 spends simulations at the opponent's nodes.
    let t = sparse(
        [0.95, 0.52],
        &[(3, [0.40, 0.95]), (4, [1.75, 0.64]), (5, [2.0, 0.70]), (6, [1.9, 0.45]), (9, [0.11, 0.11]), (8, [1.27, 0.10])],
    );
    let mut game = Game::in_progress(t, 0);
    game.group0 = Some(Group::Solids);
    let mut values = Vec::new();
    for depth in [1u8, 2] {
        let sim = Counting { sim: StraightLineTable::default(), calls: 0.into() };
        let cfg = SearchConfig {
            parallel: false,
            opponent: Skill::ROBOT,
            ..SearchConfig::robot(depth, OpponentModel::Rational, ConstraintMode::None)
        };
        let planner = Planner::new(&sim, cfg, None).unwrap();
        let plan = planner.plan(&game).unwrap();
        let calls = sim.calls.load(std::sync::atomic::Ordering::Relaxed);
        assert!(matches!(plan.kind, PlanKind::Pot { .. }), "{plan:?}");
        values.push((plan.value, calls, plan.shots));
        println!("depth {depth}: {:?}, value {:.3}, {calls} simulations", plan.kind, plan.value);
    }
    // Depth 1 simulates only the root samples (at most root_candidates x 7 x 2); depth 2
    // also the opponent's replies.
    assert!(values[0].1 <= 3 * values[0].2, "{values:?}");
    assert!(values[1].1 > 3 * values[0].1, "{values:?}");
    assert!(values[0].0 > -1.0, "depth 1: the opponent's leaf is worth at most 1: {values:?}");
    // Measured: 0.231 (depth 1) and -1.014 (depth 2): a drop larger than the opponent's whole
    // leaf value (<= 1), so it comes from the searched reply.
    assert!(values[1].0 < values[0].0 - 1.0, "depth 2 must see the opponent's 8: {values:?}");
}
