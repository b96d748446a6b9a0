//! LQR/LTE cost-function augmentation (thesis (3.17)-(3.18), appendix B).
//!
//! Two references: the fixed `P^` (states `p^_i`, inputs `u^_i`) and the LTE-deformed `P˘`
//! (`p˘_i`, `u˘_i`), replanned from the system's past at every step. The cost (3.17) is
//!
//! ```text
//! S_k = sum_{i=k}^{n} dp^_i^T Q dp^_i + du^_i^T R du^_i + dp˘_i^T L dp˘_i + du˘_i^T M du˘_i
//! dp^_i = p_i - p^_i,  du^_i = u_i - u^_i,  dp˘_i = p_i - p˘_i,  du˘_i = u_i - u˘_i
//! ```
//!
//! and the cost-to-go has the general quadratic form of appendix B in `z = (dp^, dp˘)`:
//!
//! ```text
//! S_k = v1^T dp^ + w1^T dp˘ + dp^^T v2 + dp˘^T w2
//!     + dp^^T X dp^ + dp^^T Y1 dp˘ + dp˘^T Y2 dp^ + dp˘^T Z dp˘ + c
//! ```
//!
//! Backward induction: with `A_ = diag(A, A)`, `B_ = (B; B)`, `H = [X Y1; Y2 Z]`,
//! `g = ((v1 + v2)/2; (w1 + w2)/2)` and the offsets `e = (-B u^ + d^; -B u˘ + d˘)`,
//! `d = A p_i + B u_i - p_{i+1}` of each reference (zero for dynamically consistent ones,
//! which is the thesis' assumption `dp_{k} = A dp_{k-1} + B du_{k-1}`):
//!
//! ```text
//! G   = R + M + B^T (X + Y1 + Y2 + Z) B                                   (3.18)
//! u   = G^-1 [ (R + B^T (X + Y2) B) u^ + (M + B^T (Y1 + Z) B) u˘
//!            - B^T (X + Y2) A dp^ - B^T (Y1 + Z) A dp˘ - B_^T (H d + g) ]
//!     = C1 u^ + C2 u˘ + C3 dp^ + C4 dp˘ + c5
//! H'  = diag(Q, L) + A_^T H A_ - Quz^T G^-1 Quz,      Quz = B_^T H A_
//! g'  = A_^T (H e + g) + Quz^T k,                     k = C1 u^ + C2 u˘ + c5
//! c'  = c + e^T H e + 2 g^T e + u^^T R u^ + u˘^T M u˘ + qu^T k
//! ```
//!
//! Reading of appendix B: the printed (3.18) writes `(1/2) B^T (Y1 + Y2)` for both cross
//! terms, which equals ours when `Y1` is symmetric (it is whenever `Q = L`, `R = M`, as in
//! Table 3.3); we implement the general form, collect the appendix' printed `X'`, `Y1'`, ...
//! updates into the block form above (the same algebra, without the typos of the extracted
//! text, e.g. `C~1 u^ + C2 u^` where `u˘` is meant), and check it against the batch
//! least-squares optimum over all inputs (tests/lqr_lte.rs). The form is kept symmetric:
//! `Y2 = Y1^T`, `v1 = v2`, `w1 = w2`.
//!
//! The weights of the `P^` terms can be scaled per stage (`ref_scale`): the thesis'
//! "collision avoidance can be prioritized dynamically through intelligent reweighting"; a
//! scale of 0 lets the replanned `P˘` alone decide at those samples.

use crate::error::{ControlError, Result, dim};
use crate::linalg::{cholesky_in_place, cholesky_solve_in_place};
use nalgebra::DMatrix;

/// The decomposition (3.18) of the first optimal input, `u = C1 u^ + C2 u˘ + C3 dp^ + C4 dp˘ + c5`.
#[derive(Debug, Clone, PartialEq)]
pub struct InputTerms {
    pub c1: DMatrix<f64>,
    pub c2: DMatrix<f64>,
    pub c3: DMatrix<f64>,
    pub c4: DMatrix<f64>,
    pub c5: DMatrix<f64>,
}

/// The two reference trajectories over one horizon of `N` steps: `p_hat`, `p_breve`:
/// `(N + 1) nx` values (state `i` at `i nx..(i + 1) nx`); `u_hat`, `u_breve`: `N nu` values;
/// `ref_scale`: empty (all 1) or `N + 1` factors on `Q`, `R` per stage.
#[derive(Debug, Clone, Copy)]
pub struct Horizon<'a> {
    pub p_hat: &'a [f64],
    pub u_hat: &'a [f64],
    pub p_breve: &'a [f64],
    pub u_breve: &'a [f64],
    pub ref_scale: &'a [f64],
}

/// Cost-augmented LQR controller: weights and the scratch of the backward recursion, sized
/// once; [`CostAugmentedLqr::control`] allocates nothing.
#[derive(Debug, Clone)]
pub struct CostAugmentedLqr {
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    q: DMatrix<f64>,
    r: DMatrix<f64>,
    l: DMatrix<f64>,
    m: DMatrix<f64>,
    // scratch, nz = 2 nx
    h: DMatrix<f64>,   // nz x nz
    hn: DMatrix<f64>,  // nz x nz
    ha: DMatrix<f64>,  // nz x nz (H A_)
    hb: DMatrix<f64>,  // nz x nu (H B_)
    quz: DMatrix<f64>, // nu x nz
    kz: DMatrix<f64>,  // nu x nz (solution of G K = -Quz)
    quu: DMatrix<f64>, // nu x nu
    g: DMatrix<f64>,   // nz x 1
    e: DMatrix<f64>,   // nz x 1
    heg: DMatrix<f64>, // nz x 1 (H e + g)
    qu: DMatrix<f64>,  // nu x 1
    kff: DMatrix<f64>, // nu x 1
    c: f64,
}

fn shape(m: &DMatrix<f64>) -> String {
    format!("{}x{}", m.nrows(), m.ncols())
}

impl CostAugmentedLqr {
    /// System `(A, B)` (nx x nx, nx x nu) and weights `Q, L` (nx x nx), `R, M` (nu x nu).
    /// `R + M` must be positive definite, `Q, L, R, M` finite.
    pub fn new(
        a: DMatrix<f64>,
        b: DMatrix<f64>,
        q: DMatrix<f64>,
        r: DMatrix<f64>,
        l: DMatrix<f64>,
        m: DMatrix<f64>,
    ) -> Result<CostAugmentedLqr> {
        let (nx, nu) = (a.nrows(), b.ncols());
        if nx == 0 || nu == 0 {
            return Err(dim("A / B", "at least one state and one input", shape(&b)));
        }
        let sq = format!("{nx}x{nx}");
        let su = format!("{nu}x{nu}");
        for (name, mat, want) in
            [("A", &a, (nx, nx)), ("B", &b, (nx, nu)), ("Q", &q, (nx, nx)), ("L", &l, (nx, nx)), ("R", &r, (nu, nu)), ("M", &m, (nu, nu))]
        {
            if mat.shape() != want {
                let expected = if want.1 == nx && want.0 == nx {
                    sq.clone()
                } else if want == (nu, nu) {
                    su.clone()
                } else {
                    format!("{nx}x{nu}")
                };
                return Err(dim(name, expected, shape(mat)));
            }
            if mat.iter().any(|x| !x.is_finite()) {
                return Err(ControlError::NonFinite(name));
            }
        }
        let mut rm = &r + &m;
        if !cholesky_in_place(&mut rm) {
            return Err(ControlError::NotPositiveDefinite("R + M"));
        }
        let nz = 2 * nx;
        Ok(CostAugmentedLqr {
            h: DMatrix::zeros(nz, nz),
            hn: DMatrix::zeros(nz, nz),
            ha: DMatrix::zeros(nz, nz),
            hb: DMatrix::zeros(nz, nu),
            quz: DMatrix::zeros(nu, nz),
            kz: DMatrix::zeros(nu, nz),
            quu: DMatrix::zeros(nu, nu),
            g: DMatrix::zeros(nz, 1),
            e: DMatrix::zeros(nz, 1),
            heg: DMatrix::zeros(nz, 1),
            qu: DMatrix::zeros(nu, 1),
            kff: DMatrix::zeros(nu, 1),
            c: 0.0,
            a,
            b,
            q,
            r,
            l,
            m,
        })
    }

    /// State dimension `nx`.
    pub fn nx(&self) -> usize {
        self.a.nrows()
    }

    /// Input dimension `nu`.
    pub fn nu(&self) -> usize {
        self.b.ncols()
    }

    fn check(&self, p: &[f64], hz: &Horizon, u: &[f64]) -> Result<usize> {
        let (nx, nu) = (self.nx(), self.nu());
        if p.len() != nx {
            return Err(dim("state p", nx, p.len()));
        }
        if u.len() != nu {
            return Err(dim("input u", nu, u.len()));
        }
        if hz.u_hat.is_empty() || !hz.u_hat.len().is_multiple_of(nu) {
            return Err(dim("u_hat (horizon N >= 1)", format!("N * {nu}, N >= 1"), hz.u_hat.len()));
        }
        let n = hz.u_hat.len() / nu;
        for (name, s, want) in [("p_hat", hz.p_hat, (n + 1) * nx), ("p_breve", hz.p_breve, (n + 1) * nx), ("u_breve", hz.u_breve, n * nu)] {
            if s.len() != want {
                return Err(dim(name, want, s.len()));
            }
        }
        if !hz.ref_scale.is_empty() && hz.ref_scale.len() != n + 1 {
            return Err(dim("ref_scale", n + 1, hz.ref_scale.len()));
        }
        let all = p.iter().chain(hz.p_hat).chain(hz.u_hat).chain(hz.p_breve).chain(hz.u_breve);
        if all.clone().any(|x| !x.is_finite()) {
            return Err(ControlError::NonFinite("state or reference"));
        }
        if hz.ref_scale.iter().any(|s| !(*s >= 0.0 && s.is_finite())) {
            return Err(ControlError::Parameter("ref_scale must be finite and >= 0".into()));
        }
        Ok(n)
    }

    /// The optimal first input for state `p` over the horizon `hz` into `u`, by the backward
    /// recursion (3.18) / appendix B from `S_N = diag(Q, L)` (scaled). Returns the optimal
    /// cost `S_0` at `p`. No allocation.
    pub fn control(&mut self, p: &[f64], hz: &Horizon, u: &mut [f64]) -> Result<f64> {
        let n = self.check(p, hz, u)?;
        self.backward(hz, n)?;
        // u = K z + k with z = (p - p^_0, p - p˘_0)
        let (nx, nu) = (self.nx(), self.nu());
        let mut cost = self.c;
        for i in 0..nu {
            u[i] = self.kff[(i, 0)];
        }
        let z = |j: usize| {
            if j < nx { p[j] - hz.p_hat[j] } else { p[j - nx] - hz.p_breve[j - nx] }
        };
        for j in 0..2 * nx {
            let zj = z(j);
            for i in 0..nu {
                u[i] += self.kz[(i, j)] * zj;
            }
            cost += 2.0 * self.g[(j, 0)] * zj;
            for k in 0..2 * nx {
                cost += zj * self.h[(j, k)] * z(k);
            }
        }
        Ok(cost)
    }

    /// Runs the recursion down to stage 0; leaves `S_0` in `h, g, c` and the first stage's
    /// gains in `kz` (`K`) and `kff` (`k`).
    fn backward(&mut self, hz: &Horizon, n: usize) -> Result<()> {
        let scale = |i: usize| hz.ref_scale.get(i).copied().unwrap_or(1.0);
        // S_N = diag(s Q, L)
        self.h.fill(0.0);
        self.g.fill(0.0);
        self.c = 0.0;
        self.add_state_cost(scale(n));
        for i in (0..n).rev() {
            self.stage(hz, i, scale(i))?;
        }
        Ok(())
    }

    fn add_state_cost(&mut self, s: f64) {
        let nx = self.nx();
        for r in 0..nx {
            for c in 0..nx {
                self.h[(r, c)] += s * self.q[(r, c)];
                self.h[(nx + r, nx + c)] += self.l[(r, c)];
            }
        }
    }

    /// One backward step from `S_{i+1}` (in `h, g, c`) to `S_i`; the gains of stage `i` stay
    /// in `kz`, `kff`.
    fn stage(&mut self, hz: &Horizon, i: usize, s: f64) -> Result<()> {
        let (nx, nu) = (self.nx(), self.nu());
        let nz = 2 * nx;
        let uh = &hz.u_hat[i * nu..(i + 1) * nu];
        let ub = &hz.u_breve[i * nu..(i + 1) * nu];
        // e = (-B u^ + d^, -B u˘ + d˘), d = A p_i - p_{i+1} + B u_i  =>  e = A p_i - p_{i+1}
        for (half, pr) in [(0, hz.p_hat), (1, hz.p_breve)] {
            for r in 0..nx {
                let mut v = -pr[(i + 1) * nx + r];
                for c in 0..nx {
                    v += self.a[(r, c)] * pr[i * nx + c];
                }
                self.e[(half * nx + r, 0)] = v;
            }
        }
        // H A_ (A_ = diag(A, A)) and H B_ (B_ = (B; B))
        for r in 0..nz {
            for c in 0..nx {
                let (mut s1, mut s2) = (0.0, 0.0);
                for k in 0..nx {
                    s1 += self.h[(r, k)] * self.a[(k, c)];
                    s2 += self.h[(r, nx + k)] * self.a[(k, c)];
                }
                self.ha[(r, c)] = s1;
                self.ha[(r, nx + c)] = s2;
            }
            for c in 0..nu {
                let mut s1 = 0.0;
                for k in 0..nx {
                    s1 += (self.h[(r, k)] + self.h[(r, nx + k)]) * self.b[(k, c)];
                }
                self.hb[(r, c)] = s1;
            }
        }
        // G = s R + M + B_^T H B_ ;  Quz = B_^T H A_ = (H B_)^T A_  (H symmetric)
        for r in 0..nu {
            for c in 0..nu {
                let mut v = s * self.r[(r, c)] + self.m[(r, c)];
                for k in 0..nx {
                    v += (self.hb[(k, r)] + self.hb[(nx + k, r)]) * self.b[(k, c)];
                }
                self.quu[(r, c)] = v;
            }
            for c in 0..nz {
                let mut v = 0.0;
                for k in 0..nz {
                    v += self.hb[(k, r)] * self.ha_col_a(k, c);
                }
                self.quz[(r, c)] = v;
            }
        }
        // H e + g ; qu = B_^T (H e + g) - s R u^ - M u˘
        for r in 0..nz {
            let mut v = self.g[(r, 0)];
            for k in 0..nz {
                v += self.h[(r, k)] * self.e[(k, 0)];
            }
            self.heg[(r, 0)] = v;
        }
        for r in 0..nu {
            let mut v = 0.0;
            for k in 0..nx {
                v += self.b[(k, r)] * (self.heg[(k, 0)] + self.heg[(nx + k, 0)]);
            }
            for c in 0..nu {
                v -= s * self.r[(r, c)] * uh[c] + self.m[(r, c)] * ub[c];
            }
            self.qu[(r, 0)] = v;
        }
        // constant part of the cost before the solve destroys nothing we still need
        let mut dc = 0.0;
        for r in 0..nz {
            dc += 2.0 * self.g[(r, 0)] * self.e[(r, 0)];
            for k in 0..nz {
                dc += self.e[(r, 0)] * self.h[(r, k)] * self.e[(k, 0)];
            }
        }
        for r in 0..nu {
            for c in 0..nu {
                dc += s * uh[r] * self.r[(r, c)] * uh[c] + ub[r] * self.m[(r, c)] * ub[c];
            }
        }
        if !cholesky_in_place(&mut self.quu) {
            return Err(ControlError::NotPositiveDefinite("R + M + B^T (X + Y1 + Y2 + Z) B"));
        }
        // K = -G^-1 Quz, k = -G^-1 qu
        self.kz.copy_from(&self.quz);
        cholesky_solve_in_place(&self.quu, &mut self.kz);
        self.kz.neg_mut();
        self.kff.copy_from(&self.qu);
        cholesky_solve_in_place(&self.quu, &mut self.kff);
        self.kff.neg_mut();
        // H' = diag(sQ, L) + A_^T H A_ + Quz^T K
        for r in 0..nz {
            for c in 0..nz {
                let mut v = 0.0;
                for k in 0..nz {
                    v += self.ha_col_a(k, r) * self.ha[(k, c)];
                }
                for k in 0..nu {
                    v += self.quz[(k, r)] * self.kz[(k, c)];
                }
                self.hn[(r, c)] = v;
            }
        }
        // g' = A_^T (H e + g) + Quz^T k ; c' = c + dc + qu^T k
        for r in 0..nz {
            let mut v = 0.0;
            for k in 0..nz {
                v += self.ha_col_a(k, r) * self.heg[(k, 0)];
            }
            for k in 0..nu {
                v += self.quz[(k, r)] * self.kff[(k, 0)];
            }
            self.g[(r, 0)] = v;
        }
        let quk: f64 = (0..nu).map(|k| self.qu[(k, 0)] * self.kff[(k, 0)]).sum();
        self.c += dc + quk;
        for r in 0..nz {
            for c in 0..nz {
                self.h[(r, c)] = 0.5 * (self.hn[(r, c)] + self.hn[(c, r)]);
            }
        }
        self.add_state_cost(s);
        Ok(())
    }

    /// Entry `(k, c)` of `A_ = diag(A, A)`.
    #[inline]
    fn ha_col_a(&self, k: usize, c: usize) -> f64 {
        let nx = self.nx();
        match (k < nx, c < nx) {
            (true, true) => self.a[(k, c)],
            (false, false) => self.a[(k - nx, c - nx)],
            _ => 0.0,
        }
    }

    /// The appendix-B value function `S_0` after [`CostAugmentedLqr::control`]:
    /// `(X, Y1, Y2, Z)` blocks of `H`, and `v1 = v2`, `w1 = w2`, `c`.
    pub fn value_terms(&self) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, f64) {
        let nx = self.nx();
        (
            self.h.view((0, 0), (nx, nx)).into_owned(),
            self.h.view((0, nx), (nx, nx)).into_owned(),
            self.h.view((nx, 0), (nx, nx)).into_owned(),
            self.h.view((nx, nx), (nx, nx)).into_owned(),
            self.c,
        )
    }

    /// The (3.18) decomposition of the first input of the horizon `hz` (allocating; for
    /// inspection and tests): `u = C1 u^_0 + C2 u˘_0 + C3 dp^_0 + C4 dp˘_0 + c5`.
    pub fn input_terms(&mut self, hz: &Horizon) -> Result<InputTerms> {
        let (nx, nu) = (self.nx(), self.nu());
        let dummy_u = vec![0.0; nu];
        let p = hz.p_hat.get(..nx).unwrap_or(&[]).to_vec();
        let n = self.check(&p, hz, &dummy_u)?;
        // S_1: recurse down to stage 1, then form stage 0 by hand
        self.h.fill(0.0);
        self.g.fill(0.0);
        self.c = 0.0;
        let scale = |i: usize| hz.ref_scale.get(i).copied().unwrap_or(1.0);
        self.add_state_cost(scale(n));
        for i in (1..n).rev() {
            self.stage(hz, i, scale(i))?;
        }
        let s = scale(0);
        let (x, y1, y2, z) = (
            self.h.view((0, 0), (nx, nx)).into_owned(),
            self.h.view((0, nx), (nx, nx)).into_owned(),
            self.h.view((nx, 0), (nx, nx)).into_owned(),
            self.h.view((nx, nx), (nx, nx)).into_owned(),
        );
        let (a, b) = (&self.a, &self.b);
        let bt = b.transpose();
        let g = &self.r * s + &self.m + &bt * (&x + &y1 + &y2 + &z) * b;
        let gi = g.cholesky().ok_or(ControlError::NotPositiveDefinite("R + M + B^T (X + Y1 + Y2 + Z) B"))?;
        let c1 = gi.solve(&(&self.r * s + &bt * (&x + &y2) * b));
        let c2 = gi.solve(&(&self.m + &bt * (&y1 + &z) * b));
        let c3 = -gi.solve(&(&bt * (&x + &y2) * a));
        let c4 = -gi.solve(&(&bt * (&y1 + &z) * a));
        // c5 = -G^-1 B_^T (H d + g) with d = A p_0 + B u_0 - p_1 of each reference
        let mut d = DMatrix::zeros(2 * nx, 1);
        for (half, pr, ur) in [(0, hz.p_hat, hz.u_hat), (1, hz.p_breve, hz.u_breve)] {
            for r in 0..nx {
                let mut v = -pr[nx + r];
                for c in 0..nx {
                    v += a[(r, c)] * pr[c];
                }
                for c in 0..nu {
                    v += b[(r, c)] * ur[c];
                }
                d[(half * nx + r, 0)] = v;
            }
        }
        let hdg = &self.h * &d + &self.g;
        let bbar_t_hdg = &bt * (hdg.rows(0, nx) + hdg.rows(nx, nx));
        let c5 = -gi.solve(&bbar_t_hdg);
        Ok(InputTerms { c1, c2, c3, c4, c5 })
    }
}
