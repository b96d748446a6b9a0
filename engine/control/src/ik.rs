//! Prioritized differential inverse kinematics (thesis Sec. 3.4.1).
//!
//! Each priority level stacks its tasks into `J_i` and a desired task velocity
//! `xdot_i = gain * error`. Levels are solved by the cascaded, compensated null-space scheme
//! (the second variant of Sec. 3.4.1, cascaded to any number of levels):
//!
//! ```text
//! dq = dq_fixed;  N = diag(free joints)
//! for level i:  dq += N (J_i N)^# (xdot_i - J_i dq);   N -= (J_i N)^+ (J_i N)
//! ```
//!
//! where `^#` is the WDLS inverse (3.4) with `Wq = pi_d diag(joint_weights) + w1 (1 - w/w0) I`
//! ((3.6), `w` the manipulability (3.5) of `J_i`), and `^+` the exact pseudoinverse, so that
//! `J_j N = 0` for every higher level `j`: a lower level cannot change a higher level's
//! velocity. Joint limits are an underlying clamping loop: a joint whose step would leave its
//! range is fixed at the bound and removed from `N` for a re-solve (at most `nv` passes).

use crate::collision::CollisionAvoidance;
use crate::error::{ControlError, Result, dim};
use crate::linalg::{Projector, Wdls, adaptive_damping, manipulability};
use mimic_kin::{BodyId, JointKind, Model, SiteId, Workspace};
use nalgebra::{DMatrix, Matrix3, Matrix3xX, Quaternion, Rotation3, UnitQuaternion, Vector3};

/// What a task controls.
#[derive(Debug, Clone, PartialEq)]
pub enum TaskKind {
    /// World position of a site; error `target - p`.
    Position { site: SiteId, target: Vector3<f64> },
    /// World orientation of a site (rotation site to world); error `log(R_target R^T)`
    /// (world-frame rotation vector), Jacobian the rotational site Jacobian.
    Orientation { site: SiteId, target: Matrix3<f64> },
    /// Whole-model centre of mass; error `target - c`.
    Com { target: Vector3<f64> },
}

/// One task: what, which world axes (rows), gain `K` (`xdot = K e`) and task weight (`Wx`).
#[derive(Debug, Clone, PartialEq)]
pub struct Task {
    pub kind: TaskKind,
    pub axes: [bool; 3],
    pub gain: f64,
    pub weight: f64,
}

impl Task {
    fn new(kind: TaskKind) -> Task {
        Task {
            kind,
            axes: [true; 3],
            gain: 1.0,
            weight: 1.0,
        }
    }
    /// Site position task, all three axes, gain 1, weight 1.
    pub fn position(site: SiteId, target: Vector3<f64>) -> Task {
        Task::new(TaskKind::Position { site, target })
    }
    /// Site orientation task.
    pub fn orientation(site: SiteId, target: Matrix3<f64>) -> Task {
        Task::new(TaskKind::Orientation { site, target })
    }
    /// Centre-of-mass task.
    pub fn com(target: Vector3<f64>) -> Task {
        Task::new(TaskKind::Com { target })
    }
    /// Only these world axes (e.g. `[true, true, false]` for x/y of a planar arm).
    pub fn axes(mut self, axes: [bool; 3]) -> Task {
        self.axes = axes;
        self
    }
    /// Gain `K` in `xdot = K e`.
    pub fn gain(mut self, gain: f64) -> Task {
        self.gain = gain;
        self
    }
    /// Task-space weight (diagonal of `Wx`).
    pub fn weight(mut self, weight: f64) -> Task {
        self.weight = weight;
        self
    }
    fn rows(&self) -> usize {
        self.axes.iter().filter(|a| **a).count()
    }
}

/// The two prioritization variants of Sec. 3.4.1, cascaded over levels.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Prioritization {
    /// `dq += N J_i^# xdot_i`: the first variant, `J1^+ x1 + (I - J1^+ J1) J2^+ x2`.
    Projected,
    /// `dq += N (J_i N)^# (xdot_i - J_i dq)`: the second variant (Nakamura), the lower task
    /// compensates what the higher ones already do and uses only the remaining directions.
    #[default]
    Compensated,
}

/// Solver parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct IkParams {
    /// Constant damping `pi_d` of DLS (3.3), times `joint_weights`.
    pub damping: f64,
    /// Per-dof joint weights (length nv; empty means all 1): a larger weight moves that joint less.
    pub joint_weights: Vec<f64>,
    /// Manipulability threshold `w0` of (3.6); 0 disables the adaptive term.
    pub w0: f64,
    /// Adaptive damping gain `w1` of (3.6).
    pub w1: f64,
    /// Respect the joint ranges of limited hinge/slide joints.
    pub joint_limits: bool,
    /// Which prioritization variant.
    pub prioritization: Prioritization,
    /// Largest joint step `max |dq_i|` (rad or m); a larger step is scaled down as a whole
    /// (direction and priorities kept). Infinite by default.
    pub max_step: f64,
}

impl Default for IkParams {
    fn default() -> Self {
        IkParams {
            damping: 1e-6,
            joint_weights: Vec::new(),
            w0: 0.0,
            w1: 0.0,
            joint_limits: true,
            prioritization: Prioritization::Compensated,
            max_step: f64::INFINITY,
        }
    }
}

/// Per-level numbers of one step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LevelReport {
    /// Norm of the task error `e` (before the gain).
    pub error: f64,
    /// Manipulability (3.5) of the level's Jacobian.
    pub manipulability: f64,
    /// Velocity residual `|xdot - J dq|` after the solve.
    pub residual: f64,
}

#[derive(Debug, Clone)]
struct Level {
    tasks: Vec<Task>,
    /// A collision-avoidance level (its rows come from the pairs, `tasks` is empty).
    collision: Option<CollisionAvoidance>,
    j: DMatrix<f64>,
    xdot: Vec<f64>,
    wx: Vec<f64>,
    b: DMatrix<f64>,
    rhs: Vec<f64>,
    wdls: Wdls,
    proj: Projector,
    jjt: DMatrix<f64>,
    report: LevelReport,
}

/// Prioritized IK: levels of tasks, highest priority first; all buffers sized in [`Ik::new`].
#[derive(Debug, Clone)]
pub struct Ik {
    levels: Vec<Level>,
    params: IkParams,
    nv: usize,
    ws: Workspace,
    jp: Matrix3xX<f64>,
    jr: Matrix3xX<f64>,
    jp2: Matrix3xX<f64>,
    row: Vec<f64>,
    n_mat: DMatrix<f64>,
    y: Vec<f64>,
    wq: Vec<f64>,
    fixed: Vec<bool>,
    /// (dof, qpos address, lower, upper) of limited 1-dof joints.
    limits: Vec<(usize, usize, f64, f64)>,
    /// The site whose Jacobians `jp`, `jr` hold (a position and an orientation task of the
    /// same site share one evaluation); reset at every step.
    cached_site: Option<SiteId>,
}

impl Ik {
    /// Sizes every buffer for `levels` (highest priority first) on `model`.
    pub fn new(model: &Model, levels: Vec<Vec<Task>>, params: IkParams) -> Result<Ik> {
        let nv = model.nv;
        if !params.joint_weights.is_empty() && params.joint_weights.len() != nv {
            return Err(dim("joint_weights", nv, params.joint_weights.len()));
        }
        if !(params.damping >= 0.0 && params.w0 >= 0.0 && params.w1 >= 0.0 && params.max_step > 0.0)
            || params
                .joint_weights
                .iter()
                .any(|w| !(*w > 0.0 && w.is_finite()))
        {
            return Err(ControlError::Parameter(
                "damping, w0, w1 must be >= 0 and joint weights > 0".into(),
            ));
        }
        let mut out = Vec::with_capacity(levels.len());
        for tasks in levels {
            let m: usize = tasks.iter().map(Task::rows).sum();
            if m == 0 {
                return Err(ControlError::Parameter(
                    "a priority level has no task rows".into(),
                ));
            }
            for t in &tasks {
                if !(t.gain.is_finite() && t.weight > 0.0 && t.weight.is_finite()) {
                    return Err(ControlError::Parameter(
                        "task gain finite, weight > 0".into(),
                    ));
                }
                if let TaskKind::Position { site, .. } | TaskKind::Orientation { site, .. } = t.kind
                    && site.0 >= model.sites.len()
                {
                    return Err(dim("site id", format!("< {}", model.sites.len()), site.0));
                }
            }
            out.push(Level {
                tasks,
                collision: None,
                j: DMatrix::zeros(m, nv),
                xdot: vec![0.0; m],
                wx: vec![1.0; m],
                b: DMatrix::zeros(m, nv),
                rhs: vec![0.0; m],
                wdls: Wdls::new(m, nv),
                proj: Projector::new(m, nv),
                jjt: DMatrix::zeros(m, m),
                report: LevelReport::default(),
            });
        }
        let limits = model
            .joint_limits()
            .map(|(j, lo, hi)| {
                let jt = &model.joints[j.0];
                (jt.dof_adr, jt.qpos_adr, lo, hi)
            })
            .collect();
        Ok(Ik {
            levels: out,
            params,
            nv,
            ws: model.workspace(),
            jp: model.jacobian_buffer(),
            jr: model.jacobian_buffer(),
            jp2: model.jacobian_buffer(),
            row: vec![0.0; nv],
            n_mat: DMatrix::zeros(nv, nv),
            y: vec![0.0; nv],
            wq: vec![0.0; nv],
            fixed: vec![false; nv],
            limits,
            cached_site: None,
        })
    }

    /// As [`Ik::new`], plus a collision-avoidance level ([`CollisionAvoidance`], one row per
    /// pair) inserted at priority `at` (0 = highest; `levels.len()` = lowest).
    pub fn with_collision(
        model: &Model,
        levels: Vec<Vec<Task>>,
        params: IkParams,
        at: usize,
        collision: CollisionAvoidance,
    ) -> Result<Ik> {
        collision.validate(model)?;
        if at > levels.len() {
            return Err(dim(
                "collision level index",
                format!("<= {}", levels.len()),
                at,
            ));
        }
        let mut ik = Ik::new(model, levels, params)?;
        let (m, nv) = (collision.pairs.len(), model.nv);
        ik.levels.insert(
            at,
            Level {
                tasks: Vec::new(),
                collision: Some(collision),
                j: DMatrix::zeros(m, nv),
                xdot: vec![0.0; m],
                wx: vec![1.0; m],
                b: DMatrix::zeros(m, nv),
                rhs: vec![0.0; m],
                wdls: Wdls::new(m, nv),
                proj: Projector::new(m, nv),
                jjt: DMatrix::zeros(m, m),
                report: LevelReport::default(),
            },
        );
        Ok(ik)
    }

    /// Task `i` of level `level`, e.g. to move its target.
    pub fn task_mut(&mut self, level: usize, i: usize) -> &mut Task {
        &mut self.levels[level].tasks[i]
    }

    /// Number of levels.
    pub fn levels(&self) -> usize {
        self.levels.len()
    }

    /// The reports of the last step, per level.
    pub fn report(&self, level: usize) -> LevelReport {
        self.levels[level].report
    }

    /// The level's stacked task Jacobian and desired velocity of the last step.
    pub fn level_system(&self, level: usize) -> (&DMatrix<f64>, &[f64]) {
        (&self.levels[level].j, &self.levels[level].xdot)
    }

    /// The kinematics workspace of the last step.
    pub fn workspace(&self) -> &Workspace {
        &self.ws
    }

    /// One IK step at `q` (nq): writes the joint step `dq` (nv). No allocation.
    pub fn step(&mut self, model: &Model, q: &[f64], dq: &mut [f64]) -> Result<()> {
        if dq.len() != self.nv {
            return Err(dim("dq", self.nv, dq.len()));
        }
        if q.iter().any(|x| !x.is_finite()) {
            return Err(ControlError::NonFinite("q"));
        }
        model.forward(q, &mut self.ws)?;
        self.cached_site = None;
        for l in 0..self.levels.len() {
            self.fill_level(model, l)?;
        }
        // the manipulability (3.5) of each level's Jacobian does not change between the
        // joint-limit passes: once per step
        for lv in &mut self.levels {
            lv.report.manipulability = manipulability(&lv.j, &mut lv.jjt);
        }
        dq.fill(0.0);
        self.fixed.fill(false);
        for _pass in 0..=self.nv {
            self.cascade(dq)?;
            let big = dq.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            if big > self.params.max_step {
                let k = self.params.max_step / big;
                dq.iter_mut().for_each(|x| *x *= k);
            }
            if !self.params.joint_limits || !self.clamp(q, dq) {
                break;
            }
        }
        for lv in &mut self.levels {
            let mut r2 = 0.0;
            for r in 0..lv.xdot.len() {
                let v: f64 = (0..self.nv).map(|c| lv.j[(r, c)] * dq[c]).sum();
                r2 += (lv.xdot[r] - v).powi(2);
            }
            lv.report.residual = r2.sqrt();
        }
        Ok(())
    }

    /// Marks joints whose step leaves their range as fixed at the bound; `true` if any changed.
    fn clamp(&mut self, q: &[f64], dq: &mut [f64]) -> bool {
        let mut changed = false;
        for &(d, a, lo, hi) in &self.limits {
            if self.fixed[d] {
                continue;
            }
            let next = q[a] + dq[d];
            if next > hi || next < lo {
                // fixed at the bound it would cross (a joint already outside moves back to it)
                self.fixed[d] = true;
                dq[d] = if next > hi { hi } else { lo } - q[a];
                changed = true;
            }
        }
        changed
    }

    /// The cascade over levels with the current fixed set; `dq` holds the fixed joints' steps.
    fn cascade(&mut self, dq: &mut [f64]) -> Result<()> {
        let nv = self.nv;
        self.n_mat.fill(0.0);
        for i in 0..nv {
            if self.fixed[i] {
                continue;
            }
            self.n_mat[(i, i)] = 1.0;
            dq[i] = 0.0;
        }
        let last = self.levels.len() - 1;
        for (li, lv) in self.levels.iter_mut().enumerate() {
            // a collision level with every pair outside its activation distance is all zero
            // rows: it neither moves dq nor restricts N
            if lv.collision.is_some() && lv.j.iter().all(|x| *x == 0.0) {
                continue;
            }
            let w = lv.report.manipulability;
            let extra = if self.params.w0 > 0.0 {
                adaptive_damping(w, self.params.w0, self.params.w1)
            } else {
                0.0
            };
            for i in 0..nv {
                let jw = self.params.joint_weights.get(i).copied().unwrap_or(1.0);
                self.wq[i] = self.params.damping * jw + extra;
            }
            if li == 0 {
                // N = diag(free joints): J N is J with the fixed columns zeroed
                lv.b.copy_from(&lv.j);
                for c in 0..nv {
                    if self.fixed[c] {
                        lv.b.column_mut(c).fill(0.0);
                    }
                }
            } else {
                crate::linalg::gemm_into(&lv.j, &self.n_mat, &mut lv.b);
            }
            let compensated = self.params.prioritization == Prioritization::Compensated;
            for r in 0..lv.xdot.len() {
                let v: f64 = if compensated {
                    (0..nv).map(|c| lv.j[(r, c)] * dq[c]).sum()
                } else {
                    0.0
                };
                lv.rhs[r] = lv.xdot[r] - v;
            }
            let jac = if compensated { &lv.b } else { &lv.j };
            if !lv.wdls.solve(jac, &lv.wx, &self.wq, &lv.rhs, &mut self.y) {
                return Err(ControlError::NotPositiveDefinite("J^T Wx J + Wq"));
            }
            // dq += N y (column-major, zero entries of y skipped)
            let nm = self.n_mat.as_slice();
            for c in 0..nv {
                let yc = self.y[c];
                if yc == 0.0 {
                    continue;
                }
                for r in 0..nv {
                    dq[r] += nm[r + c * nv] * yc;
                }
            }
            // the last level's projector is never used
            if li < last && !lv.proj.update(&lv.b, &mut self.n_mat) {
                return Err(ControlError::NonFinite("task Jacobian"));
            }
        }
        Ok(())
    }

    fn fill_level(&mut self, model: &Model, l: usize) -> Result<()> {
        let lv = &mut self.levels[l];
        if let Some(ca) = &lv.collision {
            // rows from the pairs; `jp` is overwritten, the site cache is void
            self.cached_site = None;
            let mut pen: f64 = 0.0;
            for i in 0..ca.pairs.len() {
                let (d, v) = ca.row(
                    model,
                    &self.ws,
                    i,
                    &mut self.jp,
                    &mut self.jp2,
                    &mut self.jr,
                    &mut self.row,
                )?;
                for c in 0..self.nv {
                    lv.j[(i, c)] = self.row[c];
                }
                lv.xdot[i] = v;
                pen = pen.max(-d);
            }
            // an inequality: its "error" is the deepest penetration (0 when clear)
            lv.report.error = pen.max(0.0);
            return Ok(());
        }
        let cached = &mut self.cached_site;
        let mut row = 0;
        let mut e2 = 0.0;
        for t in &lv.tasks {
            let (jac, err): (&Matrix3xX<f64>, Vector3<f64>) = match &t.kind {
                TaskKind::Position { site, target } => {
                    if *cached != Some(*site) {
                        model.site_jacobian(&self.ws, *site, &mut self.jp, &mut self.jr)?;
                        *cached = Some(*site);
                    }
                    (&self.jp, target - self.ws.site_position(*site))
                }
                TaskKind::Orientation { site, target } => {
                    if *cached != Some(*site) {
                        model.site_jacobian(&self.ws, *site, &mut self.jp, &mut self.jr)?;
                        *cached = Some(*site);
                    }
                    let r = self.ws.site_rotation(*site);
                    (&self.jr, orientation_error(target, &r))
                }
                TaskKind::Com { target } => {
                    // the COM Jacobian overwrites `jp`: the site cache is void
                    *cached = None;
                    model.com_jacobian(&self.ws, BodyId(0), &mut self.jp)?;
                    (&self.jp, target - self.ws.subtree_com(BodyId(0)))
                }
            };
            if err.iter().any(|x| !x.is_finite()) {
                return Err(ControlError::NonFinite("task target"));
            }
            for a in 0..3 {
                if !t.axes[a] {
                    continue;
                }
                for c in 0..self.nv {
                    lv.j[(row, c)] = jac[(a, c)];
                }
                lv.xdot[row] = t.gain * err[a];
                lv.wx[row] = t.weight;
                e2 += err[a] * err[a];
                row += 1;
            }
        }
        lv.report.error = e2.sqrt();
        Ok(())
    }

    /// Iterates [`Ik::step`] and `q <- integrate(q, dq)` until every level's error is below
    /// `tol` or `max_iter` steps; returns the steps taken. An unreachable target is not an
    /// error: the iteration saturates at the best reachable configuration and returns `max_iter`.
    pub fn solve(
        &mut self,
        model: &Model,
        q: &mut [f64],
        dq: &mut [f64],
        max_iter: usize,
        tol: f64,
    ) -> Result<usize> {
        for it in 0..max_iter {
            self.step(model, q, dq)?;
            if self.levels.iter().all(|l| l.report.error < tol) {
                return Ok(it);
            }
            integrate(model, q, dq, 1.0)?;
        }
        Ok(max_iter)
    }
}

/// `q <- q (+) scale * dq` on the configuration manifold: hinge and slide joints add; ball
/// joints and the rotation of free joints right-multiply `exp(omega)` (angular velocity in the
/// body frame, as MuJoCo's `mj_integratePos`); a free joint's position adds the world-frame
/// linear velocity. Quaternions (w, x, y, z) are renormalized.
pub fn integrate(model: &Model, q: &mut [f64], dq: &[f64], scale: f64) -> Result<()> {
    if q.len() != model.nq {
        return Err(dim("q", model.nq, q.len()));
    }
    if dq.len() != model.nv {
        return Err(dim("dq", model.nv, dq.len()));
    }
    for jt in &model.joints {
        let (a, d) = (jt.qpos_adr, jt.dof_adr);
        let rotate = |q: &mut [f64], w: Vector3<f64>| {
            let cur = UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3]));
            let next = cur * UnitQuaternion::from_scaled_axis(w);
            let c = next.quaternion().coords; // (x, y, z, w)
            q[0] = c[3];
            q[1] = c[0];
            q[2] = c[1];
            q[3] = c[2];
        };
        match jt.kind {
            JointKind::Hinge | JointKind::Slide => q[a] += scale * dq[d],
            JointKind::Ball => rotate(
                &mut q[a..a + 4],
                scale * Vector3::new(dq[d], dq[d + 1], dq[d + 2]),
            ),
            JointKind::Free => {
                for k in 0..3 {
                    q[a + k] += scale * dq[d + k];
                }
                rotate(
                    &mut q[a + 3..a + 7],
                    scale * Vector3::new(dq[d + 3], dq[d + 4], dq[d + 5]),
                );
            }
        }
    }
    Ok(())
}

/// Orientation error `log(R_target R^T)` as a world-frame rotation vector: rotating the
/// current frame by it gives the target. Its time derivative is `-omega` at zero error.
pub fn orientation_error(target: &Matrix3<f64>, current: &Matrix3<f64>) -> Vector3<f64> {
    let m = target * current.transpose();
    // sin(theta) * axis and cos(theta): atan2 keeps full precision at small angles, where
    // acos((trace - 1) / 2) loses half the digits.
    let v = 0.5
        * Vector3::new(
            m[(2, 1)] - m[(1, 2)],
            m[(0, 2)] - m[(2, 0)],
            m[(1, 0)] - m[(0, 1)],
        );
    let s = v.norm();
    let c = 0.5 * (m.trace() - 1.0);
    let theta = s.atan2(c);
    if theta < 3.0 {
        if s < 1e-300 {
            Vector3::zeros()
        } else {
            v * (theta / s)
        }
    } else {
        Rotation3::from_matrix_unchecked(m).scaled_axis()
    }
}
