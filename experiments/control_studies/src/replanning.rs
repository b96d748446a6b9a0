//! Fig. 3.1: prioritized IK with continuous LTE replanning on the planar 3-DOF arm.
//!
//! The end effector follows a straight line in `(x, y)` at constant orientation `phi` (a
//! minimum-jerk timing law, at rest at both ends). An obstacle (a disc) lies in the path of
//! the wrist (the origin of link 3, fixed by the end-effector pose). Priority 1, active only within `margin` of the disc:
//! push the wrist out along the disc normal, `n^T J_wrist dq = k (r + margin - d)`. Priority 2:
//! the end-effector pose `(x, y, phi)` towards the plan, solved in the null space of level 1
//! (the compensated scheme of Sec. 3.4.1). With the obstacle active the arm has one DOF too
//! few, so the end effector leaves the line; at every step LTE replans the rest of the
//! trajectory from the measured end-effector pose whenever it is off the plan (pins at the
//! current and the previous sample, the goal at rest at the end; the Laplacian coordinates of
//! the line elsewhere, i.e. a minimum-acceleration path), and once the wrist is clear the plan
//! is tracked exactly.

use mimic_control::linalg::{Projector, Wdls};
use mimic_control::lqr_lte::LteReplanner;
use mimic_control::task_map::{PlanarPose, TaskMap};
use mimic_control::{ControlError, Result};
use mimic_kin::{BodyId, Model};
use nalgebra::{DMatrix, Matrix3xX, Vector3};

/// The study's set-up (lengths in m, angles in rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Config {
    pub dt: f64,
    /// Duration of the line motion; `tail` steps at the goal follow.
    pub duration: f64,
    pub tail: usize,
    pub start: [f64; 2],
    pub goal: [f64; 2],
    pub phi: f64,
    /// Disc centre and radius; `None`: no obstacle.
    pub obstacle: Option<([f64; 2], f64)>,
    /// Activation distance of the avoidance task beyond the radius, and its gain (1/step).
    pub margin: f64,
    pub avoid_gain: f64,
    /// Replan when the measured pose is off the plan by more than `replan_tol` (`false`:
    /// keep the original line as the plan).
    pub replan: bool,
    pub replan_tol: f64,
}

impl Default for Config {
    fn default() -> Self {
        Config {
            dt: 0.01,
            duration: 3.0,
            tail: 50,
            start: [0.55, 0.30],
            goal: [0.55, -0.30],
            phi: 0.0,
            obstacle: Some(([0.47, 0.0], 0.05)),
            margin: 0.03,
            avoid_gain: 0.2,
            replan: true,
            replan_tol: 1e-6,
        }
    }
}

/// Per-step record (row `k`: after step `k`).
#[derive(Debug, Clone, Default)]
pub struct Trace {
    pub q: Vec<[f64; 3]>,
    /// End-effector pose and the plan's sample it was steered to.
    pub ee: Vec<[f64; 3]>,
    pub plan: Vec<[f64; 3]>,
    /// The original line sample.
    pub line: Vec<[f64; 3]>,
    pub wrist: Vec<[f64; 2]>,
    /// Elbow distance to the disc surface (`+inf` without obstacle) and whether level 1 was on.
    pub clearance: Vec<f64>,
    pub avoiding: Vec<bool>,
    /// Plan snapshots `(step, samples)` every `snapshot_every` steps.
    pub plans: Vec<(usize, Vec<[f64; 3]>)>,
}

/// The line samples `(x, y, phi)` with a minimum-jerk timing law.
pub fn line(cfg: &Config) -> Vec<f64> {
    let n = (cfg.duration / cfg.dt).round() as usize + 1;
    let mut out = Vec::with_capacity(3 * n);
    for i in 0..n {
        let s = i as f64 / (n - 1) as f64;
        let s = s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
        out.push(cfg.start[0] + s * (cfg.goal[0] - cfg.start[0]));
        out.push(cfg.start[1] + s * (cfg.goal[1] - cfg.start[1]));
        out.push(cfg.phi);
    }
    out
}

/// Damped Newton IK for the pose `target` from `q` (the start configuration).
pub fn solve_pose(task: &mut PlanarPose, q: &mut [f64; 3], target: &[f64; 3]) -> Result<()> {
    let (mut p, mut j) = ([0.0; 3], DMatrix::zeros(3, 3));
    let mut w = Wdls::new(3, 3);
    let mut dq = [0.0; 3];
    for _ in 0..100 {
        task.eval(q, &mut p, &mut j)?;
        let e = [target[0] - p[0], target[1] - p[1], target[2] - p[2]];
        if e.iter().map(|x| x * x).sum::<f64>().sqrt() < 1e-12 {
            return Ok(());
        }
        if !w.solve(&j, &[1.0; 3], &[1e-6; 3], &e, &mut dq) {
            return Err(ControlError::NotPositiveDefinite("start pose IK"));
        }
        for i in 0..3 {
            q[i] += dq[i];
        }
    }
    Err(ControlError::NoConvergence { what: "start pose IK", iterations: 100 })
}

/// Runs the study on the planar3 model.
pub fn run(cfg: &Config, model: Model, snapshot_every: usize) -> Result<Trace> {
    let wrist_body: BodyId = model.body_id("p3_link3")?;
    let mut ws = model.workspace();
    let (mut jp, mut jr): (Matrix3xX<f64>, Matrix3xX<f64>) = (model.jacobian_buffer(), model.jacobian_buffer());
    let mut task = PlanarPose::new(model.clone(), "p3_ee")?;
    let reference = line(cfg);
    let n = reference.len() / 3;
    let mut lte = LteReplanner::new(&reference, 3)?;
    lte.pin(n - 2, &reference[3 * (n - 2)..3 * (n - 1)])?;
    lte.pin(n - 1, &reference[3 * (n - 1)..])?;
    let mut plan = reference.clone();

    let mut q = [0.3, 1.2, -1.5];
    solve_pose(&mut task, &mut q, &[reference[0], reference[1], reference[2]])?;
    let (mut p, mut j2) = ([0.0; 3], DMatrix::zeros(3, 3));
    let mut j1 = DMatrix::zeros(1, 3);
    let mut b2 = DMatrix::zeros(3, 3);
    let mut nmat = DMatrix::<f64>::identity(3, 3);
    let (mut w1, mut w2) = (Wdls::new(1, 3), Wdls::new(3, 3));
    let mut proj = Projector::new(1, 3);
    let (mut y, mut dq) = ([0.0; 3], [0.0; 3]);
    let mut prev_ee: Option<[f64; 3]> = None;
    let mut tr = Trace::default();
    for k in 0..n - 1 + cfg.tail {
        task.eval(&q, &mut p, &mut j2)?;
        let measured = p;
        // replan from the measured pose (pins at k - 1 and k) when it is off the plan
        let off = (0..3).map(|i| (p[i] - plan[3 * k.min(n - 1) + i]).powi(2)).sum::<f64>().sqrt();
        if cfg.replan && k + 2 < n && off > cfg.replan_tol {
            if let Some(pe) = prev_ee
                && k >= 1
            {
                lte.pin(k - 1, &pe)?;
            }
            lte.pin(k, &p)?;
            plan.copy_from_slice(lte.solve()?);
        }
        let next = (k + 1).min(n - 1);
        let target = [plan[3 * next], plan[3 * next + 1], plan[3 * next + 2]];
        // level 1: wrist avoidance
        model.forward(&q, &mut ws)?;
        let wrist: Vector3<f64> = *ws.body_position(wrist_body);
        let mut clearance = f64::INFINITY;
        let mut active = false;
        let mut xdot1 = 0.0;
        if let Some((c, r)) = cfg.obstacle {
            let d = Vector3::new(wrist.x - c[0], wrist.y - c[1], 0.0);
            let dist = d.norm();
            clearance = dist - r;
            if clearance < cfg.margin && dist > 1e-12 {
                active = true;
                let nrm = d / dist;
                model.point_jacobian(&ws, wrist_body, &wrist, &mut jp, &mut jr)?;
                for c in 0..3 {
                    j1[(0, c)] = nrm.x * jp[(0, c)] + nrm.y * jp[(1, c)];
                }
                xdot1 = cfg.avoid_gain * (cfg.margin - clearance);
            }
        }
        // position-level: re-linearize up to 4 times towards the same target; level 1 asks
        // for its push once and then holds the wrist's normal position
        let mut qi = q;
        for it in 0..4 {
            if it > 0 {
                task.eval(&qi, &mut p, &mut j2)?;
                if active {
                    model.forward(&qi, &mut ws)?;
                    let e = *ws.body_position(wrist_body);
                    model.point_jacobian(&ws, wrist_body, &e, &mut jp, &mut jr)?;
                    let (c, _) = cfg.obstacle.unwrap_or(([0.0; 2], 0.0));
                    let d = Vector3::new(e.x - c[0], e.y - c[1], 0.0);
                    let nrm = d / d.norm().max(1e-12);
                    for c in 0..3 {
                        j1[(0, c)] = nrm.x * jp[(0, c)] + nrm.y * jp[(1, c)];
                    }
                }
            }
            let xdot2 = [target[0] - p[0], target[1] - p[1], target[2] - p[2]];
            if xdot2.iter().map(|x| x * x).sum::<f64>().sqrt() < 1e-13 && it > 0 {
                break;
            }
            nmat.fill_with_identity();
            dq.fill(0.0);
            if active {
                let x1 = if it == 0 { xdot1 } else { 0.0 };
                if !w1.solve(&j1, &[1.0], &[1e-6; 3], &[x1], &mut dq) {
                    return Err(ControlError::NotPositiveDefinite("avoidance level"));
                }
                if !proj.update(&j1, &mut nmat) {
                    return Err(ControlError::NonFinite("avoidance Jacobian"));
                }
            }
            j2.mul_to(&nmat, &mut b2);
            let mut rhs = [0.0; 3];
            for r in 0..3 {
                rhs[r] = xdot2[r] - (0..3).map(|c| j2[(r, c)] * dq[c]).sum::<f64>();
            }
            if !w2.solve(&b2, &[1.0; 3], &[1e-8; 3], &rhs, &mut y) {
                return Err(ControlError::NotPositiveDefinite("end-effector level"));
            }
            for r in 0..3 {
                dq[r] += (0..3).map(|c| nmat[(r, c)] * y[c]).sum::<f64>();
            }
            for i in 0..3 {
                qi[i] += dq[i];
            }
        }
        if snapshot_every > 0 && k % snapshot_every == 0 {
            tr.plans.push((k, plan.chunks(3).map(|s| [s[0], s[1], s[2]]).collect()));
        }
        q = qi;
        task.eval(&q, &mut p, &mut j2)?;
        tr.q.push(q);
        tr.ee.push(p);
        tr.plan.push(target);
        tr.line.push([reference[3 * next], reference[3 * next + 1], reference[3 * next + 2]]);
        tr.wrist.push([wrist.x, wrist.y]);
        tr.clearance.push(clearance);
        tr.avoiding.push(active);
        prev_ee = Some(measured);
    }
    Ok(tr)
}

/// Distance of `(x, y)` from the line through `start`, `goal`.
pub fn distance_to_line(cfg: &Config, x: f64, y: f64) -> f64 {
    let (dx, dy) = (cfg.goal[0] - cfg.start[0], cfg.goal[1] - cfg.start[1]);
    let len = (dx * dx + dy * dy).sqrt();
    ((x - cfg.start[0]) * dy - (y - cfg.start[1]) * dx).abs() / len
}
