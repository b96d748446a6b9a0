//! # mimic-bin-the-litter
//!
//! The bin-the-litter experiment: the bin-the-litter scenario's two-hand plan (multiresolution
//! LTE fit, force-field avoidance, cooperative coupling; thesis Sec. 2.10.2) and its carried
//! objects. One kind, `bin_litter_planner`, used by `scenarios/bin_the_litter.toml` and
//! `scenarios/bin_the_litter_distributed.toml`; [`register`] adds it to a
//! [`mimic_cosim::Registry`], tagged with the experiment "bin_the_litter".
//!
//! `bin_litter_planner`: the hand targets and the carried objects of the bin-the-litter
//! scenario (thesis Sec. 2.10.2, Table 2.3).
//!
//! At build time it reads the demonstration of both hands ([`demo`]) and plans both runs
//! ([`plan`]): the imitation (multiresolution LTE fit to the robot and scene) and the
//! adaptation (bag raised, cooperative hand coupling while the bag is held, force field around
//! the book while the bin is carried). During the run it plays the chosen run back, stretched
//! by `time_scale` after a `delay`, requests the grasps and closes the hand loop ([`objects`]).
//!
//! The objects are simulated by MuJoCo, not by this unit: the bin (0.40 kg), the bag (0.25 kg)
//! and the book (0.50 kg) are dynamic bodies with collision; a grasp is a weld that the MuJoCo
//! unit closes only when the hand site is within a few millimetres of the grip site, so the
//! robot carries the load and a missed grasp stays missed.
//!
//! Parameters: `demo` (CSV, see [`demo`]), `mode` ("adaptation" | "imitation"), `time_scale`
//! (2.0), `delay` (1.0 s), the scene (arrays of 3: `l_start`, `r_start`, `handle_stand`,
//! `handle_table`, `bag_l`, `bag_r`, `dump_l`, `dump_r`, `bin_offset`, `bin_half`,
//! `book_center`, `book_half`), `bag_raise` (0.40), `grasp_lead` (0.2 s), `correction_gain`
//! (6 1/s), `correction_max` (0.03 m), `smoothing` (0.025 s), LTE: `support_points` (50), `reconstruction` ("laplacian" | "affine"),
//! `omega` (1e6), `omega_c` (1e4), force field (Table 2.3): `alpha` (0.001), `beta` (0.001),
//! `gamma` (3), `phi` (0.001), `zeta` (0), plus `margin` (0.03), `influence` (0.10),
//! `field_max_step` (0.15; with `phi = beta` the equilibrium displacement of a point is at most this), `field_iterations` (3000).
//!
//! Inputs: `l_hand`, `r_hand` (measured hand positions, 3). Outputs: `l_target`, `r_target`
//! (the executed run, as planned), `l_command`, `r_command` (target + integral correction, to
//! the IK), `l_imitation`, `r_imitation` (the imitation run, for comparison), `phase` (0 free,
//! 1 bin carried, 2 bag held), `bin_grasp`, `bag_grasp` (grasp requests, 1 or 0). Parameters
//! out: `planned_clearance` (2: imitation, adapted; bin to book), `planned_peak_acceleration`
//! (4: left, right before the smoothing pass, left, right after; executed time, m/s^2).

// NaN-aware checks read `!(x > 0.0)`; kernels index several arrays by one loop variable.
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

pub mod demo;
pub mod objects;
pub mod params;
pub mod plan;

use mimic_cosim::description::{Capabilities, DescriptionBuilder, ModelDescription, VarSpec};
use mimic_cosim::store::VarStore;
use mimic_cosim::{
    InitConfig, ParamError, Params, StepOutcome, Time, Unit, UnitResult, Value, ValueRef, VarType, forward_to_store, store_lifecycle,
};
use mimic_lte::multires::{Reconstruction, RotationInterp};
use mimic_plan::field::FieldParams;
use objects::{ObjectVars, Objects};
pub use params::{BinLitterParams, Mode};
use plan::{Adaptation, LteSettings, Plans, Scene};

pub const SUMMARY: &str = "bin-the-litter planner: multiresolution LTE fit of a two-hand demonstration, force-field avoidance, cooperative coupling; plays the hand targets and moves the carried objects";

/// Registers `bin_litter_planner` (experiment "bin_the_litter").
pub fn register(r: &mut mimic_cosim::Registry) {
    r.register_experiment("bin_the_litter", "bin_litter_planner", SUMMARY, |_ctx, p| build(p));
    r.document::<BinLitterParams>("bin_litter_planner");
}

/// Why the planner cannot be built.
#[derive(Debug, thiserror::Error)]
pub enum BinLitterError {
    #[error("demonstration {path}: {reason}")]
    Demo { path: String, reason: String },
    #[error("LTE: {0}")]
    Lte(#[from] mimic_lte::LteError),
    #[error("force field: {0}")]
    Plan(#[from] mimic_plan::PlanError),
}

struct Vars {
    l_target: ValueRef,
    r_target: ValueRef,
    l_imitation: ValueRef,
    r_imitation: ValueRef,
    phase: ValueRef,
    objects: ObjectVars,
}

pub struct BinLitterPlanner {
    desc: ModelDescription,
    store: VarStore,
    vars: Vars,
    plans: Plans,
    phase: Vec<i64>,
    dt: f64,
    time_scale: f64,
    delay: f64,
    adapted: bool,
    objects: Objects,
}

fn invalid(key: &str, value: impl ToString, reason: impl ToString) -> ParamError {
    ParamError::Invalid { key: key.into(), value: value.to_string(), reason: reason.to_string() }
}

fn scene(c: &BinLitterParams) -> Result<Scene, ParamError> {
    Ok(Scene {
        l_start: c.at("l_start")?,
        r_start: c.at("r_start")?,
        handle_stand: c.at("handle_stand")?,
        handle_table: c.at("handle_table")?,
        bag_l: c.at("bag_l")?,
        bag_r: c.at("bag_r")?,
        dump_l: c.at("dump_l")?,
        dump_r: c.at("dump_r")?,
        bin_offset: c.at("bin_offset")?,
        bin_half: c.at("bin_half")?,
        book_center: c.at("book_center")?,
        book_half: c.at("book_half")?,
    })
}

/// Builds the unit: reads and checks its parameters ([`BinLitterParams`]), reads the
/// demonstration and plans both runs.
pub fn build(p: &Params) -> Result<Box<dyn Unit>, ParamError> {
    let cfg: BinLitterParams = p.typed()?;
    cfg.validate()?;
    let path = cfg.demo.path();
    let shown = cfg.demo.shown();
    let demo = demo::read(path).map_err(|e| invalid("demo", &shown, e))?;
    let adapted = cfg.mode == Mode::Adaptation;
    let (time_scale, delay) = (cfg.time_scale, cfg.delay);
    let s = scene(&cfg)?;
    let ad = Adaptation { bag_raise: cfg.bag_raise, book: true };
    let field = FieldParams {
        alpha: cfg.alpha,
        beta: cfg.beta,
        gamma: cfg.gamma,
        phi: cfg.phi,
        epsilon: None,
        zeta: cfg.zeta,
        omega: cfg.omega,
        margin: cfg.margin,
        influence: cfg.influence,
        max_step: cfg.field_max_step,
        iterations: cfg.field_iterations,
        tolerance: 1e-7,
        segment_distance: false,
    };
    let lte = LteSettings {
        support_points: cfg.support_points,
        reconstruction: match cfg.reconstruction {
            params::Reconstruction::Affine => Reconstruction::Affine,
            params::Reconstruction::Laplacian => Reconstruction::Laplacian(RotationInterp::Slerp),
        },
        omega: field.omega,
        omega_c: cfg.omega_c,
        smoothing: cfg.smoothing,
        field,
    };
    let plans = plan::plan(&demo, &s, &ad, &lte).map_err(|e| invalid("demo", &shown, e))?;

    let mut b = DescriptionBuilder::new("bin_litter_planner", SUMMARY).capabilities(Capabilities {
        can_get_and_set_state: true,
        can_serialize_state: true,
        can_handle_variable_step_size: true,
        can_return_early: false,
    });
    let run = if adapted { &plans.adapted } else { &plans.imitation };
    let out3 = |b: &mut DescriptionBuilder, name: &str, start: &[f64], what: &str| {
        b.var(VarSpec::output(name, VarType::F64).dims(&[3]).unit("m").start(Value::F64(start.to_vec())).describe(what))
    };
    let l_target = out3(&mut b, "l_target", &run[0][0..3], "left hand target (executed run)");
    let r_target = out3(&mut b, "r_target", &run[1][0..3], "right hand target (executed run)");
    let l_imitation = out3(&mut b, "l_imitation", &plans.imitation[0][0..3], "left hand, imitation run");
    let r_imitation = out3(&mut b, "r_imitation", &plans.imitation[1][0..3], "right hand, imitation run");
    let phase = b.var(VarSpec::output("phase", VarType::I64).start(Value::I64(vec![0])).describe("0 free, 1 bin carried, 2 bag held"));
    b.var(
        VarSpec::parameter("planned_clearance", VarType::F64)
            .dims(&[2])
            .start(Value::F64(vec![plans.planned_clearance.0, plans.planned_clearance.1]))
            .describe("planned bin-to-book clearance: imitation, adapted (m)"),
    );
    b.var(
        VarSpec::parameter("planned_peak_acceleration", VarType::F64)
            .dims(&[4])
            .unit("m/s2")
            .start(Value::F64(plans.peak_acceleration.iter().map(|a| a / (time_scale * time_scale)).collect()))
            .describe("peak planned hand acceleration, executed time: left, right before smoothing; left, right after"),
    );
    b.var(
        VarSpec::parameter("field_iterations", VarType::I64)
            .start(Value::I64(vec![plans.field_iterations as i64]))
            .describe("force-field iterations"),
    );
    let k = demo.keys;
    let lead = cfg.grasp_lead / time_scale / (demo.times[1] - demo.times[0]);
    let objects = Objects::new(
        (k.grasp_bin, k.release_bin),
        (k.grasp_bag, k.release_bag),
        lead,
        cfg.correction_gain,
        cfg.correction_max,
        s.l_start,
        s.r_start,
    );
    let object_vars = objects.declare(&mut b);
    let desc = b.build();
    let store = VarStore::new(&desc);
    Ok(Box::new(BinLitterPlanner {
        desc,
        store,
        vars: Vars { l_target, r_target, l_imitation, r_imitation, phase, objects: object_vars },
        phase: demo.phase.clone(),
        dt: demo.times[1] - demo.times[0],
        plans,
        time_scale,
        delay,
        adapted,
        objects,
    }))
}

/// Linear interpolation of a row-major `(n, 3)` trajectory at fractional sample `s`.
fn sample(points: &[f64], s: f64, out: &mut [f64]) {
    let n = points.len() / 3;
    let i = (s.floor() as usize).min(n - 2);
    let f = (s - i as f64).clamp(0.0, 1.0);
    for k in 0..3 {
        out[k] = points[3 * i + k] * (1.0 - f) + points[3 * (i + 1) + k] * f;
    }
}

impl BinLitterPlanner {
    fn publish(&mut self, t: f64, dt: f64) {
        let n = self.phase.len();
        let s = ((t - self.delay) / self.time_scale / self.dt).clamp(0.0, (n - 1) as f64);
        let run = if self.adapted { &self.plans.adapted } else { &self.plans.imitation };
        sample(&run[0], s, self.store.f64s_mut(self.vars.l_target));
        sample(&run[1], s, self.store.f64s_mut(self.vars.r_target));
        sample(&self.plans.imitation[0], s, self.store.f64s_mut(self.vars.l_imitation));
        sample(&self.plans.imitation[1], s, self.store.f64s_mut(self.vars.r_imitation));
        let ph = self.phase[(s.round() as usize).min(n - 1)];
        self.store.put_i64(self.vars.phase, ph);
        let mut l = [0.0; 3];
        let mut r = [0.0; 3];
        l.copy_from_slice(self.store.f64s(self.vars.l_target));
        r.copy_from_slice(self.store.f64s(self.vars.r_target));
        self.objects.update(&mut self.store, &self.vars.objects, s, dt, &l, &r);
    }

    fn init(&mut self, c: &InitConfig) -> UnitResult<()> {
        self.objects.reset(&mut self.store, &self.vars.objects);
        let _ = c;
        Ok(())
    }
}

impl Unit for BinLitterPlanner {
    forward_to_store!(store, desc);
    store_lifecycle!(store);

    fn do_step(&mut self, t: Time, step: mimic_cosim::Duration) -> UnitResult<StepOutcome> {
        self.store.check_stepping("do_step")?;
        self.publish((t + step).as_secs_f64(), step.as_secs_f64());
        Ok(StepOutcome::Complete)
    }
}
