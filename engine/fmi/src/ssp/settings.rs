//! The `[system]` section of the file translated from an SSP: the caller's options first,
//! then mimic's `org.mimic.system` annotation, then the SSD's default experiment.

use super::annotation::{ALGORITHMS, MimicSystem, time};
use super::ssd::{SSD_FILE, Ssd};
use super::{Report, SspOptions};
use mimic_cosim::system::file::TimeSpec;

/// The `[system]` section of the generated file.
#[derive(Clone, Debug)]
pub(crate) struct Settings {
    pub name: String,
    pub start: Option<TimeSpec>,
    pub stop: TimeSpec,
    pub step: TimeSpec,
    pub algorithm: Option<String>,
    pub mimic: MimicSystem,
}

/// Chooses the `[system]` settings: the caller's options first (the command line's
/// `--step`, `--algorithm`, `--stop`), then the `org.mimic.system` annotation, then the
/// default experiment (start and stop only).
pub(crate) fn settings(ssd: &Ssd, opts: &SspOptions, rep: &mut Report) -> Option<Settings> {
    let file = SSD_FILE;
    let m = ssd.mimic.clone().unwrap_or_default();
    let opt_time = |rep: &mut Report, flag: &str, v: &Option<String>| -> Option<TimeSpec> {
        let v = v.as_ref()?;
        match time(v) {
            Ok(t) => Some(t),
            Err(e) => {
                rep.err(file, "", format!("--{flag}: {e}"));
                None
            }
        }
    };
    let step = opt_time(rep, "step", &opts.step).or(m.step.clone());
    let stop = opt_time(rep, "stop", &opts.stop).or(m.stop.clone()).or(ssd.stop.map(TimeSpec::Secs));
    let start = m.start.clone().or(ssd.start.filter(|s| *s != 0.0).map(TimeSpec::Secs));
    let algorithm = match &opts.algorithm {
        Some(a) if !ALGORITHMS.contains(&a.as_str()) => {
            rep.err(file, "", format!("--algorithm {a}: not one of {}", ALGORITHMS.join(", ")));
            None
        }
        Some(a) => Some(a.clone()),
        None => m.algorithm.clone(),
    };
    if step.is_none() {
        rep.err(file, "", "no step: give --step or the org.mimic.system annotation");
    }
    if stop.is_none() {
        rep.err(file, "", "no stop time: give --stop, <ssd:DefaultExperiment stopTime> or the org.mimic.system annotation");
    }
    Some(Settings { name: opts.name.clone().unwrap_or_else(|| ssd.name.clone()), start, stop: stop?, step: step?, algorithm, mimic: m })
}
