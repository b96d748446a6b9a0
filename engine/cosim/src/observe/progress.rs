//! A progress bar on stderr for runs longer than a second, only when stderr is a terminal.
//!
//! [`crate::Master::run`] makes one per run and updates it at every communication point;
//! the bar shows the fraction of simulated time done, the current time and an estimate of
//! the wall time left.

use crate::time::Time;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::time::Instant;

/// The progress bar of one run: simulated time between start and stop, drawn only when
/// enabled, on a terminal, and after the first wall-clock second.
pub struct Progress {
    bar: Option<ProgressBar>,
    enabled: bool,
    started: Instant,
    start: Time,
    stop: Time,
}

impl Progress {
    /// `enabled = false` never draws (tests, `--quiet`, pipes).
    pub fn new(start: Time, stop: Time, enabled: bool) -> Self {
        Progress { bar: None, enabled: enabled && std::io::stderr().is_terminal(), started: Instant::now(), start, stop }
    }

    /// Cheap to call at every communication point: draws only after the first second.
    pub fn update(&mut self, t: Time) {
        if !self.enabled {
            return;
        }
        let total = self.stop.0.saturating_sub(self.start.0).max(1);
        let done = t.0.saturating_sub(self.start.0);
        match &self.bar {
            Some(bar) => bar.set_position(done * 1000 / total),
            None if self.started.elapsed().as_secs_f64() >= 1.0 => {
                let bar = ProgressBar::with_draw_target(Some(1000), ProgressDrawTarget::stderr());
                bar.set_style(
                    ProgressStyle::with_template("{bar:40.cyan/blue} {percent:>3}% sim time {msg} eta {eta}").expect("static template"),
                );
                bar.set_position(done * 1000 / total);
                self.bar = Some(bar);
            }
            None => {}
        }
        if let Some(bar) = &self.bar {
            bar.set_message(format!("{t}"));
        }
    }

    /// Writes a line to stderr above the bar (or plainly, when none is drawn).
    pub fn println(&self, line: &str) {
        match &self.bar {
            Some(bar) => bar.println(line),
            None => eprintln!("{line}"),
        }
    }

    /// Removes the bar, if one was drawn.
    pub fn finish(&mut self) {
        if let Some(bar) = self.bar.take() {
            bar.finish_and_clear();
        }
    }
}
