//! Simulation time as integer nanoseconds.
//!
//! Time is never accumulated in floating point: a run with a 1 ms base step reaches
//! `t = 10 s` exactly after 10 000 steps. Seconds appear only at the edges (system files,
//! CSV output, `f64` conversions for unit equations).

use std::fmt;

/// Nanoseconds per second.
pub const NANOS_PER_SEC: u64 = 1_000_000_000;

/// A point in simulation time, in nanoseconds since the epoch of the run (usually 0).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize, serde::Deserialize)]
pub struct Time(pub u64);

/// A span of simulation time, in nanoseconds.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize, serde::Deserialize)]
pub struct Duration(pub u64);

impl Time {
    /// The epoch, `t = 0`.
    pub const ZERO: Time = Time(0);

    /// The point `ns` nanoseconds after the epoch.
    pub const fn from_nanos(ns: u64) -> Self {
        Time(ns)
    }
    /// Nanoseconds since the epoch.
    pub const fn as_nanos(self) -> u64 {
        self.0
    }
    /// Seconds as `f64`, for use inside unit equations and output files.
    pub fn as_secs_f64(self) -> f64 {
        self.0 as f64 / NANOS_PER_SEC as f64
    }
    /// The span from `earlier` to `self`; `None` when `earlier` is later.
    pub fn since(self, earlier: Time) -> Option<Duration> {
        self.0.checked_sub(earlier.0).map(Duration)
    }
    /// `self + d`, or `None` when it would pass `u64::MAX` nanoseconds (about 584 years).
    pub fn checked_add(self, d: Duration) -> Option<Time> {
        self.0.checked_add(d.0).map(Time)
    }
}

impl Duration {
    /// No time at all.
    pub const ZERO: Duration = Duration(0);

    /// A span of `ns` nanoseconds.
    pub const fn from_nanos(ns: u64) -> Self {
        Duration(ns)
    }
    /// A span of `ms` milliseconds (overflows, as `u64` arithmetic does, past about 584
    /// years).
    pub const fn from_millis(ms: u64) -> Self {
        Duration(ms * 1_000_000)
    }
    /// The span in nanoseconds.
    pub const fn as_nanos(self) -> u64 {
        self.0
    }
    /// The span in seconds as `f64` (a step size inside unit equations).
    pub fn as_secs_f64(self) -> f64 {
        self.0 as f64 / NANOS_PER_SEC as f64
    }
}

impl std::ops::Add<Duration> for Time {
    type Output = Time;
    fn add(self, d: Duration) -> Time {
        Time(self.0 + d.0)
    }
}

impl std::ops::AddAssign<Duration> for Time {
    fn add_assign(&mut self, d: Duration) {
        self.0 += d.0;
    }
}

/// Why a number of seconds could not become whole nanoseconds.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TimeParseError {
    /// The seconds are NaN, infinite, negative, or more than `u64::MAX` nanoseconds.
    #[error("{0} is not a finite, non-negative number of seconds")]
    NotFiniteNonNegative(f64),
    /// The seconds would need rounding to more than a thousandth of a nanosecond (e.g.
    /// `1e-10`).
    #[error("{0} s is not a whole number of nanoseconds")]
    NotWholeNanos(f64),
    /// The text is neither a number nor a number followed by `s`, `ms`, `us`/`µs` or `ns`.
    #[error("'{0}' is not a time: write seconds as a number (0.001) or with a unit (\"1ms\", \"250us\", \"2s\", \"10ns\")")]
    BadText(String),
}

/// Converts seconds to whole nanoseconds, refusing values that would need rounding by
/// more than a thousandth of a nanosecond (a float artefact such as 0.1 s is accepted).
pub fn nanos_from_secs(secs: f64) -> Result<u64, TimeParseError> {
    if !secs.is_finite() || secs < 0.0 || secs > u64::MAX as f64 / NANOS_PER_SEC as f64 {
        return Err(TimeParseError::NotFiniteNonNegative(secs));
    }
    let ns = secs * NANOS_PER_SEC as f64;
    let rounded = ns.round();
    if (ns - rounded).abs() > 1e-3 * rounded.max(1.0) {
        return Err(TimeParseError::NotWholeNanos(secs));
    }
    Ok(rounded as u64)
}

/// Parses `"1ms"`, `"250us"`, `"2s"`, `"10ns"`, `"1.5s"` or a bare number of seconds.
pub fn nanos_from_text(text: &str) -> Result<u64, TimeParseError> {
    let t = text.trim();
    let split = t.find(|c: char| c.is_ascii_alphabetic()).unwrap_or(t.len());
    let (num, unit) = t.split_at(split);
    let value: f64 = num.trim().parse().map_err(|_| TimeParseError::BadText(text.to_string()))?;
    let scale = match unit.trim() {
        "" | "s" => 1.0,
        "ms" => 1e-3,
        "us" | "µs" => 1e-6,
        "ns" => 1e-9,
        _ => return Err(TimeParseError::BadText(text.to_string())),
    };
    nanos_from_secs(value * scale)
}

impl fmt::Display for Time {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} s", format_secs(self.0))
    }
}

impl fmt::Display for Duration {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} s", format_secs(self.0))
    }
}

/// Formats nanoseconds as seconds without float noise: `1500000` -> `0.0015`.
pub fn format_secs(ns: u64) -> String {
    let whole = ns / NANOS_PER_SEC;
    let frac = ns % NANOS_PER_SEC;
    if frac == 0 {
        return whole.to_string();
    }
    let digits = format!("{frac:09}");
    format!("{whole}.{}", digits.trim_end_matches('0'))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seconds_round_trip_without_float_drift() {
        assert_eq!(nanos_from_secs(0.001).unwrap(), 1_000_000);
        assert_eq!(nanos_from_secs(0.1).unwrap(), 100_000_000);
        assert_eq!(nanos_from_secs(10.0).unwrap(), 10 * NANOS_PER_SEC);
        assert_eq!(format_secs(1_500_000), "0.0015");
        assert_eq!(format_secs(2 * NANOS_PER_SEC), "2");
    }

    #[test]
    fn text_forms_and_rejections() {
        assert_eq!(nanos_from_text("1ms").unwrap(), 1_000_000);
        assert_eq!(nanos_from_text("250us").unwrap(), 250_000);
        assert_eq!(nanos_from_text("2 s").unwrap(), 2 * NANOS_PER_SEC);
        assert_eq!(nanos_from_text("0.5").unwrap(), 500_000_000);
        assert!(matches!(nanos_from_text("5 parsecs"), Err(TimeParseError::BadText(_))));
        assert!(matches!(nanos_from_secs(-1.0), Err(TimeParseError::NotFiniteNonNegative(_))));
        assert!(matches!(nanos_from_secs(f64::NAN), Err(TimeParseError::NotFiniteNonNegative(_))));
        assert!(matches!(nanos_from_secs(1e-10), Err(TimeParseError::NotWholeNanos(_))));
    }
}
