//! Data for the plots of the COM-support inequality and the imitation task on hrp4
//! (`scripts/plots/control_tasks.py`), the runs of `tests/tasks.rs`:
//!
//! - `balance_free.csv`, `balance_support.csv`: feet held, both hands pulled to
//!   (0.9, +-0.25, 0.7) m, 400 steps, without / with `com_support` (margin 0.03, band 0.02 m):
//!   per step the COM ground projection, its smallest edge distance, active rows;
//!   `balance_polygon.csv`: the support polygon (hull of the eight sole corners, CCW).
//! - `imitation.csv`: feet / COM x-y / left hand, then the imitation of five joints following
//!   sinusoids; per step the demonstration, the joints with the task and without it.
//!
//! ```sh
//! cargo run --release -p mimic-control --example ik_tasks -- OUT_DIR
//! ```
use mimic_control::ik::{Ik, IkParams, Task, TaskKind, integrate};
use mimic_control::support::{convex_hull_ccw, edge_distance};
use mimic_kin::{BodyId, Model, Site, SiteId, Workspace};
use nalgebra::Vector3;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

fn corners(m: &mut Model) -> Vec<SiteId> {
    let mut out = Vec::new();
    for foot in ["l_sole", "r_sole"] {
        let base = m.sites[m.site_id(foot).expect("sole").0].clone();
        for (x, y) in [(0.112, 0.065), (0.112, -0.065), (-0.112, -0.065), (-0.112, 0.065)] {
            m.sites.push(Site { name: None, body: base.body, pos: base.pos + base.quat * Vector3::new(x, y, 0.0), quat: base.quat });
            out.push(SiteId(m.sites.len() - 1));
        }
    }
    out
}

/// Hull (CCW, as points) of the sites' ground projections and the COM's smallest edge distance.
fn polygon(ws: &Workspace, pts_sites: &[SiteId]) -> (Vec<[f64; 2]>, f64) {
    let pts: Vec<[f64; 2]> = pts_sites.iter().map(|s| [ws.site_position(*s).x, ws.site_position(*s).y]).collect();
    let (mut order, mut hull) = (Vec::new(), Vec::new());
    let nh = convex_hull_ccw(&pts, &mut order, &mut hull);
    let c = ws.subtree_com(BodyId(0));
    let s =
        (0..nh).map(|e| edge_distance(pts[hull[e]], pts[hull[(e + 1) % nh]], [c.x, c.y]).expect("edge").0).fold(f64::INFINITY, f64::min);
    (hull.iter().map(|&i| pts[i]).collect(), s)
}

fn feet(m: &Model, ws: &Workspace) -> Vec<Task> {
    let mut t = Vec::new();
    for f in ["l_sole", "r_sole"] {
        let s = m.site_id(f).expect("sole");
        t.push(Task::position(s, *ws.site_position(s)));
        t.push(Task::orientation(s, ws.site_rotation(s)));
    }
    t
}

fn balance(path: &Path, out: &Path) {
    for support in [false, true] {
        let mut m = Model::from_file(path).expect("hrp4");
        let cs = corners(&mut m);
        let site = |n: &str| m.site_id(n).expect("site");
        let mut q = m.qpos0.clone();
        let mut ws = m.workspace();
        m.forward(&q, &mut ws).unwrap();
        let mut levels = vec![feet(&m, &ws)];
        if support {
            levels.push(vec![Task::com_support(cs.clone(), 0.03, 0.02)]);
        }
        levels.push(vec![
            Task::position(site("l_hand"), Vector3::new(0.9, 0.25, 0.7)),
            Task::position(site("r_hand"), Vector3::new(0.9, -0.25, 0.7)),
        ]);
        let p = IkParams { damping: 1e-4, max_step: 0.02, ..IkParams::default() };
        let mut ik = Ik::new(&m, levels, p).expect("IK");
        let mut dq = vec![0.0; m.nv];
        let mut csv = String::from("step,com_x,com_y,margin,active,hand_x,hand_z\n");
        for k in 0..400 {
            ik.step(&m, &q, &mut dq).expect("step");
            let active = if support { ik.active_rows(1) } else { 0 };
            integrate(&m, &mut q, &dq, 1.0).unwrap();
            m.forward(&q, &mut ws).unwrap();
            let (_, s) = polygon(&ws, &cs);
            let c = ws.subtree_com(BodyId(0));
            let h = ws.site_position(site("l_hand"));
            writeln!(csv, "{k},{},{},{s},{active},{},{}", c.x, c.y, h.x, h.z).unwrap();
        }
        let name = if support { "balance_support.csv" } else { "balance_free.csv" };
        std::fs::write(out.join(name), csv).expect("write");
        if support {
            let (hull, _) = polygon(&ws, &cs);
            let mut poly = String::from("x,y\n");
            for p in hull {
                writeln!(poly, "{},{}", p[0], p[1]).unwrap();
            }
            std::fs::write(out.join("balance_polygon.csv"), poly).expect("write");
        }
    }
}

fn imitation(path: &Path, out: &Path) {
    let m = Model::from_file(path).expect("hrp4");
    let site = |n: &str| m.site_id(n).expect("site");
    let mut q = m.qpos0.clone();
    let mut ws = m.workspace();
    m.forward(&q, &mut ws).unwrap();
    let names = ["r_shoulder_pitch", "r_shoulder_roll", "r_elbow", "neck_yaw", "neck_pitch"];
    let joints: Vec<_> = names.iter().map(|n| m.joint_id(n).expect("joint")).collect();
    let adr: Vec<usize> = joints.iter().map(|j| m.joints[j.0].qpos_adr).collect();
    let q0: Vec<f64> = adr.iter().map(|&a| q[a]).collect();
    let demo = |k: usize| -> Vec<f64> {
        let t = k as f64 * 0.01;
        q0.iter()
            .enumerate()
            .map(|(i, x)| x + 0.4 * (std::f64::consts::PI * t * (0.5 + 0.2 * i as f64)).sin() - [0.0, 0.3, 0.0, 0.0, 0.0][i])
            .collect()
    };
    let higher = vec![
        feet(&m, &ws),
        vec![Task::com(*ws.subtree_com(BodyId(0))).axes([true, true, false])],
        vec![Task::position(site("l_hand"), Vector3::new(0.35, 0.25, 0.95))],
    ];
    let mut levels = higher.clone();
    levels.push(vec![Task::imitation(&m, &joints, demo(1)).expect("task").gain(2.0)]);
    let p = IkParams { damping: 1e-6, joint_limits: false, ..IkParams::default() };
    let mut ik = Ik::new(&m, levels, p.clone()).expect("IK");
    let mut solo = Ik::new(&m, higher, p).expect("IK");
    let (mut dq, mut dqn) = (vec![0.0; m.nv], vec![0.0; m.nv]);
    let mut q_none = q.clone();
    let mut csv = String::from("step");
    for n in names {
        write!(csv, ",demo_{n},q_{n},free_{n}").unwrap();
    }
    csv.push('\n');
    for k in 0..200 {
        if let TaskKind::Imitation { reference, .. } = &mut ik.task_mut(3, 0).kind {
            reference.copy_from_slice(&demo(k + 1));
        }
        ik.step(&m, &q, &mut dq).expect("step");
        integrate(&m, &mut q, &dq, 1.0).unwrap();
        solo.step(&m, &q_none, &mut dqn).expect("step");
        integrate(&m, &mut q_none, &dqn, 1.0).unwrap();
        let r = demo(k + 1);
        write!(csv, "{}", k + 1).unwrap();
        for (i, &a) in adr.iter().enumerate() {
            write!(csv, ",{},{},{}", r[i], q[a], q_none[a]).unwrap();
        }
        csv.push('\n');
    }
    std::fs::write(out.join("imitation.csv"), csv).expect("write");
}

fn main() {
    let out = PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| "target/ik_tasks".into()));
    std::fs::create_dir_all(&out).expect("output directory");
    let path = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../py-sims/models/hrp4.xml"));
    balance(&path, &out);
    imitation(&path, &out);
    println!("wrote {}", out.display());
}
