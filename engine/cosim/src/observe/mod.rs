//! Observers of a run: CSV recorders, the progress bar, the summary.
//!
//! They watch the master without steering it: a [`recorder::CsvRecorder`] writes chosen
//! signals from the exchange buffers at each recorded communication point,
//! [`progress::Progress`] shows simulated time on a terminal, and [`summary::Summary`]
//! counts what the run did.

pub mod progress;
pub mod recorder;
pub mod summary;
