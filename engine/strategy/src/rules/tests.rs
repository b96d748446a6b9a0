use super::*;
use mimic_pool::{Pocket, ShotEvent};

fn g() -> TableGeometry {
    TableGeometry::default()
}

/// Outcome in which the cue ball first hits `first`, `rail` says whether a cushion follows,
/// and `down` are pocketed (0 = scratch).
fn outcome(game: &Game, first: Option<BallId>, rail: bool, down: &[BallId]) -> ShotOutcome {
    let mut events = Vec::new();
    if let Some(b) = first {
        events.push(ShotEvent::BallBall { t: 0.1, a: 0, b });
    }
    if rail {
        events.push(ShotEvent::Cushion { t: 0.2, ball: 0 });
    }
    let mut fs = game.table;
    for &b in down {
        events.push(ShotEvent::Pocketed { t: 0.3, ball: b, pocket: Pocket::TopLeft });
        fs.balls[b as usize] = Ball::pocketed(fs.balls[b as usize].pos, Pocket::TopLeft);
    }
    ShotOutcome { final_state: fs, events, duration: 1.0 }
}

fn midgame() -> Game {
    Game::in_progress(TableState::rack(&g()), 0)
}

#[test]
fn open_table_pot_assigns_the_group_and_continues() {
    let mut game = midgame();
    let o = outcome(&game, Some(3), false, &[3]);
    let v = game.apply(&g(), &o).unwrap();
    assert_eq!(v.foul, None);
    assert_eq!(v.assigned, Some(Group::Solids));
    assert!(v.continues);
    assert_eq!(game.group(0), Some(Group::Solids));
    assert_eq!(game.group(1), Some(Group::Stripes));
    assert_eq!(game.to_move, 0);
    assert_eq!(v.reward(10.0), 1.0);
}

#[test]
fn fouls_pass_the_turn_with_ball_in_hand() {
    let cases: [(Option<BallId>, bool, &[BallId], Foul); 4] = [
        (None, true, &[], Foul::NoHit),
        (Some(8), true, &[], Foul::WrongBallFirst { hit: 8 }),
        (Some(3), false, &[], Foul::NoRail),
        (Some(3), true, &[0], Foul::Scratch),
    ];
    for (first, rail, down, foul) in cases {
        let mut game = midgame();
        let v = game.apply(&g(), &outcome(&game, first, rail, down)).unwrap();
        assert_eq!(v.foul, Some(foul));
        assert!(!v.continues);
        assert_eq!(game.to_move, 1);
        assert!(game.ball_in_hand);
    }
}

#[test]
fn wrong_group_first_is_a_foul_and_pots_do_not_count() {
    let mut game = midgame();
    game.group0 = Some(Group::Solids);
    let v = game.judge(&outcome(&game, Some(12), true, &[2]));
    assert_eq!(v.foul, Some(Foul::WrongBallFirst { hit: 12 }));
    assert!(!v.continues);
    // Legal hit, potting only an opponent ball: no foul, turn passes, reward -1.
    let v = game.judge(&outcome(&game, Some(2), true, &[12]));
    assert_eq!((v.foul, v.continues, v.reward(5.0)), (None, false, -1.0));
}

#[test]
fn the_eight_wins_only_after_the_group_is_cleared() {
    let mut game = midgame();
    game.group0 = Some(Group::Stripes);
    // Early 8: player 0 loses.
    let v = game.judge(&outcome(&game, Some(9), true, &[8]));
    assert_eq!(v.winner, Some((1, WinReason::EightLost)));
    assert_eq!(v.reward(5.0), -5.0);
    // Clear the stripes, then the 8 legally.
    for b in 9..=15 {
        game.table.balls[b] = Ball::pocketed([0.0, 0.0], Pocket::BottomLeft);
    }
    assert_eq!(game.target_mask(0), EIGHT);
    let v = game.judge(&outcome(&game, Some(8), false, &[8]));
    assert_eq!(v.winner, Some((0, WinReason::EightPocketed)));
    // The 8 with a scratch loses.
    let v = game.judge(&outcome(&game, Some(8), false, &[8, 0]));
    assert_eq!(v.winner, Some((1, WinReason::EightLost)));
    let mut done = game;
    done.apply(&g(), &outcome(&game, Some(8), false, &[8])).unwrap();
    assert!(matches!(done.apply_unreachable(), Err(StrategyError::GameOver { winner: 0 })));
}

#[test]
fn break_keeps_the_table_open_and_respots_the_eight() {
    let mut game = Game::new(TableState::rack(&g()), 1);
    let v = game.apply(&g(), &outcome(&game, Some(1), true, &[8, 12])).unwrap();
    assert_eq!((v.foul, v.continues, v.winner), (None, true, None));
    assert!(game.table.balls[8].on_table());
    assert_eq!(game.group0, None);
    assert_eq!(game.to_move, 1);
    assert!(!game.is_break);
}

#[test]
fn ball_in_hand_placement_is_checked() {
    let mut game = midgame();
    let o = outcome(&game, Some(3), true, &[0]);
    game.apply(&g(), &o).unwrap();
    assert!(matches!(game.check_playable(), Err(StrategyError::CueBallNotPlaced)));
    let apex = game.table.balls[1].pos;
    assert!(matches!(game.place_cue_ball(&g(), apex), Err(StrategyError::BadPlacement { ball: Some(1), .. })));
    game.place_cue_ball(&g(), [0.4, 0.6]).unwrap();
    game.check_playable().unwrap();
    let mut other = midgame();
    assert!(matches!(other.place_cue_ball(&g(), [0.4, 0.6]), Err(StrategyError::NoBallInHand { player: 0 })));
}
