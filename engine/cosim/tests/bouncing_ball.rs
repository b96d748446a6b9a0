//! Early return: the bouncing ball's impacts land on the analytic times when the unit may
//! return early, and up to a step late when it may not.

mod common;

const G: f64 = 9.81;
const E: f64 = 0.8;
const H0: f64 = 1.0;

/// t1 = sqrt(2 h0 / g); t_{k+1} = t_k + 2 e^k v1 / g with v1 = g t1.
fn analytic_impacts(n: usize) -> Vec<f64> {
    let t1 = (2.0 * H0 / G).sqrt();
    let v1 = G * t1;
    let mut t = vec![t1];
    for k in 1..n {
        t.push(t[k - 1] + 2.0 * E.powi(k as i32) * v1 / G);
    }
    t
}

/// Impact times seen by the master (the `last_impact` output each time `impacts` grows).
fn simulated_impacts(early_return: bool, with_partner: bool) -> (Vec<f64>, u64) {
    let partner = if with_partner {
        r#"
[[units]]
name = "echo"
kind = "feedthrough"
[[connections]]
from = "ball.h"
to = "echo.u"
"#
    } else {
        ""
    };
    let text = format!(
        r#"
[system]
stop = 3.0
step = 0.01
early_return = {early_return}
[[units]]
name = "ball"
kind = "bouncing_ball"
parameters = {{ h0 = {H0}, g = {G}, e = {E} }}
{partner}
[[recorders]]
file = "ball.csv"
variables = ["ball.*"]
"#
    );
    let mut m = common::master(&text);
    let dir = common::temp_dir(&format!("ball-{early_return}-{with_partner}"));
    let summary = m.run(&dir, false).expect("run");
    let (header, rows) = common::read_csv(&dir.join("ball.csv"));
    let col = |name: &str| header.iter().position(|h| h.starts_with(name)).unwrap();
    let (ci, cl) = (col("ball.impacts"), col("ball.last_impact"));
    let mut out = Vec::new();
    let mut count = 0.0;
    for r in rows {
        if r[ci] > count {
            count = r[ci];
            out.push(r[cl]);
        }
    }
    (out, summary.early_returns)
}

#[test]
fn early_return_puts_impacts_on_the_analytic_times() {
    let expected = analytic_impacts(6);
    let (got, early) = simulated_impacts(true, false);
    assert!(early >= 6, "the ball returned early {early} times");
    for (g, e) in got.iter().zip(&expected) {
        assert!((g - e).abs() < 1e-8, "impact at {g}, analytic {e}");
    }
}

#[test]
fn early_return_rolls_back_the_other_units() {
    let expected = analytic_impacts(6);
    let (got, _) = simulated_impacts(true, true);
    for (g, e) in got.iter().zip(&expected) {
        assert!((g - e).abs() < 1e-8, "impact at {g}, analytic {e} (with a second unit rolled back)");
    }
}

#[test]
fn without_early_return_impacts_are_late_by_up_to_a_step() {
    let expected = analytic_impacts(6);
    let (on, _) = simulated_impacts(true, false);
    let (off, early) = simulated_impacts(false, false);
    assert_eq!(early, 0);
    let err = |v: &[f64]| v.iter().zip(&expected).map(|(g, e)| (g - e).abs()).fold(0.0, f64::max);
    let (e_on, e_off) = (err(&on), err(&off));
    eprintln!("max impact-time error: early return {e_on:e} s, without {e_off:e} s");
    let first_late = off[0] - expected[0];
    assert!(first_late > 0.0 && first_late <= 0.01, "the first impact is noticed within one step, late by {first_late}");
    assert!(e_off > 1e-3, "late impacts expected, max error {e_off}");
    assert!(e_off > 1e4 * e_on);
}
