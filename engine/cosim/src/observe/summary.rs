//! The end-of-run summary: steps taken, rejected and shortened, simulated time reached,
//! wall time and real-time factor, rows per recorder, and who ended the run early; what
//! `mimic run` prints and `--json` writes.

use crate::time::Time;
use std::fmt;

/// What a run did ([`crate::Master::run`], [`crate::Master::finish`]); `Display` writes it
/// in one line plus one per recorder.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct Summary {
    /// The system's name.
    pub system: String,
    /// Accepted communication steps.
    pub steps: u64,
    /// Steps rejected by the variable-step algorithm (or redone after an early return).
    pub rejected_steps: u64,
    /// Communication steps shortened by a unit's early return.
    pub early_returns: u64,
    /// The last communication point reached.
    pub end_time: Time,
    /// Wall-clock duration of the run, seconds.
    pub wall_seconds: f64,
    /// Simulated seconds per wall-clock second.
    pub real_time_factor: f64,
    /// Rows written per recorder file.
    pub recorded_rows: Vec<(String, u64)>,
    /// The unit that ended the run early by asking to terminate (FMI `terminateSimulation`).
    pub terminated_by: Option<String>,
}

impl fmt::Display for Summary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}: {} steps to {} in {:.3} s wall (real-time factor {:.1}), {} rejected, {} early returns",
            self.system, self.steps, self.end_time, self.wall_seconds, self.real_time_factor, self.rejected_steps, self.early_returns
        )?;
        if let Some(unit) = &self.terminated_by {
            write!(f, "; ended by unit '{unit}' (terminate request)")?;
        }
        for (file, rows) in &self.recorded_rows {
            write!(f, "\n  {file}: {rows} rows")?;
        }
        Ok(())
    }
}
