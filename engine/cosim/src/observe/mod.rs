//! Observers of a run: CSV recorders, the progress bar, the summary.

pub mod progress;
pub mod recorder;
pub mod summary;
