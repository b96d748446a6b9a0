//! Input paths: `n_points x dim` coordinates stored row-major in one flat `f64` buffer.
//!
//! Row `k` (point `p_k`) occupies `data[k * dim .. (k + 1) * dim]`. This layout is what a
//! NumPy array of shape `(n_points, dim)` in C order hands over without a copy, which is
//! why the whole crate speaks [`PathView`].

use crate::error::{ClassifyError, Result};
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

/// A validated, borrowed path: `n_points x dim`, row-major, all coordinates finite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathView<'a> {
    data: &'a [f64],
    dim: usize,
}

impl<'a> PathView<'a> {
    /// Wraps a row-major buffer of shape `(data.len() / dim, dim)`.
    ///
    /// Rejects `dim == 0`, a length that is not a multiple of `dim`, and any NaN or
    /// infinite coordinate (naming the point and coordinate).
    pub fn new(data: &'a [f64], dim: usize) -> Result<Self> {
        if dim == 0 {
            return Err(ClassifyError::DimensionTooSmall { dim, min: 1 });
        }
        if !data.len().is_multiple_of(dim) {
            return Err(ClassifyError::ShapeMismatch { len: data.len(), dim });
        }
        if let Some(i) = data.iter().position(|v| !v.is_finite()) {
            return Err(ClassifyError::NonFinite { point: i / dim, coord: i % dim, value: data[i] });
        }
        Ok(Self { data, dim })
    }

    /// Number of points `n`.
    pub fn n_points(&self) -> usize {
        self.data.len() / self.dim
    }

    /// Dimension `d` of every point.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Point `p_k` as a slice of length `dim`.
    #[inline]
    pub fn point(&self, k: usize) -> &'a [f64] {
        &self.data[k * self.dim..(k + 1) * self.dim]
    }

    /// The flat row-major buffer.
    pub fn as_slice(&self) -> &'a [f64] {
        self.data
    }

    /// Copies the view into an owned [`Path`].
    pub fn to_path(&self) -> Path {
        Path { data: self.data.to_vec(), dim: self.dim }
    }
}

/// An owned path: `n_points x dim`, row-major. Built through [`Path::new`], so always valid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Path {
    data: Vec<f64>,
    dim: usize,
}

impl Path {
    /// Takes ownership of a row-major buffer of shape `(data.len() / dim, dim)`, with the
    /// same checks as [`PathView::new`].
    pub fn new(data: Vec<f64>, dim: usize) -> Result<Self> {
        PathView::new(&data, dim)?;
        Ok(Self { data, dim })
    }

    /// Copies an nalgebra matrix of shape `(n_points, dim)` (one point per row).
    pub fn from_matrix(points: &DMatrix<f64>) -> Result<Self> {
        let (n, d) = points.shape();
        let mut data = Vec::with_capacity(n * d);
        for row in points.row_iter() {
            data.extend(row.iter().copied());
        }
        Self::new(data, d)
    }

    /// The path as an nalgebra matrix of shape `(n_points, dim)`.
    pub fn to_matrix(&self) -> DMatrix<f64> {
        DMatrix::from_row_slice(self.n_points(), self.dim, &self.data)
    }

    /// Borrowed view.
    pub fn view(&self) -> PathView<'_> {
        PathView { data: &self.data, dim: self.dim }
    }

    /// Number of points `n`.
    pub fn n_points(&self) -> usize {
        self.data.len() / self.dim
    }

    /// Dimension `d`.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Point `p_k`.
    pub fn point(&self, k: usize) -> &[f64] {
        &self.data[k * self.dim..(k + 1) * self.dim]
    }

    /// The flat row-major buffer.
    pub fn as_slice(&self) -> &[f64] {
        &self.data
    }
}
