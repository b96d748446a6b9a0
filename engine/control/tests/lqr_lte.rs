//! LQR/LTE (Sec. 3.4.3): the appendix-B recursion against the batch optimum, its limiting
//! cases, the LTE replanner, state augmentation, and the Fig. 3.5 particle study.
use mimic_control::ControlError;
use mimic_control::lqr::finite_horizon;
use mimic_control::lqr_lte::tracker::lte_rls;
use mimic_control::lqr_lte::{CostAugmentedLqr, Horizon, LteReplanner, StateAugmentedLqr, Tracker, TrackerParams};
use mimic_control::particle::Particle;
use nalgebra::{DMatrix, DVector};

fn diag(v: &[f64]) -> DMatrix<f64> {
    DMatrix::from_diagonal(&DVector::from_column_slice(v))
}

/// Batch least squares over all `N` inputs: cost (3.17) with terminal state weights, states
/// by the true dynamics from `p0`. Independent of the recursion.
#[allow(clippy::too_many_arguments)]
fn batch_optimum(a: &DMatrix<f64>, b: &DMatrix<f64>, w: [&DMatrix<f64>; 4], p0: &[f64], hz: &Horizon) -> (Vec<f64>, f64) {
    let [q, r, l, m] = w;
    let (nx, nu) = (a.nrows(), b.ncols());
    let n = hz.u_hat.len() / nu;
    // p_i = Phi_i p0 + Gam_i u
    let mut phi = vec![DMatrix::identity(nx, nx)];
    let mut gam = vec![DMatrix::zeros(nx, n * nu)];
    for i in 0..n {
        let p = a * &phi[i];
        let mut g = a * &gam[i];
        g.view_mut((0, i * nu), (nx, nu)).copy_from(b);
        phi.push(p);
        gam.push(g);
    }
    // stacked residual rows: sqrt(W) (Gam u + Phi p0 - ref)
    let sqrt =
        |mat: &DMatrix<f64>| mat.clone().cholesky().map(|c| c.l().transpose()).unwrap_or_else(|| DMatrix::zeros(mat.nrows(), mat.ncols()));
    let (sq, sr, sl, sm) = (sqrt(q), sqrt(r), sqrt(l), sqrt(m));
    let rows = (n + 1) * 2 * nx + n * 2 * nu;
    let mut hm = DMatrix::zeros(rows, n * nu);
    let mut y = DMatrix::zeros(rows, 1);
    let p0v = DMatrix::from_column_slice(nx, 1, p0);
    let mut row = 0;
    for i in 0..=n {
        let s = hz.ref_scale.get(i).copied().unwrap_or(1.0).sqrt();
        for (wm, refs, f) in [(&sq, hz.p_hat, s), (&sl, hz.p_breve, 1.0)] {
            let rv = DMatrix::from_column_slice(nx, 1, &refs[i * nx..(i + 1) * nx]);
            hm.view_mut((row, 0), (nx, n * nu)).copy_from(&(wm * &gam[i] * f));
            y.view_mut((row, 0), (nx, 1)).copy_from(&(wm * (rv - &phi[i] * &p0v) * f));
            row += nx;
        }
        if i < n {
            for (wm, refs, f) in [(&sr, hz.u_hat, s), (&sm, hz.u_breve, 1.0)] {
                let rv = DMatrix::from_column_slice(nu, 1, &refs[i * nu..(i + 1) * nu]);
                hm.view_mut((row, i * nu), (nu, nu)).copy_from(&(wm * f));
                y.view_mut((row, 0), (nu, 1)).copy_from(&(wm * rv * f));
                row += nu;
            }
        }
    }
    let sol = (hm.transpose() * &hm).cholesky().unwrap().solve(&(hm.transpose() * &y));
    let res = &hm * &sol - &y;
    (sol.as_slice()[..nu].to_vec(), res.norm_squared())
}

struct Case {
    p_hat: Vec<f64>,
    u_hat: Vec<f64>,
    p_breve: Vec<f64>,
    u_breve: Vec<f64>,
    scale: Vec<f64>,
}

impl Case {
    fn horizon(&self) -> Horizon<'_> {
        Horizon { p_hat: &self.p_hat, u_hat: &self.u_hat, p_breve: &self.p_breve, u_breve: &self.u_breve, ref_scale: &self.scale }
    }
}

/// Two arbitrary (dynamically inconsistent) references for the particle over `n` steps.
fn case(n: usize, scaled: bool) -> Case {
    let f = |i: usize, a: f64, b: f64| (a * i as f64).sin() + b;
    Case {
        p_hat: (0..2 * (n + 1)).map(|i| f(i, 0.3, 0.1)).collect(),
        u_hat: (0..n).map(|i| f(i, 0.7, -0.2) * 5.0).collect(),
        p_breve: (0..2 * (n + 1)).map(|i| f(i, 0.2, 0.4) * 0.8).collect(),
        u_breve: (0..n).map(|i| f(i, 0.5, 0.3) * 3.0).collect(),
        scale: if scaled { (0..=n).map(|i| if i % 3 == 0 { 0.0 } else { 0.5 }).collect() } else { Vec::new() },
    }
}

#[test]
fn appendix_b_recursion_matches_batch_least_squares() {
    let pt = Particle::default();
    let (a, b) = (pt.a(), pt.b());
    // unequal weights: Y1 not symmetric, the general form is exercised
    let (q, r, l, m) = (diag(&[1e4, 1e3]), diag(&[1.0]), diag(&[3e3, 2e2]), diag(&[2.0]));
    let mut ctrl = CostAugmentedLqr::new(a.clone(), b.clone(), q.clone(), r.clone(), l.clone(), m.clone()).unwrap();
    let p0 = [0.2, -0.4];
    let mut worst: f64 = 0.0;
    for (n, scaled) in [(1, false), (5, false), (30, false), (30, true)] {
        let c = case(n, scaled);
        let mut u = [0.0];
        let cost = ctrl.control(&p0, &c.horizon(), &mut u).unwrap();
        let (ub, cb) = batch_optimum(&a, &b, [&q, &r, &l, &m], &p0, &c.horizon());
        let du = (u[0] - ub[0]).abs() / ub[0].abs().max(1.0);
        let dc = (cost - cb).abs() / cb.max(1.0);
        println!(
            "N = {n:2} scaled {scaled}: u0 {:.9} vs batch {:.9} (rel {du:.1e}), cost {cost:.6} vs {cb:.6} (rel {dc:.1e})",
            u[0], ub[0]
        );
        worst = worst.max(du).max(dc);
        // (3.18): u = C1 u^ + C2 u˘ + C3 dp^ + C4 dp˘ + c5
        let t = ctrl.input_terms(&c.horizon()).unwrap();
        let dph = DMatrix::from_column_slice(2, 1, &[p0[0] - c.p_hat[0], p0[1] - c.p_hat[1]]);
        let dpb = DMatrix::from_column_slice(2, 1, &[p0[0] - c.p_breve[0], p0[1] - c.p_breve[1]]);
        let u318 = &t.c1 * c.u_hat[0] + &t.c2 * c.u_breve[0] + &t.c3 * dph + &t.c4 * dpb + &t.c5;
        assert!((u318[(0, 0)] - u[0]).abs() < 1e-9 * u[0].abs().max(1.0), "(3.18) form {} vs {}", u318[(0, 0)], u[0]);
    }
    assert!(worst < 1e-8, "recursion vs batch: {worst:.2e}");
}

#[test]
fn limiting_cases_of_the_augmented_cost() {
    let pt = Particle::default();
    let (a, b) = (pt.a(), pt.b());
    let (q, r) = (diag(&[1e4, 1e3]), diag(&[1.0]));
    let n = 40;
    // L = M = 0: the standard LQR (3.9)-(3.11); a consistent reference and p^ = 0 makes it
    // the regulator u = K_0 p
    let zero = Case {
        p_hat: vec![0.0; 2 * (n + 1)],
        u_hat: vec![0.0; n],
        p_breve: vec![0.0; 2 * (n + 1)],
        u_breve: vec![0.0; n],
        scale: Vec::new(),
    };
    let lqr = finite_horizon(&a, &b, &q, &r, &q, n).unwrap();
    let mut plain = CostAugmentedLqr::new(a.clone(), b.clone(), q.clone(), r.clone(), DMatrix::zeros(2, 2), DMatrix::zeros(1, 1)).unwrap();
    let p = [0.3, -0.1];
    let mut u = [0.0];
    plain.control(&p, &zero.horizon(), &mut u).unwrap();
    let k0 = &lqr.gains[0];
    let u_lqr = k0[(0, 0)] * p[0] + k0[(0, 1)] * p[1];
    println!("L = M = 0: u {:.12} vs (3.11) {:.12}", u[0], u_lqr);
    assert!((u[0] - u_lqr).abs() < 1e-9 * u_lqr.abs());
    // Theorem 2: p^ = p˘ gives the standard LQR with Q + L, R + M
    let c = case(n, false);
    let same = Case { p_breve: c.p_hat.clone(), u_breve: c.u_hat.clone(), ..c };
    let mut aug = CostAugmentedLqr::new(a.clone(), b.clone(), q.clone(), r.clone(), q.clone(), r.clone()).unwrap();
    let mut doubled = CostAugmentedLqr::new(a, b, &q * 2.0, &r * 2.0, DMatrix::zeros(2, 2), DMatrix::zeros(1, 1)).unwrap();
    let (mut u1, mut u2) = ([0.0], [0.0]);
    aug.control(&p, &same.horizon(), &mut u1).unwrap();
    doubled.control(&p, &same.horizon(), &mut u2).unwrap();
    println!("p^ = p˘: u {:.12} vs LQR(Q + L, R + M) {:.12}", u1[0], u2[0]);
    assert!((u1[0] - u2[0]).abs() < 1e-9 * u2[0].abs().max(1.0));
}

#[test]
fn cost_augmentation_rejects_bad_input() {
    let pt = Particle::default();
    let d2 = diag(&[1.0, 1.0]);
    let d1 = diag(&[1.0]);
    let zero1 = DMatrix::zeros(1, 1);
    assert!(matches!(
        CostAugmentedLqr::new(pt.a(), pt.b(), d2.clone(), zero1.clone(), d2.clone(), zero1.clone()),
        Err(ControlError::NotPositiveDefinite(_))
    ));
    assert!(matches!(
        CostAugmentedLqr::new(pt.a(), pt.b(), d1.clone(), d1.clone(), d2.clone(), d1.clone()),
        Err(ControlError::Dimension { what: "Q", .. })
    ));
    let mut nan = pt.a();
    nan[(0, 1)] = f64::NAN;
    assert!(matches!(
        CostAugmentedLqr::new(nan, pt.b(), d2.clone(), d1.clone(), d2.clone(), d1.clone()),
        Err(ControlError::NonFinite("A"))
    ));
    let mut c = CostAugmentedLqr::new(pt.a(), pt.b(), d2.clone(), d1.clone(), d2, d1).unwrap();
    let mut u = [0.0];
    let empty = Horizon { p_hat: &[0.0, 0.0], u_hat: &[], p_breve: &[0.0, 0.0], u_breve: &[], ref_scale: &[] };
    assert!(matches!(c.control(&[0.0, 0.0], &empty, &mut u), Err(ControlError::Dimension { .. })), "horizon 0");
    let k = case(3, false);
    assert!(matches!(c.control(&[f64::NAN, 0.0], &k.horizon(), &mut u), Err(ControlError::NonFinite(_))));
    let short = Horizon { p_hat: &k.p_hat[..6], ..k.horizon() };
    assert!(matches!(c.control(&[0.0, 0.0], &short, &mut u), Err(ControlError::Dimension { what: "p_hat", .. })));
    assert!(matches!(Particle::new(0.0, 1.0, 1.0), Err(ControlError::Parameter(_))));
    assert!(matches!(Tracker::new(&[0.0; 10], TrackerParams { horizon: 0, ..TrackerParams::default() }), Err(ControlError::Parameter(_))));
}

#[test]
fn lte_replanner_is_minimum_acceleration_and_respects_pins_and_bounds() {
    // straight reference: delta = 0, the plan through pins is piecewise linear (min accel)
    let n = 11;
    let line: Vec<f64> = (0..n).map(|i| i as f64 * 0.1).collect();
    let mut r = LteReplanner::new(&line, 1).unwrap();
    r.pin(0, &[0.0]).unwrap();
    r.pin(n - 1, &[2.0]).unwrap();
    let plan = r.solve().unwrap().to_vec();
    for (i, x) in plan.iter().enumerate() {
        assert!((x - 0.2 * i as f64).abs() < 1e-12, "sample {i}: {x}");
    }
    // a shaped reference with only its ends pinned reproduces itself
    let shaped: Vec<f64> = (0..50).map(|i| (i as f64 * 0.2).sin()).collect();
    let mut s = LteReplanner::new(&shaped, 1).unwrap();
    s.pin(0, &[shaped[0]]).unwrap();
    s.pin(49, &[shaped[49]]).unwrap();
    let err = s.solve().unwrap().iter().zip(&shaped).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    assert!(err < 1e-10, "{err}");
    // against the dense eliminated solve with nalgebra, with a bound active
    let up: Vec<f64> = (0..50).map(|i| if (6..12).contains(&i) { 0.5 } else { f64::INFINITY }).collect();
    let lo = vec![f64::NEG_INFINITY; 50];
    s.pin(20, &[0.3]).unwrap();
    let active = s.solve_bounded(&lo, &up).unwrap();
    let plan = s.plan().to_vec();
    assert!(active > 0);
    assert!(plan.iter().zip(&up).all(|(x, u)| *x <= u + 1e-12));
    // dense reference: minimize |L x - delta| with the same fixed set
    let fixed: Vec<usize> = (0..50).filter(|&i| i == 0 || i == 49 || i == 20 || (plan[i] - up[i]).abs() < 1e-12).collect();
    let mut lm = DMatrix::zeros(48, 50);
    let mut d = DMatrix::zeros(48, 1);
    for i in 1..49 {
        lm[(i - 1, i - 1)] = -0.5;
        lm[(i - 1, i)] = 1.0;
        lm[(i - 1, i + 1)] = -0.5;
        d[(i - 1, 0)] = shaped[i] - 0.5 * (shaped[i - 1] + shaped[i + 1]);
    }
    let free: Vec<usize> = (0..50).filter(|i| !fixed.contains(i)).collect();
    let lf = DMatrix::from_fn(48, free.len(), |r, c| lm[(r, free[c])]);
    let mut rhs = d.clone();
    for &j in &fixed {
        for r in 0..48 {
            rhs[(r, 0)] -= lm[(r, j)] * plan[j];
        }
    }
    let xf = (lf.transpose() * &lf).cholesky().unwrap().solve(&(lf.transpose() * rhs));
    let diff = free.iter().enumerate().map(|(c, &i)| (xf[(c, 0)] - plan[i]).abs()).fold(0.0, f64::max);
    println!("banded eliminated LTE vs dense: {diff:.1e} ({active} samples on the bound)");
    assert!(diff < 1e-9);
    // fewer than two pins: a typed error, not a panic
    let mut t = LteReplanner::new(&line, 1).unwrap();
    t.pin(3, &[0.0]).unwrap();
    assert!(matches!(t.solve(), Err(ControlError::NotPositiveDefinite(_))));
    assert!(matches!(LteReplanner::new(&[0.0, 1.0], 1), Err(ControlError::Dimension { .. })));
    assert!(matches!(t.pin(99, &[0.0]), Err(ControlError::Dimension { .. })));
}

#[test]
#[allow(clippy::explicit_counter_loop)]
fn rls_matches_the_batch_lte_solution() {
    let n = 200;
    let reference: Vec<f64> = (0..n).map(|i| 0.5 * (1.0 - (i as f64 * 0.05).cos())).collect();
    let omega = 1e3;
    let mut rls = lte_rls(&reference, omega).unwrap();
    // measured past: the reference plus a growing offset
    let meas = |i: usize| reference[i] + 0.002 * i as f64;
    for i in 0..80 {
        rls.update_unit(i, omega, meas(i)).unwrap();
    }
    // batch weighted least squares of the same rows (dense, independent)
    let rows = (n - 2) + 2 + 80;
    let mut h = DMatrix::zeros(rows, n);
    let mut y = DMatrix::zeros(rows, 1);
    for i in 1..n - 1 {
        h[(i - 1, i - 1)] = -0.5;
        h[(i - 1, i)] = 1.0;
        h[(i - 1, i + 1)] = -0.5;
        y[(i - 1, 0)] = reference[i] - 0.5 * (reference[i - 1] + reference[i + 1]);
    }
    let mut row = n - 2;
    for (i, v) in [(n - 2, reference[n - 2]), (n - 1, reference[n - 1])].into_iter().chain((0..80).map(|i| (i, meas(i)))) {
        h[(row, i)] = omega;
        y[(row, 0)] = omega * v;
        row += 1;
    }
    let qr = h.clone().qr();
    let batch = qr.r().try_inverse().unwrap() * (qr.q().transpose() * &y);
    let diff = rls.solution().iter().zip(batch.iter()).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    // and the exact (eliminated) pins of the banded replanner
    let mut lte = LteReplanner::new(&reference, 1).unwrap();
    for i in 0..80 {
        lte.pin(i, &[meas(i)]).unwrap();
    }
    lte.pin(n - 2, &[reference[n - 2]]).unwrap();
    lte.pin(n - 1, &[reference[n - 1]]).unwrap();
    let exact = lte.solve().unwrap();
    let dexact = rls.solution().iter().zip(exact).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    println!("RLS (80 updates, n = {n}, omega = {omega}) vs batch QR: {diff:.2e}; vs eliminated pins: {dexact:.2e}");
    assert!(diff < 1e-8, "{diff}");
    assert!(dexact < 1e-3, "{dexact}");
    assert!(matches!(rls.update_unit(n, omega, 0.0), Err(ControlError::Dimension { .. })));
    assert!(matches!(rls.update(&[0.0; 3], 1.0), Err(ControlError::Dimension { .. })));
    assert!(matches!(rls.update_unit(0, omega, f64::NAN), Err(ControlError::Parameter(_))));
}

/// Second difference of the particle's positions minus the reference's (shape error).
fn shape_error(x: &[f64], xr: &[f64]) -> f64 {
    (1..x.len() - 1).map(|i| ((x[i + 1] - 2.0 * x[i] + x[i - 1]) - (xr[i + 1] - 2.0 * xr[i] + xr[i - 1])).abs()).sum()
}

#[test]
fn state_augmentation_keeps_the_local_shape_and_converges_slower() {
    let pt = Particle::default();
    let (a, b) = (pt.a(), pt.b());
    let (q, r) = (diag(&[1e4, 1e3]), diag(&[1.0]));
    let n = 800;
    let xr: Vec<f64> = (0..n + 3).map(|i| (i as f64 * 0.01 * 2.0).sin() * 0.5).collect();
    let (mut sr, mut ur) = (vec![0.0; 2 * (n + 3)], vec![0.0; n + 3]);
    pt.reference_from_positions(&xr, &mut sr, &mut ur).unwrap();
    let e = [1.0, -2.0, 1.0];
    let run = |fw: f64| {
        let ctrl = StateAugmentedLqr::new(&a, &b, &q, &r, &diag(&[fw, fw]), &e, 30).unwrap();
        let hl = ctrl.history_len();
        // start 0.1 m above the reference, at rest relative to it
        let mut hist: Vec<[f64; 2]> = vec![[sr[0] + 0.1, sr[1]]; hl];
        let mut xs = vec![hist[0][0]];
        let (mut s, mut s_ref) = (vec![0.0; ctrl.state_len()], vec![0.0; ctrl.state_len()]);
        let (mut h, mut hr) = (vec![0.0; 2 * hl], vec![0.0; 2 * hl]);
        let mut settle = None;
        for k in 0..n {
            for j in 0..hl {
                h[2 * j..2 * j + 2].copy_from_slice(&hist[j]);
                let kr = k.saturating_sub(j); // reference index k - j, clamped at the start
                hr[2 * j..2 * j + 2].copy_from_slice(&sr[2 * kr..2 * kr + 2]);
            }
            ctrl.augmented_state(&h, &mut s).unwrap();
            ctrl.augmented_state(&hr, &mut s_ref).unwrap();
            let mut u = [0.0];
            ctrl.control(&s, &s_ref, &ur[k..k + 1], &mut u).unwrap();
            let next = pt.step(hist[0], u[0]);
            hist.rotate_right(1);
            hist[0] = next;
            xs.push(next[0]);
            let err = (next[0] - xr[k + 1]).abs();
            if err > 0.005 {
                settle = None;
            } else if settle.is_none() {
                settle = Some(k + 1);
            }
        }
        let final_err = (xs[n] - xr[n]).abs();
        (shape_error(&xs[..120], &xr[..120]), settle.unwrap_or(n), final_err)
    };
    for fw in [1e8, 1e10] {
        let (sh, t, f) = run(fw);
        println!("F = {fw:.0e}: shape error {sh:.4e}, settles at step {t}, final {f:.1e}");
    }
    let (shape0, t0, f0) = run(0.0);
    let (shape1, t1, f1) = run(1e9);
    println!(
        "state augmentation: F = 0: shape error {shape0:.4e}, settles (< 5 mm) at step {t0}, final {f0:.1e}; F = 1e9: shape error {shape1:.4e}, settles at {t1}, final {f1:.1e}"
    );
    assert!(f0 < 1e-3 && f1 < 1e-3, "both converge");
    assert!(shape1 < 0.7 * shape0, "F keeps the reference's second differences");
    assert!(t1 > t0, "and converges slower (the thesis' trade-off)");
}
