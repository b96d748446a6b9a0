//! Fig. 3.2 of the thesis on the planar arm: the reference moves with constant joint velocity
//! through the stretched (singular) configuration, the task-space reference is shifted so the
//! arm cannot follow it there; task x = (x, y, phi) of the end-effector plate.
mod common;
use common::model;
use mimic_control::ControlError;
use mimic_control::linalg::{Wdls, adaptive_damping, manipulability};
use mimic_control::lqr_ik::{LqrIk, LqrIkParams};
use mimic_kin::Model;
use nalgebra::{DMatrix, Vector3};

const DT: f64 = 0.01;
const STEPS: usize = 200;
/// Steps of the initial transient (the shifted start is 5 cm off): speeds reported apart.
const SETTLE: usize = 10;
const SHIFT: [f64; 2] = [0.04, 0.03];

fn q_ref(k: usize) -> [f64; 3] {
    let t = k as f64 * DT;
    [0.3 - 0.3 * t, 1.0 - t, -0.6 + 0.4 * t]
}

struct Arm {
    m: Model,
    ws: mimic_kin::Workspace,
    jp: nalgebra::Matrix3xX<f64>,
    jr: nalgebra::Matrix3xX<f64>,
    ee: mimic_kin::SiteId,
}

impl Arm {
    fn new() -> Arm {
        let m = model("planar3.xml");
        Arm { ws: m.workspace(), jp: m.jacobian_buffer(), jr: m.jacobian_buffer(), ee: m.site_id("p3_ee").unwrap(), m }
    }
    /// Task (x, y, phi) and its Jacobian rows.
    fn task(&mut self, q: &[f64], j: &mut DMatrix<f64>) -> Vector3<f64> {
        self.m.forward(q, &mut self.ws).unwrap();
        self.m.site_jacobian(&self.ws, self.ee, &mut self.jp, &mut self.jr).unwrap();
        for c in 0..3 {
            j[(0, c)] = self.jp[(0, c)];
            j[(1, c)] = self.jp[(1, c)];
            j[(2, c)] = self.jr[(2, c)];
        }
        let p = self.ws.site_position(self.ee);
        Vector3::new(p.x, p.y, q.iter().sum())
    }
}

#[derive(Debug, Default)]
struct Run {
    peak_speed: f64,
    start_speed: f64,
    mean_offset: f64,
    final_offset: f64,
    singular_steps: usize,
}

enum Ctrl {
    Lqr(Box<LqrIk>),
    Wdls(Wdls, f64, f64),
}

fn run(ctrl: &mut Ctrl) -> Run {
    let mut arm = Arm::new();
    let mut j = DMatrix::zeros(3, 3);
    let mut jjt = DMatrix::zeros(3, 3);
    let refs: Vec<Vector3<f64>> = (0..=STEPS).map(|k| arm.task(&q_ref(k), &mut j) + Vector3::new(SHIFT[0], SHIFT[1], 0.0)).collect();
    let mut q = q_ref(0);
    let mut dq = [0.0; 3];
    let mut out = Run::default();
    for k in 0..STEPS {
        let p = arm.task(&q, &mut j);
        let (qa, qb) = (q_ref(k), q_ref(k + 1));
        let dq_ref = [qb[0] - qa[0], qb[1] - qa[1], qb[2] - qa[2]];
        let w = match ctrl {
            Ctrl::Lqr(c) => {
                let err = p - refs[k];
                c.control(&j, err.as_slice(), &dq_ref, &mut dq).unwrap()
            }
            Ctrl::Wdls(s, w0, w1) => {
                let w = manipulability(&j, &mut jjt);
                let d = adaptive_damping(w, *w0, *w1);
                let xdot = refs[k + 1] - p;
                assert!(s.solve(&j, &[1.0; 3], &[d; 3], xdot.as_slice(), &mut dq));
                w
            }
        };
        if w < 0.05 {
            out.singular_steps += 1;
        }
        let speed = dq.iter().map(|x| x * x).sum::<f64>().sqrt() / DT;
        if k >= SETTLE {
            out.peak_speed = out.peak_speed.max(speed);
        } else {
            out.start_speed = out.start_speed.max(speed);
        }
        for i in 0..3 {
            q[i] += dq[i];
        }
        let off = (arm.task(&q, &mut j) - refs[k + 1]).xy().norm();
        out.mean_offset += off / STEPS as f64;
        out.final_offset = off;
    }
    out
}

#[test]
fn singularity_weighting_bounds_joint_velocity() {
    let weighted = LqrIkParams::default();
    let plain = LqrIkParams { singularity_weighting: false, w_eps: 1e-8, ..weighted };
    let mut lw = Ctrl::Lqr(Box::new(LqrIk::new(3, 3, weighted).unwrap()));
    let mut lp = Ctrl::Lqr(Box::new(LqrIk::new(3, 3, plain).unwrap()));
    let mut wd = Ctrl::Wdls(Wdls::new(3, 3), 0.05, 1.0);
    let (a, b, c) = (run(&mut lw), run(&mut lp), run(&mut wd));
    for (name, r) in [("LQR + (3.13)-(3.14)", &a), ("LQR, constant Q, R", &b), ("WDLS (3.6)", &c)] {
        println!(
            "{name:22}: peak joint speed {:8.3} rad/s (first {SETTLE} steps {:8.3}), mean offset {:.4} m, final offset {:.2e} m, steps with w < w0: {}",
            r.peak_speed, r.start_speed, r.mean_offset, r.final_offset, r.singular_steps
        );
    }
    assert!(a.singular_steps > 0, "the run must pass the singular region");
    assert!(a.singular_steps < c.singular_steps, "LQR-IK leaves the singular region sooner than WDLS");
    assert!(a.peak_speed < 5.0, "weighted LQR-IK keeps joint speeds bounded");
    assert!(b.peak_speed > 5.0 * a.peak_speed, "without weighting the joint speed blows up");
    assert!(a.final_offset < 1e-3, "LQR-IK tracks again after the singular region");
    assert!(c.final_offset > 10.0 * a.final_offset, "WDLS keeps a persistent offset (velocity-level error)");
}

#[test]
fn reference_is_tracked_exactly_when_reachable() {
    // No shift: error zero, the controller feeds the reference velocity through.
    let mut arm = Arm::new();
    let mut j = DMatrix::zeros(3, 3);
    let mut c = LqrIk::new(3, 3, LqrIkParams::default()).unwrap();
    let mut dq = [0.0; 3];
    let q = q_ref(10);
    let _ = arm.task(&q, &mut j);
    c.control(&j, &[0.0; 3], &[0.01, -0.02, 0.03], &mut dq).unwrap();
    assert!((dq[0] - 0.01).abs() < 1e-15 && (dq[1] + 0.02).abs() < 1e-15 && (dq[2] - 0.03).abs() < 1e-15);
    // Away from singularities with w_eps -> 0 and horizon 1 the step is the Newton step -J^-1 e.
    let p = LqrIkParams { horizon: 1, ..LqrIkParams::default() };
    let mut c1 = LqrIk::new(3, 3, p).unwrap();
    let e = [0.01, -0.005, 0.002];
    c1.control(&j, &e, &[0.0; 3], &mut dq).unwrap();
    let jdq: Vec<f64> = (0..3).map(|r| (0..3).map(|k| j[(r, k)] * dq[k]).sum()).collect();
    for r in 0..3 {
        assert!((jdq[r] + e[r]).abs() < 1e-9, "{jdq:?}");
    }
}

#[test]
fn bad_input_is_an_error() {
    assert!(matches!(LqrIk::new(3, 3, LqrIkParams { horizon: 0, ..LqrIkParams::default() }), Err(ControlError::Parameter(_))));
    let mut c = LqrIk::new(3, 3, LqrIkParams::default()).unwrap();
    let mut dq = [0.0; 3];
    let j = DMatrix::identity(3, 3);
    assert!(matches!(c.control(&DMatrix::identity(2, 3), &[0.0; 3], &[0.0; 3], &mut dq), Err(ControlError::Dimension { .. })));
    assert!(matches!(c.control(&j, &[f64::NAN, 0.0, 0.0], &[0.0; 3], &mut dq), Err(ControlError::NonFinite(_))));
    let zero = LqrIkParams { singularity_weighting: false, w_eps: 0.0, ..LqrIkParams::default() };
    let mut cz = LqrIk::new(3, 3, zero).unwrap();
    assert!(matches!(cz.control(&DMatrix::zeros(3, 3), &[0.1; 3], &[0.0; 3], &mut dq), Err(ControlError::NotPositiveDefinite(_))));
}
