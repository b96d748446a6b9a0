//! `mimic`: run, validate and describe co-simulation systems.
//!
//! Exit codes (stable, for scripts):
//! - 0: success
//! - 1: the run failed (a unit error, a NaN output, a recorder that cannot write)
//! - 2: bad command line (unknown flag, missing argument)
//! - 3: the system file (or SSP archive) cannot be read, parsed, validated or converted; unknown unit kind
//! - 4: `mimic serve`: the transport failed (Zenoh session, key expressions)
//! - 130: `mimic run` ended by SIGINT (Ctrl-C) or SIGTERM: units terminated, recordings
//!   complete up to the last step

mod describe;
mod export;
mod overrides;
mod registry;
mod report;
mod run;
mod serve;
mod ssp;

use clap::{Parser, Subcommand};
use mimic_cosim::system;
use mimic_transport::Role;
use std::path::PathBuf;
use std::process::ExitCode;

pub(crate) const EXIT_RUN_FAILED: u8 = 1;
const EXIT_USAGE: u8 = 2;
pub(crate) const EXIT_INVALID: u8 = 3;

#[derive(Parser)]
#[command(name = "mimic", version, about = "Co-simulation engine for robot motion imitation, adaptation and reasoning")]
#[command(
    after_help = "Exit codes: 0 ok, 1 run failed, 2 bad command line, 3 invalid system file, unit kind or checkpoint, 4 transport failure (`mimic serve`), 130 interrupted (Ctrl-C, SIGTERM)."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a system file to its stop time, writing recorders under --out.
    Run {
        /// The TOML system file, or an SSP archive (.ssp).
        #[arg(required_unless_present = "resume")]
        system: Option<PathBuf>,
        /// Output directory for recorder files [default: out/<system name>].
        #[arg(long)]
        out: Option<PathBuf>,
        /// No progress bar.
        #[arg(long, short)]
        quiet: bool,
        /// Print the end-of-run summary as JSON on stdout.
        #[arg(long)]
        json: bool,
        /// Override a setting: system.KEY=VALUE or UNIT.PARAM=VALUE (TOML values; repeatable).
        #[arg(long = "set", short = 's', value_name = "KEY=VALUE")]
        set: Vec<String>,
        /// Do not run the system file's [report] script after the run.
        #[arg(long)]
        no_report: bool,
        /// Write the whole co-simulation's state to OUT/checkpoint.mimic every so much
        /// simulated time ("10s", "500ms", 2.5); every unit must be able to serialize its state.
        #[arg(long, value_name = "TIME")]
        checkpoint_every: Option<String>,
        /// Continue the run whose output directory is DIR from its last checkpoint (same
        /// system file, overrides and interval; the recordings go on where it stood).
        #[arg(long, value_name = "DIR", conflicts_with_all = ["system", "set", "out", "checkpoint_every", "step", "algorithm", "stop"])]
        resume: Option<PathBuf>,
        #[command(flatten)]
        master: MasterFlags,
    },
    /// Load and validate a system file (or SSP archive) without running it.
    Validate {
        system: PathBuf,
        /// Override a setting, as for `run`.
        #[arg(long = "set", short = 's', value_name = "KEY=VALUE")]
        set: Vec<String>,
        #[command(flatten)]
        master: MasterFlags,
    },
    /// Convert an SSP archive into a system file (FMUs copied into OUT_STEM_fmus/ beside
    /// it), or a system file into an SSP archive, by the files' extensions.
    Convert {
        /// The .ssp or .toml to read.
        input: PathBuf,
        /// The .toml or .ssp to write.
        #[arg(long, short)]
        output: PathBuf,
        #[command(flatten)]
        master: MasterFlags,
    },
    /// Print a unit kind's FMI 3.0 modelDescription.xml, or (with --fmu) what mimic sees
    /// in a third-party FMU.
    Describe {
        /// The unit kind (see `mimic list`).
        #[arg(required_unless_present = "fmu")]
        kind: Option<String>,
        /// An FMI 2.0 / 3.0 Co-Simulation FMU to inspect instead of a kind.
        #[arg(long, conflicts_with = "kind")]
        fmu: Option<PathBuf>,
        /// Parameters for the instance, as key=value (TOML values: 3, 1.5, true, "text", [1, 2]).
        #[arg(long = "param", short = 'p', value_name = "KEY=VALUE")]
        params: Vec<String>,
        /// Print the kind's parameters (key, type, default, meaning) instead, for kinds that
        /// declare them.
        #[arg(long, conflicts_with_all = ["fmu", "params"])]
        parameters: bool,
    },
    /// Export a unit kind with its parameters as an FMI 3.0 Co-Simulation FMU, for any
    /// FMI master (FMPy, OMSimulator, Simulink, ...).
    Export {
        /// The unit kind (see `mimic list`).
        kind: String,
        /// A parameter, as key=value (TOML values, as for describe; repeatable).
        #[arg(long = "param", short = 'p', value_name = "KEY=VALUE")]
        params: Vec<String>,
        /// A TOML file of parameters (`key = value` lines); --param entries override it.
        #[arg(long = "set-file")]
        set_file: Option<PathBuf>,
        /// The .fmu to write.
        #[arg(long, short)]
        output: PathBuf,
    },
    /// List the unit kinds this build knows.
    List,
    /// Serve one unit of a system file over Zenoh, for a master that runs the same file
    /// with `remote = true` on that unit. The first master that greets the server claims it
    /// for its run; the server ends when that master terminates it (exit 0) or is gone
    /// (exit 4).
    Serve {
        system: PathBuf,
        /// The unit (its [[units]] name) to serve.
        #[arg(long)]
        unit: String,
        /// Serve this run only (set by a master for the children it starts).
        #[arg(long)]
        run: Option<String>,
    },
}

/// The master settings an SSP archive may lack (for a TOML system file they override
/// `[system]`, like `--set system.step=...`).
#[derive(clap::Args, Default)]
struct MasterFlags {
    /// Base communication step ("1ms", 0.001); overrides the SSP's org.mimic.system annotation.
    #[arg(long)]
    step: Option<String>,
    /// jacobi, gauss-seidel or variable.
    #[arg(long)]
    algorithm: Option<String>,
    /// Stop time ("10s", 10); overrides the SSP's annotation and default experiment.
    #[arg(long)]
    stop: Option<String>,
}

impl MasterFlags {
    /// The flags given, as `(name, value)` pairs (kept in checkpoints).
    fn pairs(&self) -> Vec<(String, String)> {
        [("step", &self.step), ("algorithm", &self.algorithm), ("stop", &self.stop)]
            .into_iter()
            .filter_map(|(k, v)| v.as_ref().map(|v| (k.to_string(), v.clone())))
            .collect()
    }
    /// The inverse of [`MasterFlags::pairs`].
    fn from_pairs(pairs: &[(String, String)]) -> Self {
        let get = |k: &str| pairs.iter().find(|(n, _)| n == k).map(|(_, v)| v.clone());
        MasterFlags { step: get("step"), algorithm: get("algorithm"), stop: get("stop") }
    }
    fn options(self) -> mimic_fmi::ssp::SspOptions {
        ssp::options(self.step, self.algorithm, self.stop)
    }
}

/// The system file to load: `system` itself, or the file generated from an SSP archive;
/// `--step`/`--algorithm`/`--stop` join `set` for a system file.
fn source(system: &std::path::Path, master: MasterFlags, set: &mut Vec<String>) -> Result<(PathBuf, Option<ssp::Generated>), String> {
    let opts = master.options();
    if ssp::is_ssp(system) {
        let g = ssp::generate(system, &opts)?;
        return Ok((g.path().to_path_buf(), Some(g)));
    }
    set.extend(ssp::as_overrides(&opts));
    Ok((system.to_path_buf(), None))
}

fn main() -> ExitCode {
    tracing_subscriber::fmt()
        .with_env_filter(tracing_subscriber::EnvFilter::try_from_env("MIMIC_LOG").unwrap_or_else(|_| "warn,zenoh=error".into()))
        .with_writer(std::io::stderr)
        .init();
    let cli = Cli::parse();
    match cli.command {
        Command::Run { system, out, quiet, json, set, no_report, checkpoint_every, resume, master } => {
            run::run(run::RunArgs { system, out, quiet, json, set, no_report, master, checkpoint_every, resume })
        }
        Command::Serve { system, unit, run } => serve::serve(&system, &unit, run.as_deref()),
        Command::Convert { input, output, master } => match ssp::convert(&input, &output, &master.options()) {
            Ok(()) => {
                println!("{}: written from {}", output.display(), input.display());
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::from(if e.starts_with("cannot convert ") { EXIT_USAGE } else { EXIT_INVALID })
            }
        },
        Command::Validate { system, mut set, master } => match source(&system, master, &mut set).and_then(|(source, generated)| {
            overrides::apply(&source, &set)
                .map_err(|e| e.to_string())
                // Nothing is started: Python and remote units are deferred (their variables
                // are known only once they run), report scripts are not run.
                .and_then(|f| {
                    let settings = registry::zenoh_settings(f.path())?;
                    system::check(f.path(), &registry::validation_registry(settings)).map_err(|e| e.to_string())
                })
                .map_err(|e| match generated {
                    Some(mut g) => format!("{e}\n{}", g.keep(&system)),
                    None => e,
                })
        }) {
            Ok(system::Checked::Complete(m)) => {
                println!(
                    "{}: ok: system '{}', {} units ({}), algorithm {}, {} to {}",
                    system.display(),
                    m.name(),
                    m.unit_names().len(),
                    m.order().join(", "),
                    m.algorithm().name(),
                    m.start_time(),
                    m.stop_time()
                );
                ExitCode::SUCCESS
            }
            Ok(system::Checked::Partial { name, units, deferred }) => {
                println!("{}: ok: system '{name}', {} units ({})", system.display(), units.len(), units.join(", "));
                println!("  not started, so their variables are checked when the system runs:");
                for (unit, what) in deferred {
                    println!("  - '{unit}': {what}");
                }
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::from(EXIT_INVALID)
            }
        },
        Command::Describe { fmu: Some(path), .. } => match mimic_fmi::Fmu::inspect(&path) {
            Ok((model, desc)) => {
                print!("{}", mimic_fmi::inspect::report(&model, &desc));
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::from(EXIT_INVALID)
            }
        },
        Command::Describe { kind, parameters: true, .. } => {
            match describe::parameters(&registry::registry(Default::default(), Role::Master), kind.as_deref().unwrap_or_default()) {
                Ok(table) => {
                    print!("{table}");
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("error: {e:#}");
                    ExitCode::from(EXIT_INVALID)
                }
            }
        }
        Command::Describe { kind, params, .. } => {
            match describe::describe(&registry::registry(Default::default(), Role::Master), kind.as_deref().unwrap_or_default(), &params) {
                Ok(xml) => {
                    print!("{xml}");
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("error: {e:#}");
                    ExitCode::from(EXIT_INVALID)
                }
            }
        }
        Command::Export { kind, params, set_file, output } => match export::export(&kind, &params, set_file.as_deref(), &output) {
            Ok(text) => {
                println!("{text}");
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("error: {e:#}");
                ExitCode::from(EXIT_INVALID)
            }
        },
        Command::List => {
            let registry = registry::registry(Default::default(), Role::Master);
            let width = registry.kinds().map(|k| k.name.len()).max().unwrap_or(0);
            println!("generic kinds (engine/):");
            for k in registry.kinds().filter(|k| k.origin == mimic_cosim::Origin::Engine) {
                println!("  {:width$}  {}", k.name, k.summary);
            }
            let mut experiments: Vec<&str> = registry
                .kinds()
                .filter_map(|k| match &k.origin {
                    mimic_cosim::Origin::Experiment(e) => Some(e.as_str()),
                    mimic_cosim::Origin::Engine => None,
                })
                .collect();
            experiments.dedup();
            for e in experiments {
                println!("experiment kinds, {e} (experiments/):");
                for k in registry.kinds().filter(|k| k.origin == mimic_cosim::Origin::Experiment(e.into())) {
                    println!("  {:width$}  {}", k.name, k.summary);
                }
            }
            ExitCode::SUCCESS
        }
    }
}
