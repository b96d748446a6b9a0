//! `ik_controller`: prioritized differential inverse kinematics (thesis Sec. 3.4.1) as a
//! co-simulation unit that turns task targets into joint position commands.
//!
//! Each step solves the cascaded, compensated null-space scheme of `mimic_control::ik`
//! (weighted damped least squares (3.4) per level, strict prioritization by projection,
//! joint-limit clamping):
//!
//! ```text
//! dq = sum_i N_{i-1} (J_i N_{i-1})^# (K e_i - J_i dq_{<i}),    q_ref <- q_ref (+) dq
//! ```
//!
//! with `e_i` the task errors and `K` = `gain` the fraction of the error removed per control
//! step (the step length `dt` is folded into `K`, so `K` has no unit). The configuration is
//! integrated on the configuration manifold (free base included: feet tasks move the base).
//!
//! **Which configuration the IK linearizes about** (`feedback`): `"reference"` (default)
//! integrates its own reference configuration `q_ref`, initialized from the measured inputs
//! at the first step; this is the usual scheme for position-servoed joints, whose tracking
//! offset under gravity would otherwise be fed back as a drift. `"measured"` resets `q_ref`
//! to the inputs (joint positions, and base pose if floating) before every step.
//!
//! Parameters: [`IkControllerParams`] (every key with its type, default and doc; `mimic
//! describe ik_controller --parameters`): `model` (MJCF file, relative to the system file),
//! `tasks` (see [`spec`]), the solver's `gain` (or `level_gains`, one `K` per priority level,
//! highest first: the per-task gains `K_f`, `K_com`, `K_im` of Tables 3.4 / 3.5), `iterations`, `damping`, `w0` / `w1`,
//! `max_step`, `joint_limits`, `prioritization`, `feedback`, the `hold_pose` `foot_points`
//! (see [`spec`]), the commanded `joints`, `collision` (capsule pairs `GEOM:GEOM ...` kept
//! apart by their own priority level, see `collision_level`; with it `level_error` /
//! `level_residual` gain one entry for that level) and `support_margin` / `support_band` (the
//! `com_support` inequality, see [`spec`]).
//!
//! Inputs: `q` (joint positions), `base_pos` (3) and `base_quat` (4, w x y z) when the model's
//! first joint is free, `SITE.target_pos` (3) per `position` task and `SITE.target_rot` (9,
//! row-major) per `orientation` task (start: the site's pose at the model's `qpos0`),
//! `imitation.reference` (one value per joint of an `imitation` task),
//! `imitation_points.reference` (x y z per site of an `imitation_points` task, m).
//! Outputs: `q_cmd` (joint position commands), `q_ref` (nq), `com` (3, at the configuration of the last IK iteration),
//! `level_error` and `level_residual` (one per level: `|e_i|` and `|K e_i - J_i dq|`).
//!
//! An unreachable target is not an error: the damped solve and `max_step` saturate and the
//! level's `level_error` stays above zero while higher levels are unaffected. NaN inputs are
//! refused by the variable store (typed `NotFinite` error naming the variable); wrong sizes
//! by `WrongLength`. No allocation per step (tests: position / COM / feet, and feet /
//! `com_support` / hands / `imitation`, and feet / `imitation_points`).

// NaN-aware checks read `!(x > 0.0)`; kernels index several arrays by one loop variable.
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

pub mod params;
pub mod spec;

pub use params::{Feedback, IkControllerParams};

use mimic_control::ik::{Ik, Task, integrate};
use mimic_cosim::description::{Capabilities, DescriptionBuilder, ModelDescription, VarSpec};
use mimic_cosim::store::{Phase, VarStore};
use mimic_cosim::{
    InitConfig, ParamError, Params, StepOutcome, Time, Unit, UnitError, UnitResult, Value, ValueRef, VarType, forward_to_store,
};
use mimic_kin::{BodyId, JointKind, Model, SiteId};
use nalgebra::{Matrix3, Vector3};
use spec::TaskSpec;

pub const SUMMARY: &str = "prioritized IK controller (WDLS, strict null-space priorities): task targets -> joint position commands";

/// A task of the solver and where its target comes from.
#[derive(Debug, Clone, Copy)]
struct Binding {
    level: usize,
    index: usize,
    spec: TaskSpec,
    input: Option<ValueRef>,
}

struct Vars {
    q: ValueRef,
    base_pos: Option<ValueRef>,
    base_quat: Option<ValueRef>,
    q_cmd: ValueRef,
    q_ref: ValueRef,
    com: ValueRef,
    level_error: ValueRef,
    level_residual: ValueRef,
    started: ValueRef,
}

pub struct IkController {
    desc: ModelDescription,
    store: VarStore,
    vars: Vars,
    model: Model,
    ik: Ik,
    bindings: Vec<Binding>,
    /// qpos addresses of the joints of `q` / `q_cmd`.
    qadr: Vec<usize>,
    iterations: usize,
    feedback: Feedback,
    q: Vec<f64>,
    dq: Vec<f64>,
}

fn invalid(key: &str, value: impl ToString, reason: impl ToString) -> ParamError {
    ParamError::invalid(key, value, reason)
}

/// The robot as the parameters select it: the model (with the foot sites `hold_pose` adds),
/// the parsed task levels, the commanded joints and their qpos addresses.
struct Robot {
    model: Model,
    levels: Vec<Vec<(TaskSpec, String)>>,
    joints: Vec<usize>,
    qadr: Vec<usize>,
    floating: bool,
    /// `model` as errors show it.
    shown: String,
}

impl Robot {
    fn load(cfg: &IkControllerParams) -> Result<Robot, ParamError> {
        let shown = cfg.model.shown();
        let mut model = Model::from_file(&cfg.model).map_err(|e| invalid("model", &shown, e))?;
        let text = &cfg.tasks;
        let levels = spec::parse(&mut model, text, cfg.foot_points()).map_err(|e| invalid("tasks", format!("\"{text}\""), e))?;
        let one_dof: Vec<usize> =
            (0..model.joints.len()).filter(|&j| matches!(model.joints[j].kind, JointKind::Hinge | JointKind::Slide)).collect();
        let joints: Vec<usize> = if cfg.joints.trim().is_empty() {
            one_dof.clone()
        } else {
            cfg.joints
                .split_whitespace()
                .map(|n| {
                    model
                        .joint_id(n)
                        .ok()
                        .map(|j| j.0)
                        .filter(|j| one_dof.contains(j))
                        .ok_or_else(|| invalid("joints", n, "is not a hinge or slide joint of the model"))
                })
                .collect::<Result<_, _>>()?
        };
        if joints.is_empty() {
            return Err(invalid("model", &shown, "has no hinge or slide joint to command"));
        }
        let qadr: Vec<usize> = joints.iter().map(|&j| model.joints[j].qpos_adr).collect();
        let floating = model.joints.first().map(|j| j.kind == JointKind::Free && j.qpos_adr == 0) == Some(true);
        Ok(Robot { model, levels, joints, qadr, floating, shown })
    }
}

/// Builds the unit: reads and checks its parameters ([`IkControllerParams`]), loads the robot
/// and its tasks, declares the variables (the tasks' target inputs among them), builds the
/// solver.
pub fn build(p: &Params) -> Result<Box<dyn Unit>, ParamError> {
    let cfg: IkControllerParams = p.typed()?;
    cfg.validate()?;
    let Robot { model, levels, joints, qadr, floating, shown } = Robot::load(&cfg)?;
    let mut b = DescriptionBuilder::new("ik_controller", SUMMARY).capabilities(Capabilities {
        can_get_and_set_state: true,
        can_serialize_state: true,
        can_handle_variable_step_size: true,
        can_return_early: false,
    });
    let nj = joints.len();
    let q0: Vec<f64> = qadr.iter().map(|&a| model.qpos0[a]).collect();
    let q = b.var(VarSpec::input("q", VarType::F64).dims(&[nj]).start(Value::F64(q0.clone())).describe("measured joint positions"));
    let (base_pos, base_quat) = if floating {
        (
            Some(
                b.var(
                    VarSpec::input("base_pos", VarType::F64)
                        .dims(&[3])
                        .start(Value::F64(model.qpos0[0..3].to_vec()))
                        .unit("m")
                        .describe("measured base position"),
                ),
            ),
            Some(
                b.var(
                    VarSpec::input("base_quat", VarType::F64)
                        .dims(&[4])
                        .start(Value::F64(model.qpos0[3..7].to_vec()))
                        .describe("measured base orientation (w x y z)"),
                ),
            ),
        )
    } else {
        (None, None)
    };
    let (task_levels, mut bindings) = bind_tasks(&mut b, &model, &levels, &cfg, &shown)?;
    let collision = collision_level(&cfg, &model, task_levels.len())?;
    if let Some((at, _)) = &collision {
        // task levels at or below the inserted collision level move down by one
        for bd in &mut bindings {
            if bd.level >= *at {
                bd.level += 1;
            }
        }
    }
    let nl = task_levels.len() + usize::from(collision.is_some());
    let q_cmd = b.var(VarSpec::output("q_cmd", VarType::F64).dims(&[nj]).start(Value::F64(q0)).describe("joint position commands"));
    let q_ref = b.var(
        VarSpec::output("q_ref", VarType::F64)
            .dims(&[model.nq])
            .start(Value::F64(model.qpos0.clone()))
            .describe("the IK's reference configuration"),
    );
    let com = b.var(VarSpec::output("com", VarType::F64).dims(&[3]).unit("m").describe("centre of mass of q_ref"));
    let level_error = b.var(VarSpec::output("level_error", VarType::F64).dims(&[nl]).describe("task error norm per priority level"));
    let level_residual =
        b.var(VarSpec::output("level_residual", VarType::F64).dims(&[nl]).describe("velocity residual |K e - J dq| per level"));
    let started =
        b.var(VarSpec::local("started", VarType::Bool).start(Value::Bool(vec![false])).describe("q_ref initialized from the inputs"));
    let ik = match collision {
        None => Ik::new(&model, task_levels, cfg.ik()),
        Some((at, ca)) => Ik::with_collision(&model, task_levels, cfg.ik(), at, ca),
    }
    .map_err(|e| invalid("tasks", format!("\"{}\"", cfg.tasks), e))?;
    let desc = b.build();
    let store = VarStore::new(&desc);
    let (nq, nv) = (model.nq, model.nv);
    Ok(Box::new(IkController {
        desc,
        store,
        vars: Vars { q, base_pos, base_quat, q_cmd, q_ref, com, level_error, level_residual, started },
        model,
        ik,
        bindings,
        qadr,
        iterations: cfg.iterations,
        feedback: cfg.feedback,
        q: vec![0.0; nq],
        dq: vec![0.0; nv],
    }))
}

/// The solver's tasks per level, their placeholder targets at `qpos0`, and where each
/// target comes from: the target inputs are declared on `b`, in task order.
fn bind_tasks(
    b: &mut DescriptionBuilder,
    model: &Model,
    levels: &[Vec<(TaskSpec, String)>],
    cfg: &IkControllerParams,
    shown: &str,
) -> Result<(Vec<Vec<Task>>, Vec<Binding>), ParamError> {
    let text = &cfg.tasks;
    if !cfg.level_gains.is_empty() && cfg.level_gains.len() != levels.len() {
        return Err(invalid(
            "level_gains",
            format!("{:?}", cfg.level_gains),
            format!("expected one gain per priority level of tasks \"{text}\" ({} levels), or none", levels.len()),
        ));
    }
    let mut ws = model.workspace();
    model.forward(&model.qpos0, &mut ws).map_err(|e| invalid("model", shown, e))?;
    let mut task_levels: Vec<Vec<Task>> = Vec::new();
    let mut bindings = Vec::new();
    for (level, tasks) in levels.iter().enumerate() {
        let gain = cfg.level_gains.get(level).copied().unwrap_or(cfg.gain);
        let mut out = Vec::new();
        for (index, (s, site)) in tasks.iter().enumerate() {
            let (task, input) = match *s {
                TaskSpec::HoldPoint(id, axes) => (Task::position(id, *ws.site_position(id)).axes(axes), None),
                TaskSpec::Position(id, _) | TaskSpec::HoldPosition(id) => {
                    let p0 = *ws.site_position(id);
                    let input = matches!(s, TaskSpec::Position(..)).then(|| {
                        b.var(
                            VarSpec::input(&format!("{site}.target_pos"), VarType::F64)
                                .dims(&[3])
                                .start(Value::F64(p0.as_slice().to_vec()))
                                .unit("m")
                                .describe("target position of the site"),
                        )
                    });
                    let axes = match *s {
                        TaskSpec::Position(_, axes) => axes,
                        _ => [true; 3],
                    };
                    (Task::position(id, p0).axes(axes), input)
                }
                TaskSpec::Orientation(id) | TaskSpec::HoldOrientation(id) => {
                    let r0 = ws.site_rotation(id);
                    let input = matches!(s, TaskSpec::Orientation(_)).then(|| {
                        let rows: Vec<f64> = (0..9).map(|k| r0[(k / 3, k % 3)]).collect();
                        b.var(
                            VarSpec::input(&format!("{site}.target_rot"), VarType::F64)
                                .dims(&[9])
                                .start(Value::F64(rows))
                                .describe("target rotation site to world, row-major"),
                        )
                    });
                    (Task::orientation(id, r0), input)
                }
                TaskSpec::ComXy => (Task::com(*ws.subtree_com(BodyId(0))).axes([true, true, false]), None),
                TaskSpec::ComSupport => {
                    let points = site
                        .split_whitespace()
                        .map(|n| model.site_id(n).map_err(|e| invalid("tasks", n, e)))
                        .collect::<Result<Vec<_>, _>>()?;
                    (Task::com_support(points, cfg.support_margin, cfg.support_band), None)
                }
                TaskSpec::Imitation => {
                    let ids =
                        site.split(',').map(|n| model.joint_id(n).map_err(|e| invalid("tasks", n, e))).collect::<Result<Vec<_>, _>>()?;
                    let r0: Vec<f64> = ids.iter().map(|j| model.qpos0[model.joints[j.0].qpos_adr]).collect();
                    let input = b.var(
                        VarSpec::input("imitation.reference", VarType::F64)
                            .dims(&[ids.len()])
                            .start(Value::F64(r0.clone()))
                            .describe("demonstrated posture of the imitation task's joints"),
                    );
                    let t = Task::imitation(model, &ids, r0).map_err(|e| invalid("tasks", format!("\"{text}\""), e))?;
                    // -2 gain c: unconstrained, `gain` of the error is removed per step
                    (t.gain(2.0 * gain), Some(input))
                }
                TaskSpec::ImitationPoints => {
                    let ids =
                        site.split(',').map(|n| model.site_id(n).map_err(|e| invalid("tasks", n, e))).collect::<Result<Vec<_>, _>>()?;
                    let mut ws0 = model.workspace();
                    model.forward(&model.qpos0, &mut ws0).map_err(|e| invalid("model", "qpos0", e))?;
                    let r0: Vec<Vector3<f64>> = ids.iter().map(|s| *ws0.site_position(*s)).collect();
                    let input = b.var(
                        VarSpec::input("imitation_points.reference", VarType::F64)
                            .dims(&[3 * ids.len()])
                            .start(Value::F64(r0.iter().flat_map(|p| [p.x, p.y, p.z]).collect()))
                            .unit("m")
                            .describe("demonstrated world points of the imitation_points sites (x y z per site)"),
                    );
                    let t = Task::imitation_points(ids, r0).map_err(|e| invalid("tasks", format!("\"{text}\""), e))?;
                    // -2 gain c: unconstrained and isotropic, `gain` of the error per step
                    (t.gain(2.0 * gain), Some(input))
                }
            };
            let task = if matches!(s, TaskSpec::Imitation | TaskSpec::ImitationPoints) { task } else { task.gain(gain) };
            out.push(task);
            bindings.push(Binding { level, index, spec: *s, input });
        }
        task_levels.push(out);
    }
    Ok((task_levels, bindings))
}

fn failed(what: &str, e: impl std::fmt::Display) -> UnitError {
    UnitError::Failed(format!("ik_controller: {what}: {e}"))
}

impl IkController {
    /// `q_ref <- measured` (joints; base pose if floating).
    fn load_measured(&mut self) -> UnitResult<()> {
        let q = self.store.f64s(self.vars.q);
        for (k, &a) in self.qadr.iter().enumerate() {
            self.q[a] = q[k];
        }
        if let (Some(p), Some(r)) = (self.vars.base_pos, self.vars.base_quat) {
            self.q[0..3].copy_from_slice(self.store.f64s(p));
            let quat = self.store.f64s(r);
            let n = quat.iter().map(|x| x * x).sum::<f64>().sqrt();
            if !(n > 1e-9) {
                return Err(UnitError::Failed("ik_controller: base_quat has zero norm".into()));
            }
            for k in 0..4 {
                self.q[3 + k] = quat[k] / n;
            }
        }
        Ok(())
    }

    /// First step: `q_ref` from the inputs, held targets from its kinematics.
    fn start(&mut self) -> UnitResult<()> {
        self.q.copy_from_slice(&self.model.qpos0);
        self.load_measured()?;
        let mut ws = self.model.workspace();
        self.model.forward(&self.q, &mut ws).map_err(|e| failed("forward kinematics", e))?;
        let (mut support, mut count) = (Vector3::zeros(), 0.0);
        for b in &self.bindings {
            // the support centre: held sites, and of the three foot points toe and heel
            let id = match b.spec {
                TaskSpec::HoldPosition(id) => Some(id),
                TaskSpec::HoldPoint(id, axes) if axes[1] => Some(id),
                _ => None,
            };
            if let Some(id) = id {
                support += ws.site_position(id);
                count += 1.0;
            }
        }
        let com = if count > 0.0 { support / count } else { *ws.subtree_com(BodyId(0)) };
        for b in self.bindings.clone() {
            let t = &mut self.ik.task_mut(b.level, b.index).kind;
            use mimic_control::ik::TaskKind as K;
            match (b.spec, t) {
                (TaskSpec::HoldPosition(id) | TaskSpec::HoldPoint(id, _), K::Position { target, .. }) => *target = *ws.site_position(id),
                (TaskSpec::HoldOrientation(id), K::Orientation { target, .. }) => *target = ws.site_rotation(id),
                (TaskSpec::ComXy, K::Com { target }) => *target = com,
                _ => {}
            }
        }
        self.store.put_bool(self.vars.started, true);
        Ok(())
    }

    /// Moves the input-driven targets. No allocation.
    fn read_targets(&mut self) {
        use mimic_control::ik::TaskKind as K;
        for k in 0..self.bindings.len() {
            let b = self.bindings[k];
            let Some(vr) = b.input else { continue };
            let v = self.store.f64s(vr);
            match &mut self.ik.task_mut(b.level, b.index).kind {
                K::Position { target, .. } => *target = Vector3::new(v[0], v[1], v[2]),
                K::Orientation { target, .. } => *target = Matrix3::new(v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8]),
                K::Imitation { reference, .. } => reference.copy_from_slice(v),
                K::ImitationPoints { reference, .. } => {
                    for (r, p) in reference.iter_mut().zip(v.chunks_exact(3)) {
                        *r = Vector3::new(p[0], p[1], p[2]);
                    }
                }
                // a distance-mesh task is not built from a unit spec (yet): nothing to bind
                K::Com { .. } | K::ComSupport { .. } | K::DistanceMesh { .. } => {}
            }
        }
    }

    fn publish(&mut self) -> UnitResult<()> {
        let cmd = self.store.f64s_mut(self.vars.q_cmd);
        for (k, &a) in self.qadr.iter().enumerate() {
            cmd[k] = self.q[a];
        }
        self.store.f64s_mut(self.vars.q_ref).copy_from_slice(&self.q);
        let c = *self.ik.workspace().subtree_com(BodyId(0));
        self.store.f64s_mut(self.vars.com).copy_from_slice(c.as_slice());
        for l in 0..self.ik.levels() {
            let r = self.ik.report(l);
            self.store.f64s_mut(self.vars.level_error)[l] = r.error;
            self.store.f64s_mut(self.vars.level_residual)[l] = r.residual;
        }
        Ok(())
    }

    /// The site ids of the position tasks (for tests and reports).
    pub fn position_sites(&self) -> Vec<SiteId> {
        self.bindings
            .iter()
            .filter_map(|b| match b.spec {
                TaskSpec::Position(id, _) => Some(id),
                _ => None,
            })
            .collect()
    }

    fn init(&mut self, _c: &InitConfig) -> UnitResult<()> {
        Ok(())
    }
}

impl Unit for IkController {
    forward_to_store!(store, desc, custom_set_f64);

    /// During initialization, `q_cmd` follows the measured `q`, so that the servos hold the
    /// initial posture until the first step.
    fn set_f64(&mut self, vrs: &[ValueRef], v: &[f64]) -> UnitResult<()> {
        self.store.set_f64(vrs, v)?;
        if self.store.phase() == Phase::Initialization && !self.store.bool(self.vars.started) {
            // initialization only: the copy may allocate
            let q = self.store.f64s(self.vars.q).to_vec();
            self.store.f64s_mut(self.vars.q_cmd).copy_from_slice(&q);
        }
        Ok(())
    }

    fn enter_initialization(&mut self, config: &InitConfig) -> UnitResult<()> {
        self.store.enter_initialization()?;
        self.init(config)
    }

    fn exit_initialization(&mut self) -> UnitResult<()> {
        self.store.exit_initialization()
    }

    fn do_step(&mut self, _t: Time, _step: mimic_cosim::Duration) -> UnitResult<StepOutcome> {
        self.store.check_stepping("do_step")?;
        if !self.store.bool(self.vars.started) {
            self.start()?;
        } else {
            let src = self.store.f64s(self.vars.q_ref);
            self.q.copy_from_slice(src);
            if self.feedback == Feedback::Measured {
                self.load_measured()?;
            }
        }
        self.read_targets();
        for _ in 0..self.iterations {
            self.ik.step(&self.model, &self.q, &mut self.dq).map_err(|e| failed("IK step", e))?;
            integrate(&self.model, &mut self.q, &self.dq, 1.0).map_err(|e| failed("integrate", e))?;
        }
        self.publish()?;
        Ok(StepOutcome::Complete)
    }

    fn terminate(&mut self) -> UnitResult<()> {
        self.store.terminate();
        Ok(())
    }
}

/// The optional capsule collision-avoidance level (thesis Sec. 3.4.1, self-collision task):
/// `collision = "l_forearm_geom:r_forearm_geom ..."` (geom pairs), inserted at priority
/// `collision_level` (default 1: below the first level, typically the feet, above balance and
/// hands; at most the number of task levels), active below `collision_distance` (m, default 0.05) with `collision_gain` (default
/// 0.5 per step). `None` when `collision` is absent or empty.
fn collision_level(
    cfg: &IkControllerParams,
    model: &Model,
    n_levels: usize,
) -> Result<Option<(usize, mimic_control::collision::CollisionAvoidance)>, ParamError> {
    let (text, at, d_act, gain) = (&cfg.collision, cfg.collision_level, cfg.collision_distance, cfg.collision_gain);
    let mut pairs = Vec::new();
    for pair in text.split_whitespace() {
        let bad = |why: String| ParamError::Invalid { key: "collision".into(), value: format!("\"{pair}\""), reason: why };
        let (a, b) = pair.split_once(':').ok_or_else(|| bad("expected GEOM:GEOM".into()))?;
        let ga = model.geom_id(a).map_err(|e| bad(e.to_string()))?;
        let gb = model.geom_id(b).map_err(|e| bad(e.to_string()))?;
        pairs.push((ga, gb));
    }
    if pairs.is_empty() {
        return Ok(None);
    }
    if at > n_levels {
        return Err(ParamError::Invalid {
            key: "collision_level".into(),
            value: at.to_string(),
            reason: format!("there are {n_levels} task levels"),
        });
    }
    Ok(Some((at, mimic_control::collision::CollisionAvoidance { pairs, d_act, gain })))
}
