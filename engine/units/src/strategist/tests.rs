//! The referee and two players play a full game, wired by hand the way a system file wires
//! them; a small harness stands in for the table unit (it runs `ThesisPhysics` directly and
//! reports the variables a table unit reports).

use super::*;
use mimic_cosim::{Duration, InitConfig, ParamValue, Params, Time, Unit, VarType};
use mimic_pool::{ShotSimulator, Stroke, ThesisPhysics};

fn vr(u: &dyn Unit, name: &str) -> (mimic_cosim::ValueRef, VarType, usize) {
    let v = u.description().by_name(name).unwrap_or_else(|| panic!("no variable {name}"));
    (v.vr, v.ty, v.dims.iter().product::<usize>().max(1))
}

/// Copies output `from` of `a` to input `to` of `b`.
fn wire(a: &mut dyn Unit, from: &str, b: &mut dyn Unit, to: &str) {
    let (va, ty, n) = vr(a, from);
    let (vb, tb, nb) = vr(b, to);
    assert_eq!((ty, n), (tb, nb), "{from} -> {to}");
    match ty {
        VarType::F64 => {
            let mut x = vec![0.0; n];
            a.get_f64(&[va], &mut x).unwrap();
            b.set_f64(&[vb], &x).unwrap();
        }
        VarType::I64 => {
            let mut x = vec![0; n];
            a.get_i64(&[va], &mut x).unwrap();
            b.set_i64(&[vb], &x).unwrap();
        }
        VarType::Bool => {
            let mut x = vec![false; n];
            a.get_bool(&[va], &mut x).unwrap();
            b.set_bool(&[vb], &x).unwrap();
        }
        other => panic!("{other:?}"),
    }
}

fn get_i64(u: &mut dyn Unit, name: &str) -> i64 {
    let (v, _, _) = vr(u, name);
    let mut x = [0];
    u.get_i64(&[v], &mut x).unwrap();
    x[0]
}

/// Stands in for the table unit: simulates a shot when `shoot` changes.
struct HarnessTable {
    sim: ThesisPhysics,
    state: mimic_pool::TableState,
    handled: i64,
    report: (i64, bool, i64),
    placed: i64,
}

impl HarnessTable {
    fn step(&mut self, referee: &mut dyn Unit) -> (Vec<f64>, i64, bool, i64, i64) {
        let shoot = get_i64(referee, "shoot");
        if shoot > self.handled {
            self.handled = shoot;
            let mut f = [0.0];
            let mut s = [0.0; 5];
            for (k, name) in ["impulse", "psi", "alpha", "beta", "gamma"].iter().enumerate() {
                let (v, _, _) = vr(referee, name);
                referee.get_f64(&[v], &mut f).unwrap();
                s[k] = f[0];
            }
            let place = get_i64(referee, "place");
            if place > self.placed {
                self.placed = place;
                let (v, _, _) = vr(referee, "cue_place");
                let mut p = [0.0; 2];
                referee.get_f64(&[v], &mut p).unwrap();
                self.state.balls[0] = mimic_pool::Ball::at_rest(p);
            }
            let out = self
                .sim
                .simulate(&self.state, &Stroke { impulse: s[0], psi: s[1], alpha: s[2], beta: s[3], gamma: s[4] })
                .expect("table accepts the stroke");
            let first = out.first_hit().map_or(-1, |b| b as i64);
            let rail = out.rail_after_contact();
            let mask = out.pocketed().fold(0i64, |m, (b, _)| m | 1 << b);
            self.state = out.final_state;
            mimic_pool::tidy_rest_state(self.sim.geometry(), &mut self.state);
            self.report = (first, rail, mask);
        }
        let pos: Vec<f64> = self.state.balls.iter().flat_map(|b| b.pos).collect();
        (pos, self.report.0, self.report.1, self.report.2, self.handled)
    }
}

fn put(u: &mut dyn Unit, name: &str, x: &[f64]) {
    let (v, _, _) = vr(u, name);
    u.set_f64(&[v], x).unwrap();
}
fn put_i(u: &mut dyn Unit, name: &str, x: i64) {
    let (v, _, _) = vr(u, name);
    u.set_i64(&[v], &[x]).unwrap();
}

#[test]
fn referee_robot_and_human_play_a_full_legal_game() {
    let p = |pairs: &[(&str, ParamValue)]| Params::from_pairs(pairs);
    let mut referee = build_referee(&p(&[("first", ParamValue::Int(0)), ("seed", ParamValue::Int(3))])).unwrap();
    let mut robot = build_player(&p(&[
        ("player", ParamValue::Str("robot".into())),
        ("index", ParamValue::Int(0)),
        ("constraints", ParamValue::Str("with_repositioning".into())),
    ]))
    .unwrap();
    let mut human = build_player(&p(&[("player", ParamValue::Str("human".into())), ("index", ParamValue::Int(1))])).unwrap();
    let cfg = InitConfig::at(Time(0));
    for u in [&mut referee, &mut robot, &mut human] {
        u.enter_initialization(&cfg).unwrap();
        u.exit_initialization().unwrap();
    }
    let g = mimic_pool::TableGeometry::default();
    let mut table = HarnessTable {
        sim: ThesisPhysics::default(),
        state: mimic_pool::TableState::rack(&g),
        handled: 0,
        report: (-1, false, 0),
        placed: 0,
    };
    let dt = Duration(100_000_000);
    let mut steps = 0;
    while get_i64(referee.as_mut(), "winner") < 0 && steps < 5000 {
        let t = Time(steps * dt.0);
        for pl in [&mut robot, &mut human] {
            for (from, to) in [
                ("table", "table"),
                ("on_table", "on_table"),
                ("group0", "group0"),
                ("to_move", "to_move"),
                ("ball_in_hand", "ball_in_hand"),
                ("request", "request"),
            ] {
                wire(referee.as_mut(), from, pl.as_mut(), to);
            }
        }
        for (k, pl) in [(0, &mut robot), (1, &mut human)] {
            for (from, to) in [
                ("stroke", format!("stroke_{k}")),
                ("place", format!("place_{k}")),
                ("status", format!("status_{k}")),
                ("decision", format!("decision_{k}")),
            ] {
                wire(pl.as_mut(), from, referee.as_mut(), &to);
            }
        }
        let (pos, first, rail, mask, count) = table.step(referee.as_mut());
        put(referee.as_mut(), "positions", &pos);
        put_i(referee.as_mut(), "first_hit", first);
        let (rv, _, _) = vr(referee.as_ref(), "rail_after_contact");
        referee.set_bool(&[rv], &[rail]).unwrap();
        put_i(referee.as_mut(), "dropped_mask", mask);
        put_i(referee.as_mut(), "table_shots", count);
        for u in [&mut referee, &mut robot, &mut human] {
            u.do_step(t, dt).unwrap();
        }
        steps += 1;
    }
    let winner = get_i64(referee.as_mut(), "winner");
    let shots = get_i64(referee.as_mut(), "shots");
    assert!(winner == 0 || winner == 1, "no winner after {steps} steps ({shots} shots)");
    assert!(shots >= 2);
    // Somebody pocketed own balls along the way, and the fouls are counted per player.
    let pots = get_i64(referee.as_mut(), "pots_0") + get_i64(referee.as_mut(), "pots_1");
    assert!(pots >= 7, "a game is won only after a group of 7 and the 8 ({pots} own pots)");
}

#[test]
fn bad_parameters_are_named() {
    let e = build_player(&Params::from_pairs(&[("player", ParamValue::Str("robot".into())), ("depth", ParamValue::Int(5))])).err().unwrap();
    assert!(e.to_string().contains("depth"), "{e}");
    let e = build_player(&Params::from_pairs(&[("index", ParamValue::Int(2))])).err().unwrap();
    assert!(e.to_string().contains("index"), "{e}");
    let e = build_player(&Params::from_pairs(&[("sigma_theta", ParamValue::Float(f64::NAN))])).err().unwrap();
    assert!(e.to_string().contains("sigma"), "{e}");
    let e = build_referee(&Params::from_pairs(&[("first", ParamValue::Int(3))])).err().unwrap();
    assert!(e.to_string().contains("first"), "{e}");
}
