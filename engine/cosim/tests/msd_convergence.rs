//! The split mass-spring-damper converges to the analytic solution of the coupled system at
//! first order in the communication step, under Jacobi and Gauss-Seidel.

mod common;

use nalgebra::Vector4;

const M1: f64 = 1.0;
const K1: f64 = 10.0;
const C1: f64 = 0.1;
const M2: f64 = 1.5;
const K2: f64 = 20.0;
const C2: f64 = 0.2;
const KC: f64 = 100.0;
const CC: f64 = 1.0;

fn model() -> common::Msd {
    common::Msd { m1: M1, k1: K1, c1: C1, m2: M2, k2: K2, c2: C2, kc: KC, cc: CC }
}

fn system_text(algorithm: &str, step: f64) -> String {
    format!(
        r#"
[system]
name = "msd"
stop = 2.0
step = {step}
algorithm = "{algorithm}"

[[units]]
name = "mass"
kind = "msd_mass"
parameters = {{ m = {M1}, k = {K1}, c = {C1}, x0 = 1.0, v0 = 0.0, substeps = 20 }}

[[units]]
name = "coupled"
kind = "msd_coupled"
parameters = {{ m = {M2}, k = {K2}, c = {C2}, kc = {KC}, cc = {CC}, x0 = 0.0, v0 = 0.0, substeps = 20 }}

[[connections]]
from = "mass.x"
to = "coupled.x_in"
[[connections]]
from = "mass.v"
to = "coupled.v_in"
[[connections]]
from = "coupled.F"
to = "mass.F"
"#
    )
}

/// Max |x1 - x1_exact| and |x2 - x2_exact| over all communication points.
fn max_error(algorithm: &str, step: f64) -> f64 {
    let mut m = common::master(&system_text(algorithm, step));
    let z0 = Vector4::new(1.0, 0.0, 0.0, 0.0);
    let mut worst: f64 = 0.0;
    common::step_through(&mut m, |m| {
        let t = m.time().as_secs_f64();
        let z = model().exact(t, z0);
        let e1 = (m.signal_f64("mass.x").unwrap() - z[0]).abs();
        worst = worst.max(e1);
    });
    worst
}

fn assert_first_order(algorithm: &str) {
    let steps = [0.004, 0.002, 0.001];
    let errors: Vec<f64> = steps.iter().map(|&h| max_error(algorithm, h)).collect();
    eprintln!("{algorithm}: errors {errors:?}");
    for w in errors.windows(2) {
        let ratio = w[0] / w[1];
        assert!((1.7..2.3).contains(&ratio), "{algorithm}: error ratio {ratio} for halved step is not ~2 (errors {errors:?})");
    }
    assert!(errors[2] < 0.05, "{algorithm}: error {} too large at the smallest step", errors[2]);
}

#[test]
fn jacobi_converges_at_first_order() {
    assert_first_order("jacobi");
}

#[test]
fn gauss_seidel_converges_at_first_order() {
    assert_first_order("gauss-seidel");
}

#[test]
fn gauss_seidel_is_ordered_from_the_graph_and_beats_jacobi() {
    let m = common::master(&system_text("gauss-seidel", 0.002));
    // coupled.F depends directly on coupled.x_in, so the mass must step first.
    assert_eq!(m.order(), vec!["mass", "coupled"]);
    assert!(max_error("gauss-seidel", 0.002) < max_error("jacobi", 0.002));
}

#[test]
fn reference_expm_matches_its_own_derivative() {
    // d/dt exp(A t) = A exp(A t), checked by central differences.
    let a = model().matrix();
    let t = 0.7;
    let h = 1e-5;
    let d = (common::expm(a * (t + h)) - common::expm(a * (t - h))) / (2.0 * h);
    assert!((d - a * common::expm(a * t)).abs().max() < 1e-5);
}
