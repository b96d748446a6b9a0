//! Dahlquist's x' = -k x matches x0 exp(-k t) at the order of the unit's integrator.

mod common;

fn final_error(method: &str, step: f64) -> f64 {
    let text = format!(
        r#"
[system]
stop = 1.0
step = {step}
[[units]]
name = "d"
kind = "dahlquist"
parameters = {{ k = 2.0, x0 = 1.0, method = "{method}" }}
[[recorders]]
file = "d.csv"
variables = ["d.x"]
"#
    );
    let mut m = common::master(&text);
    let mut last = (0.0, 0.0);
    common::step_through(&mut m, |m| last = (m.time().as_secs_f64(), m.signal_f64("d.x").unwrap()));
    assert_eq!(last.0, 1.0, "integer time lands exactly on stop");
    (last.1 - (-2.0f64).exp()).abs()
}

fn observed_order(method: &str, steps: [f64; 3]) -> Vec<f64> {
    let e: Vec<f64> = steps.iter().map(|&h| final_error(method, h)).collect();
    e.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}

#[test]
fn explicit_euler_is_first_order() {
    for p in observed_order("euler", [0.01, 0.005, 0.0025]) {
        assert!((p - 1.0).abs() < 0.05, "observed order {p}");
    }
}

#[test]
fn rk4_is_fourth_order() {
    for p in observed_order("rk4", [0.1, 0.05, 0.025]) {
        assert!((p - 4.0).abs() < 0.15, "observed order {p}");
    }
}
