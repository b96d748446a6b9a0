//! Wall-clock timing of the n = 1e5 batch solves (3D helix, four positional constraints),
//! reporting minimum and median wall time over repeats and the mean CPU time of this process
//! (user + system, from `/proc/self/stat`): a quick check beside the criterion benchmark for a
//! loaded machine, where the CPU time and the minimum are the least disturbed figures.
//! The one-shot calls (`solve_weighted`, `solve_exact`) take the closed form for these
//! operators; "banded QR path" times the streamed QR they fall back to for other operators.
//! Run: `cargo run --release -p mimic-lte --example batch_timing -- [n] [repeats]`.

use mimic_lte::{FreeFactor, LteProblem, LteSolver, Operator, OperatorSpec, Trajectory};
use std::hint::black_box;
use std::time::Instant;

fn problem(n: usize, spec: OperatorSpec) -> LteProblem {
    let mut pts = Vec::with_capacity(n * 3);
    for i in 0..n {
        let s = i as f64 / (n - 1) as f64 * 4.0 * std::f64::consts::PI;
        pts.extend_from_slice(&[s.cos(), s.sin(), 0.2 * s]);
    }
    let mut pb = LteProblem::new(Trajectory::equitemporal(pts, 3, 0.01).unwrap(), spec).unwrap();
    for (i, c) in [(0, [1.0, 0.0, 0.0]), (n / 3, [0.0, 1.8, 1.2]), (2 * n / 3, [-1.5, 0.5, 2.0]), (n - 1, [1.0, -1.0, 3.5])] {
        pb.pin(i, &c).unwrap();
    }
    pb
}

/// User + system CPU time of this process in seconds (Linux; 0 elsewhere).
fn cpu_seconds() -> f64 {
    let Ok(stat) = std::fs::read_to_string("/proc/self/stat") else {
        return 0.0;
    };
    // Fields after the parenthesised command name; utime and stime are fields 14 and 15.
    let rest = stat.rsplit(')').next().unwrap_or("");
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks = |i: usize| f.get(i).and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.0);
    (ticks(11) + ticks(12)) / 100.0
}

fn time(label: &str, repeats: usize, mut f: impl FnMut()) {
    // Optional third argument: run only the benchmarks whose label contains it.
    if let Some(filter) = std::env::args().nth(3)
        && !label.contains(&filter)
    {
        return;
    }
    let cpu0 = cpu_seconds();
    let mut t: Vec<f64> = (0..repeats)
        .map(|_| {
            let t0 = Instant::now();
            f();
            t0.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    let cpu = (cpu_seconds() - cpu0) * 1e3 / repeats as f64;
    t.sort_by(f64::total_cmp);
    println!("{label:<44} min {:8.3} ms  median {:8.3} ms  cpu {cpu:8.3} ms", t[0], t[t.len() / 2]);
}

fn main() {
    let args: Vec<usize> = std::env::args().skip(1).take(2).map(|a| a.parse().expect("n and repeats are integers")).collect();
    let n = args.first().copied().unwrap_or(100_000);
    let reps = args.get(1).copied().unwrap_or(41);
    for (name, spec) in [("laplacian", OperatorSpec::laplacian()), ("L2", OperatorSpec::single(Operator::FiniteDifference { order: 2 }))] {
        let pb = problem(n, spec);
        time(&format!("{name}: weighted fresh (build+factor+solve)"), reps, || {
            black_box(pb.weighted(1e6).unwrap().solve().unwrap());
        });
        time(&format!("{name}: weighted one-shot solve_weighted"), reps, || {
            black_box(pb.solve_weighted(1e6).unwrap());
        });
        let mut out = vec![0.0; n * 3];
        time(&format!("{name}: weighted one-shot, banded QR path"), reps, || {
            pb.solve_weighted_qr_into(1e6, &mut out).unwrap();
            black_box(out[0]);
        });
        time(&format!("{name}: exact one-shot solve_exact"), reps, || {
            black_box(pb.solve_exact().unwrap());
        });
        time(&format!("{name}: exact one-shot into a kept buffer"), reps, || {
            pb.solve_exact_into(&mut out).unwrap();
            black_box(out[0]);
        });
        let mut w = pb.weighted(1e6).unwrap();
        time(&format!("{name}: weighted refactor + solve_into"), reps, || {
            w.refactor(&pb, 1e6).unwrap();
            w.solve_into(&mut out).unwrap();
            black_box(out[0]);
        });
        time(&format!("{name}: weighted one-shot into a kept buffer"), reps, || {
            pb.solve_weighted_into(1e6, &mut out).unwrap();
            black_box(out[0]);
        });
        time(&format!("{name}: weighted replan (set_target+solve)"), reps, || {
            w.set_target(mimic_lte::ConstraintId(1), &[0.1, 1.8, 1.2]).unwrap();
            w.solve_into(&mut out).unwrap();
            black_box(out[0]);
        });
        time(&format!("{name}: eliminated QR fresh"), reps, || {
            black_box(pb.eliminated().unwrap().solve().unwrap());
        });
        time(&format!("{name}: eliminated Cholesky fresh"), reps, || {
            black_box(pb.eliminated_with(FreeFactor::Cholesky).unwrap().solve().unwrap());
        });
        for how in [FreeFactor::Qr, FreeFactor::Cholesky] {
            let mut e = pb.eliminated_with(how).unwrap();
            time(&format!("{name}: eliminated {how:?} refactor+solve_into (storage reused)"), reps, || {
                e.refactor(&pb).unwrap();
                e.solve_into(&mut out).unwrap();
                black_box(out[0]);
            });
        }
    }
}
