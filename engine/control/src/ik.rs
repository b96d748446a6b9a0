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
use crate::kernels::{LevelSolver, dot, manipulability_t, project_rows};
use crate::linalg::adaptive_damping;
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
    /// COM balance as an inequality (Sec. 3.4.1: the ground projection of the COM stays in
    /// the support polygon, the convex hull of the ground projections of `points`, e.g. the
    /// foot corners). One row per hull edge, active only while the COM projection is closer
    /// than `margin + band` to that edge's line: `n^T (J_com - (1-l) J_a - l J_b) dq =
    /// gain * max(margin - s, 0)` ([`crate::support`]): inside the band the outward motion
    /// is stopped, below the margin the COM is pushed back. Reading: the thesis states the
    /// goal ("keeping the projected COM within the support polygon") and gives the equality
    /// controller towards the polygon centre; we add the activation form of its collision
    /// task (rows only near the boundary), so the COM is free inside.
    ComSupport { points: Vec<SiteId>, margin: f64, band: f64 },
    /// Imitation task driven by a cost gradient (Sec. 3.4.1: `xdot_im = -K_im c_im`,
    /// `J_im = (d c_im / d q)^T`): one row, `c = 1/2 sum_i (q_i - r_i)^2` over the listed
    /// 1-dof joints (`(qpos address, dof)` pairs) against the demonstrated posture
    /// `reference` (move it every step to follow a demonstration), row `dc/dq`, desired
    /// velocity `-gain c`. Reading: the thesis writes `q2 = J_im x_im` with `J_im` the cost's
    /// gradient; we solve the one-row task with the level's WDLS inverse like every task
    /// (with `Wq = 0`: `dq = -gain c grad / |grad|^2`, i.e. `-gain/2 (q - r)` in the free
    /// directions), inside the null space of the higher levels.
    Imitation { joints: Vec<(usize, usize)>, reference: Vec<f64> },
    /// Imitation in task space, the thesis' own example of `c_im` ("the squared distance in
    /// task space", Sec. 3.4.1): one row, `c = 1/2 sum_i |p_i - r_i|^2` over the world
    /// positions `p_i` of `sites` against the demonstrated points `reference` (move them
    /// every step to follow a demonstration), row `dc/dq = sum_i (p_i - r_i)^T J_i`, desired
    /// velocity `-gain c`; solved like [`TaskKind::Imitation`].
    ImitationPoints { sites: Vec<SiteId>, reference: Vec<Vector3<f64>> },
    /// Whole-body imitation through a task-space distance mesh (Sec. 3.6): one row,
    /// `c_cf = Σ_i W_i d_rel,i²` with `d_rel,i = (d̃_i(q) − d̂_i) / d̂_i` over the mesh's
    /// elements, row `∂c_cf/∂q` ([`mimic_mesh::mesh::DistanceMesh::cost_gradient`]),
    /// desired velocity `−gain c_cf`: the thesis optimises `c_cf` "using a gradient descent
    /// approach as described in Sec. 3.4.1", i.e. as [`TaskKind::Imitation`]. `reference`
    /// is `d̂_t` and `weights` is `f(Σ̂_s,t⁻¹)` from the GMR (move both every step);
    /// `objects` are the object points of the mesh (world frame); with `manipulability`,
    /// each weight is multiplied by `D_man` at the current posture (`W_t = D_man Σ̂⁻¹`).
    DistanceMesh {
        /// The mesh (its points and buffers).
        mesh: Box<mimic_mesh::mesh::DistanceMesh>,
        /// The reference mesh `d̂_t`.
        reference: Vec<f64>,
        /// The importance weights of the elements.
        weights: Vec<f64>,
        /// The object points, world frame.
        objects: Vec<Vector3<f64>>,
        /// The `D_man` reading, or none.
        manipulability: Option<mimic_mesh::mesh::Manipulability>,
    },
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
        Task { kind, axes: [true; 3], gain: 1.0, weight: 1.0 }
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
    /// COM-in-support-polygon inequality over the ground projections of `points` (at least
    /// three, e.g. foot corners), active within `margin + band` of an edge; gain 1.
    pub fn com_support(points: Vec<SiteId>, margin: f64, band: f64) -> Task {
        Task::new(TaskKind::ComSupport { points, margin, band })
    }
    /// Imitation of a demonstrated posture of the 1-dof (hinge / slide) `joints`; `reference`
    /// holds one value per joint. Errors on other joint kinds or wrong lengths.
    pub fn imitation(model: &Model, joints: &[mimic_kin::JointId], reference: Vec<f64>) -> Result<Task> {
        if reference.len() != joints.len() {
            return Err(dim("imitation reference", joints.len(), reference.len()));
        }
        let mut adr = Vec::with_capacity(joints.len());
        for j in joints {
            let jt = model.joints.get(j.0).ok_or_else(|| dim("joint id", format!("< {}", model.joints.len()), j.0))?;
            if !matches!(jt.kind, JointKind::Hinge | JointKind::Slide) {
                return Err(ControlError::Parameter(format!("imitation task: joint {:?} is not a hinge or slide joint", jt.name)));
            }
            adr.push((jt.qpos_adr, jt.dof_adr));
        }
        if joints.is_empty() {
            return Err(ControlError::Parameter("imitation task without joints".into()));
        }
        Ok(Task::new(TaskKind::Imitation { joints: adr, reference }))
    }
    /// Imitation of demonstrated world positions of `sites` (one `reference` point per
    /// site; [`TaskKind::ImitationPoints`]). Errors on wrong lengths or no sites.
    pub fn imitation_points(sites: Vec<SiteId>, reference: Vec<Vector3<f64>>) -> Result<Task> {
        check_imitation_points(&sites, &reference)?;
        Ok(Task::new(TaskKind::ImitationPoints { sites, reference }))
    }
    /// Distance-mesh imitation ([`TaskKind::DistanceMesh`]) with the reference `d̂` and
    /// weights `W` (one per element of `mesh`) and the mesh's object points. Errors on wrong
    /// lengths.
    pub fn distance_mesh(
        mesh: mimic_mesh::mesh::DistanceMesh,
        reference: Vec<f64>,
        weights: Vec<f64>,
        objects: Vec<Vector3<f64>>,
        manipulability: Option<mimic_mesh::mesh::Manipulability>,
    ) -> Result<Task> {
        check_mesh(&mesh, &reference, &weights)?;
        Ok(Task::new(TaskKind::DistanceMesh { mesh: Box::new(mesh), reference, weights, objects, manipulability }))
    }
    fn rows(&self) -> usize {
        match &self.kind {
            TaskKind::ComSupport { points, .. } => points.len(),
            TaskKind::Imitation { .. } | TaskKind::ImitationPoints { .. } | TaskKind::DistanceMesh { .. } => 1,
            _ => self.axes.iter().filter(|a| **a).count(),
        }
    }
}

/// One demonstrated point per site, and at least one site (the task's kind may be edited
/// between construction and [`Ik::new`], so both check).
fn check_imitation_points(sites: &[SiteId], reference: &[Vector3<f64>]) -> Result<()> {
    if reference.len() != sites.len() {
        return Err(dim("imitation points reference", sites.len(), reference.len()));
    }
    if sites.is_empty() {
        return Err(ControlError::Parameter("imitation points task without sites".into()));
    }
    Ok(())
}

/// One reference element and one weight per mesh element.
fn check_mesh(mesh: &mimic_mesh::mesh::DistanceMesh, reference: &[f64], weights: &[f64]) -> Result<()> {
    if reference.len() != mesh.len() {
        return Err(dim("distance-mesh reference", mesh.len(), reference.len()));
    }
    if weights.len() != mesh.len() {
        return Err(dim("distance-mesh weights", mesh.len(), weights.len()));
    }
    Ok(())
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
    /// All `m` rows (inactive inequality rows zero), for [`Ik::level_system`].
    j: DMatrix<f64>,
    xdot: Vec<f64>,
    /// The `active` rows packed, transposed: `J^T` (nv x m, first `active` columns used),
    /// their desired velocities and weights: what the cascade solves.
    jt: Vec<f64>,
    xs: Vec<f64>,
    wxs: Vec<f64>,
    active: usize,
    /// `(J N)^T` of the active rows.
    bt: Vec<f64>,
    rhs: Vec<f64>,
    solver: LevelSolver,
    scratch: Vec<f64>,
    report: LevelReport,
}

impl Level {
    fn new(tasks: Vec<Task>, collision: Option<CollisionAvoidance>, m: usize, nv: usize) -> Level {
        Level {
            tasks,
            collision,
            j: DMatrix::zeros(m, nv),
            xdot: vec![0.0; m],
            jt: vec![0.0; nv * m],
            xs: vec![0.0; m],
            wxs: vec![1.0; m],
            active: 0,
            bt: vec![0.0; nv * m],
            rhs: vec![0.0; m],
            solver: LevelSolver::new(m, nv),
            scratch: vec![0.0; m * m],
            report: LevelReport::default(),
        }
    }

    /// Appends full row `row` (of `m`): active rows are packed into `jt`, inactive ones are
    /// zero in `j`. `value(c)` is the Jacobian entry of column `c`.
    fn put(&mut self, row: usize, active: bool, xdot: f64, wx: f64, value: impl Fn(usize) -> f64) {
        let nv = self.j.ncols();
        if !active {
            self.j.row_mut(row).fill(0.0);
            self.xdot[row] = 0.0;
            return;
        }
        let k = self.active;
        let col = &mut self.jt[k * nv..(k + 1) * nv];
        for c in 0..nv {
            let v = value(c);
            col[c] = v;
            self.j[(row, c)] = v;
        }
        self.xdot[row] = xdot;
        self.xs[k] = xdot;
        self.wxs[k] = wx;
        self.active += 1;
    }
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
    jp3: Matrix3xX<f64>,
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
    /// Cascade passes of the last step (1 + the joint-limit re-solves).
    passes: usize,
    /// Support polygon scratch: ground points, sort order, hull indices.
    pts: Vec<[f64; 2]>,
    order: Vec<usize>,
    hull: Vec<usize>,
}

impl Ik {
    /// Sizes every buffer for `levels` (highest priority first) on `model`.
    pub fn new(model: &Model, levels: Vec<Vec<Task>>, params: IkParams) -> Result<Ik> {
        let nv = model.nv;
        if !params.joint_weights.is_empty() && params.joint_weights.len() != nv {
            return Err(dim("joint_weights", nv, params.joint_weights.len()));
        }
        if !(params.damping >= 0.0 && params.w0 >= 0.0 && params.w1 >= 0.0 && params.max_step > 0.0)
            || params.joint_weights.iter().any(|w| !(*w > 0.0 && w.is_finite()))
        {
            return Err(ControlError::Parameter("damping, w0, w1 must be >= 0 and joint weights > 0".into()));
        }
        let mut out = Vec::with_capacity(levels.len());
        let mut max_points = 0;
        for tasks in levels {
            let m: usize = tasks.iter().map(Task::rows).sum();
            if m == 0 {
                return Err(ControlError::Parameter("a priority level has no task rows".into()));
            }
            for t in &tasks {
                if !(t.gain.is_finite() && t.weight > 0.0 && t.weight.is_finite()) {
                    return Err(ControlError::Parameter("task gain finite, weight > 0".into()));
                }
                let site_ok = |site: &SiteId| -> Result<()> {
                    if site.0 >= model.sites.len() {
                        return Err(dim("site id", format!("< {}", model.sites.len()), site.0));
                    }
                    Ok(())
                };
                match &t.kind {
                    TaskKind::Position { site, .. } | TaskKind::Orientation { site, .. } => site_ok(site)?,
                    TaskKind::ComSupport { points, margin, band } => {
                        if points.len() < 3 {
                            return Err(ControlError::Parameter(format!(
                                "COM support task needs at least 3 contact points, got {}",
                                points.len()
                            )));
                        }
                        if !(margin.is_finite() && band.is_finite() && *band >= 0.0) {
                            return Err(ControlError::Parameter("COM support task: margin finite, band finite and >= 0".into()));
                        }
                        points.iter().try_for_each(site_ok)?;
                        max_points = max_points.max(points.len());
                    }
                    TaskKind::Imitation { joints, reference } => {
                        if joints.len() != reference.len() {
                            return Err(dim("imitation reference", joints.len(), reference.len()));
                        }
                        if joints.iter().any(|&(a, d)| a >= model.nq || d >= nv) {
                            return Err(ControlError::Parameter("imitation task: joint address out of range".into()));
                        }
                    }
                    TaskKind::ImitationPoints { sites, reference } => {
                        check_imitation_points(sites, reference)?;
                        sites.iter().try_for_each(site_ok)?;
                    }
                    TaskKind::DistanceMesh { mesh, reference, weights, .. } => check_mesh(mesh, reference, weights)?,
                    TaskKind::Com { .. } => {}
                }
            }
            out.push(Level::new(tasks, None, m, nv));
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
            jp3: model.jacobian_buffer(),
            row: vec![0.0; nv],
            n_mat: DMatrix::zeros(nv, nv),
            y: vec![0.0; nv],
            wq: vec![0.0; nv],
            fixed: vec![false; nv],
            limits,
            cached_site: None,
            passes: 0,
            pts: Vec::with_capacity(max_points),
            order: Vec::with_capacity(max_points),
            hull: Vec::with_capacity(2 * max_points + 1),
        })
    }

    /// As [`Ik::new`], plus a collision-avoidance level ([`CollisionAvoidance`], one row per
    /// pair) inserted at priority `at` (0 = highest; `levels.len()` = lowest).
    pub fn with_collision(model: &Model, levels: Vec<Vec<Task>>, params: IkParams, at: usize, collision: CollisionAvoidance) -> Result<Ik> {
        collision.validate(model)?;
        if at > levels.len() {
            return Err(dim("collision level index", format!("<= {}", levels.len()), at));
        }
        let mut ik = Ik::new(model, levels, params)?;
        let (m, nv) = (collision.pairs.len(), model.nv);
        ik.levels.insert(at, Level::new(Vec::new(), Some(collision), m, nv));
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

    /// The level's stacked task Jacobian and desired velocity of the last step (rows of
    /// inactive inequality rows are zero).
    pub fn level_system(&self, level: usize) -> (&DMatrix<f64>, &[f64]) {
        (&self.levels[level].j, &self.levels[level].xdot)
    }

    /// Number of rows of the level that were active in the last step (all rows of an
    /// equality level; the pairs / edges within their activation distance otherwise).
    pub fn active_rows(&self, level: usize) -> usize {
        self.levels[level].active
    }

    /// Cascade passes of the last step: 1, plus one re-solve per round of joints newly
    /// clamped at a limit.
    pub fn passes(&self) -> usize {
        self.passes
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
        if q.len() != model.nq {
            return Err(dim("q", model.nq, q.len()));
        }
        if q.iter().any(|x| !x.is_finite()) {
            return Err(ControlError::NonFinite("q"));
        }
        model.forward(q, &mut self.ws)?;
        self.cached_site = None;
        for l in 0..self.levels.len() {
            self.fill_level(model, q, l)?;
        }
        // the manipulability (3.5) of each level's (active) Jacobian does not change between
        // the joint-limit passes: once per step
        let nv = self.nv;
        for lv in &mut self.levels {
            lv.report.manipulability = if lv.active == 0 { 0.0 } else { manipulability_t(&lv.jt, nv, lv.active, &mut lv.scratch) };
        }
        dq.fill(0.0);
        self.fixed.fill(false);
        self.passes = 0;
        for _pass in 0..=self.nv {
            self.passes += 1;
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
            for r in 0..lv.active {
                let v = dot(&lv.jt[r * nv..(r + 1) * nv], dq);
                r2 += (lv.xs[r] - v).powi(2);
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
    /// Works on the packed, transposed active rows ([`crate::kernels`]); levels without an
    /// active row (inequalities far from their bounds) neither move `dq` nor restrict `N`.
    fn cascade(&mut self, dq: &mut [f64]) -> Result<()> {
        let nv = self.nv;
        let nm = self.n_mat.as_mut_slice();
        nm.fill(0.0);
        for i in 0..nv {
            if self.fixed[i] {
                continue;
            }
            nm[i + i * nv] = 1.0;
            dq[i] = 0.0;
        }
        // N = diag(free joints) until the first projector update
        let mut diag = true;
        // the projector after the last level with active rows is never used
        let last = self.levels.iter().rposition(|l| l.active > 0).unwrap_or(0);
        let compensated = self.params.prioritization == Prioritization::Compensated;
        for (li, lv) in self.levels.iter_mut().enumerate() {
            let ma = lv.active;
            if ma == 0 {
                continue;
            }
            let w = lv.report.manipulability;
            let extra = if self.params.w0 > 0.0 { adaptive_damping(w, self.params.w0, self.params.w1) } else { 0.0 };
            for i in 0..nv {
                let jw = self.params.joint_weights.get(i).copied().unwrap_or(1.0);
                self.wq[i] = self.params.damping * jw + extra;
            }
            if diag {
                // J N is J with the fixed columns zeroed (rows of J^T)
                lv.bt[..ma * nv].copy_from_slice(&lv.jt[..ma * nv]);
                for r in 0..ma {
                    for c in 0..nv {
                        if self.fixed[c] {
                            lv.bt[r * nv + c] = 0.0;
                        }
                    }
                }
            } else {
                project_rows(nm, &lv.jt, nv, ma, &mut lv.bt);
            }
            for r in 0..ma {
                let v = if compensated { dot(&lv.jt[r * nv..(r + 1) * nv], dq) } else { 0.0 };
                lv.rhs[r] = lv.xs[r] - v;
            }
            let src = if compensated { &lv.bt } else { &lv.jt };
            if !lv.solver.solve(src, nv, ma, &lv.wxs, &self.wq, &lv.rhs, &mut self.y) {
                return Err(ControlError::NotPositiveDefinite("J^T Wx J + Wq"));
            }
            // dq += N y
            if diag {
                for i in 0..nv {
                    if !self.fixed[i] {
                        dq[i] += self.y[i];
                    }
                }
            } else {
                for c in 0..nv {
                    let yc = self.y[c];
                    if yc != 0.0 {
                        for (d, n) in dq.iter_mut().zip(&nm[c * nv..(c + 1) * nv]) {
                            *d += n * yc;
                        }
                    }
                }
            }
            if li < last {
                if !lv.solver.project_out(&lv.bt, nv, ma, nm) {
                    return Err(ControlError::NonFinite("task Jacobian"));
                }
                diag = false;
            }
        }
        Ok(())
    }

    fn fill_level(&mut self, model: &Model, q: &[f64], l: usize) -> Result<()> {
        let nv = self.nv;
        let lv = &mut self.levels[l];
        lv.active = 0;
        if let Some(ca) = lv.collision.take() {
            // rows from the pairs; `jp` is overwritten, the site cache is void
            self.cached_site = None;
            let mut pen: f64 = 0.0;
            let mut res = Ok(());
            for i in 0..ca.pairs.len() {
                match ca.row(model, &self.ws, i, &mut self.jp, &mut self.jp2, &mut self.jr, &mut self.row) {
                    Ok((d, v)) => {
                        // pairs beyond the activation distance give no row
                        let row = &self.row;
                        lv.put(i, d < ca.d_act && v != 0.0, v, 1.0, |c| row[c]);
                        pen = pen.max(-d);
                    }
                    Err(e) => {
                        res = Err(e);
                        break;
                    }
                }
            }
            lv.collision = Some(ca);
            res?;
            // an inequality: its "error" is the deepest penetration (0 when clear)
            lv.report.error = pen.max(0.0);
            return Ok(());
        }
        let cached = &mut self.cached_site;
        let mut row = 0;
        let mut e2 = 0.0;
        let mut tasks = std::mem::take(&mut lv.tasks);
        let ws = &self.ws;
        let (jp, jp2, jp3, jr) = (&mut self.jp, &mut self.jp2, &mut self.jp3, &mut self.jr);
        let (grad, pts, order, hull) = (&mut self.row, &mut self.pts, &mut self.order, &mut self.hull);
        let mut run = || -> Result<()> {
            for t in tasks.iter_mut() {
                if let TaskKind::DistanceMesh { mesh, reference, weights, objects, manipulability } = &mut t.kind {
                    // c_cf and its gradient; row dc/dq; xdot = -gain c (as Imitation)
                    mesh.update(model, ws, objects)?;
                    let c = mesh.cost_gradient(reference, weights, *manipulability, grad)?;
                    if !c.is_finite() {
                        return Err(ControlError::NonFinite("distance-mesh cost"));
                    }
                    let g = &*grad;
                    lv.put(row, true, -t.gain * c, t.weight, |k| g[k]);
                    e2 += c;
                    row += 1;
                    continue;
                }
                match &t.kind {
                    TaskKind::DistanceMesh { .. } => unreachable!("handled above"),
                    TaskKind::ComSupport { points, margin, band } => {
                        *cached = None;
                        support_rows(
                            model,
                            ws,
                            lv,
                            row,
                            t.gain,
                            t.weight,
                            (points, *margin, *band),
                            [&mut *jp, &mut *jp2, &mut *jp3, &mut *jr],
                            (&mut *pts, &mut *order, &mut *hull),
                        )
                        .map(|viol| {
                            e2 += viol * viol;
                            row += points.len();
                        })?
                    }
                    TaskKind::Imitation { joints, reference } => {
                        // c = 1/2 |q - r|^2 over the joints; row dc/dq; xdot = -gain c
                        let mut c2 = 0.0;
                        grad.fill(0.0);
                        for (&(a, d), r) in joints.iter().zip(reference) {
                            let e = q[a] - r;
                            grad[d] = e;
                            c2 += e * e;
                        }
                        if !c2.is_finite() {
                            return Err(ControlError::NonFinite("imitation reference"));
                        }
                        let g = &*grad;
                        lv.put(row, true, -t.gain * 0.5 * c2, t.weight, |c| g[c]);
                        e2 += c2;
                        row += 1;
                    }
                    TaskKind::ImitationPoints { sites, reference } => {
                        // c = 1/2 sum |p_i - r_i|^2; row sum (p_i - r_i)^T J_i; xdot = -gain c
                        let mut c2 = 0.0;
                        grad.fill(0.0);
                        for (site, r) in sites.iter().zip(reference) {
                            if *cached != Some(*site) {
                                model.site_jacobian(ws, *site, jp, jr)?;
                                *cached = Some(*site);
                            }
                            let e = ws.site_position(*site) - r;
                            for (c, g) in grad.iter_mut().enumerate() {
                                *g += e.x * jp[(0, c)] + e.y * jp[(1, c)] + e.z * jp[(2, c)];
                            }
                            c2 += e.norm_squared();
                        }
                        if !c2.is_finite() {
                            return Err(ControlError::NonFinite("imitation points reference"));
                        }
                        let g = &*grad;
                        lv.put(row, true, -t.gain * 0.5 * c2, t.weight, |c| g[c]);
                        e2 += c2;
                        row += 1;
                    }
                    _ => {
                        let (jac, err): (&Matrix3xX<f64>, Vector3<f64>) = match &t.kind {
                            TaskKind::Position { site, target } => {
                                if *cached != Some(*site) {
                                    model.site_jacobian(ws, *site, jp, jr)?;
                                    *cached = Some(*site);
                                }
                                (&*jp, target - ws.site_position(*site))
                            }
                            TaskKind::Orientation { site, target } => {
                                if *cached != Some(*site) {
                                    model.site_jacobian(ws, *site, jp, jr)?;
                                    *cached = Some(*site);
                                }
                                let r = ws.site_rotation(*site);
                                (&*jr, orientation_error(target, &r))
                            }
                            _ => {
                                // Com: the COM Jacobian overwrites `jp`: the site cache is void
                                let TaskKind::Com { target } = &t.kind else { unreachable!("handled above") };
                                *cached = None;
                                model.com_jacobian(ws, BodyId(0), jp)?;
                                (&*jp, target - ws.subtree_com(BodyId(0)))
                            }
                        };
                        if err.iter().any(|x| !x.is_finite()) {
                            return Err(ControlError::NonFinite("task target"));
                        }
                        for a in 0..3 {
                            if !t.axes[a] {
                                continue;
                            }
                            lv.put(row, true, t.gain * err[a], t.weight, |c| jac[(a, c)]);
                            e2 += err[a] * err[a];
                            row += 1;
                        }
                    }
                }
            }
            Ok(())
        };
        let res = run();
        lv.tasks = tasks;
        res?;
        debug_assert!(row == lv.xdot.len() && nv == lv.j.ncols());
        lv.report.error = e2.sqrt();
        Ok(())
    }

    /// Iterates [`Ik::step`] and `q <- integrate(q, dq)` until every level's error is below
    /// `tol` or `max_iter` steps; returns the steps taken. An unreachable target is not an
    /// error: the iteration saturates at the best reachable configuration and returns `max_iter`.
    pub fn solve(&mut self, model: &Model, q: &mut [f64], dq: &mut [f64], max_iter: usize, tol: f64) -> Result<usize> {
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

/// Rows of a [`TaskKind::ComSupport`] task starting at full row `row0` of `lv` (one per hull
/// edge, then zero rows up to `points.len()`): active where the COM projection is closer than
/// `margin + band` to the edge line. Returns the margin violation `max(margin - s, 0)` over
/// the edges. `jac` = 4 scratch Jacobians, `scratch` = the hull buffers. No allocation.
#[allow(clippy::too_many_arguments)]
fn support_rows(
    model: &Model,
    ws: &Workspace,
    lv: &mut Level,
    row0: usize,
    gain: f64,
    weight: f64,
    (points, margin, band): (&[SiteId], f64, f64),
    jac: [&mut Matrix3xX<f64>; 4],
    (pts, order, hull): (&mut Vec<[f64; 2]>, &mut Vec<usize>, &mut Vec<usize>),
) -> Result<f64> {
    let [jc, ja, jb, jr] = jac;
    pts.clear();
    for s in points {
        let p = ws.site_position(*s);
        pts.push([p.x, p.y]);
    }
    let nh = crate::support::convex_hull_ccw(pts, order, hull);
    if nh < 3 {
        return Err(ControlError::Parameter(format!("COM support polygon is degenerate: {nh} hull vertices from {} points", points.len())));
    }
    model.com_jacobian(ws, BodyId(0), jc)?;
    let com = ws.subtree_com(BodyId(0));
    let c = [com.x, com.y];
    if !(c[0].is_finite() && c[1].is_finite()) {
        return Err(ControlError::NonFinite("COM"));
    }
    let mut viol: f64 = 0.0;
    for e in 0..points.len() {
        let row = row0 + e;
        if e >= nh {
            lv.put(row, false, 0.0, weight, |_| 0.0);
            continue;
        }
        let (ia, ib) = (hull[e], hull[(e + 1) % nh]);
        let Some((s, n, lam)) = crate::support::edge_distance(pts[ia], pts[ib], c) else {
            lv.put(row, false, 0.0, weight, |_| 0.0);
            continue;
        };
        viol = viol.max(margin - s);
        if s >= margin + band {
            lv.put(row, false, 0.0, weight, |_| 0.0);
            continue;
        }
        model.site_jacobian(ws, points[ia], ja, jr)?;
        model.site_jacobian(ws, points[ib], jb, jr)?;
        let (wa, wb) = (1.0 - lam, lam);
        let xdot = gain * (margin - s).max(0.0);
        lv.put(row, true, xdot, weight, |k| {
            n[0] * (jc[(0, k)] - wa * ja[(0, k)] - wb * jb[(0, k)]) + n[1] * (jc[(1, k)] - wa * ja[(1, k)] - wb * jb[(1, k)])
        });
    }
    Ok(viol.max(0.0))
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
            JointKind::Ball => rotate(&mut q[a..a + 4], scale * Vector3::new(dq[d], dq[d + 1], dq[d + 2])),
            JointKind::Free => {
                for k in 0..3 {
                    q[a + k] += scale * dq[d + k];
                }
                rotate(&mut q[a + 3..a + 7], scale * Vector3::new(dq[d + 3], dq[d + 4], dq[d + 5]));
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
    let v = 0.5 * Vector3::new(m[(2, 1)] - m[(1, 2)], m[(0, 2)] - m[(2, 0)], m[(1, 0)] - m[(0, 1)]);
    let s = v.norm();
    let c = 0.5 * (m.trace() - 1.0);
    let theta = s.atan2(c);
    if theta < 3.0 {
        if s < 1e-300 { Vector3::zeros() } else { v * (theta / s) }
    } else {
        Rotation3::from_matrix_unchecked(m).scaled_axis()
    }
}
