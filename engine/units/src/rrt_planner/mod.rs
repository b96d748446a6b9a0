//! `rrt_planner`: plans once with Laplacian-RRT* (thesis Sec. 2.9.3, Alg. 4-6, biased:
//! task-space bias (2.39), growing exploration ratio, multiple sampling point expansion,
//! reduced rewiring) when the unit is built, then plays the planned path.
//!
//! Parameters ([`RrtParams`]: every key with its type, default and doc; `mimic describe
//! rrt_planner --parameters`): `reference` (CSV `t, x1..xm`, m = 2 or 3, resolved against the system file),
//! `lo`, `hi` (f64\[m\], the sampling box), `spheres` (flat `[c_1..c_m, r]*`), `boxes` (flat
//! axis-aligned `[c_1..c_m, h_1..h_m]*`), `margin` (default 0.01), `iterations` (Table 2.4:
//! 1000), `w1` (0.1), `w2` (1), `phi_r` (1e-4), `kappa_r` (0.6), `sigma_r` (10),
//! `near_radius` (0.02), `seed` (0). A plan that does not reach the goal fails the build with
//! the planner's message ("no solution within N iterations ...").
//!
//! `method` = `"laplacian_rrt"` (default) or `"potential_field"`: the online baseline of
//! Sec. 2.10.3, `V = 1/2 k_r (d_0 - d)^2` (see `mimic_plan::potential`), gains `kr` (1.0),
//! `d0` (0.05), `ka` (0.2), `pf_step` (0.05). `reach` (optional f64\[m+1\], `[c_1..c_m, r]`):
//! the IK-feasibility veto of Sec. 2.10.3 in its simplest honest form: a tree segment whose
//! end lies farther than `r` from `c` (the arm's reach sphere around its shoulder) is
//! rejected. It is a necessary condition of IK feasibility, not a full IK solve. `delay`
//! (s, default 0) holds the start before the path is played. `ik_model` (MJCF of the robot,
//! optional) adds the full IK veto ([`ik_veto`]): the prioritized IK, feet held and COM over
//! them, must bring `ik_site` ("r_hand") within `ik_tol` (0.01 m) of the segment's end within
//! `ik_iterations` (30) steps from the model's `qpos0`; outputs `ik_checks`, `ik_refused`.
//!
//! Outputs after a step to `t + dt`: `q` (f64\[m\], the path at `t + dt - delay`, linear
//! between samples, held at the ends), `d_sum` (f64, (2.37) of the path, `w1`, `w2`, for either
//! method), `end_error` (f64, distance of the path's end from the reference goal; 0 for the
//! pinned Laplacian-RRT*) and `nodes` (i64, tree size; 0 for the potential field).
//! `track_gain` (default 0) adds an integral tracking correction for a position-servoed
//! robot whose measured end point sags below the commanded one (gravity against finite servo
//! stiffness): input `measured` (f64\[m\], the measured end point), outputs `target`
//! (f64\[m\], `q + c`, the point to command) and `correction` (`c`), with
//! `c <- c + track_gain (q - measured)` once per step (integral action; with 0, `target = q`),
//! its norm clipped to `track_limit` (0.05 m) so that a blocked robot winds up no correction.
//! Stepping reads the stored path only: no allocation.

use mimic_cosim::description::{Capabilities, DescriptionBuilder, ModelDescription, VarSpec};
use mimic_cosim::store::VarStore;
use mimic_cosim::{InitConfig, ParamError, Params, StepOutcome, Time, Unit, UnitResult, Value, ValueRef, VarType, forward_to_store};
use mimic_lte::Trajectory;
use mimic_plan::PlanError;
use mimic_plan::potential::potential_field;
use mimic_plan::rrt::{LteMetric, Scene, laplacian_rrt_star};

use crate::lte_planner::read_csv;

pub mod params;
pub use params::{RrtMethod, RrtParams};

fn invalid(key: &str, value: impl ToString, reason: impl ToString) -> ParamError {
    ParamError::invalid(key, value, reason)
}

pub const SUMMARY: &str = "Laplacian-RRT* planner: plans around sphere/box obstacles at build time, then plays the path";

pub struct RrtPlanner {
    desc: ModelDescription,
    store: VarStore,
    q: ValueRef,
    measured: ValueRef,
    target: ValueRef,
    correction: ValueRef,
    track_gain: f64,
    track_limit: f64,
    times: Vec<f64>,
    path: Vec<f64>,
    m: usize,
    delay: f64,
    scratch: Vec<f64>,
}

/// The planned path with its figures, whichever method made it.
struct Plan {
    times: Vec<f64>,
    points: Vec<f64>,
    d_sum: f64,
    end_error: f64,
    nodes: usize,
    /// IK checks run / candidates the IK veto refused (0 without `ik_model`).
    ik_checks: usize,
    ik_refused: usize,
}

/// Builds the unit: reads and checks its parameters ([`RrtParams`]), reads the reference,
/// plans, declares the variables.
pub fn build(p: &Params) -> Result<Box<dyn Unit>, ParamError> {
    let cfg: RrtParams = p.typed()?;
    cfg.validate(|key| p.contains(key))?;
    let shown = cfg.reference.shown();
    let reference = read_csv(cfg.reference.path()).map_err(|e| invalid("reference", &shown, e))?;
    let m = reference.dim();
    let scene = Scene::new(cfg.obstacles(m)?, &cfg.lo, &cfg.hi, cfg.margin).map_err(|e| invalid("lo/hi/margin", "", e))?;
    let mut ik = ik_veto(&cfg, m)?;
    let plan = plan(&cfg, &reference, &scene, ik.as_mut(), &shown)?;

    let mut b = DescriptionBuilder::new("rrt_planner", SUMMARY).capabilities(Capabilities {
        can_get_and_set_state: true,
        can_serialize_state: true,
        can_handle_variable_step_size: true,
        can_return_early: false,
    });
    let start = plan.points[..m].to_vec();
    let q = b.var(VarSpec::output("q", VarType::F64).dims(&[m]).start(Value::F64(start)).describe("planned path at the current time"));
    b.var(VarSpec::output("d_sum", VarType::F64).start_f64(plan.d_sum).describe("d_sum (2.37) of the planned path"));
    b.var(
        VarSpec::output("end_error", VarType::F64).start_f64(plan.end_error).describe("distance of the path's end from the reference goal"),
    );
    b.var(VarSpec::output("nodes", VarType::I64).start(Value::I64(vec![plan.nodes as i64])).describe("Laplacian-RRT* tree size"));
    b.var(
        VarSpec::output("ik_checks", VarType::I64)
            .start(Value::I64(vec![plan.ik_checks as i64]))
            .describe("IK feasibility checks run while planning"),
    );
    b.var(
        VarSpec::output("ik_refused", VarType::I64)
            .start(Value::I64(vec![plan.ik_refused as i64]))
            .describe("tree segments the IK veto refused"),
    );
    let measured = b.var(
        VarSpec::input("measured", VarType::F64)
            .dims(&[m])
            .start(Value::F64(plan.points[..m].to_vec()))
            .describe("measured end point (for the tracking correction of track_gain)"),
    );
    let target = b.var(
        VarSpec::output("target", VarType::F64)
            .dims(&[m])
            .start(Value::F64(plan.points[..m].to_vec()))
            .describe("q + correction: the point to command"),
    );
    let correction = b.var(
        VarSpec::output("correction", VarType::F64).dims(&[m]).start(Value::F64(vec![0.0; m])).describe("integral tracking correction"),
    );
    let desc = b.build();
    let store = VarStore::new(&desc);
    Ok(Box::new(RrtPlanner {
        desc,
        store,
        q,
        measured,
        target,
        correction,
        track_gain: cfg.track_gain,
        track_limit: cfg.track_limit,
        times: plan.times,
        path: plan.points,
        m,
        delay: cfg.delay,
        scratch: vec![0.0; m],
    }))
}

impl RrtPlanner {
    fn publish(&mut self, t: f64) {
        let t = t - self.delay;
        let (times, m) = (&self.times, self.m);
        let k = times.partition_point(|&tk| tk <= t);
        if k == 0 || k == times.len() {
            let i = if k == 0 { 0 } else { times.len() - 1 };
            self.scratch.copy_from_slice(&self.path[i * m..(i + 1) * m]);
        } else {
            let s = (t - times[k - 1]) / (times[k] - times[k - 1]);
            for d in 0..m {
                let (a, b) = (self.path[(k - 1) * m + d], self.path[k * m + d]);
                self.scratch[d] = a + s * (b - a);
            }
        }
        self.store.f64s_mut(self.q).copy_from_slice(&self.scratch);
    }

    /// `c <- c + track_gain (q_prev - measured)`, clipped to `track_limit` (module doc).
    fn correct(&mut self) {
        for d in 0..self.m {
            let e = self.store.f64s(self.q)[d] - self.store.f64s(self.measured)[d];
            self.store.f64s_mut(self.correction)[d] += self.track_gain * e;
        }
        let c = self.store.f64s_mut(self.correction);
        let norm = c.iter().map(|x| x * x).sum::<f64>().sqrt();
        if norm > self.track_limit {
            c.iter_mut().for_each(|x| *x *= self.track_limit / norm);
        }
    }

    fn publish_target(&mut self) {
        for d in 0..self.m {
            let v = self.store.f64s(self.q)[d] + self.store.f64s(self.correction)[d];
            self.store.f64s_mut(self.target)[d] = v;
        }
    }
}

impl Unit for RrtPlanner {
    forward_to_store!(store, desc);

    fn enter_initialization(&mut self, config: &InitConfig) -> UnitResult<()> {
        self.store.enter_initialization()?;
        self.publish(config.start.as_secs_f64());
        self.publish_target();
        Ok(())
    }

    fn exit_initialization(&mut self) -> UnitResult<()> {
        self.store.exit_initialization()
    }

    fn do_step(&mut self, t: Time, step: mimic_cosim::Duration) -> UnitResult<StepOutcome> {
        self.store.check_stepping("do_step")?;
        if self.track_gain > 0.0 {
            self.correct();
        }
        self.publish((t + step).as_secs_f64());
        self.publish_target();
        Ok(StepOutcome::Complete)
    }

    fn terminate(&mut self) -> UnitResult<()> {
        self.store.terminate();
        Ok(())
    }
}

/// The IK veto of `ik_model` (MJCF, relative to the system file), `ik_site`, `ik_tol`,
/// `ik_iterations`; `None` without `ik_model`. 3D paths only.
fn ik_veto(cfg: &RrtParams, m: usize) -> Result<Option<ik_veto::IkVeto>, ParamError> {
    let Some(path) = &cfg.ik_model else {
        return Ok(None);
    };
    if m != 3 {
        return Err(invalid("ik_model", path.path().display(), "the IK veto needs a 3D path"));
    }
    let model = mimic_kin::Model::from_file(path).map_err(|e| invalid("ik_model", path.path().display(), e))?;
    ik_veto::IkVeto::new(model, &cfg.ik_site, None, cfg.ik_tol, cfg.ik_iterations)
        .map(Some)
        .map_err(|e| invalid("ik_site", &cfg.ik_site, e))
}

/// Plans with `cfg.method` (the potential field ignores the vetoes); a failure names the
/// parameters, or the reference (`shown`) when the planner found no path.
fn plan(
    cfg: &RrtParams,
    reference: &Trajectory,
    scene: &Scene,
    mut ik: Option<&mut ik_veto::IkVeto>,
    shown: &str,
) -> Result<Plan, ParamError> {
    let m = reference.dim();
    let err = |e: PlanError| invalid("reference", shown, e);
    if cfg.method == RrtMethod::PotentialField {
        let r = potential_field(reference, scene.obstacles(), &cfg.gains()).map_err(|e| invalid("kr/d0/ka/pf_step", "", e))?;
        let metric = LteMetric::new(reference, cfg.w1, cfg.w2, 1).map_err(|e| invalid("w1/w2", "", e))?;
        return Ok(Plan {
            times: r.path.times().to_vec(),
            points: r.path.points().to_vec(),
            d_sum: metric.d_sum(r.path.points()).map_err(err)?,
            end_error: r.end_error,
            nodes: 0,
            ik_checks: 0,
            ik_refused: 0,
        });
    }
    // IK-feasibility veto (Sec. 2.10.3): the segment's end must be inside the reach sphere
    // (cheap necessary condition, checked first) and, with `ik_model`, reachable by the
    // prioritized IK with the feet held and the COM over them.
    let reach = &cfg.reach;
    let mut veto = |_: &[f64], to: &[f64], _: usize| {
        let in_reach = reach.is_empty() || to.iter().zip(&reach[..m]).map(|(a, c)| (a - c).powi(2)).sum::<f64>().sqrt() <= reach[m];
        in_reach && ik.as_mut().is_none_or(|v| v.feasible(to))
    };
    let r = laplacian_rrt_star(reference, scene, &cfg.laplacian(), &mut veto).map_err(err)?;
    let (ik_checks, ik_refused) = ik.as_ref().map_or((0, 0), |v| (v.checks, v.refused));
    let n = r.path.len();
    let end_error = r.path.point(n - 1).iter().zip(reference.point(reference.len() - 1)).map(|(a, b)| (a - b).powi(2)).sum::<f64>().sqrt();
    Ok(Plan {
        times: r.path.times().to_vec(),
        points: r.path.points().to_vec(),
        d_sum: r.d_sum,
        end_error,
        nodes: r.stats.tree_nodes,
        ik_checks,
        ik_refused,
    })
}

mod ik_veto;

#[cfg(test)]
mod tests;
