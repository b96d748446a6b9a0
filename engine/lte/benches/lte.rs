//! Criterion benchmarks of the LTE solvers on a 3D helix with four positional constraints.
//! Run: `CARGO_TARGET_DIR=/work/target-lte cargo bench -p mimic-lte --bench lte`.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use mimic_lte::bounds::{SplineKind, SplineLte};
use mimic_lte::multires::{MultiresOptions, multires};
use mimic_lte::{ArapOptions, FreeFactor, LteProblem, LteSolver, Operator, OperatorSpec, QrBackend, Trajectory, arap};
use std::hint::black_box;
use std::time::Duration;

fn helix(n: usize) -> Trajectory {
    let mut pts = Vec::with_capacity(n * 3);
    for i in 0..n {
        let s = i as f64 / (n - 1) as f64 * 4.0 * std::f64::consts::PI;
        pts.extend_from_slice(&[s.cos(), s.sin(), 0.2 * s]);
    }
    Trajectory::equitemporal(pts, 3, 0.01).unwrap()
}

fn pins(n: usize) -> Vec<(usize, Vec<f64>)> {
    vec![(0, vec![1.0, 0.0, 0.0]), (n / 3, vec![0.0, 1.8, 1.2]), (2 * n / 3, vec![-1.5, 0.5, 2.0]), (n - 1, vec![1.0, -1.0, 3.5])]
}

fn problem(n: usize, spec: OperatorSpec) -> LteProblem {
    let mut pb = LteProblem::new(helix(n), spec).unwrap();
    for (i, c) in pins(n) {
        pb.pin(i, &c).unwrap();
    }
    pb
}

const SIZES: [usize; 4] = [100, 1_000, 10_000, 100_000];

fn bench_solvers(c: &mut Criterion) {
    let mut g = c.benchmark_group("lte");
    g.sample_size(10).measurement_time(Duration::from_secs(2)).warm_up_time(Duration::from_millis(300));
    for n in SIZES {
        let pb = problem(n, OperatorSpec::laplacian());
        g.bench_with_input(BenchmarkId::new("batch_weighted_qr", n), &n, |b, _| {
            b.iter(|| black_box(pb.weighted(1e6).unwrap().solve().unwrap()))
        });
        g.bench_with_input(BenchmarkId::new("batch_weighted_oneshot", n), &n, |b, _| b.iter(|| black_box(pb.solve_weighted(1e6).unwrap())));
        let pb2 = problem(n, OperatorSpec::single(Operator::FiniteDifference { order: 2 }));
        g.bench_with_input(BenchmarkId::new("batch_weighted_oneshot_l2", n), &n, |b, _| {
            b.iter(|| black_box(pb2.solve_weighted(1e6).unwrap()))
        });
        let mut warm = pb.weighted(1e6).unwrap();
        let mut out = vec![0.0; n * 3];
        g.bench_with_input(BenchmarkId::new("batch_weighted_qr_refactor", n), &n, |b, _| {
            b.iter(|| {
                warm.refactor(&pb, 1e6).unwrap();
                warm.solve_into(&mut out).unwrap();
                black_box(out[0])
            })
        });
        g.bench_with_input(BenchmarkId::new("batch_sparse_qr_faer", n), &n, |b, _| {
            b.iter(|| black_box(pb.weighted_with(1e6, QrBackend::Sparse).unwrap().solve().unwrap()))
        });
        g.bench_with_input(BenchmarkId::new("eliminated_qr", n), &n, |b, _| {
            b.iter(|| black_box(pb.eliminated().unwrap().solve().unwrap()))
        });
        g.bench_with_input(BenchmarkId::new("eliminated_cholesky", n), &n, |b, _| {
            b.iter(|| black_box(pb.eliminated_with(FreeFactor::Cholesky).unwrap().solve().unwrap()))
        });
        let traj = helix(n);
        let p = pins(n);
        g.bench_with_input(BenchmarkId::new("spline_cubic", n), &n, |b, _| {
            b.iter(|| black_box(SplineLte::new(&traj, SplineKind::MinAcceleration, &p).unwrap().trajectory()))
        });
        let opts = MultiresOptions::default();
        g.bench_with_input(BenchmarkId::new("multires_50_support", n), &n, |b, _| {
            b.iter(|| black_box(multires(&traj, &p, &opts).unwrap()))
        });
        let mut solver = pb.eliminated().unwrap();
        g.bench_with_input(BenchmarkId::new("arap_10_rounds", n), &n, |b, _| {
            b.iter(|| black_box(arap(&mut solver, ArapOptions { max_iterations: 10, tolerance: 0.0 }).unwrap()))
        });
    }
    g.finish();
}

fn bench_replan(c: &mut Criterion) {
    let mut g = c.benchmark_group("replan");
    g.sample_size(50).measurement_time(Duration::from_secs(2)).warm_up_time(Duration::from_millis(300));
    for n in [500usize, 10_000, 100_000] {
        let pb = problem(n, OperatorSpec::laplacian());
        let id = mimic_lte::ConstraintId(1);
        let mut out = vec![0.0; n * 3];
        let mut w = pb.weighted(1e6).unwrap();
        let mut k = 0.0;
        g.bench_with_input(BenchmarkId::new("weighted_qr", n), &n, |b, _| {
            b.iter(|| {
                k += 1e-3;
                w.set_target(id, &[k, 1.8, 1.2]).unwrap();
                w.solve_into(&mut out).unwrap();
                black_box(out[3 * n / 2]);
            })
        });
        let mut e = pb.eliminated().unwrap();
        g.bench_with_input(BenchmarkId::new("eliminated_qr", n), &n, |b, _| {
            b.iter(|| {
                k += 1e-3;
                e.set_target(id, &[k, 1.8, 1.2]).unwrap();
                e.solve_into(&mut out).unwrap();
                black_box(out[3 * n / 2]);
            })
        });
        let mut ec = pb.eliminated_with(FreeFactor::Cholesky).unwrap();
        g.bench_with_input(BenchmarkId::new("eliminated_cholesky", n), &n, |b, _| {
            b.iter(|| {
                k += 1e-3;
                ec.set_target(id, &[k, 1.8, 1.2]).unwrap();
                ec.solve_into(&mut out).unwrap();
                black_box(out[3 * n / 2]);
            })
        });
    }
    // L2 at n = 500 as well (the min-acceleration planner case).
    let pb = problem(500, OperatorSpec::single(Operator::FiniteDifference { order: 2 }));
    let mut e = pb.eliminated().unwrap();
    let mut out = vec![0.0; 1500];
    g.bench_function("eliminated_qr_l2/500", |b| {
        b.iter(|| {
            e.set_target(mimic_lte::ConstraintId(1), &[0.1, 1.8, 1.2]).unwrap();
            e.solve_into(&mut out).unwrap();
            black_box(out[700]);
        })
    });
    g.finish();
}

criterion_group!(benches, bench_solvers, bench_replan);
criterion_main!(benches);
