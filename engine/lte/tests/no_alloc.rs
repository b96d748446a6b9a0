//! The replanning hot path allocates nothing: a counting global allocator watches
//! `set_target` + `solve_into` on factorized solvers, and a change of the constraint set
//! through `LteProblem::repin` + `WeightedSolver::refactor` / `EliminatedSolver::refactor`
//! once the storage has grown. (The counter counts the test's own thread only, so the tests
//! may run in parallel.)

mod common;

use common::helix;
use mimic_lte::{Constraint, CoopProblem, FreeFactor, LteProblem, LteSolver, OperatorSpec, QrBackend};

#[global_allocator]
static ALLOCATOR: mimic_alloc_count::CountingAllocator = mimic_alloc_count::CountingAllocator;

/// Allocations `f` makes on this thread.
fn allocations_during(f: impl FnOnce()) -> usize {
    mimic_alloc_count::allocations_during(f).0
}

#[test]
fn replanning_does_not_allocate() {
    let traj = helix(500);
    let mut pb = LteProblem::new(traj.clone(), OperatorSpec::laplacian()).unwrap();
    pb.pin(0, traj.point(0)).unwrap();
    let moving = pb.pin(250, &[0.0, 1.0, 2.0]).unwrap();
    pb.pin(499, traj.point(499)).unwrap();
    let vel = pb.add(Constraint::Velocity { index: 100, target: vec![0.0, 0.0, 1.0] }).unwrap();
    let mut out = vec![0.0; 1500];
    let mut solvers: Vec<(&str, Box<dyn LteSolver>)> = vec![
        ("weighted banded", Box::new(pb.weighted(1e6).unwrap())),
        ("weighted sparse", Box::new(pb.weighted_with(1e6, QrBackend::Sparse).unwrap())),
        ("eliminated qr", Box::new(pb.eliminated().unwrap())),
        ("eliminated cholesky", Box::new(pb.eliminated_with(FreeFactor::Cholesky).unwrap())),
    ];
    for (name, s) in solvers.iter_mut() {
        s.solve_into(&mut out).unwrap(); // warm
        let n = allocations_during(|| {
            for k in 0..10 {
                s.set_target(moving, &[k as f64 * 0.1, 1.0, 2.0]).unwrap();
                s.set_target(vel, &[0.0, k as f64, 1.0]).unwrap();
                s.solve_into(&mut out).unwrap();
            }
        });
        assert_eq!(n, 0, "{name}: {n} allocations in the replanning loop");
    }
    let mut coop = CoopProblem::new(vec![traj.clone(), traj.clone()], OperatorSpec::laplacian()).unwrap();
    coop.couple(0, 1, 1e6).unwrap();
    let id = coop.pin(0, 10, &[0.0, 0.0, 0.0]).unwrap();
    coop.pin(0, 400, &[1.0, 0.0, 0.0]).unwrap();
    let mut cs = coop.weighted(1e6).unwrap();
    let mut out2 = vec![0.0; 3000];
    cs.solve_into(&mut out2).unwrap();
    let n = allocations_during(|| {
        cs.set_target(id, &[0.5, 0.0, 0.0]).unwrap();
        cs.solve_into(&mut out2).unwrap();
    });
    assert_eq!(n, 0, "coop: {n} allocations");

    // A new constraint set every cycle (the planner's continuity hold): two, three or four
    // positional pins moving along the trajectory, refactorized in place.
    let mut pb = LteProblem::new(traj.clone(), OperatorSpec::laplacian()).unwrap();
    let (start, end) = (traj.point(0).to_vec(), traj.point(499).to_vec());
    let sets = |k: usize| -> Vec<(usize, Vec<f64>)> {
        let hold = 50 + 10 * k;
        let mut pins = vec![(hold, traj.point(hold).to_vec()), (hold + 1, traj.point(hold + 1).to_vec())];
        if k.is_multiple_of(2) {
            pins.push((300, vec![0.0, 1.0, 2.0 + k as f64 * 0.1]));
        }
        pins.push((499, end.clone()));
        pins
    };
    pb.repin(&[(0, &start[..]), (250, &[0.0, 1.0, 2.0][..]), (400, &[1.0; 3][..]), (499, &end[..])]).unwrap();
    let mut w = pb.weighted(1e6).unwrap();
    w.solve_into(&mut out).unwrap();
    let prepared: Vec<Vec<(usize, Vec<f64>)>> = (0..10).map(sets).collect();
    let views: Vec<Vec<(usize, &[f64])>> = prepared.iter().map(|set| set.iter().map(|(i, t)| (*i, &t[..])).collect()).collect();
    let mut cycle = || {
        for set in &views {
            pb.repin(set).unwrap();
            w.refactor(&pb, 1e6).unwrap();
            w.solve_into(&mut out).unwrap();
        }
    };
    cycle(); // the storage grows to the largest set once
    let n = allocations_during(cycle);
    assert_eq!(n, 0, "repin + refactor: {n} allocations for 10 new constraint sets");
    // And the last plan is the one a fresh problem gives.
    let mut fresh = LteProblem::new(traj.clone(), OperatorSpec::laplacian()).unwrap();
    for &(i, t) in views.last().unwrap() {
        fresh.pin(i, t).unwrap();
    }
    let mut expect = vec![0.0; 1500];
    fresh.weighted(1e6).unwrap().solve_into(&mut expect).unwrap();
    assert_eq!(out, expect, "repin + refactor gives the fresh problem's plan");
}

#[test]
fn eliminated_refactor_does_not_allocate_once_grown() {
    // The exact limit with a new pin set every cycle (the planner's continuity hold, method
    // "eliminated"), for both factorizations of the free part. After one cycle has grown the
    // storage, 10 re-pins + refactorizations allocate nothing, and the last plan is
    // bit-identical to a freshly built eliminated solver's.
    let traj = helix(500);
    let end = traj.point(499).to_vec();
    let prepared: Vec<Vec<(usize, Vec<f64>)>> = (0..10)
        .map(|k| {
            let hold = 40 + 13 * k;
            let mut pins = vec![(hold, traj.point(hold).to_vec())];
            if k % 3 != 0 {
                pins.push((hold + 1, traj.point(hold + 1).to_vec()));
            }
            pins.push((320, vec![0.2, 1.0, 2.0 + k as f64 * 0.1]));
            pins.push((499, end.clone()));
            pins
        })
        .collect();
    let views: Vec<Vec<(usize, &[f64])>> = prepared.iter().map(|set| set.iter().map(|(i, t)| (*i, &t[..])).collect()).collect();
    for how in [FreeFactor::Qr, FreeFactor::Cholesky] {
        let mut pb = LteProblem::new(traj.clone(), OperatorSpec::laplacian()).unwrap();
        pb.repin(&views[0]).unwrap();
        let mut s = pb.eliminated_with(how).unwrap();
        let mut out = vec![0.0; 1500];
        let mut cycle = || {
            for set in &views {
                pb.repin(set).unwrap();
                s.refactor(&pb).unwrap();
                s.solve_into(&mut out).unwrap();
            }
        };
        cycle();
        let n = allocations_during(cycle);
        assert_eq!(n, 0, "{how:?}: {n} allocations for 10 new pin sets");
        let mut fresh = LteProblem::new(traj.clone(), OperatorSpec::laplacian()).unwrap();
        for &(i, t) in views.last().unwrap() {
            fresh.pin(i, t).unwrap();
        }
        let mut expect = vec![0.0; 1500];
        fresh.eliminated_with(how).unwrap().solve_into(&mut expect).unwrap();
        assert_eq!(out, expect, "{how:?}: refactor gives the fresh solver's plan");
        for &(i, t) in views.last().unwrap() {
            assert_eq!(&out[3 * i..3 * i + 3], t, "{how:?}: pin {i} met exactly");
        }
    }
}

#[test]
fn a_failed_eliminated_refactor_refuses_to_solve_until_a_good_one() {
    // A velocity row and a general row that is twice it are dependent: the refactorization
    // fails, and the solver reports NotFactorized instead of handing out the stale plan.
    let traj = helix(20);
    let mut pb = LteProblem::new(traj.clone(), OperatorSpec::laplacian()).unwrap();
    pb.pin(0, traj.point(0)).unwrap();
    pb.pin(19, traj.point(19)).unwrap();
    let mut s = pb.eliminated().unwrap();
    let mut out = vec![0.0; 60];
    s.solve_into(&mut out).unwrap();
    let mut bad = LteProblem::new(traj.clone(), OperatorSpec::laplacian()).unwrap();
    bad.pin(0, traj.point(0)).unwrap();
    bad.add(Constraint::Velocity { index: 5, target: vec![0.0; 3] }).unwrap();
    let dt = traj.times()[5] - traj.times()[4];
    bad.add(Constraint::Linear { entries: vec![(4, -2.0 / dt), (5, 2.0 / dt)], target: vec![0.0; 3] }).unwrap();
    let err = s.refactor(&bad).unwrap_err();
    assert!(matches!(err, mimic_lte::LteError::DependentConstraints { id: 2 }), "{err}");
    assert!(matches!(s.solve_into(&mut out), Err(mimic_lte::LteError::NotFactorized)));
    s.refactor(&pb).unwrap();
    s.solve_into(&mut out).unwrap();
    assert_eq!(&out[57..60], traj.point(19));
}
