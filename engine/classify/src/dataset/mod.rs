//! A seeded generator of gesture-like data sets in the spirit of Sec. 3.9.3 (the Kinect
//! recordings of the thesis are proprietary): 32 base classes of 3D hand paths, 8 paused
//! variants, a 6D variant by concatenation and a noisy variant.

mod generator;
mod shapes;

pub use generator::{Dataset, DatasetConfig, PAUSED_BASES};
pub use shapes::{BASE_SHAPE_NAMES, N_BASE_SHAPES, base_shape};
