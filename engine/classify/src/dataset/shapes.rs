//! The 32 base gesture shapes: curves `t in [0, 1] -> R^3` of extent about 1, drawn as a
//! hand would draw them in front of a sensor (mostly in a plane, with some depth).
//!
//! Half are smooth parametric curves, half are strokes through corner points (letters,
//! polygons, arrows) that are rounded like a tracked hand would round them.

use std::f64::consts::{PI, TAU};

/// Number of base shapes.
pub const N_BASE_SHAPES: usize = 32;

/// Names of the base shapes, index = class.
pub const BASE_SHAPE_NAMES: [&str; N_BASE_SHAPES] = [
    "circle",
    "figure eight",
    "spiral",
    "helix",
    "sine wave",
    "three-petal rose",
    "heart",
    "lissajous 3:2",
    "conical helix",
    "growing wave",
    "semicircle",
    "cycloid",
    "s-curve",
    "cardioid",
    "astroid",
    "saddle loop",
    "square",
    "triangle",
    "star",
    "letter Z",
    "letter N",
    "letter M",
    "letter W",
    "letter L",
    "letter V",
    "check mark",
    "arrow up",
    "staircase",
    "zigzag",
    "square wave",
    "hook",
    "3D corner",
];

fn stroke(corners: &[[f64; 3]], t: f64) -> [f64; 3] {
    // Arc-length parameterized polyline, then rounded by averaging over a small window
    // of the parameter (a hand does not draw sharp corners).
    let lengths: Vec<f64> = corners.windows(2).map(|w| (0..3).map(|k| (w[1][k] - w[0][k]).powi(2)).sum::<f64>().sqrt()).collect();
    let total: f64 = lengths.iter().sum();
    let at = |s: f64| -> [f64; 3] {
        let mut s = s.clamp(0.0, 1.0) * total;
        for (i, &l) in lengths.iter().enumerate() {
            if s <= l || i == lengths.len() - 1 {
                let u = if l > 0.0 { (s / l).min(1.0) } else { 0.0 };
                return [0, 1, 2].map(|k| corners[i][k] + u * (corners[i + 1][k] - corners[i][k]));
            }
            s -= l;
        }
        corners[corners.len() - 1]
    };
    let h = 0.03;
    let taps = [-1.0, -0.5, 0.0, 0.5, 1.0];
    let mut p = [0.0; 3];
    for tap in taps {
        let q = at(t + tap * h);
        (0..3).for_each(|k| p[k] += q[k] / taps.len() as f64);
    }
    p
}

/// Point of base shape `class` at parameter `t in [0, 1]`; `class` is taken modulo
/// [`N_BASE_SHAPES`].
pub fn base_shape(class: usize, t: f64) -> [f64; 3] {
    let th = TAU * t;
    match class % N_BASE_SHAPES {
        0 => [th.cos(), th.sin(), 0.1 * th.sin()],
        1 => [th.sin(), (2.0 * th).sin() * 0.5, 0.1 * th.cos()],
        2 => {
            let r = 0.2 + 0.8 * t;
            [r * (2.0 * th).cos(), r * (2.0 * th).sin(), 0.1 * t]
        }
        3 => [(3.0 * th).cos() * 0.5, (3.0 * th).sin() * 0.5, 2.0 * t - 1.0],
        4 => [2.0 * t - 1.0, (2.0 * th).sin() * 0.5, 0.1 * th.cos()],
        5 => {
            let r = (3.0 * PI * t).sin();
            [r * (PI * t).cos(), r * (PI * t).sin(), 0.1 * r]
        }
        6 => {
            let x = 16.0 * th.sin().powi(3) / 16.0;
            let y = (13.0 * th.cos() - 5.0 * (2.0 * th).cos() - 2.0 * (3.0 * th).cos() - (4.0 * th).cos()) / 16.0;
            [x, y, 0.1 * th.sin()]
        }
        7 => [(3.0 * th).sin(), (2.0 * th).sin(), 0.2 * th.cos()],
        8 => {
            let r = 1.0 - 0.8 * t;
            [r * (2.0 * th).cos(), r * (2.0 * th).sin(), 1.5 * t]
        }
        9 => [2.0 * t - 1.0, t * (3.0 * th).sin(), 0.1 * t],
        10 => [(PI * t).cos(), (PI * t).sin(), 0.2 * t],
        11 => {
            let u = 3.0 * th;
            [(u - u.sin()) / (3.0 * TAU) * 2.0 - 1.0, (1.0 - u.cos()) * 0.3, 0.1 * t]
        }
        12 => {
            let u = PI * (2.0 * t).min(1.0);
            let v = PI * (2.0 * t - 1.0).max(0.0);
            if t < 0.5 { [-u.sin() * 0.5, 0.5 + 0.5 * u.cos(), 0.1 * t] } else { [v.sin() * 0.5, -0.5 + 0.5 * v.cos(), 0.1 * t] }
        }
        13 => {
            let r = 0.5 * (1.0 - th.cos());
            [r * th.cos(), r * th.sin(), 0.1 * th.sin()]
        }
        14 => [th.cos().powi(3), th.sin().powi(3), 0.1 * th.cos()],
        15 => [th.cos(), th.sin(), 0.4 * (2.0 * th).sin()],
        16 => stroke(&[[-1., -1., 0.], [1., -1., 0.], [1., 1., 0.], [-1., 1., 0.], [-1., -1., 0.]], t),
        17 => stroke(&[[-1., -0.8, 0.], [1., -0.8, 0.], [0., 0.9, 0.1], [-1., -0.8, 0.]], t),
        18 => {
            let pts: Vec<[f64; 3]> = (0..=5)
                .map(|k| {
                    let a = PI / 2.0 + k as f64 * 4.0 * PI / 5.0;
                    [a.cos(), a.sin(), 0.05 * k as f64]
                })
                .collect();
            stroke(&pts, t)
        }
        19 => stroke(&[[-1., 1., 0.], [1., 1., 0.], [-1., -1., 0.1], [1., -1., 0.1]], t),
        20 => stroke(&[[-1., -1., 0.], [-1., 1., 0.], [1., -1., 0.1], [1., 1., 0.1]], t),
        21 => stroke(&[[-1., -1., 0.], [-0.5, 1., 0.], [0., 0., 0.], [0.5, 1., 0.], [1., -1., 0.]], t),
        22 => stroke(&[[-1., 1., 0.], [-0.5, -1., 0.], [0., 0., 0.1], [0.5, -1., 0.], [1., 1., 0.]], t),
        23 => stroke(&[[-0.6, 1., 0.], [-0.6, -1., 0.], [0.8, -1., 0.2]], t),
        24 => stroke(&[[-1., 1., 0.], [0., -1., 0.2], [1., 1., 0.]], t),
        25 => stroke(&[[-1., 0., 0.], [-0.4, -0.8, 0.], [1., 1., 0.1]], t),
        26 => stroke(&[[0., -1., 0.], [0., 1., 0.], [-0.6, 0.4, 0.], [0., 1., 0.], [0.6, 0.4, 0.]], t),
        27 => stroke(
            &[
                [-1., -1., 0.],
                [-0.5, -1., 0.],
                [-0.5, -0.33, 0.],
                [0., -0.33, 0.],
                [0., 0.33, 0.],
                [0.5, 0.33, 0.],
                [0.5, 1., 0.],
                [1., 1., 0.],
            ],
            t,
        ),
        28 => stroke(&[[-1., 0., 0.], [-0.6, 0.8, 0.], [-0.2, -0.8, 0.], [0.2, 0.8, 0.], [0.6, -0.8, 0.], [1., 0., 0.]], t),
        29 => stroke(
            &[
                [-1., 0., 0.],
                [-1., 0.7, 0.],
                [-0.33, 0.7, 0.],
                [-0.33, -0.7, 0.],
                [0.33, -0.7, 0.],
                [0.33, 0.7, 0.],
                [1., 0.7, 0.],
                [1., 0., 0.],
            ],
            t,
        ),
        30 => {
            if t < 0.6 {
                [0.5, 1.0 - 2.5 * t, 0.0]
            } else {
                let a = PI * (t - 0.6) / 0.4;
                [0.5 * a.cos(), -0.5 - 0.5 * a.sin(), 0.1 * a.sin()]
            }
        }
        _ => stroke(&[[0., 0., 0.], [1., 0., 0.], [1., 1., 0.], [1., 1., 1.]], t),
    }
}
