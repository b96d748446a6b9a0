//! Earliest contact time of a gap function by safe (never overshooting) steps.
//!
//! A contact is the first `tau` in `[0, t_end]` where a gap `f(tau)` (distance-like,
//! positive while apart) reaches zero while decreasing. Between events the ball motions are
//! closed-form but not polynomial (exponential speed laws), so instead of a polynomial solver
//! we bound the curvature: with `|f''| <= m` on the interval, Taylor's theorem gives
//! `f(tau + h) >= f(tau) + f'(tau) h - m h^2 / 2`, and stepping to the first root of that
//! lower bound can never jump over a contact. Near a transversal root the steps converge
//! quadratically (like Newton's); far from one they grow. A small slack lets a gap that
//! starts in contact but separating move on.

/// Gap value counted as contact.
pub(crate) const F_TOL: f64 = 1e-12;
/// Penetration a safe step may reach (keeps steps positive from a touching start).
const F_SLACK: f64 = 1e-12;
/// Steps before giving up for now (the caller re-checks from the reached time).
const MAX_STEPS: usize = 64;

/// Result of a search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Hit {
    /// Contact at this offset.
    At(f64),
    /// No contact up to this offset, but the search stopped early: search again from here.
    Recheck(f64),
    /// No contact in the interval.
    Never,
}

/// Searches `[0, t_end]` for the first approaching contact of `eval(tau) -> (f, f')` with
/// `|f''| <= m` on the interval.
pub(crate) fn first_contact(t_end: f64, m: f64, mut eval: impl FnMut(f64) -> (f64, f64)) -> Hit {
    let mut tau = 0.0;
    for _ in 0..MAX_STEPS {
        let (f, df) = eval(tau);
        if f <= F_TOL && df < 0.0 {
            return Hit::At(tau);
        }
        let margin = if f + F_SLACK > 0.0 { f + F_SLACK } else { F_SLACK };
        let step = if m > 0.0 {
            // Root of margin + df h - m h^2 / 2 = 0, written without cancellation.
            2.0 * margin / (-df + (df * df + 2.0 * m * margin).sqrt())
        } else if df < 0.0 {
            margin / -df
        } else {
            return Hit::Never;
        };
        if !step.is_finite() {
            return Hit::Never;
        }
        tau += step;
        if tau > t_end {
            return Hit::Never;
        }
    }
    Hit::Recheck(tau)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_first_root_of_a_parabola_and_skips_a_near_miss() {
        // f = 1 - 2 t + 0.5 t^2: roots 2 - sqrt 2 and 2 + sqrt 2.
        let hit = first_contact(10.0, 1.0, |t| (1.0 - 2.0 * t + 0.5 * t * t, -2.0 + t));
        let Hit::At(t) = hit else { panic!("{hit:?}") };
        assert!((t - (2.0 - 2f64.sqrt())).abs() < 1e-11);
        // Minimum 1e-6 above zero: no contact, found within the step budget.
        let hit = first_contact(10.0, 2.0, |t| ((t - 1.0).powi(2) + 1e-6, 2.0 * (t - 1.0)));
        assert!(matches!(hit, Hit::Never | Hit::Recheck(_)), "{hit:?}");
        // Touching but separating: no contact.
        assert_eq!(first_contact(1.0, 2.0, |t| (t * t + t, 2.0 * t + 1.0)), Hit::Never);
        // Touching and approaching: contact now.
        assert_eq!(first_contact(1.0, 2.0, |t| (-t, -1.0)), Hit::At(0.0));
    }
}
