//! `mimic run`: a system file to its stop time, with checkpoints (`--checkpoint-every`),
//! resume from the last checkpoint (`--resume DIR`) and a clean end on Ctrl-C.
//!
//! A checkpoint is taken at the first communication point at or after each multiple of the
//! interval (simulated time from the start), never at the stop time; it replaces
//! `DIR/checkpoint.mimic` atomically, and one line on stderr says so. `--resume DIR` reads
//! that file, loads the system file and overrides it names (refusing a file that changed
//! since), starts every unit afresh (Python children and remote servers included), puts the
//! checkpointed states back and records on from where the checkpoint stood.
//!
//! SIGINT (Ctrl-C) or SIGTERM ends the run after the current step: units terminated,
//! recordings flushed and complete up to that step, children gone, exit code 130. Python
//! units run in their own process group, so the terminal's Ctrl-C reaches only the master,
//! which ends them in order.

use crate::{EXIT_INVALID, EXIT_RUN_FAILED, MasterFlags, overrides, registry, report};
use mimic_cosim::checkpoint::{self, Checkpoint, RunOrigin};
use mimic_cosim::observe::progress::Progress;
use mimic_cosim::time::nanos_from_text;
use mimic_cosim::{Master, Time, error_chain, system};
use mimic_transport::Role;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};

/// Exit code of a run ended by SIGINT or SIGTERM (128 + SIGINT, as shells report it).
pub const EXIT_INTERRUPTED: u8 = 130;

/// `mimic run`'s arguments.
pub struct RunArgs {
    pub system: Option<PathBuf>,
    pub out: Option<PathBuf>,
    pub quiet: bool,
    pub json: bool,
    pub set: Vec<String>,
    pub no_report: bool,
    pub master: MasterFlags,
    pub checkpoint_every: Option<String>,
    pub resume: Option<PathBuf>,
}

static INTERRUPTED: AtomicBool = AtomicBool::new(false);

extern "C" fn on_signal(_: libc::c_int) {
    INTERRUPTED.store(true, Ordering::SeqCst);
}

/// SIGINT and SIGTERM set [`INTERRUPTED`] instead of killing the process.
fn catch_interrupts() {
    let handler = on_signal as extern "C" fn(libc::c_int) as libc::sighandler_t;
    // SAFETY: the handler only stores into an atomic, which is async-signal-safe.
    unsafe {
        libc::signal(libc::SIGINT, handler);
        libc::signal(libc::SIGTERM, handler);
    }
}

fn invalid(message: impl std::fmt::Display) -> ExitCode {
    eprintln!("error: {message}");
    ExitCode::from(EXIT_INVALID)
}

/// The fingerprint of a run's inputs: the system file's bytes, the overrides and the
/// master flags, so that a resume against an edited file is refused.
fn fingerprint(system: &Path, overrides: &[String], flags: &[(String, String)]) -> std::io::Result<String> {
    let mut bytes = std::fs::read(system)?;
    for o in overrides {
        bytes.extend_from_slice(b"\0set\0");
        bytes.extend_from_slice(o.as_bytes());
    }
    for (k, v) in flags {
        bytes.extend_from_slice(format!("\0{k}\0{v}").as_bytes());
    }
    Ok(format!("{:016x}", checkpoint::fnv1a64(&bytes)))
}

/// How this invocation starts: fresh (with an optional checkpoint interval) or from a
/// checkpoint, whose origin replaces the command line's system, overrides and flags.
fn plan(args: &mut RunArgs) -> Result<(RunOrigin, Option<Checkpoint>), String> {
    if let Some(dir) = &args.resume {
        let ck = Checkpoint::read(&dir.join(checkpoint::FILE_NAME)).map_err(|e| error_chain(&e))?;
        let o = &ck.origin;
        let now = fingerprint(&o.system_file, &o.overrides, &o.flags).map_err(|e| {
            format!("cannot read '{}', the system file of the checkpoint in {}: {e}", o.system_file.display(), dir.display())
        })?;
        if now != o.fingerprint {
            return Err(format!(
                "'{}' (or its overrides) changed since the checkpoint in {} was taken; resume needs the same system file",
                o.system_file.display(),
                dir.display()
            ));
        }
        args.system = Some(o.system_file.clone());
        args.set.clone_from(&o.overrides);
        args.master = MasterFlags::from_pairs(&o.flags);
        args.no_report |= o.no_report;
        args.out = Some(dir.clone());
        return Ok((o.clone(), Some(ck)));
    }
    let system = args.system.clone().ok_or("a system file is required (or --resume DIR)")?;
    let every_ns = match &args.checkpoint_every {
        Some(text) => match nanos_from_text(text) {
            Ok(0) | Err(_) => {
                return Err(format!("--checkpoint-every {text}: expected a positive simulated time (\"10s\", \"500ms\", 2.5)"));
            }
            Ok(ns) => ns,
        },
        None => 0,
    };
    let flags = args.master.pairs();
    // An unreadable file is reported by the loader, with its own message.
    let fingerprint = fingerprint(&system, &args.set, &flags).unwrap_or_default();
    let system_file = std::fs::canonicalize(&system).unwrap_or(system);
    Ok((RunOrigin { system_file, overrides: args.set.clone(), flags, every_ns, no_report: args.no_report, fingerprint }, None))
}

/// `mimic run` (see the module doc).
pub fn run(mut args: RunArgs) -> ExitCode {
    let (origin, resume_from) = match plan(&mut args) {
        Ok(p) => p,
        Err(e) => return invalid(e),
    };
    let original = args.system.clone().expect("plan sets the system");
    let mut set = args.set.clone();
    let flags = std::mem::take(&mut args.master);
    let (source, mut generated) = match crate::source(&original, flags, &mut set) {
        Ok(s) => s,
        Err(e) => return invalid(e),
    };
    let effective = match overrides::apply(&source, &set) {
        Ok(f) => f,
        Err(e) => return invalid(e),
    };
    let system = effective.path().to_path_buf();
    let registry = match registry::zenoh_settings(&system) {
        Ok(s) => registry::registry(s, Role::Master),
        Err(e) => return invalid(e),
    };
    let mut master = match system::load(&system, &registry) {
        Ok(m) => m,
        Err(e) => {
            if let Some(g) = generated.as_mut() {
                return invalid(format!("{e}\n{}", g.keep(&original)));
            }
            return invalid(e);
        }
    };
    if origin.every_ns > 0 {
        let units = master.units_without_serializable_state();
        if !units.is_empty() {
            return invalid(format!("--checkpoint-every: {}", checkpoint::CheckpointError::NotSerializable { units }));
        }
    }
    let out = args.out.clone().unwrap_or_else(|| PathBuf::from("out").join(master.name()));
    catch_interrupts();
    let stepped = step_to_stop(&mut master, &out, &origin, resume_from.as_ref(), args.quiet);
    let finished = master.finish();
    match (stepped, finished) {
        (Ok(Ending::Interrupted), _) => {
            eprintln!(
                "interrupted at t = {}: units terminated, the recordings in {} are complete up to there{}",
                master.time(),
                out.display(),
                if origin.every_ns > 0 {
                    format!(" (mimic run --resume {} continues from the last checkpoint)", out.display())
                } else {
                    String::new()
                }
            );
            eprintln!("{}", master.summary());
            ExitCode::from(EXIT_INTERRUPTED)
        }
        (Ok(Ending::Stop), Ok(summary)) => {
            if args.json {
                println!("{}", serde_json::to_string_pretty(&summary).expect("summary serializes"));
            } else {
                eprintln!("{summary}");
            }
            drop(master);
            match report::section(&system) {
                Some(section) if !args.no_report => match report::run(&original, &system, &section, &out, args.json) {
                    Ok(()) => ExitCode::SUCCESS,
                    Err(e) => {
                        eprintln!("error: {e} (the recordings in {} are complete)", out.display());
                        ExitCode::from(EXIT_RUN_FAILED)
                    }
                },
                _ => ExitCode::SUCCESS,
            }
        }
        (Err(e), _) => {
            eprintln!("error: {e}");
            eprintln!("{}", master.summary());
            ExitCode::from(if e.invalid { EXIT_INVALID } else { EXIT_RUN_FAILED })
        }
        (Ok(Ending::Stop), Err(e)) => {
            eprintln!("error: {e}");
            eprintln!("{}", master.summary());
            ExitCode::from(EXIT_RUN_FAILED)
        }
    }
}

enum Ending {
    Stop,
    Interrupted,
}

/// A failure while stepping; `invalid` when the checkpoint itself does not fit (exit 3).
struct StepFailure {
    message: String,
    invalid: bool,
}

impl std::fmt::Display for StepFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

fn failure(e: &dyn std::error::Error) -> StepFailure {
    StepFailure { message: error_chain(e), invalid: false }
}

/// Begins (or resumes) the run and steps it to the stop time, checkpointing on the way;
/// returns early on SIGINT / SIGTERM. The caller finishes the master in every case.
fn step_to_stop(m: &mut Master, out: &Path, origin: &RunOrigin, from: Option<&Checkpoint>, quiet: bool) -> Result<Ending, StepFailure> {
    let mut sequence = 0;
    match from {
        Some(ck) => {
            m.resume(out, ck)
                .map_err(|e| StepFailure { invalid: matches!(e, checkpoint::CheckpointError::Mismatch { .. }), ..failure(&e) })?;
            sequence = ck.sequence;
            if !quiet {
                eprintln!("resumed from checkpoint {sequence} at t = {}", ck.time());
            }
        }
        None => m.begin(out).map_err(|e| failure(&e))?,
    }
    let path = out.join(checkpoint::FILE_NAME);
    let mut next = next_checkpoint(m.start_time(), m.time(), origin.every_ns);
    let mut progress = Progress::new(m.time(), m.stop_time(), !quiet);
    while m.time() < m.stop_time() {
        if INTERRUPTED.load(Ordering::SeqCst) {
            progress.finish();
            return Ok(Ending::Interrupted);
        }
        m.advance().map_err(|e| failure(&e))?;
        progress.update(m.time());
        if let Some(at) = next.filter(|&at| m.time() >= at && m.time() < m.stop_time()) {
            sequence += 1;
            let ck = m.checkpoint(origin, sequence).map_err(|e| failure(&e))?;
            ck.write_atomic(&path).map_err(|e| failure(&e))?;
            if !quiet {
                progress.println(&format!("checkpoint {sequence} at t = {} ({})", m.time(), path.display()));
            }
            next = next_checkpoint(m.start_time(), at.max(m.time()), origin.every_ns);
        }
    }
    progress.finish();
    Ok(Ending::Stop)
}

/// The first multiple of `every_ns` after `start` that lies beyond `now` (none without
/// checkpoints).
fn next_checkpoint(start: Time, now: Time, every_ns: u64) -> Option<Time> {
    if every_ns == 0 {
        return None;
    }
    let k = now.0.saturating_sub(start.0) / every_ns + 1;
    Some(Time(start.0.saturating_add(k.saturating_mul(every_ns))))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn checkpoints_fall_on_multiples_of_the_interval_from_the_start() {
        assert_eq!(next_checkpoint(Time(0), Time(0), 10), Some(Time(10)));
        assert_eq!(next_checkpoint(Time(0), Time(10), 10), Some(Time(20)));
        assert_eq!(next_checkpoint(Time(5), Time(14), 10), Some(Time(15)));
        assert_eq!(next_checkpoint(Time(5), Time(27), 10), Some(Time(35)));
        assert_eq!(next_checkpoint(Time(0), Time(7), 0), None);
    }
}
