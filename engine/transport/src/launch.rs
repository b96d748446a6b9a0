//! Python units as child processes: `kind = "python"` under the `mimic` binary (which has
//! no Python inside) starts `python -m mimic_adapters serve SYSTEM --unit NAME`, waits for
//! the unit to come up on Zenoh, and talks to it through a [`RemoteUnit`]. The child dies
//! with the unit (drop, terminate) and, through `PR_SET_PDEATHSIG`, with the master process
//! even when the master is killed: no orphans. Each child has its own process group, so a
//! Ctrl-C at the terminal interrupts the master, which ends the children in order.

use crate::LazySession;
use crate::remote::{RemoteOptions, RemoteUnit};
use mimic_cosim::{
    Duration, FactoryError, InitConfig, ModelDescription, ParamError, Registry, StepOutcome, Time, Unit, UnitResult, ValueRef,
};
use mimic_wire::keys::UnitKeys;
use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Child, Command};
use std::time::Instant;

/// The Python interpreter for child units: `$MIMIC_PYTHON`, `$VIRTUAL_ENV/bin/python`,
/// a `.venv/bin/python` in the working directory or above the system file, else `python3`.
pub fn python_for(system_file: &Path) -> PathBuf {
    if let Some(p) = std::env::var_os("MIMIC_PYTHON") {
        return PathBuf::from(p);
    }
    if let Some(v) = std::env::var_os("VIRTUAL_ENV") {
        return Path::new(&v).join("bin/python");
    }
    let mut dirs: Vec<PathBuf> = std::env::current_dir().into_iter().collect();
    if let Ok(abs) = std::fs::canonicalize(system_file) {
        dirs.extend(abs.ancestors().skip(1).map(Path::to_path_buf));
    }
    dirs.into_iter().map(|d| d.join(".venv/bin/python")).find(|p| p.exists()).unwrap_or_else(|| PathBuf::from("python3"))
}

/// A unit served by a child process that this value owns.
pub struct LaunchedUnit {
    remote: RemoteUnit,
    child: Child,
}

impl Drop for LaunchedUnit {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn spawn(python: &Path, system_file: &Path, unit: &str, run: &str) -> std::io::Result<Child> {
    let mut cmd = Command::new(python);
    cmd.args(["-m", "mimic_adapters", "serve"]).arg(system_file).args(["--unit", unit, "--run", run]);
    // SAFETY: prctl and setpgid are async-signal-safe; the closure allocates nothing.
    unsafe {
        cmd.pre_exec(|| {
            if libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGKILL) != 0 {
                return Err(std::io::Error::last_os_error());
            }
            // A process group of its own: the terminal's Ctrl-C reaches the master only,
            // which then terminates this unit in order (instead of the child dying first).
            if libc::setpgid(0, 0) != 0 {
                return Err(std::io::Error::last_os_error());
            }
            Ok(())
        });
    }
    cmd.spawn()
}

/// Registers `kind = "python"` (parameters: `module`, the unit's own; `timeout_ms`,
/// `wait_ms` for the proxy) as a child process per unit.
pub fn register_python_launcher(registry: &mut Registry, session: LazySession) {
    registry.register_with_setup(
        "python",
        "a Python object following mimic.Unit (module = \"pkg.mod:Class\"), in a child process",
        move |ctx, p| {
            let _ = p.all(); // the unit's parameters are read by the child from the same file
            let timeout = p.usize_or("timeout_ms", 5000)?;
            let wait = p.usize_or("wait_ms", 30000)?;
            let file = ctx.system_file.clone().ok_or_else(|| ParamError::Other("a python unit needs a system file".into()))?;
            let python = python_for(&file);
            let mut child = spawn(&python, &file, &ctx.name, session.run())
                .map_err(|e| FactoryError::setup(format!("cannot start {} -m mimic_adapters", python.display()), e))?;
            let keys = UnitKeys::new(&ctx.system, &ctx.name)
                .and_then(|k| k.for_run(session.run()))
                .map_err(|e| FactoryError::setup(format!("the key of Python unit '{}'", ctx.name), e))?;
            let s = session.for_system(&ctx.system).map_err(|e| FactoryError::setup("zenoh", e))?;
            let started = Instant::now();
            let opts =
                RemoteOptions { timeout: std::time::Duration::from_millis(timeout as u64), wait: std::time::Duration::from_millis(200) };
            loop {
                if let Ok(Some(status)) = child.try_wait() {
                    return Err(FactoryError::setup(
                        format!("Python unit '{}'", ctx.name),
                        format!(
                            "its process ({} -m mimic_adapters serve) exited with {status} before serving; its error is above",
                            python.display()
                        ),
                    ));
                }
                match RemoteUnit::connect(&s, keys.clone(), session.run(), opts) {
                    Ok(remote) => return Ok(Box::new(LaunchedUnit { remote, child })),
                    Err(crate::TransportError::NoUnit { .. }) if started.elapsed().as_millis() < wait as u128 => continue,
                    Err(e) => {
                        let _ = child.kill();
                        let _ = child.wait();
                        return Err(FactoryError::setup(format!("Python unit '{}'", ctx.name), e));
                    }
                }
            }
        },
    );
}

impl Unit for LaunchedUnit {
    fn description(&self) -> &ModelDescription {
        self.remote.description()
    }
    fn enter_initialization(&mut self, c: &InitConfig) -> UnitResult<()> {
        self.remote.enter_initialization(c)
    }
    fn exit_initialization(&mut self) -> UnitResult<()> {
        self.remote.exit_initialization()
    }
    fn get_f64(&mut self, vrs: &[ValueRef], v: &mut [f64]) -> UnitResult<()> {
        self.remote.get_f64(vrs, v)
    }
    fn set_f64(&mut self, vrs: &[ValueRef], v: &[f64]) -> UnitResult<()> {
        self.remote.set_f64(vrs, v)
    }
    fn get_i64(&mut self, vrs: &[ValueRef], v: &mut [i64]) -> UnitResult<()> {
        self.remote.get_i64(vrs, v)
    }
    fn set_i64(&mut self, vrs: &[ValueRef], v: &[i64]) -> UnitResult<()> {
        self.remote.set_i64(vrs, v)
    }
    fn get_bool(&mut self, vrs: &[ValueRef], v: &mut [bool]) -> UnitResult<()> {
        self.remote.get_bool(vrs, v)
    }
    fn set_bool(&mut self, vrs: &[ValueRef], v: &[bool]) -> UnitResult<()> {
        self.remote.set_bool(vrs, v)
    }
    fn get_str(&mut self, vrs: &[ValueRef], v: &mut [String]) -> UnitResult<()> {
        self.remote.get_str(vrs, v)
    }
    fn set_str(&mut self, vrs: &[ValueRef], v: &[String]) -> UnitResult<()> {
        self.remote.set_str(vrs, v)
    }
    fn get_bytes(&mut self, vrs: &[ValueRef], v: &mut [Vec<u8>]) -> UnitResult<()> {
        self.remote.get_bytes(vrs, v)
    }
    fn set_bytes(&mut self, vrs: &[ValueRef], v: &[Vec<u8>]) -> UnitResult<()> {
        self.remote.set_bytes(vrs, v)
    }
    fn do_step(&mut self, t: Time, dt: Duration) -> UnitResult<StepOutcome> {
        self.remote.do_step(t, dt)
    }
    fn start_step(&mut self, t: Time, dt: Duration) -> UnitResult<Option<StepOutcome>> {
        self.remote.start_step(t, dt)
    }
    fn finish_step(&mut self) -> UnitResult<StepOutcome> {
        self.remote.finish_step()
    }
    fn save_state(&mut self, slot: usize) -> UnitResult<()> {
        self.remote.save_state(slot)
    }
    fn restore_state(&mut self, slot: usize) -> UnitResult<()> {
        self.remote.restore_state(slot)
    }
    fn serialize_state(&mut self, slot: usize) -> UnitResult<Vec<u8>> {
        self.remote.serialize_state(slot)
    }
    fn deserialize_state(&mut self, slot: usize, bytes: &[u8]) -> UnitResult<()> {
        self.remote.deserialize_state(slot, bytes)
    }
    fn terminate(&mut self) -> UnitResult<()> {
        let r = self.remote.terminate();
        let _ = self.child.wait();
        r
    }
}
