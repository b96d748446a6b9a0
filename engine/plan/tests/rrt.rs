//! Laplacian-RRT* and RRT* (Sec. 2.9.3): the qualitative results of Fig. 2.14-2.18 and
//! Table 2.2 with measured numbers, the metric against an independent LTE solve,
//! reproducibility, the user validity check, and the parry3d certificate of every path.

#![allow(clippy::needless_range_loop)] // coordinate loops over several buffers read best indexed

mod common;

use mimic_lte::{LteProblem, LteSolver, Operator, OperatorSpec};
use mimic_plan::collide::ParryScene;
use mimic_plan::rrt::{AlwaysValid, LaplacianParams, LteMetric, RrtStarParams, laplacian_rrt_star, rrt_star};

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// (2.37) equals `w1 ||L1 E||^2 + w2 ||L2 E||^2`, and the continuation coefficients give the
/// same next point as a full weighted LTE solve (Omega = 1e6) with the branch and goal pinned.
#[test]
fn metric_and_continuation_match_an_independent_lte_solve() {
    let (reference, _) = common::sinusoid_scene();
    let (n, m) = (reference.len(), 2);
    let metric = LteMetric::new(&reference, 0.1, 1.0, 3).unwrap();
    assert_eq!(metric.d_sum(reference.points()).unwrap(), 0.0);
    // A perturbed path.
    let path: Vec<f64> = reference.points().iter().enumerate().map(|(k, v)| v + 0.01 * ((k * 7919 % 13) as f64 - 6.0) / 6.0).collect();
    let e: Vec<f64> = path.iter().zip(reference.points()).map(|(a, b)| a - b).collect();
    let mut l1 = 0.0;
    let mut l2 = 0.0;
    for i in 1..n {
        for k in 0..m {
            l1 += (e[i * m + k] - e[(i - 1) * m + k]).powi(2);
            if i >= 2 {
                l2 += (e[i * m + k] - 2.0 * e[(i - 1) * m + k] + e[(i - 2) * m + k]).powi(2);
            }
        }
    }
    let d = metric.d_sum(&path).unwrap();
    assert!((d - (0.1 * l1 + l2)).abs() < 1e-14, "{d} vs {}", 0.1 * l1 + l2);

    // Continuation at l = 20 against a weighted LTE solve of the whole path.
    let l = 20;
    let spec = OperatorSpec::stacked(vec![
        (Operator::FiniteDifference { order: 1 }, 0.1f64.sqrt()),
        (Operator::FiniteDifference { order: 2 }, 1.0),
    ]);
    let mut problem = LteProblem::new(reference.clone(), spec).unwrap();
    for i in 0..=l {
        problem.pin(i, &path[i * m..(i + 1) * m]).unwrap();
    }
    problem.pin(n - 1, reference.point(n - 1)).unwrap();
    let solved = problem.weighted(1e6).unwrap().solve().unwrap();
    let mut out = [0.0; 2];
    for k in 1..=3 {
        metric.continuation(l, k, &path[l * m..(l + 1) * m], Some(&path[(l - 1) * m..l * m]), &mut out);
        for c in 0..m {
            let err = (out[c] - solved.point(l + k)[c]).abs();
            assert!(err < 1e-6, "k = {k}: continuation off by {err}");
        }
    }
}

/// Fig. 2.14 / 2.15 / Table 2.2: the biased version's `d_sum` is orders of magnitude lower
/// than the unbiased one's, and it is found in fewer iterations. 10 seeds each (the figure
/// example runs 30).
#[test]
fn biased_cost_is_orders_of_magnitude_lower_and_found_earlier() {
    let (reference, scene) = common::sinusoid_scene();
    let parry = ParryScene::new(scene.obstacles(), 2).unwrap();
    let (mut biased, mut unbiased) = (Vec::new(), Vec::new());
    let (mut it_b, mut it_u) = (Vec::new(), Vec::new());
    for seed in 0..10 {
        let b = laplacian_rrt_star(&reference, &scene, &LaplacianParams::biased(10_000, 0.05, seed), &mut AlwaysValid)
            .expect("biased run finds a path");
        let u = laplacian_rrt_star(&reference, &scene, &LaplacianParams::unbiased(5000, 0.05, 0.08, seed), &mut AlwaysValid)
            .expect("unbiased run finds a path");
        for r in [&b, &u] {
            assert!(parry.clearance(r.path.points()) > 0.0);
            assert_eq!(r.path.point(0), reference.point(0));
            assert_eq!(r.path.point(59), reference.point(59));
        }
        biased.push(b.d_sum);
        unbiased.push(u.d_sum);
        it_b.push(b.stats.first_solution_iteration.unwrap() as f64);
        it_u.push(u.stats.first_solution_iteration.unwrap() as f64);
    }
    let (mb, mu) = (median(biased.clone()), median(unbiased.clone()));
    println!(
        "d_sum median biased {mb:.3e} (max {:.3e}), unbiased {mu:.3e} (min {:.3e}); ratio {:.0}; \
         first solution median iteration biased {}, unbiased {}",
        biased.iter().cloned().fold(0.0, f64::max),
        unbiased.iter().cloned().fold(f64::INFINITY, f64::min),
        mu / mb,
        median(it_b.clone()),
        median(it_u.clone())
    );
    assert!(mu / mb > 100.0, "ratio {}", mu / mb);
    assert!(median(it_b) < median(it_u));
}

/// Fig. 2.17: on a straight reference Laplacian-RRT* and RRT* find nearly the same path (both
/// pass the disc on the same, shorter side, and the paths stay close).
#[test]
fn straight_reference_laplacian_rrt_star_resembles_rrt_star() {
    let (reference, scene) = common::straight_scene();
    let lap = laplacian_rrt_star(&reference, &scene, &LaplacianParams::biased(10_000, 0.05, 3), &mut AlwaysValid).unwrap();
    let rrt = rrt_star(
        reference.point(0),
        reference.point(49),
        &scene,
        &RrtStarParams { iterations: 10_000, step: 0.05, gamma: 1.0, near_radius: 0.15, goal_bias: 0.05, seed: 3 },
        &mut AlwaysValid,
    )
    .unwrap();
    // Hausdorff distance between the polylines (sampled 20x finer).
    let dense = |p: &[f64]| -> Vec<[f64; 2]> {
        let mut out = Vec::new();
        for w in p.chunks_exact(2).collect::<Vec<_>>().windows(2) {
            for s in 0..20 {
                let t = s as f64 / 20.0;
                out.push([w[0][0] + t * (w[1][0] - w[0][0]), w[0][1] + t * (w[1][1] - w[0][1])]);
            }
        }
        out
    };
    let (a, b) = (dense(lap.path.points()), dense(&rrt.path));
    let one_way = |a: &[[f64; 2]], b: &[[f64; 2]]| {
        a.iter()
            .map(|p| b.iter().map(|q| ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt()).fold(f64::INFINITY, f64::min))
            .fold(0.0, f64::max)
    };
    let hausdorff = one_way(&a, &b).max(one_way(&b, &a));
    let peak = |p: &[[f64; 2]]| p.iter().map(|q| q[1]).fold(f64::NEG_INFINITY, f64::max);
    println!("straight: Hausdorff {hausdorff:.4}, peak y Laplacian {:.4}, RRT* {:.4}, RRT* length {:.4}", peak(&a), peak(&b), rrt.length);
    assert!(peak(&a) > 0.05 && peak(&b) > 0.05, "both pass above the disc");
    assert!(hausdorff < 0.06, "Hausdorff {hausdorff}");
}

/// Fig. 2.18: share of rewiring operations (Parent + Rewire) per new node. RRT* rewires most;
/// the unbiased Laplacian-RRT* (Alg. 6 as printed, radius Near sets) far less, the biased one
/// with the default reduced rewiring (one node of least offset) barely at all. Measured (seed
/// 1): RRT* 1.57, unbiased 0.48, biased 0.14 (no parent change at all), docs/planning.md.
#[test]
fn rewiring_share_falls_with_the_bias() {
    let (reference, scene) = common::sinusoid_scene();
    let biased = laplacian_rrt_star(&reference, &scene, &LaplacianParams::biased(10_000, 0.05, 1), &mut AlwaysValid).unwrap();
    let unbiased = laplacian_rrt_star(&reference, &scene, &LaplacianParams::unbiased(5000, 0.05, 0.08, 1), &mut AlwaysValid).unwrap();
    let rrt = rrt_star(
        reference.point(0),
        reference.point(59),
        &scene,
        &RrtStarParams { iterations: 5000, step: 0.05, gamma: 1.0, near_radius: 0.15, goal_bias: 0.05, seed: 1 },
        &mut AlwaysValid,
    )
    .unwrap();
    let (r, u, b) = (rrt.stats.rewiring_share(), unbiased.stats.rewiring_share(), biased.stats.rewiring_share());
    for (name, st) in [("RRT*", &rrt.stats), ("unbiased", &unbiased.stats), ("biased", &biased.stats)] {
        println!(
            "rewiring share {name}: parent {:.3}, rewire {:.3}, total {:.3} ({} nodes)",
            st.parent_rewires as f64 / st.nodes_added as f64,
            st.rewires as f64 / st.nodes_added as f64,
            st.rewiring_share(),
            st.nodes_added
        );
    }
    assert!(u < 0.5 * r, "unbiased share {u} vs RRT* {r}");
    assert!(b < 0.2 * r, "biased share {b} vs RRT* {r}");
    assert!(biased.stats.parent_rewires as f64 / (biased.stats.nodes_added as f64) < 0.01, "biased parent changes");
}

/// Same seed, same result bit for bit; another seed, another tree.
#[test]
fn planning_is_seeded_and_reproducible() {
    let (reference, scene) = common::sinusoid_scene();
    let run = |seed| laplacian_rrt_star(&reference, &scene, &LaplacianParams::biased(3000, 0.05, seed), &mut AlwaysValid).unwrap();
    let (a, b, c) = (run(5), run(5), run(6));
    assert_eq!(a.path.points(), b.path.points());
    assert_eq!(a.tree.positions(), b.tree.positions());
    assert_ne!(a.tree.positions(), c.tree.positions());
}

/// The user validity check vetoes segments: forbidding `y > 0.05` forces the path below the
/// disc (which it would otherwise pass above).
#[test]
fn validity_check_vetoes_segments() {
    let (reference, scene) = common::straight_scene();
    let mut calls = 0usize;
    let mut below = |_: &[f64], to: &[f64], _: usize| {
        calls += 1;
        to[1] <= 0.05
    };
    let r = laplacian_rrt_star(&reference, &scene, &LaplacianParams::biased(20_000, 0.05, 2), &mut below).unwrap();
    let max_y = r.path.points().chunks_exact(2).map(|p| p[1]).fold(f64::NEG_INFINITY, f64::max);
    let min_y = r.path.points().chunks_exact(2).map(|p| p[1]).fold(f64::INFINITY, f64::min);
    println!("vetoed run: y in [{min_y:.3}, {max_y:.3}], {calls} validity calls");
    assert!(max_y <= 0.05 && min_y < -0.1);
    assert!(calls > 0);
}

/// A reference that needs no detour is followed up to the exploration offsets.
#[test]
fn free_reference_is_followed_closely() {
    let (reference, _) = common::sinusoid_scene();
    let scene = mimic_plan::rrt::Scene::new(vec![], &[-0.1, -0.5], &[1.1, 0.5], 0.0).unwrap();
    let r = laplacian_rrt_star(&reference, &scene, &LaplacianParams::biased(200, 0.05, 0), &mut AlwaysValid).unwrap();
    let dev = r.path.points().iter().zip(reference.points()).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    println!("free reference: d_sum {:.3e}, max deviation {dev:.3e}", r.d_sum);
    // Only the tiny exploration offsets (alpha_r <= phi_r 200^kappa_r = 2.8e-3) remain.
    assert!(r.d_sum < 1e-5 && dev < 1e-2, "{} {dev}", r.d_sum);
}

/// Fig. 2.18, the two readings of "Reduced rewiring": the default `Rewiring::NearestOnly` (one
/// node of least offset) against `Rewiring::Reduced` (a k-nearest Near set): the default never
/// changes the parent Nearest gave and rewires far less, with a `d_sum` of the same order
/// (seed 1: 2.34e-4 vs 1.82e-4; seed 0 in the scaling example: 2.00e-4 vs 1.90e-4; the
/// biased-vs-unbiased gap of Table 2.2 is orders of magnitude).
#[test]
fn nearest_only_rewiring_barely_rewires() {
    let (reference, scene) = common::sinusoid_scene();
    let near = laplacian_rrt_star(
        &reference,
        &scene,
        &LaplacianParams { rewiring: mimic_plan::rrt::Rewiring::Reduced, ..LaplacianParams::biased(10_000, 0.05, 1) },
        &mut AlwaysValid,
    )
    .unwrap();
    let one = laplacian_rrt_star(&reference, &scene, &LaplacianParams::biased(10_000, 0.05, 1), &mut AlwaysValid).unwrap();
    assert!(one.stats.rewires > 0, "the default still rewires (index id + 1)");
    let per = |s: &mimic_plan::rrt::PlanStats, x: usize| x as f64 / s.nodes_added as f64;
    let (pn, rn) = (per(&near.stats, near.stats.parent_rewires), per(&near.stats, near.stats.rewires));
    let (po, ro) = (per(&one.stats, one.stats.parent_rewires), per(&one.stats, one.stats.rewires));
    println!("Near sets: parent {pn:.3} rewire {rn:.3} d_sum {:.4e}", near.d_sum);
    println!("nearest only: parent {po:.3} rewire {ro:.3} d_sum {:.4e}", one.d_sum);
    assert!(po < 0.01, "parent changes per node {po}");
    assert!(ro < 0.5 * rn, "rewires per node {ro} vs {rn}");
    assert!(one.d_sum <= 2.0 * near.d_sum, "d_sum {} vs {}", one.d_sum, near.d_sum);
}
