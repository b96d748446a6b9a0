//! Evaluation harness of Sec. 3.9.3: all-pairs distance matrices with timing per 1:1
//! comparison, 1-nearest-neighbour leave-one-out accuracy (Tables 3.6-3.9) and the
//! dendrogram criterion of Table 3.10.

mod dendrogram;
mod matrix;

pub use dendrogram::{dendrogram_accuracy, top_split};
pub use matrix::{DistanceMatrix, one_nn_accuracy};
