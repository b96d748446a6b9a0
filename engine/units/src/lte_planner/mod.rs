//! `lte_planner`: follows a reference trajectory and replans it with Laplacian trajectory
//! editing (thesis Sec. 2.4, `P_s = [L; Omega P_bar]^+ [Delta; Omega C_bar]` (2.4), graph
//! Laplacian with uniform umbrella weights) whenever an input changes.
//!
//! Parameters: `reference` (CSV file, header then rows `t, x1..xm`, resolved against the system
//! file's directory; `t` is simulation time), `omega` (default 1e6; `0` selects the exact
//! limit, as does `method = "eliminated"`), `window` (look-ahead samples, default 10).
//!
//! Inputs: `goal` (f64\[m\], start: the reference's last point), `via` (f64\[m\]) and
//! `via_index` (i64, start -1 = no via point; else a sample in `1..n-1`). The start stays
//! pinned to the reference start.
//!
//! Outputs after a step to `t + dt`: `q` (f64\[m\], the plan at `t + dt`, interpolated),
//! `window` (f64\[window*m\], the next `window` plan samples after `t + dt`) and `replans`
//! (i64, how many times an input change replanned). A change of `goal` or `via` moves the
//! targets of the kept factorization (`set_target` + `solve_into`, no allocation in
//! `do_step`); a new `via_index` is a new constraint set and refactorizes. The whole plan is
//! retargeted, so `q` may jump at a change (as in the thesis' online adaptation).

mod plan;
mod reference;

pub use plan::{Method, Plan};
pub use reference::{ReferenceError, read_csv};

use mimic_cosim::description::{Capabilities, DescriptionBuilder, ModelDescription, VarSpec};
use mimic_cosim::store::VarStore;
use mimic_cosim::{
    InitConfig, ParamError, Params, StepOutcome, Time, Unit, UnitError, UnitResult, Value,
    ValueRef, VarType, forward_to_store,
};

pub const SUMMARY: &str = "LTE planner: follows a reference CSV trajectory, replans (Laplacian trajectory editing) when goal or via inputs change";

/// Value references of the planner's variables.
struct Vars {
    goal: ValueRef,
    via: ValueRef,
    via_index: ValueRef,
    q: ValueRef,
    window: ValueRef,
    replans: ValueRef,
}

pub struct LtePlanner {
    desc: ModelDescription,
    store: VarStore,
    vars: Vars,
    plan: Plan,
    /// The targets the plan was last solved for: goal `(m)`, via `(m)`, via index.
    applied_goal: Vec<f64>,
    applied_via: Vec<f64>,
    applied_index: i64,
    /// Start time of the run (outputs at initialization are for it).
    start: f64,
}

fn invalid(key: &str, value: impl ToString, reason: impl ToString) -> ParamError {
    ParamError::Invalid {
        key: key.into(),
        value: value.to_string(),
        reason: reason.to_string(),
    }
}

pub fn build(p: &Params) -> Result<Box<dyn Unit>, ParamError> {
    let path = p.path("reference")?.ok_or(ParamError::Missing {
        key: "reference".into(),
        what: "CSV file with columns t, x1..xm",
    })?;
    let omega = p.f64_or("omega", 1e6)?;
    let method_name = p.choice_or("method", "weighted", &["weighted", "eliminated"])?;
    let window = p.usize_or("window", 10)?;
    let method = match (method_name.as_str(), omega) {
        ("eliminated", _) | (_, 0.0) => Method::Eliminated,
        (_, w) if w > 0.0 => Method::Weighted { omega: w },
        (_, w) => {
            return Err(invalid(
                "omega",
                w,
                "must be > 0, or 0 for the exact (eliminated) form",
            ));
        }
    };
    let reference =
        read_csv(&path).map_err(|e| invalid("reference", format!("\"{}\"", path.display()), e))?;
    if reference.len() < 3 {
        return Err(invalid(
            "reference",
            format!("\"{}\"", path.display()),
            "needs at least 3 samples",
        ));
    }
    let (n, m) = (reference.len(), reference.dim());
    let end = reference.point(n - 1).to_vec();
    let plan = Plan::new(reference, method)
        .map_err(|e| invalid("reference", format!("\"{}\"", path.display()), e))?;

    let mut b = DescriptionBuilder::new("lte_planner", SUMMARY).capabilities(Capabilities {
        can_get_and_set_state: true,
        can_serialize_state: true,
        can_handle_variable_step_size: true,
        can_return_early: false,
    });
    b.var(
        VarSpec::parameter("omega", VarType::F64)
            .start_f64(omega)
            .describe("constraint weight of (2.4); 0: eliminated"),
    );
    let goal = b.var(
        VarSpec::input("goal", VarType::F64)
            .dims(&[m])
            .start(Value::F64(end.clone()))
            .describe("end point of the plan"),
    );
    let via = b.var(
        VarSpec::input("via", VarType::F64)
            .dims(&[m])
            .start(Value::F64(vec![0.0; m]))
            .describe("via point target"),
    );
    let via_index = b.var(
        VarSpec::input("via_index", VarType::I64)
            .start(Value::I64(vec![-1]))
            .describe("via point sample, -1: none"),
    );
    let q = b.var(
        VarSpec::output("q", VarType::F64)
            .dims(&[m])
            .describe("plan at the current time"),
    );
    let window_vr = b.var(
        VarSpec::output("window", VarType::F64)
            .dims(&[window * m])
            .describe("next plan samples, row-major"),
    );
    let replans = b.var(VarSpec::output("replans", VarType::I64).describe("replans so far"));
    let desc = b.build();
    let store = VarStore::new(&desc);
    let vars = Vars {
        goal,
        via,
        via_index,
        q,
        window: window_vr,
        replans,
    };
    Ok(Box::new(LtePlanner {
        desc,
        store,
        vars,
        plan,
        applied_goal: end,
        applied_via: vec![0.0; m],
        applied_index: -1,
        start: 0.0,
    }))
}

impl LtePlanner {
    /// Replans when an input differs from the targets last solved for. Allocation free unless
    /// `via_index` changed.
    fn refresh(&mut self) -> UnitResult<()> {
        let (goal, via, index) = (
            self.store.f64s(self.vars.goal),
            self.store.f64s(self.vars.via),
            self.store.i64(self.vars.via_index),
        );
        if goal == self.applied_goal.as_slice()
            && index == self.applied_index
            && (index < 0 || via == self.applied_via.as_slice())
        {
            return Ok(());
        }
        let n = self.plan.reference().len() as i64;
        if index == 0 || index >= n - 1 || index < -1 {
            return Err(UnitError::Failed(format!(
                "via_index = {index} is invalid; expected -1 (none) or 1..{}",
                n - 2
            )));
        }
        let via_pin = (index > 0).then_some((index as usize, via));
        self.plan
            .retarget(goal, via_pin)
            .map_err(|e| UnitError::Failed(format!("replanning failed: {e}")))?;
        self.applied_goal.copy_from_slice(goal);
        self.applied_via.copy_from_slice(via);
        self.applied_index = index;
        let count = self.store.i64(self.vars.replans) + 1;
        self.store.put_i64(self.vars.replans, count);
        Ok(())
    }

    /// Writes `q` and `window` for time `t`.
    fn publish(&mut self, t: f64) {
        let (plan, store) = (&self.plan, &mut self.store);
        plan.sample(t, store.f64s_mut(self.vars.q));
        plan.window(t, store.f64s_mut(self.vars.window));
    }

    fn init(&mut self, c: &InitConfig) -> UnitResult<()> {
        self.start = c.start.as_secs_f64();
        self.publish(self.start);
        Ok(())
    }
}

impl Unit for LtePlanner {
    forward_to_store!(store, desc);

    fn enter_initialization(&mut self, config: &InitConfig) -> UnitResult<()> {
        self.store.phase = mimic_cosim::store::Phase::Initialization;
        self.init(config)
    }

    /// Inputs set during initialization take effect here.
    fn exit_initialization(&mut self) -> UnitResult<()> {
        self.store.phase = mimic_cosim::store::Phase::Stepping;
        self.refresh()?;
        self.publish(self.start);
        Ok(())
    }

    fn do_step(&mut self, t: Time, step: mimic_cosim::Duration) -> UnitResult<StepOutcome> {
        self.refresh()?;
        self.publish((t + step).as_secs_f64());
        Ok(StepOutcome::Complete)
    }

    fn terminate(&mut self) -> UnitResult<()> {
        self.store.phase = mimic_cosim::store::Phase::Terminated;
        Ok(())
    }
}
