//! Master overhead per unit per step: rings of N trivial units (`delay`, one f64 in and out,
//! one connection each), Jacobi and Gauss-Seidel, in-process. The figure is the time of one
//! communication step divided by N; target under 200 ns.
//!
//! `cargo bench -p mimic-cosim --bench master_overhead`

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use mimic_cosim::{Registry, system};
use std::path::Path;

fn ring(n: usize, algorithm: &str) -> String {
    let mut s = format!("[system]\nstop = 1000000.0\nstep = 0.001\nalgorithm = \"{algorithm}\"\n");
    for i in 0..n {
        s += &format!("[[units]]\nname = \"u{i}\"\nkind = \"delay\"\nparameters = {{ increment = 1.0 }}\n");
    }
    for i in 0..n {
        s += &format!("[[connections]]\nfrom = \"u{i}.y\"\nto = \"u{}.u\"\n", (i + 1) % n);
    }
    s
}

fn bench(c: &mut Criterion) {
    let registry = Registry::with_reference_units();
    let mut group = c.benchmark_group("master_step");
    for algorithm in ["jacobi", "gauss-seidel"] {
        for n in [2usize, 8, 32] {
            let mut m = system::load_str(&ring(n, algorithm), Path::new("bench.toml"), &registry).expect("valid");
            m.initialize().expect("init");
            group.throughput(Throughput::Elements(n as u64));
            group.bench_with_input(BenchmarkId::new(algorithm, n), &n, |b, _| {
                b.iter(|| m.step().expect("step"));
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
