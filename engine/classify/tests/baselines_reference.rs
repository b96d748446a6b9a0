//! The row-by-row baselines against naive full-matrix / recursive implementations
//! written independently here from the textbook definitions.

mod common;

use common::walk;
use mimic_classify::PathView;
use mimic_classify::baselines::{Scratch, discrete_frechet, dtw, lcss_length};
use proptest::prelude::*;
use std::collections::HashMap;

fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum::<f64>().sqrt()
}

/// Full-matrix DTW restricted to a predicate on cells; paths as vectors of points.
fn dtw_naive(a: &[Vec<f64>], b: &[Vec<f64>], allowed: impl Fn(usize, usize) -> bool) -> f64 {
    let (n, m) = (a.len(), b.len());
    let mut g = vec![vec![f64::INFINITY; m + 1]; n + 1];
    g[0][0] = 0.0;
    for i in 1..=n {
        for j in 1..=m {
            if allowed(i - 1, j - 1) {
                g[i][j] = dist(&a[i - 1], &b[j - 1]) + g[i - 1][j].min(g[i][j - 1]).min(g[i - 1][j - 1]);
            }
        }
    }
    g[n][m] / (n + m) as f64
}

/// Eiter-Mannila recursion with memoisation, straight from the definition.
fn frechet_naive(a: &[Vec<f64>], b: &[Vec<f64>]) -> f64 {
    fn c(i: usize, j: usize, a: &[Vec<f64>], b: &[Vec<f64>], memo: &mut HashMap<(usize, usize), f64>) -> f64 {
        if let Some(&v) = memo.get(&(i, j)) {
            return v;
        }
        let d = dist(&a[i], &b[j]);
        let v = match (i, j) {
            (0, 0) => d,
            (0, _) => c(0, j - 1, a, b, memo).max(d),
            (_, 0) => c(i - 1, 0, a, b, memo).max(d),
            _ => c(i - 1, j, a, b, memo).min(c(i - 1, j - 1, a, b, memo)).min(c(i, j - 1, a, b, memo)).max(d),
        };
        memo.insert((i, j), v);
        v
    }
    c(a.len() - 1, b.len() - 1, a, b, &mut HashMap::new())
}

/// Textbook LCSS table with a match predicate.
fn lcss_naive(n: usize, m: usize, matches: impl Fn(usize, usize) -> bool) -> usize {
    let mut t = vec![vec![0usize; m + 1]; n + 1];
    for i in 1..=n {
        for j in 1..=m {
            t[i][j] = if matches(i - 1, j - 1) { t[i - 1][j - 1] + 1 } else { t[i - 1][j].max(t[i][j - 1]) };
        }
    }
    t[n][m]
}

fn points(data: &[f64], d: usize) -> Vec<Vec<f64>> {
    data.chunks(d).map(<[f64]>::to_vec).collect()
}

fn pair() -> impl Strategy<Value = (usize, Vec<f64>, Vec<f64>)> {
    (1usize..4).prop_flat_map(|d| {
        (
            Just(d),
            (1usize..40).prop_flat_map(move |n| prop::collection::vec(-1.0f64..1.0, n * d)),
            (1usize..40).prop_flat_map(move |n| prop::collection::vec(-1.0f64..1.0, n * d)),
        )
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn dtw_matches_full_matrix((d, sa, sb) in pair(), window in 0.0f64..1.0) {
        let (a, b) = (walk(&sa, d), walk(&sb, d));
        let (pa, pb) = (points(&a, d), points(&b, d));
        let mut s = Scratch::default();
        let fast = dtw(PathView::new(&a, d).unwrap(), PathView::new(&b, d).unwrap(), window, &mut s).unwrap();
        // band of the documented definition, evaluated on the (short, long) orientation
        let (short, long) = if pa.len() <= pb.len() { (&pa, &pb) } else { (&pb, &pa) };
        let (n, m) = (short.len(), long.len());
        let slope = if n > 1 { (m - 1) as f64 / (n - 1) as f64 } else { (m - 1) as f64 };
        let w = (window * m as f64).max(slope).max(1.0);
        let naive = dtw_naive(short, long, |i, j| (j as f64 - i as f64 * slope).abs() <= w);
        prop_assert!((fast - naive).abs() <= 1e-12 * naive.max(1.0), "{fast} vs {naive}");
        // window 1 is unconstrained DTW
        let free = dtw(PathView::new(&a, d).unwrap(), PathView::new(&b, d).unwrap(), 1.0, &mut s).unwrap();
        let free_naive = dtw_naive(&pa, &pb, |_, _| true);
        prop_assert!((free - free_naive).abs() <= 1e-12 * free_naive.max(1.0));
        prop_assert!(free <= fast + 1e-12);
    }

    #[test]
    fn frechet_matches_recursion((d, sa, sb) in pair()) {
        let (a, b) = (walk(&sa, d), walk(&sb, d));
        let mut s = Scratch::with_capacity(8);
        let fast = discrete_frechet(PathView::new(&a, d).unwrap(), PathView::new(&b, d).unwrap(), &mut s).unwrap();
        prop_assert_eq!(fast, frechet_naive(&points(&a, d), &points(&b, d)));
        let back = discrete_frechet(PathView::new(&b, d).unwrap(), PathView::new(&a, d).unwrap(), &mut s).unwrap();
        prop_assert_eq!(fast, back);
    }

    #[test]
    fn lcss_matches_table((d, sa, sb) in pair(), eps in 0.05f64..2.0, tw in 0.0f64..1.0) {
        let (a, b) = (walk(&sa, d), walk(&sb, d));
        let (pa, pb) = (points(&a, d), points(&b, d));
        let (n, m) = (pa.len(), pb.len());
        let slope = if n > 1 { (m - 1) as f64 / (n - 1) as f64 } else { 0.0 };
        let delta = tw * n.max(m) as f64;
        let naive = lcss_naive(n, m, |i, j| {
            (j as f64 - i as f64 * slope).abs() <= delta && (0..d).all(|k| (pa[i][k] - pb[j][k]).abs() < eps)
        });
        let mut s = Scratch::default();
        let fast = lcss_length(PathView::new(&a, d).unwrap(), PathView::new(&b, d).unwrap(), eps, tw, &mut s).unwrap();
        prop_assert_eq!(fast, naive);
        prop_assert!(fast <= n.min(m));
    }
}

#[test]
fn identical_paths_have_zero_distance_and_full_lcss() {
    let a: Vec<f64> = (0..50).flat_map(|k| [k as f64, (k as f64).sin()]).collect();
    let p = PathView::new(&a, 2).unwrap();
    let mut s = Scratch::default();
    assert_eq!(dtw(p, p, 0.0, &mut s).unwrap(), 0.0);
    assert_eq!(discrete_frechet(p, p, &mut s).unwrap(), 0.0);
    assert_eq!(lcss_length(p, p, 1e-9, 0.0, &mut s).unwrap(), 50);
}
