//! Per-step cost of the controllers of Sec. 3.4.2-3.4.3: ILQR vs LQR-IK on the planar arm
//! (Fig. 3.2), the cost-augmented LQR recursion (horizon 100), one full LQR/LTE tracker step
//! (LTE replanning of 601 samples + recursion), the banded LTE replan and one RLS update.
use criterion::{Criterion, criterion_group, criterion_main};
use mimic_control::ilqr::{Ilqr, IlqrParams};
use mimic_control::lqr_ik::{LqrIk, LqrIkParams};
use mimic_control::lqr_lte::tracker::lte_rls;
use mimic_control::lqr_lte::{CostAugmentedLqr, Horizon, LteReplanner, Tracker, TrackerParams};
use mimic_control::particle::Particle;
use mimic_control::task_map::{PlanarPose, TaskMap};
use nalgebra::{DMatrix, DVector};
use std::hint::black_box;

/// The reference joint trajectory of Fig. 3.2 at step `k` (the singularity study of
/// `mimic-control-studies`): joint 2 passes 0 (arm stretched) at `t = 1 s`.
fn q_ref(dt: f64, k: usize) -> [f64; 3] {
    let t = k as f64 * dt;
    [0.3 - 0.3 * t, 1.0 - t, -0.6 + 0.4 * t]
}

fn bench(c: &mut Criterion) {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../py-sims/models/planar3.xml");
    let model = mimic_kin::Model::from_file(path).unwrap();
    let mut task = PlanarPose::new(model, "p3_ee").unwrap();
    // Fig. 3.2 at t = 0.8 s (near the singularity), shifted reference
    let (h, k0) = (10, 80);
    let mut p = [0.0; 3];
    let mut j = DMatrix::zeros(3, 3);
    let mut p_ref = vec![0.0; 3 * (h + 1)];
    let mut dq_ref = vec![0.0; 3 * h];
    for i in 0..=h {
        task.eval(&q_ref(0.01, k0 + i), &mut p, &mut j).unwrap();
        p_ref[3 * i..3 * i + 3].copy_from_slice(&[p[0] + 0.04, p[1] + 0.03, p[2]]);
        if i < h {
            let (a, b) = (q_ref(0.01, k0 + i), q_ref(0.01, k0 + i + 1));
            for d in 0..3 {
                dq_ref[3 * i + d] = b[d] - a[d];
            }
        }
    }
    let q = q_ref(0.01, k0);
    task.eval(&q, &mut p, &mut j).unwrap();
    let mut dq = [0.0; 3];
    let mut ilqr = Ilqr::new(3, 3, IlqrParams::default()).unwrap();
    c.bench_function("ILQR-IK control step (planar3, horizon 10, <= 20 iterations, cold start)", |b| {
        b.iter(|| {
            ilqr.reset();
            ilqr.control(&mut task, black_box(&q), &p_ref, &dq_ref, &mut dq).unwrap()
        })
    });
    let mut lqr = LqrIk::new(3, 3, LqrIkParams::default()).unwrap();
    let err = [p[0] - p_ref[0], p[1] - p_ref[1], p[2] - p_ref[2]];
    c.bench_function("LQR-IK control step incl. task evaluation (planar3, horizon 10)", |b| {
        b.iter(|| {
            task.eval(black_box(&q), &mut p, &mut j).unwrap();
            lqr.control(&j, &err, &dq_ref[..3], &mut dq).unwrap()
        })
    });

    // cost augmentation, particle (Table 3.3), horizon 100
    let pt = Particle::default();
    let diag = |v: &[f64]| DMatrix::from_diagonal(&DVector::from_column_slice(v));
    let mut ca = CostAugmentedLqr::new(pt.a(), pt.b(), diag(&[1e4, 1e3]), diag(&[1.0]), diag(&[1e4, 1e3]), diag(&[1.0])).unwrap();
    let n = 100;
    let ph: Vec<f64> = (0..2 * (n + 1)).map(|i| (i as f64 * 0.01).sin()).collect();
    let pb: Vec<f64> = (0..2 * (n + 1)).map(|i| (i as f64 * 0.012).sin()).collect();
    let uh = vec![0.5; n];
    let ub = vec![0.3; n];
    let hz = Horizon { p_hat: &ph, u_hat: &uh, p_breve: &pb, u_breve: &ub, ref_scale: &[] };
    let mut u = [0.0];
    c.bench_function("cost-augmented LQR recursion (3.18) / App. B, horizon 100", |b| {
        b.iter(|| ca.control(black_box(&[0.1, 0.2]), &hz, &mut u).unwrap())
    });

    let xr: Vec<f64> = (0..601).map(|i| 0.5 * (1.0 - (std::f64::consts::TAU * i as f64 / 600.0).cos())).collect();
    let mut lte = LteReplanner::new(&xr, 1).unwrap();
    lte.pin(0, &[0.0]).unwrap();
    lte.pin(1, &[0.01]).unwrap();
    lte.pin(599, &[xr[599]]).unwrap();
    lte.pin(600, &[xr[600]]).unwrap();
    c.bench_function("LTE replan, 601 samples, banded eliminated solve", |b| {
        b.iter(|| {
            lte.pin(1, black_box(&[0.01])).unwrap();
            lte.solve().unwrap()[300]
        })
    });
    let mut rls = lte_rls(&xr, 1e3).unwrap();
    let mut i = 0usize;
    c.bench_function("RLS update of the LTE plan, 601 samples (one new pin)", |b| {
        b.iter(|| {
            i = (i + 1) % 500;
            rls.update_unit(black_box(i), 1e3, xr[i] + 0.01).unwrap()
        })
    });
    // how both scale with the trajectory length (docs/control.md, "RLS"): the RLS update is
    // O(n^2) (its covariance downdate), the banded batch replan O(n)
    for n in [301usize, 1201, 2401] {
        let xs: Vec<f64> = (0..n).map(|i| 0.5 * (1.0 - (std::f64::consts::TAU * i as f64 / (n - 1) as f64).cos())).collect();
        let mut lte = LteReplanner::new(&xs, 1).unwrap();
        for (k, v) in [(0, 0.0), (1, 0.01), (n - 2, xs[n - 2]), (n - 1, xs[n - 1])] {
            lte.pin(k, &[v]).unwrap();
        }
        c.bench_function(&format!("scaling: LTE replan, {n} samples, banded"), |b| {
            b.iter(|| {
                lte.pin(1, black_box(&[0.01])).unwrap();
                lte.solve().unwrap()[n / 2]
            })
        });
        let mut rls = lte_rls(&xs, 1e3).unwrap();
        let mut i = 0usize;
        c.bench_function(&format!("scaling: RLS update, {n} samples"), |b| {
            b.iter(|| {
                i = (i + 1) % (n - 100);
                rls.update_unit(black_box(i), 1e3, xs[i] + 0.01).unwrap()
            })
        });
    }
    // one full tracker step: replanning + recursion (the tracker advances; restart when done)
    let mk = || Tracker::new(&xr, TrackerParams::default()).unwrap();
    let mut tr = mk();
    let mut s = [0.0, 1.0];
    c.bench_function("LQR/LTE tracker step (batch replan of 601 samples + horizon 100)", |b| {
        b.iter(|| {
            if tr.sample() >= 590 {
                tr = mk();
                s = [0.0, 1.0];
            }
            let u = tr.step(black_box(s)).unwrap();
            s = pt.step(s, u);
            u
        })
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().measurement_time(std::time::Duration::from_secs(2)).warm_up_time(std::time::Duration::from_millis(500));
    targets = bench
}
criterion_main!(benches);
