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
//! Example (humanoid): `"hold_pose:l_sole hold_pose:r_sole | com_xy | position:l_hand position:r_hand"`.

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
}

/// Why a task list cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SpecError {
    #[error(
        "task list is empty; expected levels like \"hold_pose:l_sole | com_xy | position:l_hand\""
    )]
    Empty,
    #[error("priority level {level} (counting from 0) has no task")]
    EmptyLevel { level: usize },
    #[error(
        "unknown task kind '{kind}' in '{task}'; expected position, orientation, hold_position, hold_orientation, hold_pose or com_xy"
    )]
    UnknownKind { task: String, kind: String },
    #[error("task '{task}' needs a site: '{kind}:SITE'")]
    MissingSite { task: String, kind: String },
    #[error("task '{task}': the model has no site '{site}' (sites: {valid})")]
    UnknownSite {
        task: String,
        site: String,
        valid: String,
    },
    #[error("task '{task}': axes '{axes}' must be a non-empty subset of x, y, z")]
    BadAxes { task: String, axes: String },
    #[error("task '{task}' appears twice")]
    Duplicate { task: String },
}

/// Parses `text` into levels of tasks against `model`'s sites.
pub fn parse(
    model: &mut Model,
    text: &str,
    foot_points: (f64, f64),
) -> Result<Vec<Vec<(TaskSpec, String)>>, SpecError> {
    if text.trim().is_empty() {
        return Err(SpecError::Empty);
    }
    let mut seen = Vec::<String>::new();
    let mut levels = Vec::new();
    for (level, part) in text.split('|').enumerate() {
        let mut tasks = Vec::new();
        for token in part.split_whitespace() {
            let (kind, site) = match token.split_once(':') {
                Some((k, s)) => (k, Some(s)),
                None => (token, None),
            };
            let site_id = |s: Option<&str>| -> Result<(SiteId, String), SpecError> {
                let s = s
                    .filter(|s| !s.is_empty())
                    .ok_or_else(|| SpecError::MissingSite {
                        task: token.into(),
                        kind: kind.into(),
                    })?;
                let id = model.site_id(s).map_err(|_| SpecError::UnknownSite {
                    task: token.into(),
                    site: s.into(),
                    valid: model
                        .sites
                        .iter()
                        .filter_map(|x| x.name.clone())
                        .collect::<Vec<_>>()
                        .join(", "),
                })?;
                Ok((id, s.to_string()))
            };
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
                                return Err(SpecError::BadAxes {
                                    task: token.into(),
                                    axes: a.into(),
                                });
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
                }
                "com_xy" => push(TaskSpec::ComXy, "com".into(), &mut tasks)?,
                other => {
                    return Err(SpecError::UnknownKind {
                        task: token.into(),
                        kind: other.into(),
                    });
                }
            }
        }
        if tasks.is_empty() {
            return Err(SpecError::EmptyLevel { level });
        }
        levels.push(tasks);
    }
    Ok(levels)
}
