//! Fig. 4.6 of the thesis: `pool_depth_decisions [--states N (200)] [--seed S] [--out DIR]`.
//! Plans N random table states at depths 0, 1 and 2 on the thesis physics, in the two
//! scenarios of the figure (no constraints and no human model; the reach model "without
//! repositioning" and the human model), prints the agreement of the (object ball, pocket)
//! decisions beside the thesis' numbers and writes `DIR/depth_decisions.json`.

use mimic_pool::{ShotSimulator, ThesisPhysics};
use mimic_pool_study::depth_study::depth_decisions;
use mimic_strategy::{ConstraintMode, OpponentModel, ReachMap, RobotModel, SearchConfig};

fn usage(msg: &str) -> ! {
    eprintln!("pool_depth_decisions: {msg}\nusage: pool_depth_decisions [--states N] [--seed S] [--out DIR]");
    std::process::exit(2)
}

fn main() {
    let mut states = 200usize;
    let mut seed = 46u64;
    let mut out = std::path::PathBuf::from("out/pool_study");
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut val = || args.next().unwrap_or_else(|| usage(&format!("{a} needs a value")));
        match a.as_str() {
            "--states" => states = val().parse().unwrap_or_else(|_| usage("--states: a count")),
            "--seed" => seed = val().parse().unwrap_or_else(|_| usage("--seed: an integer")),
            "--out" => out = val().into(),
            other => usage(&format!("unknown argument {other}")),
        }
    }
    if states == 0 {
        usage("--states must be at least 1");
    }
    let sim = ThesisPhysics::default();
    let reach = ReachMap::new(RobotModel::default(), sim.geometry(), 0.02);
    let cpu0 = mimic_pool_study::study::process_cpu_seconds();
    let scenarios = [
        ("no-constraints/no-human-model", SearchConfig::robot(0, OpponentModel::Rational, ConstraintMode::None), None, Some(105), Some(17)),
        (
            "without-repositioning/human-model",
            SearchConfig::robot(0, OpponentModel::Human, ConstraintMode::WithoutRepositioning),
            Some(&reach),
            Some(77),
            None,
        ),
    ];
    let mut results = Vec::new();
    println!(
        "{:<36} {:>8} {:>8} {:>8} {:>8} {:>10} {:>9} {:>14}",
        "scenario", "all same", "0=1 only", "0=2 only", "1=2 only", "all differ", "with pot", "thesis same/0=1"
    );
    for (name, cfg, map, t_same, t01) in scenarios {
        let r = depth_decisions(&sim, map, &cfg, name, states, seed).unwrap_or_else(|e| {
            eprintln!("pool_depth_decisions: {e}");
            std::process::exit(1)
        });
        let a = r.agreement;
        let f = |x: Option<u32>| x.map_or("-".to_string(), |v| format!("{:.0}", v as f64 * states as f64 / 200.0));
        println!(
            "{:<36} {:>8} {:>8} {:>8} {:>8} {:>10} {:>9} {:>14}",
            name,
            a.all_same,
            a.d01_only,
            a.d02_only,
            a.d12_only,
            a.all_differ,
            r.with_pot,
            format!("{}/{}", f(t_same), f(t01))
        );
        results.push(serde_json::json!({"scenario": r, "thesis_all_same": t_same, "thesis_d01_only": t01}));
    }
    let cpu = cpu0.zip(mimic_pool_study::study::process_cpu_seconds()).map(|(a, b)| b - a);
    println!("{} states per scenario; CPU {:?} s", states, cpu.map(|c| (c * 10.0).round() / 10.0));
    std::fs::create_dir_all(&out).unwrap_or_else(|e| usage(&format!("cannot create {}: {e}", out.display())));
    let json = serde_json::json!({"states": states, "seed": seed, "cpu_s": cpu, "thesis_states": 200, "scenarios": results});
    std::fs::write(out.join("depth_decisions.json"), serde_json::to_string_pretty(&json).expect("serialisable"))
        .expect("write depth_decisions.json");
    eprintln!("pool_depth_decisions: wrote {}/depth_decisions.json", out.display());
}
