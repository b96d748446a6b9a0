//! The hit planner (thesis Sec. 2.10.1 + App. A), free of any co-simulation detail: from a
//! puck flight estimate to a deformed hitting motion.
//!
//! 1. [`HitPlanner::target`]: hit time and point on the circle (A.1), outgoing velocity
//!    through the two waypoints, plate angle and velocity (A.2) ([`crate::impact`]).
//! 2. The time map ([`TimeMap`]): the reach phase of the reference is stretched to end at the
//!    hit (at most `max_reach` long; a shorter time than `min_reach` is "no hit").
//! 3. The deformation `d(t)` of the time-mapped reference: the spline LTE limit through the
//!    start state, the hit state (position and velocity) and the rest state
//!    ([`Deformation`]), with free knots at the 50 ms segment boundaries, moved by the
//!    convex-hull avoidance until the motion stays inside the workspace ([`avoid`]).
//! 4. Feasibility: the arm's inverse kinematics along the motion (every `check_step`).
//!
//! [`HitPlanner::refine`] replans a running motion for a new estimate: the time map and hit
//! time stay, the hit state moves to the refined prediction at that time, and the deformation
//! is re-solved from the present state (position and velocity continuous). Everything works in
//! fixed-size storage; a failed plan or refinement leaves the previous plan in place.

use crate::arm::{Arm, IkFailure};
use crate::error::NoHit;
use crate::hull::{Avoidance, Workspace, avoid};
use crate::impact::{ImpactModel, Parabola, outgoing_velocity};
use crate::reference::Reference;
use crate::spline::{DIM, Deformation};
use crate::timemap::TimeMap;

/// How far inside the workspace (m) the plate site of an annulus hit must lie
/// ([`PlannerConfig::inner`]): room for the convex hulls of the pieces next to the hit.
pub const ANNULUS_MARGIN: f64 = 0.08;
/// Spacing (s) and number of the annulus hits tried by [`HitPlanner::plan`].
pub const ANNULUS_RETRY: f64 = 0.02;
pub const ANNULUS_TRIES: usize = 8;

/// Everything the planner needs besides the reference.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannerConfig {
    pub arm: Arm,
    pub impact: ImpactModel,
    /// In-plane gravity (m/s^2).
    pub g: f64,
    /// Centre and radius of the hit circle.
    pub base: [f64; 2],
    pub rc: f64,
    /// Allowed arc of hit points on the circle, degrees from +x.
    pub arc_deg: [f64; 2],
    /// Waypoints of the outgoing flight: above the net, then in the far field.
    pub waypoints: [[f64; 2]; 2],
    pub puck_radius: f64,
    /// Reach durations (s): shorter is "too late", longer delays the start.
    pub min_reach: f64,
    pub max_reach: f64,
    /// No refinement later than this before the hit (s).
    pub freeze: f64,
    /// Look-ahead for the circle crossing (s).
    pub horizon: f64,
    /// Inner radius of the hit annulus (m), our extension for throws not aimed at the circle:
    /// when the flight meets no acceptable crossing of the circle at least `min_reach` ahead,
    /// the hit is the earliest point of the flight at least `min_reach` ahead with
    /// `inner <= |p - base| <= rc` that passes the same arc and workspace test and whose hit
    /// state is feasible with the plate site [`ANNULUS_MARGIN`] inside the workspace. `None`: the
    /// thesis' circle only (App. A).
    pub inner: Option<f64>,
    pub max_plate_speed: f64,
    pub workspace: Workspace,
    /// Shift gain `eta` and rounds of the hull avoidance.
    pub eta: f64,
    pub max_iter: usize,
    /// Joint-limit margin (rad) and time step (s) of the feasibility check.
    pub joint_margin: f64,
    pub check_step: f64,
}

/// The planned hit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HitTarget {
    pub t_hit: f64,
    /// Puck centre at the hit and its incoming / desired outgoing velocity.
    pub puck: [f64; 2],
    pub v_in: [f64; 2],
    pub v_out: [f64; 2],
    /// Plate site pose `(x, y, psi)` and velocity at the hit.
    pub pose: [f64; DIM],
    pub vel: [f64; DIM],
    /// Position of the hit on the circle, degrees.
    pub angle_deg: f64,
}

/// What one (re)plan did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanReport {
    pub target: HitTarget,
    pub avoidance: Avoidance,
    /// Largest planned acceleration of the plate site in the table plane (m/s^2).
    pub max_acc: f64,
}

#[derive(Debug, Clone)]
pub struct HitPlanner {
    cfg: PlannerConfig,
    reference: Reference,
    def: Deformation,
    trial: Deformation,
    map: Option<TimeMap>,
    target: Option<HitTarget>,
}

fn wrap_near(angle: f64, near: f64) -> f64 {
    let two_pi = std::f64::consts::TAU;
    angle - two_pi * ((angle - near) / two_pi).round()
}

impl HitPlanner {
    pub fn new(cfg: PlannerConfig, reference: Reference) -> Self {
        HitPlanner { cfg, reference, def: Deformation::default(), trial: Deformation::default(), map: None, target: None }
    }

    pub fn config(&self) -> &PlannerConfig {
        &self.cfg
    }

    pub fn reference(&self) -> &Reference {
        &self.reference
    }

    pub fn time_map(&self) -> Option<&TimeMap> {
        self.map.as_ref()
    }

    pub fn target_state(&self) -> Option<&HitTarget> {
        self.target.as_ref()
    }

    pub fn deformation(&self) -> &Deformation {
        &self.def
    }

    /// The hull boxes of the planned motion's pieces ([`crate::hull::piece_box`]),
    /// written to `out`; returns how many (0 without a plan).
    pub fn hull_boxes(&self, out: &mut [[f64; 4]]) -> usize {
        let Some(map) = &self.map else { return 0 };
        let n = (self.def.len() - 1).min(out.len());
        for (k, o) in out.iter_mut().enumerate().take(n) {
            *o = crate::hull::piece_box(&self.def, k, map, &self.reference);
        }
        n
    }

    /// Whether a motion is planned and not finished at `t`.
    pub fn active(&self, t: f64) -> bool {
        self.map.is_some_and(|m| t < m.t_end())
    }

    /// Drops the plan (back to rest).
    pub fn clear(&mut self) {
        self.map = None;
        self.target = None;
    }

    /// Hit time, point and plate state for the flight `flight`, searched from `t_now`, or at
    /// `fixed_t_hit`.
    pub fn target(&self, flight: &Parabola, t_now: f64, fixed_t_hit: Option<f64>) -> Result<HitTarget, NoHit> {
        self.target_after(flight, t_now, fixed_t_hit, f64::NEG_INFINITY).map(|(t, _)| t)
    }

    /// [`Self::target`], with annulus hits searched from `not_before` on; the flag says the hit
    /// is an annulus hit ([`PlannerConfig::inner`]).
    fn target_after(&self, flight: &Parabola, t_now: f64, fixed_t_hit: Option<f64>, not_before: f64) -> Result<(HitTarget, bool), NoHit> {
        let c = &self.cfg;
        let (lo, hi) = (c.arc_deg[0].to_radians(), c.arc_deg[1].to_radians());
        let ws = c.workspace;
        let accept = |p: [f64; 2]| {
            let a = (p[1] - c.base[1]).atan2(p[0] - c.base[0]);
            a >= lo && a <= hi && ws.contains(p)
        };
        let mut annulus = false;
        let t_hit = match fixed_t_hit {
            Some(t) => t,
            None => {
                let crossing = flight.circle_crossing(c.base, c.rc, t_now, t_now + c.horizon, 0.002, accept);
                match (crossing, c.inner) {
                    (Some(t), Some(_)) if t - t_now >= c.min_reach => t,
                    (_, Some(inner)) => {
                        // the earliest annulus point whose hit state is feasible, its plate site
                        // `ANNULUS_MARGIN` inside the workspace (room for the hulls around the hit)
                        let from = (t_now + c.min_reach).max(not_before);
                        let mut t = from;
                        let mut found = None;
                        while t <= t_now + c.horizon {
                            match flight.first_inside(c.base, inner, c.rc, t, t_now + c.horizon, 0.002, accept) {
                                Some(ti) => {
                                    if let Ok(h) = self.target_at(flight, ti) {
                                        let m = ANNULUS_MARGIN;
                                        let (x, y) = (h.pose[0], h.pose[1]);
                                        if x >= ws.x[0] + m && x <= ws.x[1] - m && y >= ws.y[0] + m && y <= ws.y[1] - m {
                                            found = Some(ti);
                                            annulus = true;
                                            break;
                                        }
                                    }
                                    t = ti + 0.002;
                                }
                                None => break,
                            }
                        }
                        found.or(crossing).ok_or(NoHit::NoCrossing { horizon_s: c.horizon })?
                    }
                    (crossing, None) => crossing.ok_or(NoHit::NoCrossing { horizon_s: c.horizon })?,
                }
            }
        };
        self.target_at(flight, t_hit).map(|t| (t, annulus))
    }

    /// The hit state for the flight at `t_hit` (outgoing flight, plate state, workspace test).
    fn target_at(&self, flight: &Parabola, t_hit: f64) -> Result<HitTarget, NoHit> {
        let c = &self.cfg;
        let ws = c.workspace;
        let puck = flight.position(t_hit);
        let v_in = flight.velocity(t_hit);
        let (v_out, _, _) = outgoing_velocity(puck, c.waypoints[0], c.waypoints[1], c.g)?;
        let hit = c.impact.plate_state(v_in, v_out)?;
        let speed = hit.w[0].hypot(hit.w[1]);
        if speed > c.max_plate_speed {
            return Err(NoHit::PlateTooFast { speed, limit: c.max_plate_speed });
        }
        let psi = wrap_near(hit.psi, self.reference_hit_pose()[2]);
        let pose = [puck[0] - c.puck_radius * hit.normal[0], puck[1] - c.puck_radius * hit.normal[1], psi];
        if !ws.contains([pose[0], pose[1]]) {
            let d = (ws.x[0] - pose[0]).max(pose[0] - ws.x[1]).max(ws.y[0] - pose[1]).max(pose[1] - ws.y[1]);
            return Err(NoHit::Boundary { penetration: d, iterations: 0 });
        }
        let angle_deg = (puck[1] - c.base[1]).atan2(puck[0] - c.base[0]).to_degrees();
        Ok(HitTarget { t_hit, puck, v_in, v_out, pose, vel: [hit.w[0], hit.w[1], 0.0], angle_deg })
    }

    fn reference_hit_pose(&self) -> [f64; DIM] {
        let (mut p, mut v, mut a) = ([0.0; DIM], [0.0; DIM], [0.0; DIM]);
        self.reference.sample(self.reference.hit_time(), &mut p, &mut v, &mut a);
        p
    }

    /// A new motion for the flight `flight` starting at `t_now` from the pose `start` (at rest).
    /// With [`PlannerConfig::inner`], an annulus hit whose motion fails (hull crossing,
    /// kinematics) is retried at later annulus points, [`ANNULUS_RETRY`] s apart, at most
    /// [`ANNULUS_TRIES`] times; the first failure is the answer if none succeeds.
    pub fn plan(&mut self, flight: &Parabola, t_now: f64, start: [f64; DIM]) -> Result<PlanReport, NoHit> {
        let mut not_before = f64::NEG_INFINITY;
        let mut first_err = None;
        for _ in 0..ANNULUS_TRIES {
            let (target, annulus) = match self.target_after(flight, t_now, None, not_before) {
                Ok(t) => t,
                Err(e) => return Err(first_err.unwrap_or(e)),
            };
            match self.plan_target(target, t_now, start) {
                Ok(r) => return Ok(r),
                Err(e) if annulus => {
                    first_err.get_or_insert(e);
                    not_before = target.t_hit + ANNULUS_RETRY;
                }
                Err(e) => return Err(first_err.unwrap_or(e)),
            }
        }
        Err(first_err.expect("ANNULUS_TRIES > 0"))
    }

    fn plan_target(&mut self, target: HitTarget, t_now: f64, start: [f64; DIM]) -> Result<PlanReport, NoHit> {
        let available = target.t_hit - t_now;
        if available < self.cfg.min_reach {
            return Err(NoHit::TooLate { available_s: available, needed_s: self.cfg.min_reach });
        }
        let map = TimeMap {
            t_start: t_now.max(target.t_hit - self.cfg.max_reach),
            t_hit: target.t_hit,
            tau_hit: self.reference.hit_time(),
            tau_end: self.reference.duration(),
        };
        let r0 = self.reference.start();
        let d0 = [start[0] - r0[0], start[1] - r0[1], start[2] - r0[2]];
        let av = self.build(&map, &target, map.t_start, d0, [0.0; DIM])?;
        self.finish(map, target, av)
    }

    /// Replans the running motion for a refined flight estimate at `t_now` (same hit time).
    /// `Ok(None)`: nothing to refine (no motion, or within `freeze` of the hit).
    pub fn refine(&mut self, flight: &Parabola, t_now: f64) -> Result<Option<PlanReport>, NoHit> {
        let Some(map) = self.map else { return Ok(None) };
        if t_now >= map.t_hit - self.cfg.freeze {
            return Ok(None);
        }
        let target = self.target(flight, t_now, Some(map.t_hit))?;
        let t0 = t_now.max(map.t_start);
        let (mut d, mut dv, mut da) = ([0.0; DIM], [0.0; DIM], [0.0; DIM]);
        self.def.eval(t0, &mut d, &mut dv, &mut da);
        let av = self.build(&map, &target, t0, d, dv)?;
        self.finish(map, target, av).map(Some)
    }

    /// Builds `trial`: knots at `t0` (clamped `d0`, `v0`), the segment boundaries, the hit
    /// (clamped) and the end (clamped at rest), then the hull avoidance.
    fn build(&mut self, map: &TimeMap, target: &HitTarget, t0: f64, d0: [f64; DIM], v0: [f64; DIM]) -> Result<Avoidance, NoHit> {
        let (mut rp, mut rv, mut ra) = ([0.0; DIM], [0.0; DIM], [0.0; DIM]);
        self.reference.sample(map.tau_hit, &mut rp, &mut rv, &mut ra);
        let rate = map.reach_rate();
        let mut dh = [0.0; DIM];
        // the plate velocity at the hit is `tau' ref' + d'`: tau' is the reach rate before the
        // hit and 1 after it, so d' differs on the two sides
        let (mut vl, mut vr) = ([0.0; DIM], [0.0; DIM]);
        for d in 0..DIM {
            dh[d] = target.pose[d] - rp[d];
            vl[d] = target.vel[d] - rv[d] * rate;
            vr[d] = target.vel[d] - rv[d];
        }
        let vh = (vl, vr);
        let t_end = map.t_end();
        // the minimum-acceleration deformation through the clamped states only...
        let tr = &mut self.trial;
        tr.clear();
        tr.push(t0, d0, Some(v0));
        tr.push_split(map.t_hit, dh, Some(vh));
        tr.push(t_end, [0.0; DIM], Some([0.0; DIM]));
        tr.solve();
        // ...re-expressed with free knots (pins) at the segment boundaries after t0
        let base = tr.clone();
        let (mut p, mut v, mut a) = ([0.0; DIM], [0.0; DIM], [0.0; DIM]);
        tr.clear();
        tr.push(t0, d0, Some(v0));
        for seg in self.reference.segments() {
            let tb = map.time_of(seg.tau0);
            if seg.tau0 > 0.0 && tb > t0 + 1e-6 && (tb - map.t_hit).abs() > 1e-6 {
                if tb > map.t_hit && tr.knot_time(tr.len() - 1) < map.t_hit {
                    tr.push_split(map.t_hit, dh, Some(vh));
                }
                base.eval(tb, &mut p, &mut v, &mut a);
                tr.push(tb, p, None);
            }
        }
        if tr.knot_time(tr.len() - 1) < map.t_hit {
            tr.push_split(map.t_hit, dh, Some(vh));
        }
        tr.push(t_end, [0.0; DIM], Some([0.0; DIM]));
        tr.solve();
        let av = avoid(&mut self.trial, map, &self.reference, &self.cfg.workspace, self.cfg.eta, self.cfg.max_iter);
        if av.penetration > 0.0 {
            return Err(NoHit::Boundary { penetration: av.penetration, iterations: av.iterations });
        }
        Ok(av)
    }

    /// Checks `trial` along the motion and commits it.
    fn finish(&mut self, map: TimeMap, target: HitTarget, avoidance: Avoidance) -> Result<PlanReport, NoHit> {
        let mut max_acc = 0.0f64;
        let (t0, t1) = (self.trial.knot_time(0), map.t_end());
        let steps = ((t1 - t0) / self.cfg.check_step).ceil() as usize;
        let (mut p, mut v, mut a) = ([0.0; DIM], [0.0; DIM], [0.0; DIM]);
        for s in 0..=steps {
            let t = (t0 + s as f64 * self.cfg.check_step).min(t1);
            sample_with(&self.reference, &self.trial, &map, t, &mut p, &mut v, &mut a);
            max_acc = max_acc.max(a[0].hypot(a[1]));
            if let Err(e) = self.cfg.arm.inverse(&p, self.cfg.joint_margin) {
                let joint = match e {
                    IkFailure::OutOfReach => 1,
                    IkFailure::JointLimit { joint } => joint,
                };
                return Err(NoHit::Kinematics { t, joint });
            }
        }
        std::mem::swap(&mut self.def, &mut self.trial);
        self.map = Some(map);
        self.target = Some(target);
        Ok(PlanReport { target, avoidance, max_acc })
    }

    /// The planned plate-site pose, velocity and acceleration at `t` (the rest pose of the
    /// reference when no motion is planned).
    pub fn sample(&self, t: f64, p: &mut [f64; DIM], v: &mut [f64; DIM], a: &mut [f64; DIM]) {
        match &self.map {
            Some(map) => sample_with(&self.reference, &self.def, map, t, p, v, a),
            None => {
                self.reference.sample(0.0, p, v, a);
                *v = [0.0; DIM];
                *a = [0.0; DIM];
            }
        }
    }
}

/// `ref(tau(t)) + d(t)` and its time derivatives (the reach phase scales the reference
/// velocity by `tau'` and its acceleration by `tau'^2`).
fn sample_with(
    reference: &Reference,
    def: &Deformation,
    map: &TimeMap,
    t: f64,
    p: &mut [f64; DIM],
    v: &mut [f64; DIM],
    a: &mut [f64; DIM],
) {
    let (tau, rate) = map.tau(t);
    let (mut rp, mut rv, mut ra) = ([0.0; DIM], [0.0; DIM], [0.0; DIM]);
    reference.sample(tau, &mut rp, &mut rv, &mut ra);
    let (mut dp, mut dv, mut da) = ([0.0; DIM], [0.0; DIM], [0.0; DIM]);
    if t >= def.knot_time(0) {
        def.eval(t, &mut dp, &mut dv, &mut da);
    } else {
        dp = def.knot_value(0);
    }
    for d in 0..DIM {
        p[d] = rp[d] + dp[d];
        v[d] = rv[d] * rate + dv[d];
        a[d] = ra[d] * rate * rate + da[d];
    }
}
