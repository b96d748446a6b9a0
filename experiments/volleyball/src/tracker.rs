//! The puck tracker's estimator (thesis Sec. 2.10.1: motion capture at 250 Hz, "LS regression
//! based on 20 frames"): noisy position samples, and a least-squares fit of the flight (A.1)
//! over the latest `window` frames. With the in-plane gravity `g` known, (A.1) is linear in
//! the unknowns: with `s_i = t_i - t_mean`,
//!
//! ```text
//! x_i = x_m + vx s_i,        y_i + g s_i^2 / 2 = y_m + vy s_i,
//! ```
//!
//! two straight-line regressions on the same centred design (well conditioned); the state is
//! then moved to the newest frame's time. Fixed-size ring buffer, no allocation.

use crate::impact::Parabola;

/// Most frames a fit may use.
pub const MAX_WINDOW: usize = 64;

/// Ring buffer of `(t, x, y)` frames and the LS fit of (A.1).
#[derive(Debug, Clone)]
pub struct FlightFit {
    window: usize,
    g: f64,
    frames: [[f64; 3]; MAX_WINDOW],
    len: usize,
    head: usize,
}

impl FlightFit {
    /// `window` in `2..=MAX_WINDOW` (checked by the unit's builder).
    pub fn new(window: usize, g: f64) -> Self {
        FlightFit { window: window.clamp(2, MAX_WINDOW), g, frames: [[0.0; 3]; MAX_WINDOW], len: 0, head: 0 }
    }

    pub fn clear(&mut self) {
        self.len = 0;
        self.head = 0;
    }

    /// Frames held (at most `window`).
    pub fn len(&self) -> usize {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    pub fn push(&mut self, t: f64, x: f64, y: f64) {
        self.frames[self.head] = [t, x, y];
        self.head = (self.head + 1) % self.window;
        self.len = (self.len + 1).min(self.window);
    }

    /// The least-squares flight through the held frames, at the newest frame's time; `None`
    /// until `window` frames are held.
    pub fn fit(&self) -> Option<Parabola> {
        if self.len < self.window {
            return None;
        }
        let frames = &self.frames[..self.window];
        let n = self.window as f64;
        let tm = frames.iter().map(|f| f[0]).sum::<f64>() / n;
        let (mut sxx, mut sx, mut sy, mut sxs, mut sys) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for f in frames {
            let s = f[0] - tm;
            let yc = f[2] + 0.5 * self.g * s * s;
            sxx += s * s;
            sx += f[1];
            sy += yc;
            sxs += s * f[1];
            sys += s * yc;
        }
        if !(sxx > 0.0) {
            return None;
        }
        let (xm, ym, vx, vy) = (sx / n, sy / n, sxs / sxx, sys / sxx);
        let mid = Parabola { t0: tm, p0: [xm, ym], v0: [vx, vy], g: self.g };
        let t_new = frames.iter().map(|f| f[0]).fold(f64::NEG_INFINITY, f64::max);
        Some(Parabola { t0: t_new, p0: mid.position(t_new), v0: mid.velocity(t_new), g: self.g })
    }
}

/// Gaussian noise from a seed: SplitMix64 and the Box-Muller transform (the tracker's
/// measurement noise; deterministic per seed, no dependency).
#[derive(Debug, Clone)]
pub struct Noise {
    state: u64,
    spare: Option<f64>,
}

impl Noise {
    pub fn new(seed: u64) -> Self {
        Noise { state: seed ^ 0x9E37_79B9_7F4A_7C15, spare: None }
    }

    fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in (0, 1).
    fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    /// A standard normal sample.
    pub fn normal(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        let (u1, u2) = (self.uniform(), self.uniform());
        let r = (-2.0 * u1.ln()).sqrt();
        let th = std::f64::consts::TAU * u2;
        self.spare = Some(r * th.sin());
        r * th.cos()
    }
}
