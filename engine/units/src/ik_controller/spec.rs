//! The task list of an `ik_controller`: parsed from the `tasks` parameter.
//!
//! Grammar: levels separated by `|`, highest priority first; inside a level, tasks separated
//! by whitespace, each `kind[:site]`:
//!
//! * `position:SITE` — world position of `SITE` follows the input `SITE.target_pos` (3);
//!   `position:SITE@xy` (any of x, y, z) controls only those world axes (a planar arm).
//! * `orientation:SITE` — orientation of `SITE` follows the input `SITE.target_rot` (9,
//!   row-major rotation site to world).
//! * `hold_position:SITE`, `hold_orientation:SITE` — held at the value of the first step.
//! * `hold_pose:SITE` — a foot fixed from three points (Sec. 3.4.1, "fixed feet from three
//!   points per foot"): points `SITE + R (+a, 0, 0)` (toe), `SITE + R (-a, 0, 0)` (heel) and
//!   `SITE + R (0, b, 0)` (side), `a, b` = `foot_points` (default 0.1, 0.05 m), held in world
//!   axes x y z, y z and z (3-2-1 fixation: six independent rows that fix the pose of a foot
//!   whose sole is roughly level and aligned with the world axes). The points are added to the
//!   model as sites `SITE#toe`, `SITE#heel`, `SITE#side`.
//! * `com_xy` — the horizontal centre of mass is held over the centroid of every
//!   `hold_position` site and every `hold_pose` toe and heel point (the centre of the feet's
//!   support polygon; the initial COM if there is none); the height is left free.
//!
//! * `com_support` — COM balance as an inequality (Sec. 3.4.1, `mimic_control::ik::TaskKind::ComSupport`):
//!   the ground projection of the COM stays inside the support polygon, the convex hull of the
//!   four corners `SITE + R (+-a, +-b, 0)` of every `hold_pose` foot (sites `SITE#c0..c3`) and
//!   of every `hold_position` site, by the unit's `support_margin`; rows are active only within
//!   `support_margin + support_band` of an edge. Needs at least one `hold_pose` foot or three
//!   `hold_position` sites.
//! * `imitation:J1,J2,...` — imitation by the cost gradient (`TaskKind::Imitation`): the
//!   listed hinge/slide joints follow the demonstrated posture of the input
//!   `imitation.reference` (one value per joint; start: the joints' `qpos0`), cost
//!   `c = 1/2 |q_J - r|^2`, row `dc/dq`, desired velocity `-2 gain c` (so that, unconstrained,
//!   `gain` is again the fraction of the error removed per step). At most one per unit,
//!   normally on the lowest level.
//! * `imitation_points:S1,S2,...` — imitation in task space (`TaskKind::ImitationPoints`, the
//!   thesis' "squared distance in task space"): the listed sites follow the demonstrated world
//!   points of the input `imitation_points.reference` (3 per site, x y z; start: the sites'
//!   positions at `qpos0`), cost `c = 1/2 sum |p_i - r_i|^2`, one row `dc/dq`, desired
//!   velocity `-2 gain c`. At most one per unit.
//!
//! Example (humanoid): `"hold_pose:l_sole hold_pose:r_sole | com_xy | position:l_hand position:r_hand"`;
//! with balance by the inequality and an imitated head and right arm:
//! `"hold_pose:l_sole hold_pose:r_sole | com_support | position:l_hand | imitation:neck_yaw,neck_pitch,r_shoulder_pitch,r_elbow"`.

use mimic_kin::{Model, Site, SiteId};
use nalgebra::Vector3;

/// What one parsed task does.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TaskSpec {
    /// Site position from an input, on the selected world axes.
    Position(SiteId, [bool; 3]),
    /// Site orientation from an input.
    Orientation(SiteId),
    /// Site position held at its first-step value.
    HoldPosition(SiteId),
    /// A point (site) held at its first-step value along the given world axes.
    HoldPoint(SiteId, [bool; 3]),
    /// Site orientation held at its first-step value.
    HoldOrientation(SiteId),
    /// Horizontal COM over the centroid of the held sites.
    ComXy,
    /// COM projection inside the support polygon; its name lists the polygon's point sites.
    ComSupport,
    /// Imitation of the demonstrated posture of the joints listed (comma-separated) in its name.
    Imitation,
    /// Imitation of demonstrated world positions of the sites listed (comma-separated) in its
    /// name.
    ImitationPoints,
}

/// Why a task list cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SpecError {
    #[error("task list is empty; expected levels like \"hold_pose:l_sole | com_xy | position:l_hand\"")]
    Empty,
    #[error("priority level {level} (counting from 0) has no task")]
    EmptyLevel { level: usize },
    #[error(
        "unknown task kind '{kind}' in '{task}'; expected position, orientation, hold_position, hold_orientation, hold_pose, com_xy, com_support, imitation or imitation_points"
    )]
    UnknownKind { task: String, kind: String },
    #[error("task '{task}' needs a site: '{kind}:SITE'")]
    MissingSite { task: String, kind: String },
    #[error("task '{task}': the model has no site '{site}' (sites: {valid})")]
    UnknownSite { task: String, site: String, valid: String },
    #[error("task '{task}': axes '{axes}' must be a non-empty subset of x, y, z")]
    BadAxes { task: String, axes: String },
    #[error("task '{task}' appears twice")]
    Duplicate { task: String },
    #[error("com_support needs a support polygon: at least one hold_pose foot or three hold_position sites")]
    NoSupport,
    #[error("task '{task}': '{joint}' is not a hinge or slide joint of the model (joints: {valid})")]
    UnknownJoint { task: String, joint: String, valid: String },
}

/// Parses `text` into levels of tasks against `model`'s sites.
pub fn parse(model: &mut Model, text: &str, foot_points: (f64, f64)) -> Result<Vec<Vec<(TaskSpec, String)>>, SpecError> {
    if text.trim().is_empty() {
        return Err(SpecError::Empty);
    }
    let mut seen = Vec::<String>::new();
    let mut levels = Vec::new();
    let mut support = Vec::<String>::new();
    for (level, part) in text.split('|').enumerate() {
        let mut tasks = Vec::new();
        for token in part.split_whitespace() {
            let (kind, site) = match token.split_once(':') {
                Some((k, s)) => (k, Some(s)),
                None => (token, None),
            };
            let site_id = |s: Option<&str>| -> Result<(SiteId, String), SpecError> {
                let s = s.filter(|s| !s.is_empty()).ok_or_else(|| SpecError::MissingSite { task: token.into(), kind: kind.into() })?;
                let id = model.site_id(s).map_err(|_| SpecError::UnknownSite {
                    task: token.into(),
                    site: s.into(),
                    valid: model.sites.iter().filter_map(|x| x.name.clone()).collect::<Vec<_>>().join(", "),
                })?;
                Ok((id, s.to_string()))
            };
            // the comma-separated list of `kind:A,B,...` (imitation tasks)
            let listed = || site.filter(|s| !s.is_empty()).ok_or_else(|| SpecError::MissingSite { task: token.into(), kind: kind.into() });
            let mut push = |spec: TaskSpec, name: String, tasks: &mut Vec<(TaskSpec, String)>| {
                let key = format!("{spec:?}");
                if seen.contains(&key) {
                    return Err(SpecError::Duplicate { task: token.into() });
                }
                seen.push(key);
                tasks.push((spec, name));
                Ok(())
            };
            match kind {
                "position" => {
                    let (site, axes) = match site.and_then(|s| s.split_once('@')) {
                        Some((s, a)) => {
                            let sel = [a.contains('x'), a.contains('y'), a.contains('z')];
                            if a.is_empty() || a.chars().any(|c| !"xyz".contains(c)) {
                                return Err(SpecError::BadAxes { task: token.into(), axes: a.into() });
                            }
                            (Some(s), sel)
                        }
                        None => (site, [true; 3]),
                    };
                    let (id, s) = site_id(site)?;
                    push(TaskSpec::Position(id, axes), s, &mut tasks)?;
                }
                "orientation" => {
                    let (id, s) = site_id(site)?;
                    push(TaskSpec::Orientation(id), s, &mut tasks)?;
                }
                "hold_position" => {
                    let (id, s) = site_id(site)?;
                    support.push(s.clone());
                    push(TaskSpec::HoldPosition(id), s, &mut tasks)?;
                }
                "hold_orientation" => {
                    let (id, s) = site_id(site)?;
                    push(TaskSpec::HoldOrientation(id), s, &mut tasks)?;
                }
                "hold_pose" => {
                    let (id, s) = site_id(site)?;
                    let base = model.sites[id.0].clone();
                    let (a, b) = foot_points;
                    for (tag, off, axes) in [
                        ("toe", Vector3::new(a, 0.0, 0.0), [true, true, true]),
                        ("heel", Vector3::new(-a, 0.0, 0.0), [false, true, true]),
                        ("side", Vector3::new(0.0, b, 0.0), [false, false, true]),
                    ] {
                        let name = format!("{s}#{tag}");
                        let point = match model.site_id(&name) {
                            Ok(p) => p,
                            Err(_) => {
                                model.sites.push(Site {
                                    name: Some(name.clone()),
                                    body: base.body,
                                    pos: base.pos + base.quat * off,
                                    quat: base.quat,
                                });
                                SiteId(model.sites.len() - 1)
                            }
                        };
                        push(TaskSpec::HoldPoint(point, axes), name, &mut tasks)?;
                    }
                    // the foot's corners: the support polygon of `com_support`
                    for (k, (x, y)) in [(a, b), (a, -b), (-a, -b), (-a, b)].into_iter().enumerate() {
                        let name = format!("{s}#c{k}");
                        if model.site_id(&name).is_err() {
                            model.sites.push(Site {
                                name: Some(name.clone()),
                                body: base.body,
                                pos: base.pos + base.quat * Vector3::new(x, y, 0.0),
                                quat: base.quat,
                            });
                        }
                        support.push(name);
                    }
                }
                "com_xy" => push(TaskSpec::ComXy, "com".into(), &mut tasks)?,
                // the polygon's points are filled in once every level is parsed
                "com_support" => push(TaskSpec::ComSupport, String::new(), &mut tasks)?,
                "imitation" => {
                    let list = listed()?;
                    for j in list.split(',') {
                        let ok = model
                            .joint_id(j)
                            .ok()
                            .is_some_and(|id| matches!(model.joints[id.0].kind, mimic_kin::JointKind::Hinge | mimic_kin::JointKind::Slide));
                        if !ok {
                            return Err(SpecError::UnknownJoint {
                                task: token.into(),
                                joint: j.into(),
                                valid: model
                                    .joints
                                    .iter()
                                    .filter(|x| matches!(x.kind, mimic_kin::JointKind::Hinge | mimic_kin::JointKind::Slide))
                                    .filter_map(|x| x.name.clone())
                                    .collect::<Vec<_>>()
                                    .join(", "),
                            });
                        }
                    }
                    push(TaskSpec::Imitation, list.to_string(), &mut tasks)?;
                }
                "imitation_points" => {
                    let list = listed()?;
                    for name in list.split(',') {
                        site_id(Some(name))?;
                    }
                    push(TaskSpec::ImitationPoints, list.to_string(), &mut tasks)?;
                }
                other => {
                    return Err(SpecError::UnknownKind { task: token.into(), kind: other.into() });
                }
            }
        }
        if tasks.is_empty() {
            return Err(SpecError::EmptyLevel { level });
        }
        levels.push(tasks);
    }
    for (spec, name) in levels.iter_mut().flatten() {
        if *spec == TaskSpec::ComSupport {
            if support.len() < 3 {
                return Err(SpecError::NoSupport);
            }
            *name = support.join(" ");
        }
    }
    Ok(levels)
}
