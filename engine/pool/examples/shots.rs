//! Runs a batch of shots through `ThesisPhysics` and prints outcomes and timings as JSON.
//!
//! Input (stdin): a JSON list of shots,
//! `{"balls": [[x, y] | null; 16], "stroke": {"impulse", "psi", "alpha", "beta", "gamma"}}`
//! (null = off the table). Output (stdout): a JSON list, per shot
//! `{"final": [[x, y] | null; 16], "events": n, "duration": s, "time_us": median}` or
//! `{"error": "..."}`; `time_us` is the median wall time of `--repeat` runs (default 21).
//!
//! `--params pooltool` runs `ThesisPhysics::pooltool_matched()` (pooltool's ball physics)
//! instead of the thesis' calibration. A shot with `"sample_dt": dt` (s) and optionally
//! `"sample_until": t` (s) also gets, from one more (untimed) run, `"samples"`: `[t, [[x, y] |
//! null; 16]]` every `dt` up to `t` (default: until rest), and `"event_list"`: `[t, kind, a,
//! b]` per event (`kind` "ball", "cushion" (incl. jaws) or "pocket"; `b` = -1 if none).
//!
//! Used by `benches/peers/pool_vs_pooltool.py`:
//! `cargo run --release -p mimic-pool --example shots -- --repeat 21 < shots.json`.

use std::io::Read;
use std::time::Instant;

use mimic_pool::{Ball, ShotEvent, ShotSimulator, Stroke, TableState, ThesisPhysics};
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
    let params = args.iter().position(|a| a == "--params").and_then(|i| args.get(i + 1)).map_or("thesis", String::as_str);
    let sim = match params {
        "thesis" => ThesisPhysics::default(),
        "pooltool" => ThesisPhysics::pooltool_matched(),
        other => {
            eprintln!("shots: --params must be `thesis` or `pooltool`, got `{other}`");
            std::process::exit(2);
        }
    };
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
                let xy = |b: &Ball| if b.on_table() { json!([b.pos[0], b.pos[1]]) } else { Value::Null };
                let fin: Vec<Value> = o.final_state.balls.iter().map(xy).collect();
                let mut row = json!({
                    "final": fin,
                    "events": o.events.len(),
                    "duration": o.duration,
                    "time_us": times[times.len() / 2],
                });
                if let Some(dt) = v.get("sample_dt").and_then(Value::as_f64) {
                    let until = v.get("sample_until").and_then(Value::as_f64).unwrap_or(f64::INFINITY);
                    let mut samples = Vec::new();
                    let sampled = sim.simulate_sampled(&state, &stroke, dt, &mut |t, balls| {
                        if t <= until + 1e-12 {
                            samples.push(json!([t, balls.iter().map(xy).collect::<Vec<_>>()]));
                        }
                    });
                    if let Err(e) = sampled {
                        out.push(json!({"error": e.to_string()}));
                        continue;
                    }
                    let events: Vec<Value> = o
                        .events
                        .iter()
                        .map(|e| match *e {
                            ShotEvent::BallBall { t, a, b } => json!([t, "ball", a, b]),
                            ShotEvent::Cushion { t, ball } => json!([t, "cushion", ball, -1]),
                            ShotEvent::Pocketed { t, ball, .. } => json!([t, "pocket", ball, -1]),
                        })
                        .collect();
                    row["samples"] = Value::Array(samples);
                    row["event_list"] = Value::Array(events);
                }
                out.push(row);
            }
            Err(e) => out.push(json!({"error": e.to_string()})),
        }
    }
    println!("{}", Value::Array(out));
}
