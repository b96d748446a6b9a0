//! Smoothing before downsampling (Sec. 2.7): the Laplacian amplifies noise (`F(nabla^2 f) ~
//! u^2 F(u)`), so support points are chosen on a smoothed copy, either by a spatial moving
//! average (SMA) or by an FFT low-pass.

use crate::error::{LteError, Result};
use std::f64::consts::PI;

/// Which smoothing to apply to the path used for choosing support points.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Smoothing {
    /// Use the path as is.
    None,
    /// Centred moving average over `2 * half_window + 1` points (shrinking at the ends).
    MovingAverage { half_window: usize },
    /// FFT low-pass keeping the lowest `keep` fraction (0..1] of the frequencies. The chord
    /// between the end points is removed first and added back afterwards, and the residual is
    /// mirrored, so the ends neither ring nor move.
    Fourier { keep: f64 },
}

/// Returns the smoothed copy of row-major `(n, m)` points.
///
/// Errors: `InvalidDimension` for `m = 0`, `ShapeMismatch` when the length is not a multiple
/// of `m`, `InvalidParameter` for `keep` outside `(0, 1]`.
pub fn smooth(points: &[f64], m: usize, how: Smoothing) -> Result<Vec<f64>> {
    if m == 0 {
        return Err(LteError::InvalidDimension { m });
    }
    if !points.len().is_multiple_of(m) {
        return Err(LteError::ShapeMismatch { what: "points (n x m, row-major)", expected: points.len() / m * m, got: points.len() });
    }
    if let Smoothing::Fourier { keep } = how
        && !(keep > 0.0 && keep <= 1.0)
    {
        return Err(LteError::InvalidParameter { what: "Fourier keep fraction", value: keep, expected: "a fraction in (0, 1]" });
    }
    Ok(smooth_unchecked(points, m, how))
}

/// [`smooth`] for validated input.
fn smooth_unchecked(points: &[f64], m: usize, how: Smoothing) -> Vec<f64> {
    let n = points.len() / m;
    if n == 0 {
        return Vec::new();
    }
    match how {
        Smoothing::None => points.to_vec(),
        Smoothing::MovingAverage { half_window } => {
            let mut prefix = vec![0.0; (n + 1) * m];
            for i in 0..n {
                for d in 0..m {
                    prefix[(i + 1) * m + d] = prefix[i * m + d] + points[i * m + d];
                }
            }
            let mut out = vec![0.0; n * m];
            for i in 0..n {
                let h = half_window.min(i).min(n - 1 - i);
                let (a, b) = (i - h, i + h + 1);
                for d in 0..m {
                    out[i * m + d] = (prefix[b * m + d] - prefix[a * m + d]) / (b - a) as f64;
                }
            }
            out
        }
        Smoothing::Fourier { keep } => {
            let keep = keep.clamp(0.0, 1.0);
            let len = (2 * n).next_power_of_two();
            let mut out = vec![0.0; n * m];
            let mut re = vec![0.0; len];
            let mut im = vec![0.0; len];
            for d in 0..m {
                let (x0, x1) = (points[d], points[(n - 1) * m + d]);
                let chord = |i: usize| x0 + (x1 - x0) * i as f64 / (n.max(2) - 1) as f64;
                // Mirror the detrended residual: r_0..r_{n-1}, r_{n-1}..r_0, zero padding.
                for k in 0..len {
                    let i = if k < n {
                        k
                    } else if k < 2 * n {
                        2 * n - 1 - k
                    } else {
                        usize::MAX
                    };
                    re[k] = if i == usize::MAX { 0.0 } else { points[i * m + d] - chord(i) };
                    im[k] = 0.0;
                }
                fft(&mut re, &mut im, false);
                let cut = ((len / 2) as f64 * keep).ceil() as usize;
                for k in 0..len {
                    let f = k.min(len - k);
                    if f > cut {
                        re[k] = 0.0;
                        im[k] = 0.0;
                    }
                }
                fft(&mut re, &mut im, true);
                for i in 0..n {
                    out[i * m + d] = re[i] / len as f64 + chord(i);
                }
            }
            out
        }
    }
}

/// In-place iterative radix-2 FFT (`inverse` without the `1/len` factor).
fn fft(re: &mut [f64], im: &mut [f64], inverse: bool) {
    let n = re.len();
    let mut j = 0;
    for i in 1..n {
        let mut bit = n >> 1;
        while j & bit != 0 {
            j ^= bit;
            bit >>= 1;
        }
        j |= bit;
        if i < j {
            re.swap(i, j);
            im.swap(i, j);
        }
    }
    let mut len = 2;
    while len <= n {
        let ang = 2.0 * PI / len as f64 * if inverse { 1.0 } else { -1.0 };
        let (ws, wc) = ang.sin_cos();
        for start in (0..n).step_by(len) {
            let (mut cr, mut ci) = (1.0, 0.0);
            for k in 0..len / 2 {
                let (a, b) = (start + k, start + k + len / 2);
                let (xr, xi) = (re[b] * cr - im[b] * ci, re[b] * ci + im[b] * cr);
                re[b] = re[a] - xr;
                im[b] = im[a] - xi;
                re[a] += xr;
                im[a] += xi;
                let t = cr * wc - ci * ws;
                ci = cr * ws + ci * wc;
                cr = t;
            }
        }
        len <<= 1;
    }
}
