//! Cooperative manipulation (Sec. 2.8, Fig. 2.7): coupled agents keep their offsets while only
//! one of them is constrained.

mod common;

use common::helix;
use mimic_lte::{CoopProblem, LteError, OperatorSpec, Trajectory};

fn shifted(t: &Trajectory, s: [f64; 3]) -> Trajectory {
    let p = t.points().chunks(3).flat_map(|p| [p[0] + s[0], p[1] + s[1], p[2] + s[2]]).collect();
    Trajectory::new(p, t.times().to_vec(), 3).unwrap()
}

fn max_offset_error(a: &Trajectory, b: &Trajectory, ra: &Trajectory, rb: &Trajectory) -> f64 {
    let mut e: f64 = 0.0;
    for i in 0..a.len() {
        for d in 0..3 {
            let want = ra.point(i)[d] - rb.point(i)[d];
            e = e.max((a.point(i)[d] - b.point(i)[d] - want).abs());
        }
    }
    e
}

#[test]
fn two_agents_keep_their_distance_while_one_is_dragged() {
    let a = helix(1000);
    let b = shifted(&a, [0.0, 0.0, 0.5]);
    let mut pb = CoopProblem::new(vec![a.clone(), b.clone()], OperatorSpec::laplacian()).unwrap();
    pb.couple(0, 1, 1e6).unwrap();
    pb.pin(0, 0, a.point(0)).unwrap();
    let drag = pb.pin(0, 500, &[2.0, 1.0, 3.0]).unwrap();
    pb.pin(0, 999, a.point(999)).unwrap();
    let mut s = pb.weighted(1e6).unwrap();
    let out = s.solve().unwrap();
    let err = max_offset_error(&out[0], &out[1], &a, &b);
    eprintln!("two agents: max offset error {err:.2e}");
    assert!(err < 1e-8, "{err}");
    // The unconstrained agent moved with the dragged one.
    assert!((out[1].point(500)[0] - 2.0).abs() < 1e-6);
    // Replanning the drag keeps the distance too.
    s.set_target(drag, &[-1.0, 0.0, 2.0]).unwrap();
    let out = s.solve().unwrap();
    assert!(max_offset_error(&out[0], &out[1], &a, &b) < 1e-8);
    assert!((out[0].point(500)[0] + 1.0).abs() < 1e-6);
}

#[test]
fn three_agents_keep_all_pairwise_distances() {
    let a = helix(400);
    let b = shifted(&a, [0.3, 0.0, 0.0]);
    let c = shifted(&a, [0.0, 0.3, 0.1]);
    let mut pb = CoopProblem::new(vec![a.clone(), b.clone(), c.clone()], OperatorSpec::laplacian()).unwrap();
    for (x, y) in [(0, 1), (0, 2), (1, 2)] {
        pb.couple(x, y, 1e6).unwrap();
    }
    pb.pin(2, 0, &[0.0, 0.0, 0.0]).unwrap();
    pb.pin(2, 399, &[1.0, 1.0, 1.0]).unwrap();
    let out = pb.weighted(1e6).unwrap().solve().unwrap();
    let refs = [&a, &b, &c];
    for (x, y) in [(0, 1), (0, 2), (1, 2)] {
        let e = max_offset_error(&out[x], &out[y], refs[x], refs[y]);
        assert!(e < 1e-8, "agents {x},{y}: {e}");
    }
    assert!((out[2].point(399)[0] - 1.0).abs() < 1e-6);
}

#[test]
fn coupling_errors_are_typed() {
    let a = helix(50);
    let short = helix(40);
    assert!(matches!(
        CoopProblem::new(vec![a.clone(), short], OperatorSpec::laplacian()),
        Err(LteError::AgentShapeMismatch { agent: 1, .. })
    ));
    let mut pb = CoopProblem::new(vec![a.clone(), a.clone()], OperatorSpec::laplacian()).unwrap();
    assert!(matches!(pb.couple(0, 0, 1.0), Err(LteError::InvalidParameter { .. })));
    assert!(matches!(pb.couple(0, 2, 1.0), Err(LteError::IndexOutOfRange { index: 2, len: 2, .. })));
    assert!(matches!(pb.couple(0, 1, -1.0), Err(LteError::InvalidWeight { .. })));
    pb.couple(0, 1, 1.0).unwrap();
    assert!(matches!(pb.couple(1, 0, 1.0), Err(LteError::DuplicateConstraint { .. })));
    assert!(matches!(pb.pin(3, 0, &[0.0; 3]), Err(LteError::IndexOutOfRange { .. })));
}

/// The coupled system of Sec. 2.8 assembled densely from the thesis' block matrix
/// `[L 0; 0 L; w_c P_- w_c P_+; w P_bar 0]` and solved by nalgebra's SVD least squares.
#[test]
fn coupled_solve_matches_a_dense_block_reference() {
    let n = 30;
    let a = helix(n);
    let b = shifted(&a, [0.2, -0.1, 0.4]);
    let (wc, w) = (1e3, 1e3);
    let mut pb = CoopProblem::new(vec![a.clone(), b.clone()], OperatorSpec::laplacian()).unwrap();
    pb.couple(0, 1, wc).unwrap();
    pb.pin(0, 0, &[0.0, 0.0, 0.0]).unwrap();
    pb.pin(0, 29, &[1.0, 2.0, 3.0]).unwrap();
    pb.pin(1, 15, &[0.5, 0.5, 0.5]).unwrap();
    let got = pb.weighted(w).unwrap().solve().unwrap();
    // Dense reference, agent-major unknowns.
    let lap = |i: usize, j: usize| -> f64 {
        if i == j {
            1.0
        } else if (i as i64 - j as i64).abs() == 1 {
            -1.0 / if i == 0 || i == n - 1 { 1.0 } else { 2.0 }
        } else {
            0.0
        }
    };
    let rows = 2 * n + n + 3;
    let mut m = nalgebra::DMatrix::<f64>::zeros(rows, 2 * n);
    let mut rhs = nalgebra::DMatrix::<f64>::zeros(rows, 3);
    for (k, t) in [&a, &b].iter().enumerate() {
        for i in 0..n {
            for j in 0..n {
                m[(k * n + i, k * n + j)] = lap(i, j);
                for d in 0..3 {
                    rhs[(k * n + i, d)] += lap(i, j) * t.point(j)[d];
                }
            }
        }
    }
    for i in 0..n {
        m[(2 * n + i, i)] = wc;
        m[(2 * n + i, n + i)] = -wc;
        for d in 0..3 {
            rhs[(2 * n + i, d)] = wc * (a.point(i)[d] - b.point(i)[d]);
        }
    }
    for (r, (agent, i, c)) in [(0usize, 0usize, [0.0, 0.0, 0.0]), (0, 29, [1.0, 2.0, 3.0]), (1, 15, [0.5, 0.5, 0.5])].iter().enumerate() {
        m[(3 * n + r, agent * n + i)] = w;
        for d in 0..3 {
            rhs[(3 * n + r, d)] = w * c[d];
        }
    }
    let x = m.svd(true, true).solve(&rhs, 1e-14).unwrap();
    let mut err: f64 = 0.0;
    for (k, t) in got.iter().enumerate() {
        for i in 0..n {
            for d in 0..3 {
                err = err.max((t.point(i)[d] - x[(k * n + i, d)]).abs());
            }
        }
    }
    eprintln!("coupled banded QR vs dense SVD reference: {err:.2e}");
    assert!(err < 1e-8, "{err}");
}
