//! One PL-field evaluation (3.26)-(3.28) with blending, for trajectories of N segments, and
//! the field construction (geometry precomputation) for the same N.
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use mimic_control::pl_field::PlField;
use std::hint::black_box;

/// A smooth 3D helix-like path with `n` segments (turns well below 90 deg).
fn path(n: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut p = Vec::with_capacity((n + 1) * 3);
    for i in 0..=n {
        let s = i as f64 / n as f64;
        p.extend_from_slice(&[s, 0.2 * (6.0 * s).sin(), 0.1 * (4.0 * s).cos()]);
    }
    let t: Vec<f64> = (0..=n).map(|i| i as f64 * 0.01).collect();
    let k = vec![2.0; n];
    (p, t, k)
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("pl_field_velocity");
    for n in [10usize, 50, 200, 1000] {
        let (p, t, k) = path(n);
        let f = PlField::new(&p, &t, &k, 3).unwrap();
        let x = [0.43, 0.05, 0.02];
        let mut v = [0.0; 3];
        g.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| b.iter(|| f.velocity(black_box(&x), &mut v).unwrap()));
    }
    g.finish();
    // the control-loop variant: nearest-segment search in a window around the last segment
    let mut g = c.benchmark_group("pl_field_velocity_near");
    for n in [10usize, 50, 200, 1000] {
        let (p, t, k) = path(n);
        let f = PlField::new(&p, &t, &k, 3).unwrap();
        let x = [0.43, 0.05, 0.02];
        let mut v = [0.0; 3];
        let hint = f.velocity(&x, &mut v).unwrap().segment;
        g.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| b.iter(|| f.velocity_near(black_box(&x), hint, &mut v)));
    }
    g.finish();
    let mut g = c.benchmark_group("pl_field_set_trajectory");
    for n in [10usize, 50, 200, 1000] {
        let (p, t, k) = path(n);
        let mut f = PlField::new(&p, &t, &k, 3).unwrap();
        g.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| b.iter(|| f.set_trajectory(black_box(&p), &t).unwrap()));
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
