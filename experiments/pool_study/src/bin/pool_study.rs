//! The Sec. 4.7 simulation study: `pool_study [--games N] [--settings fig47,fig48|all|NAME..]
//! (NAME as `without-constraints/human/d2`: any constraint mode, model and depth 0-2)
//! [--sim thesis|double] [--seed S] [--out DIR] [--theta-samples K] [--root-candidates K]
//! [--human-skill SIGMA_P,SIGMA_THETA,GAMMA] [--rational-sigma-theta S] [--no-progress]`. Prints robot wins per setting beside the thesis' numbers and the
//! two-sample tests; writes `DIR/study.json`, `DIR/wins.csv`, `DIR/reach_map.csv` and
//! `DIR/human_choices.json`.

use std::io::Write;

use mimic_pool::{ShotSimulator, ThesisPhysics};
use mimic_pool_study::study::{Setting, StudyConfig, paired_divergence, run_study, thesis_comparisons, thesis_settings};
use mimic_strategy::difficulty::{KappaModel, select_kappa_model, synthetic_ranking};
use mimic_strategy::human::{fit_gamma, percent_correct};
use mimic_strategy::stats::welch_t_bernoulli;
use mimic_strategy::testing::StraightLineTable;
use mimic_strategy::{ConstraintMode, HumanPlayer, OpponentModel, ReachMap, RobotModel, SearchConfig};

fn usage(msg: &str) -> ! {
    eprintln!(
        "pool_study: {msg}\nusage: pool_study [--games N] [--settings fig47|fig48|all|NAME,..] [--sim thesis|double] [--seed S] [--out DIR] [--theta-samples K] [--root-candidates K] [--human-skill SP,ST,G] [--rational-sigma-theta S] [--no-progress]"
    );
    std::process::exit(2)
}

fn main() {
    let mut games = 1200usize;
    let mut which = "all".to_string();
    let mut sim_name = "thesis".to_string();
    let mut seed = 2014u64;
    let mut out = std::path::PathBuf::from("out/pool_study");
    let mut robot = SearchConfig::robot(1, OpponentModel::Human, ConstraintMode::None);
    let mut progress = true;
    let mut human_skill = None;
    let mut rational_sigma = None;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut val = || args.next().unwrap_or_else(|| usage(&format!("{a} needs a value")));
        match a.as_str() {
            "--games" => games = val().parse().unwrap_or_else(|_| usage("--games: a count")),
            "--settings" => which = val(),
            "--sim" => sim_name = val(),
            "--seed" => seed = val().parse().unwrap_or_else(|_| usage("--seed: an integer")),
            "--out" => out = val().into(),
            "--theta-samples" => robot.theta_samples = val().parse().unwrap_or_else(|_| usage("--theta-samples: a count")),
            "--root-candidates" => robot.root_candidates = val().parse().unwrap_or_else(|_| usage("--root-candidates: a count")),
            "--no-progress" => progress = false,
            "--human-skill" => {
                // Sensitivity runs: the human's (and the robot's model of it) sigma_p,
                // sigma_theta, gamma instead of Table 4.5's, e.g. 0.01,0.007,0.5.
                let v: Vec<f64> = val()
                    .split(',')
                    .map(|x| x.trim().parse().unwrap_or_else(|_| usage("--human-skill: SIGMA_P,SIGMA_THETA,GAMMA")))
                    .collect();
                let [sigma_p, sigma_theta, gamma] = v[..] else { usage("--human-skill: SIGMA_P,SIGMA_THETA,GAMMA") };
                human_skill = Some(mimic_strategy::Skill { sigma_p, sigma_theta, gamma });
            }
            "--rational-sigma-theta" => {
                // The sigma_theta the robot without the human model assumes for the opponent
                // (default Table 4.5's human read as 0.007; 0.07 = as printed).
                rational_sigma = Some(val().parse().unwrap_or_else(|_| usage("--rational-sigma-theta: rad")));
            }
            other => usage(&format!("unknown argument {other}")),
        }
    }
    if games == 0 {
        usage("--games must be at least 1");
    }
    let all = thesis_settings();
    let settings: Vec<Setting> = match which.as_str() {
        "all" => all.clone(),
        "fig47" => all.iter().copied().filter(|s| s.depth == 1 && s.constraints != ConstraintMode::FakeRepositioning).collect(),
        "fig48" => all
            .iter()
            .copied()
            .filter(|s| s.human_model && matches!(s.constraints, ConstraintMode::FakeRepositioning | ConstraintMode::WithoutRepositioning))
            .collect(),
        list => list
            .split(',')
            .map(|n| {
                Setting::parse(n).unwrap_or_else(|| {
                    usage(&format!(
                        "unknown setting {n}: CONSTRAINTS/human|nohuman/d0|d1|d2, e.g. {}",
                        all.iter().map(|s| s.name()).collect::<Vec<_>>().join(", ")
                    ))
                })
            })
            .collect(),
    };
    let sim: Box<dyn ShotSimulator> = match sim_name.as_str() {
        "thesis" => Box::new(ThesisPhysics::default()),
        "double" => Box::new(StraightLineTable::default()),
        other => usage(&format!("unknown simulator {other} (thesis, double)")),
    };
    let sim = sim.as_ref();
    let reach = ReachMap::new(RobotModel::default(), sim.geometry(), 0.02);
    let mut human = HumanPlayer::default();
    if let Some(skill) = human_skill {
        // The simulated human and the robot's human model (the same model); the rational
        // model's assumption keeps its own flag.
        human.skill = skill;
        robot.human.skill = skill;
    }
    if let Some(st) = rational_sigma {
        robot.opponent.sigma_theta = st;
    }
    robot.human.lookahead = human.lookahead;
    let cfg = StudyConfig { games_per_start: games, seed, robot, human, max_shots: 150 };
    eprintln!(
        "pool_study: {} settings x {} games ({} per starting player) on {sim_name}, {} threads",
        settings.len(),
        2 * games,
        games,
        rayon::current_num_threads()
    );
    let t0 = std::time::Instant::now();
    std::fs::create_dir_all(&out).unwrap_or_else(|e| usage(&format!("cannot create {}: {e}", out.display())));
    // One setting after the other, each written to DIR/setting_I.json as soon as it is done
    // (a long run that is cut short keeps its finished settings).
    let mut results = Vec::with_capacity(settings.len());
    for (i, s) in settings.iter().enumerate() {
        let r = run_study(sim, &reach, &cfg, std::slice::from_ref(s), progress).map(|mut v| v.remove(0)).unwrap_or_else(|e| {
            eprintln!("pool_study: {e}");
            std::process::exit(1)
        });
        std::fs::write(out.join(format!("setting_{i}.json")), serde_json::to_string(&r).expect("serialisable"))
            .unwrap_or_else(|e| usage(&format!("cannot write to {}: {e}", out.display())));
        eprintln!(
            "pool_study: {} done: robot wins {} of {} ({:.0} s wall, {} CPU s)",
            r.name,
            r.robot_wins,
            r.games,
            r.wall_s,
            r.cpu_s.map_or("-".into(), |c| format!("{c:.0}"))
        );
        results.push(r);
    }
    let wall = t0.elapsed().as_secs_f64();

    std::fs::create_dir_all(&out).unwrap_or_else(|e| usage(&format!("cannot create {}: {e}", out.display())));
    let mut csv = String::from(
        "setting,constraints,human_model,depth,games,robot_wins,human_wins,unfinished,robot_wins_robot_first,robot_wins_human_first,robot_strokes,robot_successful,robot_fouls,human_strokes,human_successful,robot_unreachable,thesis_wins,wall_s,cpu_s,cpu_s_per_game\n",
    );
    println!(
        "{:<40} {:>10} {:>8} {:>12} {:>10} {:>8} {:>12}",
        "setting", "robot wins", "of", "thesis /2400", "pot rate", "aborted", "CPU s/game"
    );
    for r in &results {
        let scale = r.games as f64 / 2400.0;
        let per_game = r.cpu_s.map(|c| c / r.games as f64);
        println!(
            "{:<40} {:>10} {:>8} {:>12} {:>9.1}% {:>8} {:>12}",
            r.name,
            r.robot_wins,
            r.games,
            r.thesis_wins.map_or("-".into(), |t| format!("{t} (~{:.0})", t as f64 * scale)),
            100.0 * r.robot_successful as f64 / r.robot_strokes.max(1) as f64,
            r.aborted,
            per_game.map_or("-".into(), |c| format!("{c:.4}"))
        );
        csv.push_str(&format!(
            "{},{:?},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{:.2},{},{}\n",
            r.name,
            r.setting.constraints,
            r.setting.human_model,
            r.setting.depth,
            r.games,
            r.robot_wins,
            r.human_wins,
            r.unfinished,
            r.robot_wins_robot_first,
            r.robot_wins_human_first,
            r.robot_strokes,
            r.robot_successful,
            r.robot_fouls,
            r.human_strokes,
            r.human_successful,
            r.robot_unreachable,
            r.thesis_wins.map_or(-1, |t| t as i64),
            r.wall_s,
            r.cpu_s.map_or(String::new(), |c| format!("{c:.2}")),
            per_game.map_or(String::new(), |c| format!("{c:.5}"))
        ));
    }
    let mut tests = Vec::new();
    println!(
        "\n{:<36} {:<36} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9}",
        "a", "b", "wins a-b", "a/b only", "p McNemar", "p Welch", "thesis p", "changed"
    );
    for (a, b, tp) in thesis_comparisons() {
        let (Some(ra), Some(rb)) = (results.iter().find(|r| r.setting == a), results.iter().find(|r| r.setting == b)) else { continue };
        let t = welch_t_bernoulli(rb.robot_wins, rb.games, ra.robot_wins, ra.games);
        let pc = paired_divergence(ra, rb);
        println!(
            "{:<36} {:<36} {:>9} {:>9} {:>9.3} {:>9.3} {:>9} {:>8.1}%",
            ra.name,
            rb.name,
            format!("{}-{}", ra.robot_wins, rb.robot_wins),
            format!("{}/{}", pc.a_only, pc.b_only),
            pc.p_mcnemar,
            t.p_value,
            tp.map_or("-".into(), |p| format!("{p}")),
            100.0 * pc.decision_change_share()
        );
        tests.push(serde_json::json!({"a": ra.name, "b": rb.name, "wins_a": ra.robot_wins, "wins_b": rb.robot_wins, "t": t.statistic, "p": t.p_value, "thesis_p": tp, "paired": pc, "decision_change_share": pc.decision_change_share()}));
    }
    // gamma_h from the human's recorded choices (the model's own, so it must come back ~0.5).
    let choices: Vec<_> = results.iter().flat_map(|r| r.choices.iter().cloned()).collect();
    let mut gamma_fit = serde_json::Value::Null;
    if !choices.is_empty() {
        let grid: Vec<(f64, f64)> = (0..=20).map(|i| i as f64 / 20.0).map(|g| (g, percent_correct(&choices, g).unwrap_or(0.0))).collect();
        let mle = fit_gamma(&choices, 50.0).ok();
        println!(
            "\nhuman choices: {}; Psi(gamma_h) max at {:?}; softmax MLE (beta 50) gamma_h = {:?} (true 0.5)",
            choices.len(),
            grid.iter().max_by(|a, b| a.1.total_cmp(&b.1)).map(|x| x.0),
            mle
        );
        gamma_fit = serde_json::json!({"records": choices.len(), "psi": grid, "mle_beta50": mle});
    }
    // Table 4.2's model selection on ranking data generated from the human model (kappa_5,
    // 60 scenarios, noise 0.05 on the normalised ranking), and on data from kappa_1 (a
    // selection that must not answer kappa_5).
    let mut kappa_selection = Vec::new();
    for (truth, seed) in [(KappaModel::K5, 42u64), (KappaModel::K1, 43)] {
        let data = synthetic_ranking(truth, &truth.table_parameters(), 60, 0.05, seed);
        let sel = select_kappa_model(&data, 3, 600);
        println!(
            "Table 4.2 selection on data from {truth:?}: {}",
            sel.iter().map(|(m, _, g2)| format!("{m:?} {g2:.3}")).collect::<Vec<_>>().join(", ")
        );
        kappa_selection.push(serde_json::json!({
            "truth": format!("{truth:?}"), "scenarios": 60, "noise": 0.05,
            "ranking": sel.iter().map(|(m, q, g2)| serde_json::json!({"model": format!("{m:?}"), "gamma2": g2, "params": q, "thesis_gamma2": m.coefficients()[7]})).collect::<Vec<_>>(),
        }));
    }
    println!("\nwall time {wall:.1} s");
    // Extrapolation to the thesis' size (1200 games per starting player) on an idle machine.
    let cpu_total: Option<f64> = results.iter().map(|r| r.cpu_s.map(|c| c / r.games as f64 * 2400.0)).sum();
    if let Some(c) = cpu_total {
        println!(
            "CPU {:.1} s in all; at 2 x 1200 games per setting: {c:.0} CPU s, ~{:.1} min on 2 idle cores",
            results.iter().filter_map(|r| r.cpu_s).sum::<f64>(),
            c / 2.0 / 60.0
        );
    }
    let json = serde_json::json!({
        "sim": sim_name, "games_per_start": games, "seed": seed, "wall_s": wall,
        "threads": rayon::current_num_threads(), "results": results, "tests": tests, "gamma_h": gamma_fit,
        "robot": cfg.robot, "human": cfg.human, "kappa_selection": kappa_selection,
    });
    std::fs::write(out.join("study.json"), serde_json::to_string_pretty(&json).expect("serialisable")).expect("write study.json");
    std::fs::write(out.join("wins.csv"), csv).expect("write wins.csv");
    // The reach map (Fig. 4.3): theta_r per 2 cm cell.
    let (nx, ny, cell) = reach.grid();
    let mut f = std::fs::File::create(out.join("reach_map.csv")).expect("reach_map.csv");
    writeln!(f, "x,y,theta_r").expect("write");
    for iy in 0..ny {
        for ix in 0..nx {
            let p = [(ix as f64 + 0.5) * cell, (iy as f64 + 0.5) * cell];
            writeln!(f, "{:.3},{:.3},{:.4}", p[0], p[1], reach.theta_r(p)).expect("write");
        }
    }
    eprintln!("pool_study: wrote {}/study.json, wins.csv, reach_map.csv", out.display());
}
