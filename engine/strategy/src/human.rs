//! The human model (Sec. 4.6): which stroke a human with subjective difficulty kappa, the
//! objective difficulty P_o(kappa) and discount factor gamma_h picks, and the maximum
//! likelihood estimate of gamma_h from recorded choices.
//!
//! Choice rule (our reading of "planning depth 1" with discount gamma_h): among the direct
//! pots, the human scores each as `P_o(kappa_i) (1 + gamma_h V_i)`, where `V_i` is the best
//! P_o the human sees for the next stroke after the pot (found by simulating the nominal
//! stroke once), and takes the highest score. gamma_h = 0 is the novice "easiest stroke".
//! Success: the pot is executed with the angular noise that makes it drop with P_o(kappa)
//! ([`equivalent_sigma_theta`]).

use mimic_pool::{ShotSimulator, Stroke, TableGeometry};

use crate::candidates::{Candidate, direct_candidates};
use crate::error::{Result, StrategyError, check_range};
use crate::rules::{Game, Verdict};
use crate::search::{Plan, PlanKind, free_spot, leaf};
use crate::skill::Skill;

// The impulse rule lives beside the candidates it reads, where the planner's human-model
// opponent uses it too; it is part of the human model's public face.
pub use crate::candidates::human_impulse;

/// One option a human had: its objective difficulty now and the best one after it.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ChoiceOption {
    /// P_o of the pot.
    pub p_o: f64,
    /// Best P_o of the next stroke if it drops (0 when the turn would end).
    pub v_next: f64,
}

/// A recorded decision: the options and the one chosen.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ChoiceRecord {
    pub options: Vec<ChoiceOption>,
    pub chosen: usize,
}

/// Score of an option under discount `gamma`: `P_o (1 + gamma V_next)`.
pub fn choice_score(o: &ChoiceOption, gamma: f64) -> f64 {
    o.p_o * (1.0 + gamma * o.v_next)
}

fn check_records(records: &[ChoiceRecord]) -> Result<()> {
    if records.is_empty() {
        return Err(StrategyError::NoData { what: "gamma_h" });
    }
    for (i, r) in records.iter().enumerate() {
        if r.chosen >= r.options.len() {
            return Err(StrategyError::BadRecord { record: i, chosen: r.chosen, options: r.options.len() });
        }
        for o in &r.options {
            check_range("p_o", o.p_o, 0.0, 1.0, "a probability")?;
            check_range("v_next", o.v_next, 0.0, 1e6, "a non-negative value")?;
        }
    }
    Ok(())
}

/// Psi(gamma): the share of records whose chosen option has the highest score (the thesis'
/// "percentage of correct predictions").
pub fn percent_correct(records: &[ChoiceRecord], gamma: f64) -> Result<f64> {
    check_records(records)?;
    let hits = records
        .iter()
        .filter(|r| {
            let best =
                r.options.iter().enumerate().max_by(|a, b| choice_score(a.1, gamma).total_cmp(&choice_score(b.1, gamma))).map(|x| x.0);
            best == Some(r.chosen)
        })
        .count();
    Ok(hits as f64 / records.len() as f64)
}

/// Log-likelihood of the records under a softmax choice with inverse temperature `beta`:
/// `P(i) = exp(beta s_i) / sum_j exp(beta s_j)`.
pub fn log_likelihood(records: &[ChoiceRecord], gamma: f64, beta: f64) -> Result<f64> {
    check_records(records)?;
    check_range("beta", beta, 0.0, 1e6, "a non-negative inverse temperature")?;
    let mut ll = 0.0;
    for r in records {
        let m = r.options.iter().map(|o| beta * choice_score(o, gamma)).fold(f64::NEG_INFINITY, f64::max);
        let z: f64 = r.options.iter().map(|o| (beta * choice_score(o, gamma) - m).exp()).sum();
        ll += beta * choice_score(&r.options[r.chosen], gamma) - m - z.ln();
    }
    Ok(ll)
}

/// Maximum likelihood gamma_h in [0, 1] (grid of 101 values, then golden-section refinement),
/// with `beta` fixed.
pub fn fit_gamma(records: &[ChoiceRecord], beta: f64) -> Result<f64> {
    let mut best = (0.0, f64::NEG_INFINITY);
    for i in 0..=100 {
        let g = i as f64 / 100.0;
        let l = log_likelihood(records, g, beta)?;
        if l > best.1 {
            best = (g, l);
        }
    }
    let (mut a, mut b) = ((best.0 - 0.01).max(0.0), (best.0 + 0.01).min(1.0));
    let r = 0.618_033_988_749_895;
    for _ in 0..30 {
        let (c, d) = (b - r * (b - a), a + r * (b - a));
        if log_likelihood(records, c, beta)? > log_likelihood(records, d, beta)? { b = d } else { a = c }
    }
    Ok(0.5 * (a + b))
}

/// The angular noise that makes a stroke with allowed deviation `aad` (4.3) drop with
/// probability `p`, by the approximation of (4.5): `2 Phi(AAD / sigma) - 1 = p`, i.e.
/// `sigma = AAD / Phi^{-1}((1 + p) / 2)` (`p` capped to [1e-6, 0.999]).
///
/// This is how the human model's objective difficulty P_o(kappa) (Sec. 4.6) becomes a
/// stroke: the simulated human executes its chosen pot with this sigma_theta, so the pot
/// drops with probability P_o(kappa) (under the geometric AAD), and the robot's human model
/// weights the human's stroke outcomes with the same noise.
pub fn equivalent_sigma_theta(aad: f64, p: f64) -> f64 {
    let p = p.clamp(1e-6, 0.999);
    aad / crate::normal::quantile(0.5 * (1.0 + p))
}

/// The modelled human (Sec. 4.6): subjective difficulty kappa (kappa_5 of Table 4.2) for its
/// preference, objective difficulty P_o(kappa) for its success, discount gamma_h
/// (`skill.gamma`) for planning ahead. The study's simulated human *is* this model, and the
/// robot's human model ([`crate::search::OpponentModel::Human`]) predicts it with the same
/// code ([`HumanPlayer::choose`]).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct HumanPlayer {
    /// sigma_p (impulse noise), gamma = gamma_h; sigma_theta is the angular noise of the
    /// human's safeties only (its pots are executed with [`equivalent_sigma_theta`] of
    /// P_o(kappa)).
    pub skill: Skill,
    /// Pots whose follow-up the human looks at (by kappa).
    pub lookahead: usize,
    /// R2 weight for the 8 (the human values the winning 8 like any ball otherwise).
    pub w: f64,
}

impl Default for HumanPlayer {
    fn default() -> Self {
        Self { skill: Skill::HUMAN, lookahead: 3, w: 8.0 }
    }
}

/// The human model's choice of a pot in a state.
#[derive(Debug, Clone, PartialEq)]
pub struct HumanChoice {
    /// The chosen pot.
    pub candidate: Candidate,
    /// Its nominal stroke: ghost-ball aim, the human impulse rule.
    pub stroke: Stroke,
    /// P_o(kappa) of the chosen pot.
    pub p_o: f64,
    /// The angular noise of its execution ([`equivalent_sigma_theta`]).
    pub sigma_theta: f64,
    /// The options weighed and the one chosen (for gamma_h fits).
    pub record: ChoiceRecord,
    /// The simulated nominal outcome of the chosen stroke (state after, verdict), if the
    /// simulator took it.
    pub nominal: Option<(Game, Verdict)>,
    /// Simulator calls spent.
    pub shots: usize,
}

impl HumanPlayer {
    /// The human's cue-ball placement on ball in hand (where its kappa-best pot is, else a
    /// free spot); returns the state to shoot from and whether it placed.
    pub fn place(&self, g: &TableGeometry, game: &Game) -> Result<(Game, bool)> {
        let mut state = *game;
        if game.ball_in_hand || !game.table.balls[0].on_table() {
            let spot = leaf(game, g, self.skill.sigma_theta, self.w, None, |c| c.kappa)
                .map(|c| c.shot.cue)
                .unwrap_or_else(|| free_spot(game, g, None));
            state.ball_in_hand = true;
            state.place_cue_ball(g, spot)?;
            return Ok((state, true));
        }
        Ok((state, false))
    }

    /// The human model's choice rule (our reading of "planning depth 1" with discount
    /// gamma_h): among its `lookahead` direct pots of largest kappa it scores each as
    /// `P_o(kappa_i) (1 + gamma_h V_i)`, `V_i` the best P_o it sees for the next stroke
    /// after simulating the nominal stroke once, and takes the highest score. `None` when it
    /// has no direct pot.
    pub fn choose<S: ShotSimulator + ?Sized>(&self, sim: &S, state: &Game) -> Result<Option<HumanChoice>> {
        let g: TableGeometry = *sim.geometry();
        let cue = state.table.balls[0].pos;
        let mut cands = Vec::new();
        direct_candidates(state, &g, cue, self.skill.sigma_theta, self.w, None, &mut cands);
        if cands.is_empty() {
            return Ok(None);
        }
        cands.sort_by(|a, b| b.kappa.total_cmp(&a.kappa));
        cands.truncate(self.lookahead.max(1));
        let mut options = Vec::with_capacity(cands.len());
        let mut outcomes = Vec::with_capacity(cands.len());
        for c in &cands {
            let p = human_impulse(c);
            // Simulated even for gamma_h = 0: the record then still holds V for a later fit.
            let mut v_next = 0.0;
            let mut nominal = None;
            if let Ok(out) = sim.simulate(&state.table, &Stroke::centre(p, c.shot.theta_m)) {
                let mut after = *state;
                let v = after.apply(&g, &out)?;
                if v.continues && after.winner.is_none() {
                    v_next = leaf(&after, &g, self.skill.sigma_theta, self.w, None, |c| c.kappa).map_or(0.0, |n| n.p_objective());
                }
                nominal = Some((after, v));
            }
            options.push(ChoiceOption { p_o: c.p_objective(), v_next });
            outcomes.push(nominal);
        }
        let (k, _) = options
            .iter()
            .enumerate()
            .max_by(|a, b| choice_score(a.1, self.skill.gamma).total_cmp(&choice_score(b.1, self.skill.gamma)))
            .expect("non-empty");
        let c = cands[k];
        let p_o = c.p_objective();
        Ok(Some(HumanChoice {
            candidate: c,
            stroke: Stroke::centre(human_impulse(&c), c.shot.theta_m),
            p_o,
            sigma_theta: equivalent_sigma_theta(c.shot.aad, p_o),
            nominal: outcomes[k],
            shots: options.len(),
            record: ChoiceRecord { options, chosen: k },
        }))
    }

    /// The stroke this human picks in `game`, and the options it weighed (for gamma_h fits).
    /// The plan carries the execution noise of the pot (`Plan::sigma_theta`).
    pub fn decide<S: ShotSimulator + ?Sized>(&self, sim: &S, game: &Game) -> Result<(Plan, Option<ChoiceRecord>)> {
        if let Some((winner, _)) = game.winner {
            return Err(StrategyError::GameOver { winner });
        }
        let g: TableGeometry = *sim.geometry();
        let (state, placed) = self.place(&g, game)?;
        state.check_playable()?;
        let cue = state.table.balls[0].pos;
        let Some(ch) = self.choose(sim, &state)? else {
            let mut plan = crate::search::Planner::new(
                sim,
                crate::search::SearchConfig {
                    impulses: vec![0.25],
                    ..crate::search::SearchConfig::robot(
                        0,
                        crate::search::OpponentModel::Rational,
                        crate::constraints::ConstraintMode::None,
                    )
                },
                None,
            )?
            .safety(&state, cue)?;
            plan.placed = placed;
            plan.value = 0.0;
            return Ok((plan, None));
        };
        let plan = Plan {
            kind: PlanKind::Pot { target: ch.candidate.shot.target, pocket: ch.candidate.shot.pocket },
            stroke: ch.stroke,
            cue,
            placed,
            repositioned: false,
            value: choice_score(&ch.record.options[ch.record.chosen], self.skill.gamma),
            shots: ch.shots,
            sigma_theta: Some(ch.sigma_theta),
        };
        Ok((plan, Some(ch.record)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// Synthetic strokes: options with random P_o and follow-ups, chosen by a softmax human
    /// with known gamma_h; the MLE must find it again.
    fn synthetic(gamma: f64, beta: f64, n: usize, seed: u64) -> Vec<ChoiceRecord> {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        (0..n)
            .map(|_| {
                let k = rng.random_range(2..5);
                let options: Vec<ChoiceOption> =
                    (0..k).map(|_| ChoiceOption { p_o: rng.random_range(0.3..1.0), v_next: rng.random_range(0.0..1.0) }).collect();
                let m = options.iter().map(|o| beta * choice_score(o, gamma)).fold(f64::NEG_INFINITY, f64::max);
                let ws: Vec<f64> = options.iter().map(|o| (beta * choice_score(o, gamma) - m).exp()).collect();
                let mut u = rng.random::<f64>() * ws.iter().sum::<f64>();
                let mut chosen = k - 1;
                for (i, w) in ws.iter().enumerate() {
                    if u < *w {
                        chosen = i;
                        break;
                    }
                    u -= w;
                }
                ChoiceRecord { options, chosen }
            })
            .collect()
    }

    #[test]
    fn mle_recovers_a_known_gamma() {
        for truth in [0.0, 0.55, 0.9] {
            let recs = synthetic(truth, 25.0, 3000, 11);
            let fit = fit_gamma(&recs, 25.0).unwrap();
            assert!((fit - truth).abs() < 0.08, "truth {truth} fit {fit}");
            // The thesis' criterion agrees: Psi at the truth beats Psi far away.
            let far = if truth > 0.5 { 0.0 } else { 1.0 };
            assert!(percent_correct(&recs, truth).unwrap() > percent_correct(&recs, far).unwrap());
        }
    }

    #[test]
    fn bad_records_are_named() {
        assert!(matches!(fit_gamma(&[], 1.0), Err(StrategyError::NoData { .. })));
        let r = ChoiceRecord { options: vec![ChoiceOption { p_o: 0.5, v_next: 0.0 }], chosen: 3 };
        assert!(matches!(fit_gamma(&[r], 1.0), Err(StrategyError::BadRecord { record: 0, chosen: 3, options: 1 })));
        let r = ChoiceRecord { options: vec![ChoiceOption { p_o: f64::NAN, v_next: 0.0 }], chosen: 0 };
        assert!(matches!(fit_gamma(&[r], 1.0), Err(StrategyError::InvalidParameter { name: "p_o", .. })));
    }
}
