//! `hit_planner`: the robot side of the volleyball scenario (thesis Sec. 2.10.1, App. A) as a
//! unit stepping at 1 kHz. On the first valid tracker estimate of a throw it plans a hitting
//! motion ([`HitPlanner::plan`]); later estimates of the same throw refine it
//! ([`HitPlanner::refine`]) until `freeze` before the hit. Every step it samples the plan,
//! solves the arm's inverse kinematics and outputs position-servo targets. Each (re)plan is
//! timed inside the unit (`replan_us`, wall clock, `std::time::Instant`).
//!
//! Servo targets with velocity feed-forward: MuJoCo's position actuator applies
//! `kp (ctrl - q) - kv qd`; with `ctrl = q_d + (kv / kp) qd_d` this is the PD law
//! `kp (q_d - q) + kv (qd_d - qd)` (gains `kp`, `kv` are parameters, planar3.xml's by default).
//!
//! Parameters (defaults in brackets): `reference` (CSV, required), `hit_time` [0.35],
//! `segment` [0.05], `rc` [0.5], `base` [[0, 0]], `arc` [[40, 150]] deg, `waypoints`
//! [[-0.40, 0.34, -0.80, 0.0]], `restitution` [0.083], `stick` [0.344] (both measured in MuJoCo by
//! `scripts/volleyball/calibrate_impact.py`), `puck_radius` [0.032],
//! `g` [2.539], `min_reach` [0.2], `max_reach` [0.45], `freeze` [0.04], `horizon` [1.5], `inner`
//! [none: the circle only] (m, the inner radius of the hit annulus, see [`PlannerConfig::inner`]),
//! `max_plate_speed` [3.0], `workspace` [[-0.33, 0.33, 0.0, 0.68]] (x_lo, x_hi, y_lo, y_hi of
//! the plate site), `eta` [1.5], `max_iter` [20], `joint_margin` [0.02], `links`
//! [[0.35, 0.30, 0.11]], `elbow` [1], `q_min`/`q_max` (planar3.xml), `kp` [[400, 250, 60]],
//! `kv` [[20, 10, 2]], `lead` [0.0] s (the plan is sampled this much ahead).
//!
//! Inputs: `estimate` (f64\[7\] from `puck_tracker`). Outputs: `ctrl`, `q_des`, `qd_des`
//! (f64\[3\]), `pose`, `pose_vel` (f64\[3\], plate site `(x, y, psi)`), `phase` (i64: 0 rest,
//! 1 waiting, 2 reach, 3 return), `plans`, `replans`, `no_hits`, `no_hit_reason` (i64; the
//! code of [`NoHit`]), `replan_us`, `replan_max_us` (f64), `hit` (f64\[9\]: throw id, t_hit,
//! puck x, y at the hit, psi, plate vx, vy, hit angle on the circle (deg), planned max
//! acceleration (m/s^2)), `avoid_iters` (i64), `hull_clearance` (f64, m), `ik_failures` (i64).
//!
//! The plan lives outside the variable store, so the unit does not claim get/set state.

use crate::arm::Arm;
use crate::error::NoHit;
use crate::hull::Workspace;
use crate::impact::{ImpactModel, Parabola};
use crate::params::{array, in_range, interval, invalid};
use crate::plan::{HitPlanner, PlanReport, PlannerConfig};
use crate::reference::Reference;
use crate::spline::DIM;
use crate::tracker_unit::G_PLANE;
use mimic_cosim::description::{Capabilities, DescriptionBuilder, ModelDescription, VarSpec};
use mimic_cosim::store::VarStore;
use mimic_cosim::{
    InitConfig, ParamError, Params, StepOutcome, Time, Unit, UnitResult, Value, ValueRef, VarType, forward_to_store, store_lifecycle,
};
use std::time::Instant;

pub const SUMMARY: &str =
    "volleyball hit planner: impact model (App. A), spline LTE + convex-hull avoidance of the reference hit, IK at 1 kHz";

struct Vars {
    estimate: ValueRef,
    ctrl: ValueRef,
    q_des: ValueRef,
    qd_des: ValueRef,
    pose: ValueRef,
    pose_vel: ValueRef,
    phase: ValueRef,
    plans: ValueRef,
    replans: ValueRef,
    no_hits: ValueRef,
    no_hit_reason: ValueRef,
    replan_us: ValueRef,
    replan_max_us: ValueRef,
    hit: ValueRef,
    avoid_iters: ValueRef,
    hull_clearance: ValueRef,
    ik_failures: ValueRef,
}

pub struct HitPlannerUnit {
    desc: ModelDescription,
    store: VarStore,
    v: Vars,
    planner: HitPlanner,
    kp: [f64; 3],
    kv: [f64; 3],
    lead: f64,
    /// Throw id handled last (planned or refused), and whether it got a plan.
    throw: f64,
    planned: bool,
    last_estimate_t: f64,
    q_last: [f64; 3],
}

/// Builds the planner's configuration from the parameters.
pub fn config(p: &Params) -> Result<PlannerConfig, ParamError> {
    let links = array::<3>(p, "links", [0.35, 0.30, 0.11])?;
    let d = Arm::default();
    let q_min = array::<3>(p, "q_min", d.q_min)?;
    let q_max = array::<3>(p, "q_max", d.q_max)?;
    let elbow = p.f64_or("elbow", 1.0)?;
    let arm = Arm::new(links, elbow, q_min, q_max).map_err(|e| invalid("links/elbow/q_min/q_max", "", e))?;
    let w = array::<4>(p, "waypoints", [-0.40, 0.34, -0.80, 0.0])?;
    let ws = array::<4>(p, "workspace", [-0.33, 0.33, 0.0, 0.68])?;
    if !(ws[0] < ws[1] && ws[2] < ws[3]) {
        return Err(invalid("workspace", format!("{ws:?}"), "needs x_lo < x_hi and y_lo < y_hi"));
    }
    let min_reach = p.positive_or("min_reach", 0.2)?;
    let max_reach = p.positive_or("max_reach", 0.45)?;
    if max_reach < min_reach {
        return Err(invalid("max_reach", max_reach, "must be >= min_reach"));
    }
    Ok(PlannerConfig {
        arm,
        impact: ImpactModel { restitution: in_range(p, "restitution", 0.083, 0.0, 1.0)?, stick: in_range(p, "stick", 0.344, 0.0, 1.0)? },
        g: p.positive_or("g", G_PLANE)?,
        base: array::<2>(p, "base", [0.0, 0.0])?,
        rc: p.positive_or("rc", 0.5)?,
        arc_deg: interval(p, "arc", [40.0, 150.0])?,
        waypoints: [[w[0], w[1]], [w[2], w[3]]],
        puck_radius: p.positive_or("puck_radius", 0.032)?,
        min_reach,
        max_reach,
        freeze: in_range(p, "freeze", 0.04, 0.0, 1.0)?,
        horizon: p.positive_or("horizon", 1.5)?,
        inner: if p.contains("inner") { Some(in_range(p, "inner", 0.3, 0.0, p.f64_or("rc", 0.5)?)?) } else { None },
        max_plate_speed: p.positive_or("max_plate_speed", 3.0)?,
        workspace: Workspace { x: [ws[0], ws[1]], y: [ws[2], ws[3]] },
        eta: in_range(p, "eta", 1.5, 1.0, 10.0)?,
        max_iter: p.usize_or("max_iter", 20)?,
        joint_margin: in_range(p, "joint_margin", 0.02, 0.0, 0.5)?,
        check_step: 0.005,
    })
}

pub fn build(p: &Params) -> Result<Box<dyn Unit>, ParamError> {
    let path = p.path("reference")?.ok_or(ParamError::Missing { key: "reference".into(), what: "CSV file with columns t, x, y, psi" })?;
    let hit_time = p.positive_or("hit_time", 0.35)?;
    let segment = p.positive_or("segment", 0.05)?;
    let reference =
        Reference::read_csv(&path, hit_time, segment).map_err(|e| invalid("reference", format!("\"{}\"", path.display()), e))?;
    let cfg = config(p)?;
    let kp = array::<3>(p, "kp", [400.0, 250.0, 60.0])?;
    let kv = array::<3>(p, "kv", [20.0, 10.0, 2.0])?;
    if kp.iter().any(|&k| k <= 0.0) {
        return Err(invalid("kp", format!("{kp:?}"), "servo gains must be > 0"));
    }
    let lead = in_range(p, "lead", 0.0, 0.0, 0.1)?;
    let rest = cfg
        .arm
        .inverse(&reference.start(), 0.0)
        .map_err(|e| invalid("reference", format!("\"{}\"", path.display()), format!("its rest pose is not reachable: {e:?}")))?;

    let mut b = DescriptionBuilder::new("hit_planner", SUMMARY).capabilities(Capabilities {
        can_get_and_set_state: false,
        can_serialize_state: false,
        can_handle_variable_step_size: true,
        can_return_early: false,
    });
    let f3 = |b: &mut DescriptionBuilder, name: &str, unit: Option<&str>, what: &str, start: [f64; 3]| {
        let mut s = VarSpec::output(name, VarType::F64).dims(&[3]).start(Value::F64(start.to_vec())).describe(what);
        if let Some(u) = unit {
            s = s.unit(u);
        }
        b.var(s)
    };
    let i1 = |b: &mut DescriptionBuilder, name: &str, what: &str| b.var(VarSpec::output(name, VarType::I64).describe(what));
    let estimate = b.var(
        VarSpec::input("estimate", VarType::F64)
            .dims(&[7])
            .start(Value::F64(vec![0.0; 7]))
            .describe("tracker estimate: valid, throw id, t, x, y, vx, vy"),
    );
    let ctrl = f3(&mut b, "ctrl", Some("rad"), "position-servo targets with velocity feed-forward", rest);
    let q_des = f3(&mut b, "q_des", Some("rad"), "joint positions of the plan", rest);
    let qd_des = f3(&mut b, "qd_des", Some("rad/s"), "joint velocities of the plan", [0.0; 3]);
    let pose = f3(&mut b, "pose", None, "plate site x, y (m), psi (rad) of the plan", reference.start());
    let pose_vel = f3(&mut b, "pose_vel", None, "plate site velocity of the plan", [0.0; 3]);
    let phase = i1(&mut b, "phase", "0 rest, 1 waiting, 2 reach, 3 return");
    let plans = i1(&mut b, "plans", "throws that got a hitting motion");
    let replans = i1(&mut b, "replans", "plans and refinements so far");
    let no_hits = i1(&mut b, "no_hits", "throws answered with no hit");
    let no_hit_reason = i1(&mut b, "no_hit_reason", "code of the last no-hit reason (0 none)");
    let replan_us = b.var(VarSpec::output("replan_us", VarType::F64).unit("us").describe("wall time of the last (re)plan"));
    let replan_max_us = b.var(VarSpec::output("replan_max_us", VarType::F64).unit("us").describe("longest (re)plan so far"));
    let hit = b.var(
        VarSpec::output("hit", VarType::F64).dims(&[9]).describe("throw id, t_hit, puck x, y, psi, plate vx, vy, angle (deg), max acc"),
    );
    let avoid_iters = i1(&mut b, "avoid_iters", "hull-avoidance rounds of the last (re)plan");
    let hull_clearance =
        b.var(VarSpec::output("hull_clearance", VarType::F64).unit("m").describe("least hull distance to the workspace boundary"));
    let ik_failures = i1(&mut b, "ik_failures", "steps whose plan sample had no IK (held)");
    let desc = b.build();
    let store = VarStore::new(&desc);
    let v = Vars {
        estimate,
        ctrl,
        q_des,
        qd_des,
        pose,
        pose_vel,
        phase,
        plans,
        replans,
        no_hits,
        no_hit_reason,
        replan_us,
        replan_max_us,
        hit,
        avoid_iters,
        hull_clearance,
        ik_failures,
    };
    Ok(Box::new(HitPlannerUnit {
        desc,
        store,
        v,
        planner: HitPlanner::new(cfg, reference),
        kp,
        kv,
        lead,
        throw: 0.0,
        planned: false,
        last_estimate_t: f64::NEG_INFINITY,
        q_last: rest,
    }))
}

impl HitPlannerUnit {
    fn init(&mut self, _c: &InitConfig) -> UnitResult<()> {
        Ok(())
    }

    fn bump(&mut self, vr: ValueRef) {
        let n = self.store.i64(vr) + 1;
        self.store.put_i64(vr, n);
    }

    fn record(&mut self, id: f64, r: &PlanReport, elapsed_us: f64) {
        self.bump(self.v.replans);
        self.store.put_f64(self.v.replan_us, elapsed_us);
        let m = self.store.f64(self.v.replan_max_us).max(elapsed_us);
        self.store.put_f64(self.v.replan_max_us, m);
        let t = &r.target;
        self.store.f64s_mut(self.v.hit).copy_from_slice(&[
            id,
            t.t_hit,
            t.puck[0],
            t.puck[1],
            t.pose[2],
            t.vel[0],
            t.vel[1],
            t.angle_deg,
            r.max_acc,
        ]);
        self.store.put_i64(self.v.avoid_iters, r.avoidance.iterations as i64);
        self.store.put_f64(self.v.hull_clearance, r.avoidance.clearance);
    }

    fn refuse(&mut self, why: NoHit, elapsed_us: f64) {
        self.bump(self.v.no_hits);
        self.store.put_i64(self.v.no_hit_reason, why.code());
        self.store.put_f64(self.v.replan_us, elapsed_us);
    }

    /// Plans or refines for a new estimate.
    fn on_estimate(&mut self, t_now: f64) {
        let e = self.store.f64s(self.v.estimate);
        let (valid, id, te) = (e[0], e[1], e[2]);
        if valid < 0.5 || id <= 0.0 || te <= self.last_estimate_t {
            return;
        }
        self.last_estimate_t = te;
        let flight = Parabola { t0: te, p0: [e[3], e[4]], v0: [e[5], e[6]], g: self.planner.config().g };
        if id != self.throw {
            if self.planner.active(t_now) {
                return; // still busy with the previous throw: this one is not handled
            }
            self.throw = id;
            let mut start = [0.0; DIM];
            let (mut v, mut a) = ([0.0; DIM], [0.0; DIM]);
            self.planner.clear();
            self.planner.sample(t_now, &mut start, &mut v, &mut a);
            let clock = Instant::now();
            let result = self.planner.plan(&flight, t_now, start);
            let us = clock.elapsed().as_secs_f64() * 1e6;
            match result {
                Ok(r) => {
                    self.planned = true;
                    self.bump(self.v.plans);
                    self.record(id, &r, us);
                }
                Err(why) => {
                    self.planned = false;
                    self.refuse(why, us);
                }
            }
        } else if self.planned {
            let clock = Instant::now();
            let result = self.planner.refine(&flight, t_now);
            let us = clock.elapsed().as_secs_f64() * 1e6;
            if let Ok(Some(r)) = result {
                self.record(id, &r, us);
            }
            // a refused refinement keeps the running plan (counted nowhere: the hit stays planned)
        }
    }

    /// Samples the plan at `t` and writes the servo outputs.
    fn publish(&mut self, t: f64) {
        let (mut p, mut v, mut a) = ([0.0; DIM], [0.0; DIM], [0.0; DIM]);
        let ts = t + self.lead;
        self.planner.sample(ts, &mut p, &mut v, &mut a);
        let phase = match self.planner.time_map() {
            Some(m) if ts < m.t_start => 1,
            Some(m) if ts < m.t_hit => 2,
            Some(m) if ts < m.t_end() => 3,
            _ => 0,
        };
        self.store.put_i64(self.v.phase, phase);
        let arm = &self.planner.config().arm;
        let (q, qd) = match arm.inverse(&p, 0.0) {
            Ok(q) => (q, arm.joint_velocity(&q, &v).unwrap_or([0.0; 3])),
            Err(_) => {
                self.bump(self.v.ik_failures);
                (self.q_last, [0.0; 3])
            }
        };
        self.q_last = q;
        let mut ctrl = [0.0; 3];
        for j in 0..3 {
            ctrl[j] = q[j] + self.kv[j] / self.kp[j] * qd[j];
        }
        self.store.f64s_mut(self.v.ctrl).copy_from_slice(&ctrl);
        self.store.f64s_mut(self.v.q_des).copy_from_slice(&q);
        self.store.f64s_mut(self.v.qd_des).copy_from_slice(&qd);
        self.store.f64s_mut(self.v.pose).copy_from_slice(&p);
        self.store.f64s_mut(self.v.pose_vel).copy_from_slice(&v);
        if phase == 0 && self.planner.time_map().is_some() {
            self.planner.clear();
        }
    }
}

impl Unit for HitPlannerUnit {
    forward_to_store!(store, desc);
    store_lifecycle!(store);

    fn do_step(&mut self, t: Time, step: mimic_cosim::Duration) -> UnitResult<StepOutcome> {
        self.store.check_stepping("do_step")?;
        self.on_estimate(t.as_secs_f64());
        self.publish((t + step).as_secs_f64());
        Ok(StepOutcome::Complete)
    }
}
