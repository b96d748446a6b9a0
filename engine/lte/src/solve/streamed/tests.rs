//! The two-ended kernel against the one-stream kernel: the same least-squares solution (to
//! rounding) for every operator, dimension, weight and split point, and the same errors; the
//! stencil fast path of the row sources against their general path: the same rows.

use super::rows::{Backward, ConstraintRow, Forward, RowSource, Stencil};
use super::{Split, solve_weighted_split};
use crate::operator::TermRows;
use crate::{Constraint, LteError, LteProblem, Operator, OperatorSpec, Trajectory, Umbrella};

fn curve(n: usize, m: usize) -> Trajectory {
    let mut p = Vec::with_capacity(n * m);
    for i in 0..n {
        let t = i as f64 / (n - 1) as f64;
        for d in 0..m {
            p.push((3.0 * t * (d as f64 + 1.0)).sin() + 0.3 * d as f64 * t * t);
        }
    }
    Trajectory::equitemporal(p, m, 0.01).unwrap()
}

fn specs() -> Vec<OperatorSpec> {
    vec![
        OperatorSpec::laplacian(),
        OperatorSpec::single(Operator::GraphLaplacian(Umbrella::ScaleDependent)),
        OperatorSpec::single(Operator::FiniteDifference { order: 1 }),
        OperatorSpec::single(Operator::FiniteDifference { order: 2 }),
        OperatorSpec::single(Operator::FiniteDifference { order: 3 }),
        OperatorSpec::single(Operator::FiniteDifference { order: 0 }).with(Operator::FiniteDifference { order: 2 }, 3.0),
        OperatorSpec::single(Operator::FiniteDifference { order: 1 }).with(Operator::GraphLaplacian(Umbrella::Uniform), 0.5),
    ]
}

/// Pins at both ends and two interior points (one of them at `near`, to put constraints on
/// both sides of and right at a split point), a velocity and an acceleration row.
fn problem(n: usize, m: usize, spec: OperatorSpec, near: usize) -> LteProblem {
    let reference = curve(n, m);
    let mut pb = LteProblem::new(reference.clone(), spec).unwrap();
    let shift = |i: usize, s: f64| -> Vec<f64> { (0..m).map(|d| reference.point(i)[d] + s * (d as f64 + 1.0)).collect() };
    pb.pin(0, &shift(0, 0.0)).unwrap();
    pb.pin(near, &shift(near, 0.4)).unwrap();
    pb.pin(2 * n / 3, &shift(2 * n / 3, -0.3)).unwrap();
    pb.pin(n - 1, &shift(n - 1, 0.2)).unwrap();
    pb.add(Constraint::Velocity { index: near + 1, target: vec![0.5; m] }).unwrap();
    pb.add(Constraint::Acceleration { index: n / 4, target: vec![-1.0; m] }).unwrap();
    pb
}

fn solve(pb: &LteProblem, omega: f64, split: Split) -> Vec<f64> {
    let mut out = vec![0.0; pb.reference().points().len()];
    assert!(solve_weighted_split(pb, omega, &mut out, split).unwrap());
    out
}

#[test]
fn two_ended_equals_one_stream_for_every_operator_split_and_dimension() {
    let n = 240;
    let mut worst = 0.0f64;
    for spec in specs() {
        for m in 1..=3 {
            for omega in [1e-2, 1.0, 1e6] {
                for h in [1, 2, 5, 79, 80, 81, 120, 200, 234, 237] {
                    let pb = problem(n, m, spec.clone(), 80);
                    let one = solve(&pb, omega, Split::Never);
                    let mut two = vec![0.0; one.len()];
                    if let Err(e) = solve_weighted_split(&pb, omega, &mut two, Split::At(h)) {
                        panic!("{spec:?} m={m} omega={omega} h={h}: {e}");
                    }
                    let scale = one.iter().fold(1.0f64, |a, v| a.max(v.abs()));
                    let gap = one.iter().zip(&two).fold(0.0f64, |a, (x, y)| a.max((x - y).abs())) / scale;
                    // L3 at Omega = 1e6 is the worst conditioned case here (2.8e-10).
                    // Measured: <= 1.7e-12 everywhere but L3 at Omega = 1e6 split next to the
                    // pin/velocity pair (1.9e-9; the worst conditioned system here).
                    let tol = if omega > 1e3 && format!("{spec:?}").contains("order: 3") { 1e-8 } else { 1e-11 };
                    assert!(gap < tol, "{spec:?} m={m} omega={omega} h={h}: gap {gap:.2e}");
                    worst = worst.max(gap);
                }
            }
        }
    }
    eprintln!("two-ended vs one-stream: worst relative gap {worst:.2e}");
}

#[test]
fn auto_split_agrees_with_one_stream() {
    for n in [super::SPLIT_MIN_N + 7, 40_007] {
        for spec in [OperatorSpec::laplacian(), OperatorSpec::single(Operator::FiniteDifference { order: 2 })] {
            let pb = problem(n, 3, spec, n / 2);
            let one = solve(&pb, 1e6, Split::Never);
            let auto = solve(&pb, 1e6, Split::Auto);
            let gap = one.iter().zip(&auto).fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
            let scale = one.iter().fold(1.0f64, |a, v| a.max(v.abs()));
            // L2 at n = 4e4 has cond ~ n^2 = 1.6e9; measured 1.2e-9 relative there.
            assert!(gap / scale < 1e-8, "n {n}: relative gap {:.2e}", gap / scale);
        }
    }
}

#[test]
fn an_underdetermined_problem_fails_with_either_kernel() {
    // L2 without constraints: constants and lines are free.
    let pb = LteProblem::new(curve(300, 2), OperatorSpec::single(Operator::FiniteDifference { order: 2 })).unwrap();
    for split in [Split::Never, Split::At(150)] {
        let mut out = vec![0.0; 600];
        let e = solve_weighted_split(&pb, 1e6, &mut out, split).unwrap_err();
        assert!(matches!(e, LteError::Underdetermined { .. }), "{split:?}: {e}");
    }
}

/// Regression: an acceleration constraint is parallel to an L2 operator row on the same three
/// points. Rotated after that row, its remainder is rounding noise; placed as a pivot it gave
/// a solution 0.1-1 off (both banded kernels). Reference: dense normal equations (n = 12,
/// well conditioned enough), compared through the least-squares residual and the solution.
#[test]
fn a_row_parallel_to_an_operator_row_is_dropped_not_placed_as_a_noise_pivot() {
    use crate::solve::LteSolver;
    let n = 12usize;
    let reference = curve(n, 1);
    let p = reference.points().to_vec();
    for acc in [3usize, 4, 6] {
        let mut pb = LteProblem::new(reference.clone(), OperatorSpec::single(Operator::FiniteDifference { order: 2 })).unwrap();
        pb.pin(0, &[0.0]).unwrap();
        pb.pin(n - 1, &[1.0]).unwrap();
        pb.add(Constraint::Acceleration { index: acc, target: vec![0.5] }).unwrap();
        let mut rows: Vec<(Vec<f64>, f64)> = Vec::new();
        for i in 0..n - 2 {
            let mut r = vec![0.0; n];
            (r[i], r[i + 1], r[i + 2]) = (1.0, -2.0, 1.0);
            rows.push((r, p[i] - 2.0 * p[i + 1] + p[i + 2]));
        }
        let mut r = vec![0.0; n];
        r[0] = 1.0;
        rows.push((r, 0.0));
        let mut r = vec![0.0; n];
        r[n - 1] = 1.0;
        rows.push((r, 1.0));
        let dt2 = 0.01f64 * 0.01;
        let mut r = vec![0.0; n];
        (r[acc - 1], r[acc], r[acc + 1]) = (1.0 / dt2, -2.0 / dt2, 1.0 / dt2);
        rows.push((r, 0.5));
        // Dense normal equations, Gauss-Jordan with partial pivoting.
        let mut a = vec![vec![0.0; n + 1]; n];
        for (r, b) in &rows {
            for i in 0..n {
                for j in 0..n {
                    a[i][j] += r[i] * r[j];
                }
                a[i][n] += r[i] * b;
            }
        }
        for c in 0..n {
            let piv = (c..n).max_by(|&x, &y| a[x][c].abs().total_cmp(&a[y][c].abs())).unwrap();
            a.swap(c, piv);
            for r2 in 0..n {
                if r2 != c {
                    let f = a[r2][c] / a[c][c];
                    let pivot_row = a[c].clone();
                    for (x, p) in a[r2].iter_mut().zip(&pivot_row).skip(c) {
                        *x -= f * p;
                    }
                }
            }
        }
        let dense: Vec<f64> = (0..n).map(|i| a[i][n] / a[i][i]).collect();
        let residual =
            |v: &[f64]| -> f64 { rows.iter().map(|(r, b)| (r.iter().zip(v).map(|(a, x)| a * x).sum::<f64>() - b).powi(2)).sum() };
        let banded = pb.weighted(1.0).unwrap().solve().unwrap();
        for (name, x) in [
            ("one stream", solve(&pb, 1.0, Split::Never)),
            ("two-ended", solve(&pb, 1.0, Split::At(3))),
            ("factorizing", banded.points().to_vec()),
        ] {
            let gap = x.iter().zip(&dense).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            let (rd, rx) = (residual(&dense), residual(&x));
            assert!(gap < 1e-6, "acc {acc} {name}: {gap:.2e} off the dense solution");
            assert!((rx - rd).abs() <= 1e-9 * rd, "acc {acc} {name}: residual {rx:.6e} vs {rd:.6e}");
        }
    }
}

/// The rows of one source, through the general path only or with the stencil runs taken
/// wherever offered: `(first column, coefficients, right-hand side)` in order.
type Rows = Vec<(usize, [f64; 5], [f64; 3])>;

/// Also returns how many rows came through the fast path.
fn rows_of(src: &mut impl RowSource, stencil: Option<&Stencil<'_, 5>>) -> (Rows, usize) {
    let (mut w, mut b, mut out, mut fast) = ([0.0; 5], [0.0; 3], Vec::new(), 0);
    loop {
        if let Some(st) = stencil {
            for _ in 0..src.stencil_run(st) {
                let j = src.stencil_row(st, &mut w, &mut b);
                out.push((j, w, b));
                fast += 1;
            }
        }
        match src.next(&mut w, &mut b).unwrap() {
            Some(j) => out.push((j, w, b)),
            None => return (out, fast),
        }
    }
}

#[test]
fn stencil_runs_give_the_rows_of_the_general_path_in_its_order() {
    let n = 40;
    let single = [
        Operator::GraphLaplacian(Umbrella::Uniform),
        Operator::FiniteDifference { order: 0 },
        Operator::FiniteDifference { order: 1 },
        Operator::FiniteDifference { order: 2 },
        Operator::FiniteDifference { order: 4 },
    ];
    for op in single {
        for near in [1, 7, 20, 21, 38] {
            let pb = problem(n, 3, OperatorSpec::single(op), near);
            let reference = pb.reference();
            let terms = TermRows::of(pb.operator(), reference).unwrap();
            assert!(Stencil::<5>::of(&terms).is_some(), "{op:?} has a constant stencil");
            let mut rows: Vec<ConstraintRow<'_>> =
                pb.constraints().iter().enumerate().map(|(id, c)| (c.coefficients(id, reference).unwrap(), c.target())).collect();
            for h in [0, 1, 5, n / 2, n - 6, n] {
                let (mut top, mut bottom): (Vec<_>, Vec<_>) = rows.iter().cloned().partition(|(c, _)| c[0].0 < h);
                top.sort_by_key(|(c, _)| c[0].0);
                bottom.sort_by_key(|(c, _)| std::cmp::Reverse(c[c.len() - 1].0));
                let st = Stencil::<5>::of(&terms);
                let forward = || Forward::new(&terms, &top, h, 1e6);
                let (general, _) = rows_of(&mut forward(), None);
                let (rows_fast, fast_top) = rows_of(&mut forward(), st.as_ref());
                assert_eq!(rows_fast, general, "{op:?} forward, h = {h}");
                assert!(!general.is_empty() || h == 0);
                let backward = || Backward::new(&terms, &bottom, h, n, 1e6);
                let (general, _) = rows_of(&mut backward(), None);
                let (rows_fast, fast_bottom) = rows_of(&mut backward(), st.as_ref());
                assert_eq!(rows_fast, general, "{op:?} backward, h = {h}");
                // Most operator rows take the fast path (all but the ends and the rows next to
                // constraint rows).
                if h == n / 2 {
                    assert!(fast_top > 5 && fast_bottom > 5, "{op:?}: {fast_top} {fast_bottom}");
                }
            }
            rows.clear();
        }
    }
    // Scale-dependent weights and stacked terms have no constant stencil: general path only.
    let pb = problem(n, 2, OperatorSpec::single(Operator::GraphLaplacian(Umbrella::ScaleDependent)), 7);
    assert!(Stencil::<5>::of(&TermRows::of(pb.operator(), pb.reference()).unwrap()).is_none());
    let stacked = OperatorSpec::single(Operator::FiniteDifference { order: 1 }).with(Operator::FiniteDifference { order: 2 }, 2.0);
    let pb = problem(n, 2, stacked, 7);
    assert!(Stencil::<5>::of(&TermRows::of(pb.operator(), pb.reference()).unwrap()).is_none());
}
