//! The decision-change share between the two arms of Fig. 4.7 (issue 19):
//! `pool_decision_change [--fig46-states N (40)] [--study-games G (8)] [--every K (3)]
//! [--depths 1,2] [--seed S] [--out DIR]`. Plans Fig. 4.6's random states (both scenarios:
//! no constraints; without repositioning) and a sample of study states with the robot
//! without and with the human model, everything else equal, and prints the share of states
//! where the decision (ball, pocket, pot or safety) differs and the mean |V_a - V_b| of the
//! root values; writes `DIR/decision_change.json`.

use mimic_pool::{ShotSimulator, ThesisPhysics};
use mimic_pool_study::decision_change::{compare_arms, fig46_states, study_states};
use mimic_strategy::{ConstraintMode, HumanPlayer, OpponentModel, ReachMap, RobotModel, SearchConfig};

fn usage(msg: &str) -> ! {
    eprintln!(
        "pool_decision_change: {msg}\nusage: pool_decision_change [--fig46-states N] [--study-games G] [--every K] [--depths 1,2] [--seed S] [--out DIR]"
    );
    std::process::exit(2)
}

fn main() {
    let (mut fig46, mut games, mut every, mut seed) = (40usize, 8usize, 3usize, 46u64);
    let mut depths = vec![1u8];
    let mut out = std::path::PathBuf::from("out/pool_study");
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut val = || args.next().unwrap_or_else(|| usage(&format!("{a} needs a value")));
        match a.as_str() {
            "--fig46-states" => fig46 = val().parse().unwrap_or_else(|_| usage("--fig46-states: a count")),
            "--study-games" => games = val().parse().unwrap_or_else(|_| usage("--study-games: a count")),
            "--every" => every = val().parse().unwrap_or_else(|_| usage("--every: a count")),
            "--seed" => seed = val().parse().unwrap_or_else(|_| usage("--seed: an integer")),
            "--depths" => {
                depths = val().split(',').map(|d| d.trim().parse().unwrap_or_else(|_| usage("--depths: e.g. 1,2"))).collect();
                if depths.iter().any(|&d| d > 2) {
                    usage("--depths: each 0, 1 or 2");
                }
            }
            "--out" => out = val().into(),
            other => usage(&format!("unknown argument {other}")),
        }
    }
    let sim = ThesisPhysics::default();
    let reach = ReachMap::new(RobotModel::default(), sim.geometry(), 0.02);
    let fail = |e: mimic_strategy::StrategyError| -> ! {
        eprintln!("pool_decision_change: {e}");
        std::process::exit(1)
    };
    let cpu0 = mimic_pool_study::study::process_cpu_seconds();
    let mut rows = Vec::new();
    println!(
        "{:<28} {:<10} {:>6} {:>7} {:>8} {:>8} {:>12} {:>12}",
        "scenario", "states", "depth", "n", "changed", "share", "mean|dV|", "max|dV|"
    );
    for (cname, mode) in [("no-constraints", ConstraintMode::None), ("without-repositioning", ConstraintMode::WithoutRepositioning)] {
        let map = mode.enforced().then_some(&reach);
        let f46 = fig46_states(sim.geometry(), map, fig46, seed);
        let template = SearchConfig::robot(1, OpponentModel::Human, mode);
        let st = if games > 0 {
            study_states(&sim, &reach, &template, HumanPlayer::default(), games, every, seed).unwrap_or_else(|e| fail(e))
        } else {
            Vec::new()
        };
        for (sname, states) in [("fig46", &f46), ("study", &st)] {
            if states.is_empty() {
                continue;
            }
            for &d in &depths {
                let a = SearchConfig::robot(d, OpponentModel::Rational, mode);
                let b = SearchConfig::robot(d, OpponentModel::Human, mode);
                let r = compare_arms(&sim, map, &a, &b, states).unwrap_or_else(|e| fail(e));
                println!(
                    "{:<28} {:<10} {:>6} {:>7} {:>8} {:>7.1}% {:>12.4} {:>12.4} {:>14.4}",
                    cname,
                    sname,
                    d,
                    r.states,
                    r.changed,
                    100.0 * r.share(),
                    r.mean_abs_value_diff,
                    r.max_abs_value_diff,
                    r.mean_gain_when_changed
                );
                rows.push(serde_json::json!({"constraints": cname, "states": sname, "depth": d, "share": r.share(), "result": r}));
            }
        }
    }
    let cpu = cpu0.zip(mimic_pool_study::study::process_cpu_seconds()).map(|(a, b)| b - a);
    println!("CPU {:?} s", cpu.map(|c| (c * 10.0).round() / 10.0));
    std::fs::create_dir_all(&out).unwrap_or_else(|e| usage(&format!("cannot create {}: {e}", out.display())));
    let json = serde_json::json!({"seed": seed, "fig46_states": fig46, "study_games": games, "every": every, "cpu_s": cpu, "rows": rows});
    std::fs::write(out.join("decision_change.json"), serde_json::to_string_pretty(&json).expect("serialisable"))
        .expect("write decision_change.json");
    eprintln!("pool_decision_change: wrote {}/decision_change.json", out.display());
}
