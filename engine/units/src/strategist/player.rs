//! `pool_strategist`: one player of the pool game. `player = "robot"`: the MAXPROB
//! strategist (Sec. 4.5, expectiminimax of depth `depth` with or without the human model,
//! under the robot's kinematic constraints); `player = "human"`: the human model of Sec. 4.6.
//! It plans on its own copy of the thesis physics (the robot's "pool simulator" of Sec. 4.7).
//!
//! Parameters: `player` ("robot"), `index` (0 or 1: which player it is), `depth` (1),
//! `human_model` (true), `constraints` ("none", "without_repositioning",
//! "with_repositioning", "fake_repositioning"; default "none"), `sigma_p`, `sigma_theta`,
//! `gamma` (Table 4.5 for the role), `theta_samples` (7), `root_candidates` (3), `seed` (1,
//! execution noise).
//!
//! Inputs (from `pool_referee`): `table` (f64\[32\]), `on_table` (i64 mask), `group0` (i64),
//! `to_move` (i64), `ball_in_hand` (bool), `request` (i64). Outputs: `stroke` (f64\[5\]: impulse
//! N s, psi, alpha, beta, gamma rad — the executed stroke, execution noise included),
//! `planned` (f64\[5\]), `place` (f64\[3\]: flag, x, y), `status` (i64: 0 stroke, 1 unreachable
//! = foul without stroke), `decision` (i64: the request answered), `target`, `pocket` (i64,
//! -1 for a safety), `value` (f64, V(S0) of (4.8)), `plan_shots` (i64, simulations spent).

use mimic_cosim::description::{Capabilities, DescriptionBuilder, ModelDescription, VarSpec};
use mimic_cosim::store::VarStore;
use mimic_cosim::{
    InitConfig, ParamError, Params, StepOutcome, Time, Unit, UnitError, UnitResult, Value, ValueRef, VarType, forward_to_store,
    store_lifecycle,
};
use mimic_pool::{TableGeometry, ThesisPhysics};
use mimic_strategy::normal::standard_sample;
use mimic_strategy::{ConstraintMode, Game, HumanPlayer, OpponentModel, PlanKind, Planner, ReachMap, RobotModel, SearchConfig, Skill};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::{group_of_code, invalid, table_from};

pub const PLAYER_SUMMARY: &str =
    "pool player: the robot's MAXPROB expectiminimax strategist (Sec. 4.5) or the modelled human (Sec. 4.6); game state in, stroke out";

enum Role {
    Robot(SearchConfig),
    Human(HumanPlayer),
}

struct Vars {
    table: ValueRef,
    on_table: ValueRef,
    group0: ValueRef,
    to_move: ValueRef,
    ball_in_hand: ValueRef,
    request: ValueRef,
    stroke: ValueRef,
    planned: ValueRef,
    place: ValueRef,
    status: ValueRef,
    decision: ValueRef,
    target: ValueRef,
    pocket: ValueRef,
    value: ValueRef,
    plan_shots: ValueRef,
}

pub struct PoolPlayer {
    desc: ModelDescription,
    store: VarStore,
    v: Vars,
    role: Role,
    index: i64,
    skill: Skill,
    sim: ThesisPhysics,
    reach: Option<ReachMap>,
    rng: ChaCha8Rng,
    answered: i64,
}

fn constraint_mode(name: &str) -> ConstraintMode {
    match name {
        "without_repositioning" => ConstraintMode::WithoutRepositioning,
        "with_repositioning" => ConstraintMode::WithRepositioning,
        "fake_repositioning" => ConstraintMode::FakeRepositioning,
        _ => ConstraintMode::None,
    }
}

pub fn build_player(p: &Params) -> Result<Box<dyn Unit>, ParamError> {
    let role_name = p.choice_or("player", "robot", &["robot", "human"])?;
    let index = p.i64_or("index", 0)?;
    if !(0..=1).contains(&index) {
        return Err(invalid("index", index, "must be 0 or 1"));
    }
    let base = if role_name == "robot" { Skill::ROBOT } else { Skill::HUMAN };
    let skill = Skill {
        sigma_p: p.f64_or("sigma_p", base.sigma_p)?,
        sigma_theta: p.f64_or("sigma_theta", base.sigma_theta)?,
        gamma: p.f64_or("gamma", base.gamma)?,
    }
    .validated()
    .map_err(|e| invalid("sigma_p/sigma_theta/gamma", "", e))?;
    let seed = p.i64_or("seed", 1)?;
    let sim = ThesisPhysics::default();
    let (role, reach) = if role_name == "robot" {
        let depth = p.i64_or("depth", 1)?;
        let constraints = constraint_mode(&p.choice_or(
            "constraints",
            "none",
            &["none", "without_repositioning", "with_repositioning", "fake_repositioning"],
        )?);
        let human_model = p.bool_or("human_model", true)?;
        let mut cfg = SearchConfig::robot(
            depth.clamp(0, 255) as u8,
            if human_model { OpponentModel::Human } else { OpponentModel::Rational },
            constraints,
        );
        cfg.skill = skill;
        cfg.theta_samples = p.usize_or("theta_samples", cfg.theta_samples)?;
        cfg.root_candidates = p.usize_or("root_candidates", cfg.root_candidates)?;
        cfg.validated().map_err(|e| invalid("depth/theta_samples/root_candidates", "", e))?;
        let reach = constraints.enforced().then(|| ReachMap::new(RobotModel::default(), &TableGeometry::default(), 0.02));
        (Role::Robot(cfg), reach)
    } else {
        (Role::Human(HumanPlayer { skill, ..HumanPlayer::default() }), None)
    };

    let mut b = DescriptionBuilder::new("pool_strategist", PLAYER_SUMMARY).capabilities(Capabilities {
        can_get_and_set_state: false,
        can_serialize_state: false,
        can_handle_variable_step_size: true,
        can_return_early: false,
    });
    b.var(VarSpec::parameter("index", VarType::I64).start(Value::I64(vec![index])).describe("which player (0 or 1)"));
    let v = Vars {
        table: b.var(
            VarSpec::input("table", VarType::F64)
                .dims(&[32])
                .start(Value::F64(vec![0.0; 32]))
                .unit("m")
                .describe("ball centres x0, y0, .. x15, y15"),
        ),
        on_table: b.var(VarSpec::input("on_table", VarType::I64).start(Value::I64(vec![0xffff])).describe("mask of balls on the table")),
        group0: b.var(
            VarSpec::input("group0", VarType::I64).start(Value::I64(vec![0])).describe("group of player 0: 0 open, 1 solids, 2 stripes"),
        ),
        to_move: b.var(VarSpec::input("to_move", VarType::I64).start(Value::I64(vec![0])).describe("player to shoot")),
        ball_in_hand: b.var(
            VarSpec::input("ball_in_hand", VarType::Bool).start(Value::Bool(vec![false])).describe("player to move may place the cue ball"),
        ),
        request: b.var(VarSpec::input("request", VarType::I64).start(Value::I64(vec![0])).describe("decision counter of the referee")),
        stroke: b.var(VarSpec::output("stroke", VarType::F64).dims(&[5]).describe("executed stroke: impulse, psi, alpha, beta, gamma")),
        planned: b.var(VarSpec::output("planned", VarType::F64).dims(&[5]).describe("planned stroke (mu_p, mu_theta)")),
        place: b.var(VarSpec::output("place", VarType::F64).dims(&[3]).describe("ball in hand: flag, x, y")),
        status: b.var(VarSpec::output("status", VarType::I64).describe("0 stroke, 1 unreachable (foul)")),
        decision: b.var(VarSpec::output("decision", VarType::I64).describe("request answered")),
        target: b.var(VarSpec::output("target", VarType::I64).describe("target ball, -1 none")),
        pocket: b.var(VarSpec::output("pocket", VarType::I64).describe("target pocket, -1 none")),
        value: b.var(VarSpec::output("value", VarType::F64).describe("planner value V(S0)")),
        plan_shots: b.var(VarSpec::output("plan_shots", VarType::I64).describe("simulations spent on the decision")),
    };
    let desc = b.build();
    let store = VarStore::new(&desc);
    Ok(Box::new(PoolPlayer {
        desc,
        store,
        v,
        role,
        index,
        skill,
        sim,
        reach,
        rng: ChaCha8Rng::seed_from_u64(seed as u64 ^ (index as u64) << 32),
        answered: 0,
    }))
}

impl PoolPlayer {
    fn init(&mut self, _c: &InitConfig) -> UnitResult<()> {
        self.store.put_i64(self.v.target, -1);
        self.store.put_i64(self.v.pocket, -1);
        Ok(())
    }

    fn decide(&mut self, request: i64) -> UnitResult<()> {
        let table = table_from(self.store.f64s(self.v.table), self.store.i64(self.v.on_table));
        let mut game = Game::in_progress(table, self.index as usize);
        game.group0 = group_of_code(self.store.i64(self.v.group0));
        game.ball_in_hand = self.store.bool(self.v.ball_in_hand);
        let fail = |e: mimic_strategy::StrategyError| UnitError::computation(format!("pool_strategist {}", self.index), e);
        let plan = match &self.role {
            Role::Robot(cfg) => Planner::new(&self.sim, cfg.clone(), self.reach.as_ref()).and_then(|p| p.plan(&game)).map_err(fail)?,
            Role::Human(h) => h.decide(&self.sim, &game).map_err(fail)?.0,
        };
        let unreachable = match &self.role {
            Role::Robot(cfg) => {
                plan.value == f64::NEG_INFINITY
                    || (cfg.constraints.enforced()
                        && self.reach.as_ref().is_some_and(|m| !m.feasible(plan.cue, plan.stroke.psi, plan.stroke.impulse)))
            }
            Role::Human(_) => false,
        };
        let s = plan.stroke;
        let mut ex = s;
        ex.psi += plan.sigma_theta.unwrap_or(self.skill.sigma_theta) * standard_sample(&mut self.rng);
        ex.impulse = (ex.impulse + self.skill.sigma_p * standard_sample(&mut self.rng)).max(0.02);
        self.store.f64s_mut(self.v.planned).copy_from_slice(&[s.impulse, s.psi, s.alpha, s.beta, s.gamma]);
        self.store.f64s_mut(self.v.stroke).copy_from_slice(&[ex.impulse, ex.psi, ex.alpha, ex.beta, ex.gamma]);
        let moved = plan.placed || plan.repositioned;
        self.store.f64s_mut(self.v.place).copy_from_slice(&[if moved { 1.0 } else { 0.0 }, plan.cue[0], plan.cue[1]]);
        self.store.put_i64(self.v.status, i64::from(unreachable));
        let (t, pk) = match plan.kind {
            PlanKind::Pot { target, pocket } => (target as i64, pocket.index() as i64),
            PlanKind::Safety { target } => (target as i64, -1),
            PlanKind::NoLegalShot => (-1, -1),
        };
        self.store.put_i64(self.v.target, t);
        self.store.put_i64(self.v.pocket, pk);
        self.store.put_f64(self.v.value, if plan.value.is_finite() { plan.value } else { -1.0 });
        self.store.put_i64(self.v.plan_shots, plan.shots as i64);
        self.store.put_i64(self.v.decision, request);
        self.answered = request;
        Ok(())
    }
}

impl Unit for PoolPlayer {
    forward_to_store!(store, desc);
    store_lifecycle!(store);

    /// Decides when a new request names this player.
    fn do_step(&mut self, _t: Time, _step: mimic_cosim::Duration) -> UnitResult<StepOutcome> {
        self.store.check_stepping("do_step")?;
        let request = self.store.i64(self.v.request);
        if request > self.answered && self.store.i64(self.v.to_move) == self.index {
            self.decide(request)?;
        }
        Ok(StepOutcome::Complete)
    }
}
