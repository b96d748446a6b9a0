//! Runs a batch of shots through `ThesisPhysics` and prints outcomes and timings as JSON.
//!
//! Input (stdin): a JSON list of shots,
//! `{"balls": [[x, y] | null; 16], "stroke": {"impulse", "psi", "alpha", "beta", "gamma"}}`
//! (null = off the table). Output (stdout): a JSON list, per shot
//! `{"final": [[x, y] | null; 16], "events": n, "duration": s, "time_us": median}` or
//! `{"error": "..."}`; `time_us` is the median wall time of `--repeat` runs (default 21).
//!
//! Used by `benches/peers/pool_vs_pooltool.py`:
//! `cargo run --release -p mimic-pool --example shots -- --repeat 21 < shots.json`.

use std::io::Read;
use std::time::Instant;

use mimic_pool::{Ball, ShotSimulator, Stroke, TableState, ThesisPhysics};
use serde_json::{Value, json};

fn parse_shot(v: &Value) -> Option<(TableState, Stroke)> {
    let mut s = TableState::cue_only([0.0, 0.0]);
    for (i, b) in v.get("balls")?.as_array()?.iter().enumerate().take(16) {
        if let Some(xy) = b.as_array() {
            s.balls[i] = Ball::at_rest([xy.first()?.as_f64()?, xy.get(1)?.as_f64()?]);
        } else if i == 0 {
            return None;
        }
    }
    let k = v.get("stroke")?;
    let f = |n: &str| k.get(n).and_then(Value::as_f64);
    let stroke = Stroke {
        impulse: f("impulse")?,
        psi: f("psi")?,
        alpha: f("alpha").unwrap_or(0.0),
        beta: f("beta").unwrap_or(0.0),
        gamma: f("gamma").unwrap_or(std::f64::consts::FRAC_PI_2),
    };
    Some((s, stroke))
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let repeat =
        args.iter().position(|a| a == "--repeat").and_then(|i| args.get(i + 1)).and_then(|r| r.parse::<usize>().ok()).unwrap_or(21).max(1);
    let mut input = String::new();
    if std::io::stdin().read_to_string(&mut input).is_err() {
        eprintln!("shots: could not read stdin");
        std::process::exit(2);
    }
    let shots: Value = match serde_json::from_str(&input) {
        Ok(v) => v,
        Err(e) => {
            eprintln!("shots: input is not JSON: {e}");
            std::process::exit(2);
        }
    };
    let sim = ThesisPhysics::default();
    let mut out = Vec::new();
    for v in shots.as_array().map(Vec::as_slice).unwrap_or(&[]) {
        let Some((state, stroke)) = parse_shot(v) else {
            out.push(json!({"error": "malformed shot"}));
            continue;
        };
        let mut times = Vec::with_capacity(repeat);
        let mut result = None;
        for _ in 0..repeat {
            let t = Instant::now();
            let r = sim.simulate(&state, &stroke);
            times.push(t.elapsed().as_secs_f64() * 1e6);
            result = Some(r);
        }
        times.sort_by(f64::total_cmp);
        match result.expect("repeat >= 1") {
            Ok(o) => {
                let fin: Vec<Value> =
                    o.final_state.balls.iter().map(|b| if b.on_table() { json!([b.pos[0], b.pos[1]]) } else { Value::Null }).collect();
                out.push(json!({
                    "final": fin,
                    "events": o.events.len(),
                    "duration": o.duration,
                    "time_us": times[times.len() / 2],
                }));
            }
            Err(e) => out.push(json!({"error": e.to_string()})),
        }
    }
    println!("{}", Value::Array(out));
}
