//! The per-segment PL systems `xdot = A x + b` as matrices (3.26)-(3.27), for inspection
//! and tests; [`PlField::velocity`](super::PlField::velocity) evaluates them without forming
//! the matrices.

use super::PlField;
use nalgebra::{DMatrix, DVector};

/// One affine system `xdot = a x + b`.
#[derive(Debug, Clone, PartialEq)]
pub struct PlSystem {
    /// `A` `(m, m)`.
    pub a: DMatrix<f64>,
    /// `b` `(m)`.
    pub b: DVector<f64>,
}

impl PlSystem {
    /// `A x + b`.
    pub fn eval(&self, x: &DVector<f64>) -> DVector<f64> {
        &self.a * x + &self.b
    }
}

impl PlField {
    /// The parallel system of segment `i` (3.26): `A = 0`, `b = (p_{i+1} - p_i) / (t_{i+1} - t_i)`.
    pub fn parallel_system(&self, i: usize) -> PlSystem {
        let m = self.dim();
        let a1 = DVector::from_column_slice(self.direction(i));
        PlSystem { a: DMatrix::zeros(m, m), b: a1 * self.parallel_speed(i) }
    }

    /// The orthogonal system of segment `i` (3.27) in the closed form
    /// `A = -kappa_i (I - a_1 a_1^T)`, `b = -A p_{m,i}`.
    pub fn orthogonal_system(&self, i: usize) -> PlSystem {
        let m = self.dim();
        let a1 = DVector::from_column_slice(self.direction(i));
        let a = -(DMatrix::identity(m, m) - &a1 * a1.transpose()) * self.kappa()[i];
        let pm = (DVector::from_column_slice(self.point(i)) + DVector::from_column_slice(self.point(i + 1))) * 0.5;
        let b = -(&a * pm);
        PlSystem { a, b }
    }
}
