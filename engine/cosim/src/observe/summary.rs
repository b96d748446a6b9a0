//! The end-of-run summary.

use crate::time::Time;
use std::fmt;

#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct Summary {
    pub system: String,
    /// Accepted communication steps.
    pub steps: u64,
    /// Steps rejected by the variable-step algorithm (or redone after an early return).
    pub rejected_steps: u64,
    /// Communication steps shortened by a unit's early return.
    pub early_returns: u64,
    pub end_time: Time,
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
