//! The simulation study of Sec. 4.7: robot (Table 4.5) against the modelled human, many
//! games per setting, both starting players, wins with two-sample tests (Figs. 4.7, 4.8).

use indicatif::{ProgressBar, ProgressStyle};
use mimic_pool::ShotSimulator;
use rayon::prelude::*;

use mimic_strategy::Result;
use mimic_strategy::constraints::{ConstraintMode, ReachMap};
use mimic_strategy::game::{Match, PlayerSpec};
use mimic_strategy::human::{ChoiceRecord, HumanPlayer};
use mimic_strategy::search::{OpponentModel, SearchConfig};

/// One setting: how the robot treats its constraints, whether it models the human, its depth.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
pub struct Setting {
    pub constraints: ConstraintMode,
    pub human_model: bool,
    pub depth: u8,
}

impl Setting {
    /// Short name, e.g. `without-repositioning/human/d1`.
    pub fn name(&self) -> String {
        let c = match self.constraints {
            ConstraintMode::None => "without-constraints",
            ConstraintMode::WithoutRepositioning => "without-repositioning",
            ConstraintMode::WithRepositioning => "with-repositioning",
            ConstraintMode::FakeRepositioning => "fake-repositioning",
        };
        format!("{c}/{}/d{}", if self.human_model { "human" } else { "nohuman" }, self.depth)
    }

    /// The setting named `name` as [`Setting::name`] writes it (`CONSTRAINTS/MODEL/dDEPTH`,
    /// e.g. `without-constraints/human/d2`), or `None` for another string. Settings outside
    /// Figs. 4.7/4.8 (depth 2, say) can be studied this way.
    pub fn parse(name: &str) -> Option<Setting> {
        let mut it = name.split('/');
        let constraints = match it.next()? {
            "without-constraints" => ConstraintMode::None,
            "without-repositioning" => ConstraintMode::WithoutRepositioning,
            "with-repositioning" => ConstraintMode::WithRepositioning,
            "fake-repositioning" => ConstraintMode::FakeRepositioning,
            _ => return Option::None,
        };
        let human_model = match it.next()? {
            "human" => true,
            "nohuman" => false,
            _ => return Option::None,
        };
        let depth: u8 = it.next()?.strip_prefix('d')?.parse().ok()?;
        if depth > 2 || it.next().is_some() {
            return Option::None;
        }
        Some(Setting { constraints, human_model, depth })
    }

    /// The thesis' robot wins out of 2400 for this setting (Figs. 4.7, 4.8), if it has one.
    pub fn thesis_wins(&self) -> Option<u32> {
        use ConstraintMode::*;
        match (self.constraints, self.human_model, self.depth) {
            (None, false, 1) => Some(720),
            (None, true, 1) => Some(794),
            (WithoutRepositioning, false, 1) => Some(266),
            (WithoutRepositioning, true, 1) => Some(319),
            (WithRepositioning, false, 1) => Some(535),
            (WithRepositioning, true, 1) => Some(597),
            (WithoutRepositioning, true, 0) => Some(272),
            (FakeRepositioning, true, 0) => Some(226),
            (FakeRepositioning, true, 1) => Some(250),
            _ => Option::None,
        }
    }
}

/// The nine distinct settings of Figs. 4.7 and 4.8.
pub fn thesis_settings() -> Vec<Setting> {
    use ConstraintMode::*;
    let mut v = Vec::new();
    for c in [None, WithoutRepositioning, WithRepositioning] {
        for h in [false, true] {
            v.push(Setting { constraints: c, human_model: h, depth: 1 });
        }
    }
    v.push(Setting { constraints: WithoutRepositioning, human_model: true, depth: 0 });
    v.push(Setting { constraints: FakeRepositioning, human_model: true, depth: 0 });
    v.push(Setting { constraints: FakeRepositioning, human_model: true, depth: 1 });
    v
}

/// The comparisons the thesis tests: (a, b, thesis p-value).
pub fn thesis_comparisons() -> Vec<(Setting, Setting, Option<f64>)> {
    use ConstraintMode::*;
    let s = |c, h, d| Setting { constraints: c, human_model: h, depth: d };
    vec![
        (s(WithoutRepositioning, false, 1), s(WithoutRepositioning, true, 1), Some(0.019)),
        (s(WithRepositioning, false, 1), s(WithRepositioning, true, 1), Some(0.035)),
        (s(None, false, 1), s(None, true, 1), Some(0.022)),
        (s(FakeRepositioning, true, 0), s(FakeRepositioning, true, 1), Some(0.24)),
        (s(WithoutRepositioning, true, 0), s(WithoutRepositioning, true, 1), Some(0.039)),
    ]
}

/// Per-setting result.
#[derive(Debug, Clone, serde::Serialize)]
pub struct SettingResult {
    pub setting: Setting,
    pub name: String,
    pub games: usize,
    pub robot_wins: usize,
    pub human_wins: usize,
    pub unfinished: usize,
    /// Games abandoned because the simulator refused an executed stroke.
    pub aborted: usize,
    pub abort_reasons: Vec<String>,
    /// Robot wins when the robot broke / when the human broke.
    pub robot_wins_robot_first: usize,
    pub robot_wins_human_first: usize,
    pub robot_strokes: usize,
    pub robot_successful: usize,
    pub robot_fouls: usize,
    pub human_strokes: usize,
    pub human_successful: usize,
    pub planning_shots: usize,
    pub wall_s: f64,
    /// CPU seconds of the whole process (all threads) spent on this setting, where the OS
    /// reports it (Linux `/proc/self/stat`), else `None`.
    pub cpu_s: Option<f64>,
    pub thesis_wins: Option<u32>,
    /// Unreachable fouls of the robot.
    pub robot_unreachable: usize,
    /// Per game (index i: seed pair i / 2, first player i % 2, the same in every setting):
    /// 1 robot won, 0 human won, -1 unfinished or aborted. Paired across settings.
    pub outcomes: Vec<i8>,
    /// Per game, the robot's decisions in order (kind, planned angle, planned impulse), for
    /// the paired decision-change count ([`paired_divergence`]).
    #[serde(skip)]
    pub robot_decisions: Vec<Vec<(mimic_strategy::PlanKind, f64, f64)>>,
    #[serde(skip)]
    pub choices: Vec<ChoiceRecord>,
}

impl SettingResult {
    /// A result of `games` games with every count zero and nothing recorded yet.
    pub fn empty(setting: Setting, games: usize) -> Self {
        SettingResult {
            setting,
            name: setting.name(),
            games,
            robot_wins: 0,
            human_wins: 0,
            unfinished: 0,
            aborted: 0,
            abort_reasons: Vec::new(),
            robot_wins_robot_first: 0,
            robot_wins_human_first: 0,
            robot_strokes: 0,
            robot_successful: 0,
            robot_fouls: 0,
            human_strokes: 0,
            human_successful: 0,
            planning_shots: 0,
            wall_s: 0.0,
            cpu_s: None,
            thesis_wins: setting.thesis_wins(),
            robot_unreachable: 0,
            outcomes: Vec::new(),
            robot_decisions: Vec::new(),
            choices: Vec::new(),
        }
    }
}

/// The paired comparison of two settings played on the same games.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PairedComparison {
    /// Games won by the robot in a only / in b only.
    pub a_only: usize,
    pub b_only: usize,
    /// Exact McNemar test on the discordant games.
    pub p_mcnemar: f64,
    /// Robot decisions compared along the paired games (up to and including the first one
    /// that differs: after it the tables differ).
    pub decisions_compared: usize,
    /// Games whose robot decisions differ somewhere in kind (ball, pocket, pot/safety).
    pub kind_diverged: usize,
    /// Games whose first difference is only the stroke (same ball and pocket).
    pub stroke_diverged: usize,
}

impl PairedComparison {
    /// Share of the compared robot decisions where the two arms choose a different ball,
    /// pocket or kind of stroke.
    pub fn decision_change_share(&self) -> f64 {
        if self.decisions_compared == 0 { 0.0 } else { self.kind_diverged as f64 / self.decisions_compared as f64 }
    }
}

/// Pairs the games of `a` and `b` (same seeds): wins in one only, the exact McNemar test,
/// and where the robot's decisions first differ.
pub fn paired_divergence(a: &SettingResult, b: &SettingResult) -> PairedComparison {
    let (mut a_only, mut b_only) = (0, 0);
    for (x, y) in a.outcomes.iter().zip(&b.outcomes) {
        match (*x == 1, *y == 1) {
            (true, false) => a_only += 1,
            (false, true) => b_only += 1,
            _ => {}
        }
    }
    let (mut compared, mut kind, mut stroke) = (0, 0, 0);
    for (da, db) in a.robot_decisions.iter().zip(&b.robot_decisions) {
        for (x, y) in da.iter().zip(db) {
            compared += 1;
            if x.0 != y.0 {
                kind += 1;
                break;
            }
            if (x.1 - y.1).abs() > 1e-9 || (x.2 - y.2).abs() > 1e-9 {
                stroke += 1;
                break;
            }
        }
    }
    PairedComparison {
        a_only,
        b_only,
        p_mcnemar: mimic_strategy::stats::mcnemar_exact(a_only, b_only).p_value,
        decisions_compared: compared,
        kind_diverged: kind,
        stroke_diverged: stroke,
    }
}

/// Study parameters.
#[derive(Debug, Clone)]
pub struct StudyConfig {
    /// Games per starting player (thesis: 1200).
    pub games_per_start: usize,
    pub seed: u64,
    /// Robot planner template (depth, constraints and opponent model are set per setting).
    pub robot: SearchConfig,
    pub human: HumanPlayer,
    pub max_shots: usize,
}

/// Runs one setting: `games_per_start` games with each starting player, in parallel over
/// games. Game i is seeded by (seed, i / 2) and broken by player i % 2 in *every* setting
/// (`index` is kept for the progress only), so two settings play the same racks and, while
/// their decisions agree, the same noise: a paired design. Reproducible for any thread count.
pub fn run_setting<S: ShotSimulator + ?Sized>(
    sim: &S,
    reach: &ReachMap,
    cfg: &StudyConfig,
    setting: Setting,
    index: usize,
    bar: Option<&ProgressBar>,
) -> Result<SettingResult> {
    let t0 = std::time::Instant::now();
    let cpu0 = process_cpu_seconds();
    let mut robot = cfg.robot.clone();
    robot.depth = setting.depth;
    robot.constraints = setting.constraints;
    robot.opponent_model = if setting.human_model { OpponentModel::Human } else { OpponentModel::Rational };
    robot.parallel = false; // parallel over games instead
    // Robot is player 0.
    let m = Match { max_shots: cfg.max_shots, ..Match::new(sim, [PlayerSpec::Robot(robot), PlayerSpec::Human(cfg.human)], Some(reach)) };
    let n = cfg.games_per_start;
    let recs: Vec<Result<mimic_strategy::game::GameRecord>> = (0..2 * n)
        .into_par_iter()
        .map(|i| {
            let first = i % 2;
            let _ = index;
            let seed = cfg.seed ^ (i as u64 / 2).wrapping_mul(0x9E37_79B9_7F4A_7C15);
            let r = m.play(first, seed);
            if let Some(b) = bar {
                b.inc(1);
            }
            r
        })
        .collect();
    let mut res = SettingResult {
        outcomes: Vec::with_capacity(2 * n),
        robot_decisions: Vec::with_capacity(2 * n),
        ..SettingResult::empty(setting, 2 * n)
    };
    for r in recs {
        let r = r?;
        if let Some(e) = &r.aborted {
            res.aborted += 1;
            res.abort_reasons.push(e.to_string());
        }
        res.outcomes.push(match (r.winner, &r.aborted) {
            (_, Some(_)) | (None, _) => -1,
            (Some(0), _) => 1,
            (Some(_), _) => 0,
        });
        res.robot_unreachable +=
            r.shots.iter().filter(|s| s.player == 0 && s.verdict.foul == Some(mimic_strategy::Foul::Unreachable)).count();
        res.robot_decisions.push(
            r.shots
                .iter()
                .filter(|s| s.player == 0 && s.kind.is_some())
                .map(|s| {
                    let p = s.planned.unwrap_or(mimic_pool::Stroke::centre(0.0, 0.0));
                    (s.kind.expect("filtered"), p.psi, p.impulse)
                })
                .collect(),
        );
        match r.winner {
            Some(0) => {
                res.robot_wins += 1;
                if r.first == 0 { res.robot_wins_robot_first += 1 } else { res.robot_wins_human_first += 1 }
            }
            Some(_) => res.human_wins += 1,
            None => res.unfinished += 1,
        }
        res.robot_strokes += r.strokes(0);
        res.robot_successful += r.successful(0);
        res.robot_fouls += r.fouls(0);
        res.human_strokes += r.strokes(1);
        res.human_successful += r.successful(1);
        res.planning_shots += r.planning_shots;
        res.choices.extend(r.choices);
    }
    res.wall_s = t0.elapsed().as_secs_f64();
    res.cpu_s = cpu0.zip(process_cpu_seconds()).map(|(a, b)| b - a);
    Ok(res)
}

/// User + system CPU seconds of this process, all threads (Linux: fields 14 and 15 of
/// `/proc/self/stat`, in the fixed 100 Hz USER_HZ ticks of that interface); `None` elsewhere.
pub fn process_cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // The command name (field 2) is in parentheses and may hold spaces: split after it.
    let rest = &stat[stat.rfind(')')? + 1..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    // rest starts at field 3; utime = field 14, stime = field 15.
    let utime: f64 = f.get(11)?.parse().ok()?;
    let stime: f64 = f.get(12)?.parse().ok()?;
    Some((utime + stime) / 100.0)
}

/// Runs `settings` one after the other with one progress bar over all games.
pub fn run_study<S: ShotSimulator + ?Sized>(
    sim: &S,
    reach: &ReachMap,
    cfg: &StudyConfig,
    settings: &[Setting],
    progress: bool,
) -> Result<Vec<SettingResult>> {
    let total = (settings.len() * 2 * cfg.games_per_start) as u64;
    let bar = progress.then(|| {
        let b = ProgressBar::new(total);
        b.set_style(
            ProgressStyle::with_template("{bar:40} {pos}/{len} games  {elapsed_precise} eta {eta}  {msg}").expect("static template"),
        );
        b
    });
    let mut out = Vec::with_capacity(settings.len());
    for (i, s) in settings.iter().enumerate() {
        if let Some(b) = &bar {
            b.set_message(s.name());
        }
        out.push(run_setting(sim, reach, cfg, *s, i, bar.as_ref())?);
    }
    if let Some(b) = bar {
        b.finish();
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn result(outcomes: Vec<i8>, decisions: Vec<Vec<(mimic_strategy::PlanKind, f64, f64)>>) -> SettingResult {
        let setting = Setting { constraints: ConstraintMode::None, human_model: false, depth: 1 };
        let (robot_wins, games) = (outcomes.iter().filter(|&&o| o == 1).count(), outcomes.len());
        SettingResult { robot_wins, thesis_wins: None, outcomes, robot_decisions: decisions, ..SettingResult::empty(setting, games) }
    }

    #[test]
    fn paired_comparison_counts_discordant_games_and_the_first_divergence() {
        use mimic_strategy::PlanKind::{Pot, Safety};
        let pot = |t| Pot { target: t, pocket: mimic_pool::Pocket::TopLeft };
        // 10 games: a wins 0, 1, 5; b wins 1, 2, 3, 4, 6, 7, 8, 9 -> a only 2 (0, 5),
        // b only 7 (2, 3, 4, 6, 7, 8, 9); exact McNemar 2 * (1 + 9 + 36) / 512 = 0.1797.
        let a = result(
            vec![1, 1, 0, 0, 0, 1, 0, 0, 0, 0],
            vec![
                vec![(pot(1), 0.1, 0.17), (pot(2), 0.2, 0.17), (pot(3), 0.3, 0.3)],
                vec![(pot(1), 0.1, 0.17), (Safety { target: 4 }, 0.5, 0.3)],
                vec![(pot(5), 0.1, 0.17)],
            ],
        );
        let b = result(
            vec![0, 1, 1, 1, 1, 0, 1, 1, 1, 1],
            vec![
                // Differs in kind at the third decision.
                vec![(pot(1), 0.1, 0.17), (pot(2), 0.2, 0.17), (pot(6), 0.3, 0.3)],
                // Same kind, another angle at the second.
                vec![(pot(1), 0.1, 0.17), (Safety { target: 4 }, 0.6, 0.3)],
                // Agrees everywhere.
                vec![(pot(5), 0.1, 0.17)],
            ],
        );
        let pc = paired_divergence(&a, &b);
        assert_eq!((pc.a_only, pc.b_only), (2, 7));
        assert!((pc.p_mcnemar - 2.0 * 46.0 / 512.0).abs() < 1e-12, "{pc:?}");
        assert_eq!((pc.decisions_compared, pc.kind_diverged, pc.stroke_diverged), (3 + 2 + 1, 1, 1));
        assert!((pc.decision_change_share() - 1.0 / 6.0).abs() < 1e-12);
    }

    #[test]
    fn setting_names_round_trip_and_bad_names_are_refused() {
        for s in thesis_settings() {
            assert_eq!(Setting::parse(&s.name()), Some(s));
        }
        let d2 = Setting::parse("without-constraints/human/d2").unwrap();
        assert_eq!((d2.constraints, d2.human_model, d2.depth), (ConstraintMode::None, true, 2));
        assert_eq!(d2.thesis_wins(), None);
        for bad in [
            "",
            "without-constraints/human",
            "without-constraints/human/d3",
            "sideways/human/d1",
            "without-constraints/maybe/d1",
            "without-constraints/human/d1/x",
            "without-constraints/human/1",
        ] {
            assert_eq!(Setting::parse(bad), None, "{bad}");
        }
    }
}
