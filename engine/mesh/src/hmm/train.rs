//! Baum-Welch training of a [`Chmm`] over demonstrations (thesis Sec. 3.6): log-space
//! forward-backward, the constrained M-step with variance floors, the convergence test.

use super::*;

/// The transition structure Baum-Welch starts from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Topology {
    /// Left-right (Bakis): state `g` stays with `1 - 1/L` or moves on to `g + 1` with
    /// `1/L`, `L` the mean number of samples per state; the last state is absorbing and
    /// every sequence starts in state 0. Baum-Welch keeps zero transitions zero, so the
    /// states stay ordered in time. The default: a demonstration is one motion running
    /// forward, and this is the structure of the time-segment initialisation.
    #[default]
    LeftRight,
    /// Ergodic: stay with `1 - 1/L`, the rest spread evenly over the other states; uniform
    /// `π`. For data whose phases may repeat or be visited out of order.
    Ergodic,
}

/// Options of [`train`].
#[derive(Debug, Clone, PartialEq)]
pub struct TrainOptions {
    /// The number of states `K` (>= 1).
    pub states: usize,
    /// The initial transition structure.
    pub topology: Topology,
    /// The most Baum-Welch iterations (E-steps).
    pub max_iter: usize,
    /// Convergence: stop when the log-likelihood rose by less than
    /// `tol · max(1, |ln p|)` in one iteration.
    pub tol: f64,
    /// Relative variance floor: the temporal variance of a state is at least
    /// `var_floor_rel · Var(t)` and the conditional spatial variance
    /// `Σ_s,g,i - Σ_ts,g,i²/Σ_t,g` at least `var_floor_abs + var_floor_rel · Var(d_i)`,
    /// with `Var(·)` the variance of all samples of all demonstrations.
    pub var_floor_rel: f64,
    /// Absolute floor of the conditional spatial variance (squared mesh units; the default
    /// `1e-8` is (0.1 mm)² for metres). It keeps mesh elements that do not vary at all (a
    /// distance fixed by the robot's geometry) at a finite weight.
    pub var_floor_abs: f64,
}

impl Default for TrainOptions {
    fn default() -> Self {
        Self { states: 5, topology: Topology::LeftRight, max_iter: 100, tol: 1e-6, var_floor_rel: 1e-4, var_floor_abs: 1e-8 }
    }
}

/// What [`train`] did.
#[derive(Debug, Clone, PartialEq)]
pub struct TrainReport {
    /// The total log-likelihood `Σ_demos ln p(X | λ)` at each E-step: entry 0 is the
    /// initial model's, the last the returned model's. Non-decreasing (Baum-Welch is EM,
    /// and the floors are constraints of the M-step, not an added term).
    pub log_likelihood: Vec<f64>,
    /// The number of M-steps done.
    pub iterations: usize,
    /// Whether the convergence test was met (rather than `max_iter` reached).
    pub converged: bool,
}

/// Sufficient statistics over all demonstrations for one M-step.
struct Posteriors {
    /// Per demonstration, `γ_j(g)` row-major `T × K`.
    gamma: Vec<Vec<f64>>,
    /// `Σ_demos Σ_j ξ_j(g, h)`, `K × K`.
    xi: Vec<f64>,
    /// `Σ_demos γ_0(g)`.
    gamma0: Vec<f64>,
}

struct Floors {
    t: f64,
    s: Vec<f64>,
}

fn check_options(opts: &TrainOptions) -> Result<(), MeshError> {
    if opts.states == 0 {
        return Err(MeshError::Empty { what: "CHMM states" });
    }
    for (what, v) in [("tol", opts.tol), ("var_floor_rel", opts.var_floor_rel), ("var_floor_abs", opts.var_floor_abs)] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(MeshError::BadValue { what, value: v, expected: "finite and >= 0" });
        }
    }
    Ok(())
}

/// Trains a CHMM on the demonstrations by Baum-Welch.
///
/// * **Initialisation** (as in Calinon's time-based initialisation): every demonstration is
///   cut into `K` equal time segments, sample `j` of `T` going to state `⌊j K / T⌋`; the
///   Gaussians are the M-step of this hard segmentation, `w` its sample shares, and `a`, `π`
///   follow [`TrainOptions::topology`] with `L` = mean samples per state.
/// * **E-step**: log-space forward-backward per demonstration,
///   `γ_j(g) = α_j(g) β_j(g) / p(X)`, `ξ_j(g,h) = α_j(g) a_gh b_h(x_{j+1}) β_{j+1}(h) / p(X)`.
/// * **M-step** (exact, under the floors): `π_g ∝ Σ γ_0(g)`, `a_gh ∝ Σ ξ(g,h)`,
///   `w_g ∝ Σ γ(g)`; with `n_g = Σ γ(g)` the weighted moments `µ_t = Σ γ t / n_g`,
///   `S_tt`, `µ_s,i`, `S_ts,i`, `S_ss,i`. The emission is the product of the temporal
///   marginal and `m` linear-Gaussian conditionals, so its maximiser is the temporal
///   variance `Σ_t = max(S_tt, floor_t)`, the least-squares slope `b_i = S_ts,i / S_tt` and
///   the residual variance `v_i = max(S_ss,i - S_ts,i²/S_tt, floor_s,i)`, stored as
///   `Σ_ts,i = b_i Σ_t`, `Σ_s,i = v_i + b_i² Σ_t`. Clamping a 1-D variance at its floor is
///   the constrained maximiser, so the likelihood never decreases. A state with
///   (numerically) no occupancy keeps its Gaussians.
/// * **Convergence**: stop when an E-step's log-likelihood rose by less than
///   `tol · max(1, |ln p|)`, or after `max_iter` E-steps. The returned model is the one
///   whose log-likelihood is the report's last entry.
///
/// # Errors
/// [`MeshError::Empty`] for no demonstrations, `K = 0` or a state no sample falls into at
/// initialisation (demonstrations shorter than `K`); [`MeshError::WrongSize`] for
/// demonstrations of different mesh dimensions; [`MeshError::BadValue`] for bad options or
/// a likelihood that is not finite.
pub fn train(demos: &[Demonstration<'_>], opts: &TrainOptions) -> Result<(Chmm, TrainReport), MeshError> {
    check_options(opts)?;
    let first = demos.first().ok_or(MeshError::Empty { what: "demonstrations" })?;
    let m = first.dim();
    if let Some(d) = demos.iter().find(|d| d.dim() != m) {
        return Err(MeshError::WrongSize { what: "demonstration mesh dimension", expected: m, got: d.dim() });
    }
    let k = opts.states;
    let floors = data_floors(demos, opts);

    // Initialisation: hard equal-time segmentation.
    let mut post = Posteriors {
        gamma: demos
            .iter()
            .map(|d| {
                let t_len = d.len();
                let mut gm = vec![0.0; t_len * k];
                for j in 0..t_len {
                    gm[j * k + j * k / t_len] = 1.0;
                }
                gm
            })
            .collect(),
        xi: vec![0.0; k * k],
        gamma0: vec![0.0; k],
    };
    let n_total: usize = demos.iter().map(|d| d.len()).sum();
    let l = (n_total as f64 / (demos.len() * k) as f64).max(1.0);
    let stay = if k == 1 { 1.0 } else { 1.0 - 1.0 / l };
    let mut transition = vec![0.0; k * k];
    let mut prior = vec![0.0; k];
    match opts.topology {
        Topology::LeftRight => {
            prior[0] = 1.0;
            for g in 0..k {
                if g + 1 < k {
                    transition[g * k + g] = stay;
                    transition[g * k + g + 1] = 1.0 - stay;
                } else {
                    transition[g * k + g] = 1.0;
                }
            }
        }
        Topology::Ergodic => {
            prior.iter_mut().for_each(|p| *p = 1.0 / k as f64);
            for g in 0..k {
                for h in 0..k {
                    transition[g * k + h] = if g == h { stay } else { (1.0 - stay) / (k - 1) as f64 };
                }
            }
        }
    }
    let mut p = ChmmParameters {
        prior,
        transition,
        weight: vec![1.0 / k as f64; k],
        mu_t: vec![0.0; k],
        var_t: vec![1.0; k],
        mu_s: vec![0.0; k * m],
        cov_ts: vec![0.0; k * m],
        var_s: vec![1.0; k * m],
    };
    let occupancy = emission_m_step(demos, &post, &floors, &mut p, m);
    if occupancy.contains(&0.0) {
        return Err(MeshError::Empty { what: "an HMM state at initialisation (demonstrations shorter than K)" });
    }
    let mut model = Chmm::from_parameters(p)?;

    let mut report = TrainReport { log_likelihood: Vec::new(), iterations: 0, converged: false };
    for _ in 0..opts.max_iter.max(1) {
        let ll = e_step(&model, demos, &mut post);
        if !ll.is_finite() {
            return Err(MeshError::BadValue { what: "log-likelihood", value: ll, expected: "finite" });
        }
        if let Some(&prev) = report.log_likelihood.last() {
            report.log_likelihood.push(ll);
            if ll - prev < opts.tol * ll.abs().max(1.0) {
                report.converged = true;
                return Ok((model, report));
            }
        } else {
            report.log_likelihood.push(ll);
        }
        if report.log_likelihood.len() == opts.max_iter.max(1) {
            break;
        }
        let mut p = model.p.clone();
        let s0: f64 = post.gamma0.iter().sum();
        for g in 0..k {
            p.prior[g] = post.gamma0[g] / s0;
            let row = &post.xi[g * k..(g + 1) * k];
            let rs: f64 = row.iter().sum();
            if rs > 0.0 {
                for (a, &x) in p.transition[g * k..(g + 1) * k].iter_mut().zip(row) {
                    *a = x / rs;
                }
            }
        }
        emission_m_step(demos, &post, &floors, &mut p, m);
        model.p = p;
        model.refresh();
        report.iterations += 1;
    }
    Ok((model, report))
}

/// The floors of [`TrainOptions`] from the pooled data variance.
fn data_floors(demos: &[Demonstration<'_>], opts: &TrainOptions) -> Floors {
    let m = demos[0].dim();
    let n: f64 = demos.iter().map(|d| d.len() as f64).sum();
    let (mut st, mut sd) = (0.0, vec![0.0; m]);
    for d in demos {
        for j in 0..d.len() {
            st += d.times[j];
            for (a, &x) in sd.iter_mut().zip(d.sample(j)) {
                *a += x;
            }
        }
    }
    let mt = st / n;
    sd.iter_mut().for_each(|a| *a /= n);
    let (mut vt, mut vd) = (0.0, vec![0.0; m]);
    for d in demos {
        for j in 0..d.len() {
            vt += (d.times[j] - mt).powi(2);
            for ((a, &x), &mu) in vd.iter_mut().zip(d.sample(j)).zip(&sd) {
                *a += (x - mu).powi(2);
            }
        }
    }
    // The temporal floor also gets a tiny absolute part so one-sample data stay valid.
    let t = (opts.var_floor_rel * vt / n).max(1e-12 * (1.0 + mt * mt));
    let s = vd.iter().map(|v| (opts.var_floor_abs + opts.var_floor_rel * v / n).max(f64::MIN_POSITIVE)).collect();
    Floors { t, s }
}

/// Updates `w, µ, Σ` of `p` from the posteriors (the emission part of the M-step); returns
/// the occupancies `n_g`.
fn emission_m_step(demos: &[Demonstration<'_>], post: &Posteriors, floors: &Floors, p: &mut ChmmParameters, m: usize) -> Vec<f64> {
    let k = p.prior.len();
    let mut n = vec![0.0; k];
    let mut st = vec![0.0; k];
    let mut sd = vec![0.0; k * m];
    for (d, gm) in demos.iter().zip(&post.gamma) {
        for j in 0..d.len() {
            let (t, x) = (d.times[j], d.sample(j));
            for g in 0..k {
                let w = gm[j * k + g];
                if w == 0.0 {
                    continue;
                }
                n[g] += w;
                st[g] += w * t;
                for (a, &xi) in sd[g * m..(g + 1) * m].iter_mut().zip(x) {
                    *a += w * xi;
                }
            }
        }
    }
    let total: f64 = n.iter().sum();
    // A state explaining less than this share of the samples keeps its Gaussians.
    let tiny = 1e-10 * total;
    let mut mu_t = vec![0.0; k];
    let mut mu_s = vec![0.0; k * m];
    for g in 0..k {
        if n[g] > tiny {
            mu_t[g] = st[g] / n[g];
            for i in 0..m {
                mu_s[g * m + i] = sd[g * m + i] / n[g];
            }
        }
    }
    let mut stt = vec![0.0; k];
    let mut sts = vec![0.0; k * m];
    let mut sss = vec![0.0; k * m];
    for (d, gm) in demos.iter().zip(&post.gamma) {
        for j in 0..d.len() {
            let (t, x) = (d.times[j], d.sample(j));
            for g in 0..k {
                let w = gm[j * k + g];
                if w == 0.0 || n[g] <= tiny {
                    continue;
                }
                let dt = t - mu_t[g];
                stt[g] += w * dt * dt;
                let mu = &mu_s[g * m..(g + 1) * m];
                let ts = &mut sts[g * m..(g + 1) * m];
                let ss = &mut sss[g * m..(g + 1) * m];
                for i in 0..m {
                    let ds = x[i] - mu[i];
                    ts[i] += w * dt * ds;
                    ss[i] += w * ds * ds;
                }
            }
        }
    }
    for g in 0..k {
        p.weight[g] = n[g] / total;
        if n[g] <= tiny {
            continue;
        }
        let s_tt = stt[g] / n[g];
        let var_t = s_tt.max(floors.t);
        p.mu_t[g] = mu_t[g];
        p.var_t[g] = var_t;
        for i in 0..m {
            let idx = g * m + i;
            let (s_ts, s_ss) = (sts[idx] / n[g], sss[idx] / n[g]);
            // The least-squares slope; none when the state saw (numerically) one time only.
            let b = if s_tt > 1e-12 * floors.t { s_ts / s_tt } else { 0.0 };
            let resid = (s_ss - b * s_ts).max(floors.s[i]);
            p.mu_s[idx] = mu_s[idx];
            p.cov_ts[idx] = b * var_t;
            p.var_s[idx] = resid + b * b * var_t;
        }
    }
    n
}

/// Log-space forward-backward over all demonstrations; fills `post`, returns the total
/// log-likelihood.
fn e_step(model: &Chmm, demos: &[Demonstration<'_>], post: &mut Posteriors) -> f64 {
    let k = model.k;
    post.xi.iter_mut().for_each(|x| *x = 0.0);
    post.gamma0.iter_mut().for_each(|x| *x = 0.0);
    let (mut lb, mut la, mut lbeta) = (Vec::new(), Vec::new(), Vec::new());
    let mut total = 0.0;
    for (d, gm) in demos.iter().zip(post.gamma.iter_mut()) {
        model.log_emissions(d, &mut lb);
        let ll = model.forward(&lb, &mut la);
        total += ll;
        let t_len = d.len();
        lbeta.clear();
        lbeta.resize(t_len * k, 0.0);
        for j in (0..t_len - 1).rev() {
            for g in 0..k {
                lbeta[j * k + g] = log_sum_exp((0..k).map(|h| model.ln_trans[g * k + h] + lb[(j + 1) * k + h] + lbeta[(j + 1) * k + h]));
            }
        }
        for j in 0..t_len {
            let row = &mut gm[j * k..(j + 1) * k];
            for g in 0..k {
                row[g] = (la[j * k + g] + lbeta[j * k + g] - ll).exp();
            }
            // Renormalise against rounding.
            let s: f64 = row.iter().sum();
            if s > 0.0 {
                row.iter_mut().for_each(|x| *x /= s);
            }
            if j + 1 < t_len {
                for g in 0..k {
                    let a = la[j * k + g] - ll;
                    if a == f64::NEG_INFINITY {
                        continue;
                    }
                    for h in 0..k {
                        post.xi[g * k + h] += (a + model.ln_trans[g * k + h] + lb[(j + 1) * k + h] + lbeta[(j + 1) * k + h]).exp();
                    }
                }
            }
        }
        for (a, &x) in post.gamma0.iter_mut().zip(&gm[..k]) {
            *a += x;
        }
    }
    total
}
