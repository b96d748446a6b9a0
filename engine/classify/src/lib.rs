//! # mimic-classify
//!
//! Model-free trajectory similarity after Sec. 3.8 of the thesis: a path of any dimension
//! is split recursively into a binary **shape tree** ((3.37)-(3.38)); each node stores
//! subspace projection lengths, inverse condition numbers and PCA eigenvalues
//! ((3.39)-(3.42)) in a **curvature tree**; two trees are compared by the depth-weighted
//! sum `l_f` over corresponding nodes (Alg. 7). `l_f` is invariant to rigid motions and
//! uniform scaling (Theorem 5).
//!
//! Trees are built once per trajectory ([`CurvatureTree::build`], serializable), so a 1:1
//! comparison ([`similarity`]) only walks two flat arrays and allocates nothing.
//!
//! Baselines with the same calling convention ([`Measure`]): windowed DTW, LCSS and the
//! discrete Fréchet distance ([`baselines`]). A seeded generator of gesture-like data sets
//! ([`dataset`]) and a 1-NN / dendrogram evaluation harness ([`eval`]) reproduce the
//! experiments of Sec. 3.9.3.
//!
//! Input convention everywhere: a row-major `&[f64]` of shape `(n_points, dim)`
//! ([`PathView`]), or an nalgebra matrix of that shape through [`Path::from_matrix`].
//!
//! ```
//! use mimic_classify::{BasisMethod, CurvatureTree, PathView, TreeConfig, similarity};
//! // an arc of a widening helix and the same arc rotated, shifted and scaled
//! let a: Vec<f64> = (0..40).flat_map(|k| {
//!     let t = k as f64 / 39.0 * std::f64::consts::PI;
//!     [(1.0 + t) * t.cos(), (1.0 + t) * t.sin(), 0.1 * t]
//! }).collect();
//! let b: Vec<f64> = a.chunks(3).flat_map(|p| [3.0 * p[1] + 1.0, -3.0 * p[0], 3.0 * p[2] - 2.0]).collect();
//! let config = TreeConfig::new(3, BasisMethod::Parent);
//! let ta = CurvatureTree::build(PathView::new(&a, 3)?, config)?;
//! let tb = CurvatureTree::build(PathView::new(&b, 3)?, config)?;
//! assert!(similarity(&ta, &tb, 3)? < 1e-9);
//! # Ok::<(), mimic_classify::ClassifyError>(())
//! ```

mod basis;
mod curvature_tree;
mod error;
mod measure;
mod path;
mod shape_tree;
mod similarity;
mod split;
mod subspace;
mod tree_data;

pub mod baselines;
pub mod dataset;
pub mod eval;

pub use basis::BasisMethod;
pub use curvature_tree::{CurvatureTree, MAX_DEPTH, TreeConfig};
pub use error::{ClassifyError, Result};
pub use measure::{CurvatureTreeMeasure, DtwMeasure, FrechetMeasure, LcssMeasure, Measure};
pub use path::{Path, PathView};
pub use shape_tree::{ShapeNode, ShapeTree};
pub use similarity::{similarity, similarity_symmetric};
pub use split::TIE_TOL;
pub use subspace::{RANK_TOL, feature_len};
