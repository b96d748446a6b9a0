//! Closed-form distance between two segments (Ericson, *Real-Time Collision Detection*,
//! Sec. 5.1.9), used for exact sphere and capsule distances: a capsule is a segment with a
//! radius, a sphere a segment of length zero, and
//! `dist = max(0, |closest(p1 + s d1, p2 + t d2)| - r1 - r2)`.

use nalgebra::Vector3;

const EPS: f64 = 1e-18;

/// Smallest distance between segments `[p1, q1]` and `[p2, q2]`.
pub(crate) fn segment_segment_distance(p1: &Vector3<f64>, q1: &Vector3<f64>, p2: &Vector3<f64>, q2: &Vector3<f64>) -> f64 {
    let (c1, c2) = segment_closest_points(p1, q1, p2, q2);
    (c1 - c2).norm()
}

/// Closest points `(c1, c2)` of segments `[p1, q1]` and `[p2, q2]` (Ericson, Sec. 5.1.9);
/// degenerate segments (points) are handled.
pub fn segment_closest_points(p1: &Vector3<f64>, q1: &Vector3<f64>, p2: &Vector3<f64>, q2: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let d1 = q1 - p1;
    let d2 = q2 - p2;
    let r = p1 - p2;
    let a = d1.dot(&d1);
    let e = d2.dot(&d2);
    let f = d2.dot(&r);
    let (s, t);
    if a <= EPS && e <= EPS {
        return (*p1, *p2);
    }
    if a <= EPS {
        s = 0.0;
        t = (f / e).clamp(0.0, 1.0);
    } else {
        let c = d1.dot(&r);
        if e <= EPS {
            t = 0.0;
            s = (-c / a).clamp(0.0, 1.0);
        } else {
            let b = d1.dot(&d2);
            let denom = a * e - b * b;
            let mut s0 = if denom > EPS * a * e { ((b * f - c * e) / denom).clamp(0.0, 1.0) } else { 0.0 };
            let mut t0 = (b * s0 + f) / e;
            if t0 < 0.0 {
                t0 = 0.0;
                s0 = (-c / a).clamp(0.0, 1.0);
            } else if t0 > 1.0 {
                t0 = 1.0;
                s0 = ((b - c) / a).clamp(0.0, 1.0);
            }
            s = s0;
            t = t0;
        }
    }
    (p1 + d1 * s, p2 + d2 * t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parallel_offset_segments() {
        let d = segment_segment_distance(
            &Vector3::new(0.0, 0.0, 0.0),
            &Vector3::new(1.0, 0.0, 0.0),
            &Vector3::new(0.5, 1.0, 0.0),
            &Vector3::new(2.0, 1.0, 0.0),
        );
        assert!((d - 1.0).abs() < 1e-15);
    }

    #[test]
    fn crossing_segments_at_height() {
        let d = segment_segment_distance(
            &Vector3::new(-1.0, 0.0, 0.0),
            &Vector3::new(1.0, 0.0, 0.0),
            &Vector3::new(0.0, -1.0, 0.3),
            &Vector3::new(0.0, 1.0, 0.3),
        );
        assert!((d - 0.3).abs() < 1e-15);
    }

    #[test]
    fn endpoint_to_endpoint_and_points() {
        let d = segment_segment_distance(
            &Vector3::new(0.0, 0.0, 0.0),
            &Vector3::new(1.0, 0.0, 0.0),
            &Vector3::new(2.0, 0.0, 0.0),
            &Vector3::new(3.0, 1.0, 0.0),
        );
        assert!((d - 1.0).abs() < 1e-15);
        let p = Vector3::new(0.3, 0.4, 0.0);
        let z = Vector3::zeros();
        assert!((segment_segment_distance(&p, &p, &z, &z) - 0.5).abs() < 1e-15);
    }
}
