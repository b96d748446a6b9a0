//! Helpers shared by the PL-field tests: random polylines and crossing detection.
#![allow(dead_code)]
use mimic_control::pl_field::PlField;

/// A small deterministic generator (SplitMix64) for test data.
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.uniform()
    }
    /// Standard normal (Box-Muller).
    pub fn normal(&mut self) -> f64 {
        let u1 = self.uniform().max(1e-300);
        let u2 = self.uniform();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }
}

pub fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

pub fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum::<f64>().sqrt()
}

/// A random polyline in `m` dimensions (2 or 3): `segments` segments with lengths in
/// `[0.05, 0.3]`, turning by at most `max_turn` rad per vertex; random segment durations and
/// strengths in `kappa`.
pub fn random_field(rng: &mut Rng, m: usize, segments: usize, max_turn: f64, kappa: (f64, f64)) -> PlField {
    let mut dir = vec![0.0; m];
    dir[0] = 1.0;
    let mut p = vec![0.0; m];
    let mut points = p.clone();
    let mut times = vec![0.0];
    let mut t = 0.0;
    for _ in 0..segments {
        // rotate dir by a random angle <= max_turn about a random axis orthogonal to it
        let mut u: Vec<f64> = (0..m).map(|_| rng.normal()).collect();
        let along: f64 = u.iter().zip(&dir).map(|(a, b)| a * b).sum();
        for d in 0..m {
            u[d] -= along * dir[d];
        }
        let un = norm(&u).max(1e-12);
        let g = rng.range(0.0, max_turn);
        for d in 0..m {
            dir[d] = g.cos() * dir[d] + g.sin() * u[d] / un;
        }
        let dn = norm(&dir);
        dir.iter_mut().for_each(|x| *x /= dn);
        let l = rng.range(0.05, 0.3);
        for d in 0..m {
            p[d] += l * dir[d];
        }
        points.extend_from_slice(&p);
        t += l / rng.range(0.1, 0.5);
        times.push(t);
    }
    let k: Vec<f64> = (0..segments).map(|_| rng.range(kappa.0, kappa.1)).collect();
    PlField::new(&points, &times, &k, m).expect("random field is valid")
}

/// A point on the mid hyperplane `h_i` at distance `d` from `p_{m,i}` in a random direction
/// orthogonal to segment `i`.
pub fn on_hyperplane(rng: &mut Rng, f: &PlField, i: usize, d: f64) -> Vec<f64> {
    let m = f.dim();
    let a = f.direction(i);
    let mut u: Vec<f64> = (0..m).map(|_| rng.normal()).collect();
    let along: f64 = u.iter().zip(a).map(|(x, y)| x * y).sum();
    for k in 0..m {
        u[k] -= along * a[k];
    }
    let un = norm(&u);
    (0..m).map(|k| 0.5 * (f.point(i)[k] + f.point(i + 1)[k]) + d * u[k] / un).collect()
}

/// Signed distance of `x` to the mid hyperplane `h_i` (positive past it).
pub fn past_hyperplane(f: &PlField, i: usize, x: &[f64]) -> f64 {
    let a = f.direction(i);
    (0..f.dim()).map(|k| (x[k] - 0.5 * (f.point(i)[k] + f.point(i + 1)[k])) * a[k]).sum()
}

/// Crossings of the mid hyperplanes by a traced curve `(steps + 1, m)` with step `dt`: for
/// each `h_i` (i >= 1) the first crossing as `(time, point)`, linearly interpolated.
pub fn crossings(f: &PlField, curve: &[f64], dt: f64) -> Vec<Option<(f64, Vec<f64>)>> {
    let m = f.dim();
    let rows = curve.len() / m;
    (0..f.segments())
        .map(|i| {
            for s in 1..rows {
                let (a, b) = (&curve[(s - 1) * m..s * m], &curve[s * m..(s + 1) * m]);
                let (da, db) = (past_hyperplane(f, i, a), past_hyperplane(f, i, b));
                if da < 0.0 && db >= 0.0 {
                    let u = da / (da - db);
                    let x: Vec<f64> = (0..m).map(|k| a[k] + u * (b[k] - a[k])).collect();
                    return Some(((s - 1) as f64 * dt + u * dt, x));
                }
            }
            None
        })
        .collect()
}

pub fn mid(f: &PlField, i: usize) -> Vec<f64> {
    (0..f.dim()).map(|k| 0.5 * (f.point(i)[k] + f.point(i + 1)[k])).collect()
}
