//! Checkpoints: the whole co-simulation's state as one file, so that a run killed at any
//! moment continues from its last checkpoint in a new process and records exactly the
//! bytes an uninterrupted run records.
//!
//! A checkpoint holds what [`Master::save_system_state`] keeps in memory, made portable:
//! every unit's state serialized (FMI 3.0 `fmi3GetFMUState` into slot 0, then
//! `fmi3SerializeFMUState`), the exchange buffers, the clock, the event position, the
//! variable-step controller's step and error scales, the summary counts and each
//! recorder's position (bytes, points seen, rows). The recorders are flushed and fsynced
//! *before* the checkpoint is written, and the checkpoint itself is written to a temporary
//! file, fsynced and renamed over the previous one ([`Checkpoint::write_atomic`]): a crash
//! at any instant leaves either the old or the new checkpoint, and never a checkpoint that
//! points past the data on disk.
//!
//! Resuming ([`Master::resume`]) builds the system afresh from its file, initializes every
//! unit as a new run does (FMI: instantiate, enter and exit initialization), then loads the
//! serialized states (`fmi3DeserializeFMUState` + `fmi3SetFMUState`), cuts each recording
//! back to its checkpointed length and continues stepping from the checkpoint's time.
//!
//! Slot 0 is the rollback slot the master uses *inside* a step; between steps it is free,
//! so checkpoints use it and hand out no slot of their own (a long run with a checkpoint
//! every second never grows a unit's slot table).
//!
//! File format (little-endian): the magic `MIMICCK\0`, the format number (u32), the
//! payload length (u64), the payload (bincode 2, standard configuration, of
//! [`Checkpoint`]) and its FNV-1a 64-bit checksum (u64). A garbled or truncated file is
//! refused with what is wrong, never half-loaded.

use crate::master::lanes::LanesSnapshot;
use crate::master::{Master, RunError};
use crate::observe::recorder::RecorderMark;
use crate::time::Time;
use crate::unit::UnitError;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The checkpoint file format this build writes and reads.
pub const FORMAT: u32 = 1;
const MAGIC: &[u8; 8] = b"MIMICCK\0";
/// The name of the checkpoint file in a run's output directory.
pub const FILE_NAME: &str = "checkpoint.mimic";

/// How a run was started, kept in its checkpoints so that `--resume` can start it again
/// the same way.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RunOrigin {
    /// The system file (or SSP archive) as an absolute path.
    pub system_file: PathBuf,
    /// The command-line overrides (`--set KEY=VALUE`, in order).
    pub overrides: Vec<String>,
    /// The master's command-line flags (`("step", "1ms")`, ...), as given.
    pub flags: Vec<(String, String)>,
    /// The checkpoint interval in simulated nanoseconds.
    pub every_ns: u64,
    /// Whether the report script was switched off (`--no-report`).
    pub no_report: bool,
    /// A fingerprint of the effective system file (its text after the overrides): a resume
    /// against a changed file is refused.
    pub fingerprint: String,
}

/// One unit's serialized state.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
struct UnitState {
    name: String,
    bytes: Vec<u8>,
}

/// One recorder's position.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
struct RecorderState {
    file: PathBuf,
    columns: Vec<String>,
    mark: RecorderMark,
}

/// The whole co-simulation's state at one communication point (see the module doc).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Checkpoint {
    /// How the run was started.
    pub origin: RunOrigin,
    /// The system's name (`[system] name`).
    pub system: String,
    /// 1 for the first checkpoint of a run, counting on across resumes.
    pub sequence: u64,
    now: Time,
    stop: Time,
    next_event: usize,
    lanes: LanesSnapshot,
    reached: Vec<Time>,
    variable_step: u64,
    magnitude: Vec<f64>,
    steps: u64,
    rejected_steps: u64,
    early_returns: u64,
    recorders: Vec<RecorderState>,
    units: Vec<UnitState>,
}

/// Why a checkpoint could not be taken, written, read or resumed from.
#[derive(Debug, thiserror::Error)]
pub enum CheckpointError {
    /// Units whose state cannot be serialized (checked before a run with checkpoints starts).
    #[error(
        "checkpoints need every unit to serialize its state, and {} cannot (canGetAndSetFMUState or canSerializeFMUState is false)",
        quoted(.units)
    )]
    NotSerializable {
        /// The units' instance names.
        units: Vec<String>,
    },
    /// A unit refused to save, serialize, deserialize or restore its state.
    #[error("unit '{unit}': {call} failed")]
    Unit {
        /// The unit's instance name.
        unit: String,
        /// The call (`"save_state"`, `"serialize_state"`, ...).
        call: &'static str,
        /// What the unit reported.
        #[source]
        error: UnitError,
    },
    /// A recorder could not be synced or reopened at its checkpointed position.
    #[error("recorder '{file}'")]
    Recorder {
        /// The recorder's file.
        file: String,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// Reading or writing the checkpoint file failed.
    #[error("checkpoint '{}'", .path.display())]
    Io {
        /// The checkpoint file.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// The file is not a checkpoint this build can read.
    #[error("checkpoint '{}' is unreadable: {reason}", .path.display())]
    Corrupt {
        /// The checkpoint file.
        path: PathBuf,
        /// What is wrong with it.
        reason: String,
    },
    /// The checkpoint belongs to another system (or another version of its file).
    #[error("checkpoint of '{system}' does not fit this system: {reason}")]
    Mismatch {
        /// The checkpoint's system name.
        system: String,
        /// What differs.
        reason: String,
    },
    /// Initializing the units for the resumed run failed.
    #[error(transparent)]
    Run(#[from] RunError),
}

fn quoted(names: &[String]) -> String {
    names.iter().map(|n| format!("'{n}'")).collect::<Vec<_>>().join(", ")
}

/// FNV-1a, 64 bit: the checksum of a checkpoint's payload and the fingerprint of a system
/// file's text (not a cryptographic hash: it detects accidents, not attacks).
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &b| (h ^ b as u64).wrapping_mul(0x0100_0000_01b3))
}

impl Checkpoint {
    /// The communication point the checkpoint was taken at.
    pub fn time(&self) -> Time {
        self.now
    }

    /// The file's bytes (see the module doc for the layout).
    pub fn encode(&self) -> Vec<u8> {
        let payload = bincode::serde::encode_to_vec(self, bincode::config::standard()).expect("a checkpoint encodes");
        let mut out = Vec::with_capacity(payload.len() + 28);
        out.extend_from_slice(MAGIC);
        out.extend_from_slice(&FORMAT.to_le_bytes());
        out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
        out.extend_from_slice(&payload);
        out.extend_from_slice(&fnv1a64(&payload).to_le_bytes());
        out
    }

    /// Parses [`Checkpoint::encode`]'s bytes; says what is wrong with any other bytes.
    pub fn decode(bytes: &[u8]) -> Result<Checkpoint, String> {
        let head = bytes.get(..20).ok_or("shorter than a checkpoint header")?;
        if &head[..8] != MAGIC {
            return Err("not a mimic checkpoint (wrong magic bytes)".into());
        }
        let format = u32::from_le_bytes(head[8..12].try_into().expect("4 bytes"));
        if format != FORMAT {
            return Err(format!("checkpoint format {format}; this build reads format {FORMAT}"));
        }
        let len = u64::from_le_bytes(head[12..20].try_into().expect("8 bytes"));
        let rest = &bytes[20..];
        if (rest.len() as u64) != len.saturating_add(8) {
            return Err(format!("payload of {} bytes where the header says {len} (a truncated file?)", rest.len().saturating_sub(8)));
        }
        let (payload, sum) = rest.split_at(len as usize);
        if fnv1a64(payload) != u64::from_le_bytes(sum.try_into().expect("8 bytes")) {
            return Err("checksum mismatch (the file was altered or damaged)".into());
        }
        let (ck, used) = bincode::serde::decode_from_slice::<Checkpoint, _>(payload, bincode::config::standard())
            .map_err(|e| format!("payload does not decode: {e}"))?;
        if used != payload.len() {
            return Err(format!("{} stray bytes after the payload", payload.len() - used));
        }
        Ok(ck)
    }

    /// Writes the checkpoint to `path` so that a crash at any moment leaves either the
    /// previous file or this one: a temporary file beside it, fsynced, renamed over it,
    /// and the directory fsynced.
    pub fn write_atomic(&self, path: &Path) -> Result<(), CheckpointError> {
        let io = |source| CheckpointError::Io { path: path.to_path_buf(), source };
        let dir = path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
        std::fs::create_dir_all(dir).map_err(io)?;
        let tmp = path.with_extension("mimic.tmp");
        let mut f = std::fs::File::create(&tmp).map_err(io)?;
        f.write_all(&self.encode()).and_then(|()| f.sync_all()).map_err(io)?;
        drop(f);
        std::fs::rename(&tmp, path).map_err(io)?;
        std::fs::File::open(dir).and_then(|d| d.sync_all()).map_err(io)
    }

    /// Reads a checkpoint file.
    pub fn read(path: &Path) -> Result<Checkpoint, CheckpointError> {
        let bytes = std::fs::read(path).map_err(|source| CheckpointError::Io { path: path.to_path_buf(), source })?;
        Checkpoint::decode(&bytes).map_err(|reason| CheckpointError::Corrupt { path: path.to_path_buf(), reason })
    }
}

impl Master {
    /// The units that cannot take part in a checkpoint (they lack
    /// `canGetAndSetFMUState` or `canSerializeFMUState`), in declaration order.
    pub fn units_without_serializable_state(&self) -> Vec<String> {
        self.units.iter().filter(|s| !(s.caps.can_get_and_set_state && s.caps.can_serialize_state)).map(|s| s.name.clone()).collect()
    }

    /// Takes a checkpoint at the current communication point (between steps of a run
    /// begun with [`Master::begin`] or [`Master::resume`]): recorders flushed and fsynced,
    /// every unit's state saved into slot 0 and serialized.
    pub fn checkpoint(&mut self, origin: &RunOrigin, sequence: u64) -> Result<Checkpoint, CheckpointError> {
        let units = self.units_without_serializable_state();
        if !units.is_empty() {
            return Err(CheckpointError::NotSerializable { units });
        }
        let mut recorders = Vec::with_capacity(self.recorders.len());
        for (rec, plan) in self.recorders.iter_mut().zip(&self.recorder_plans) {
            let mark = rec.sync().map_err(|source| CheckpointError::Recorder { file: rec.path().display().to_string(), source })?;
            let columns = plan.columns.iter().map(|c| c.header.clone()).collect();
            recorders.push(RecorderState { file: plan.file.clone(), columns, mark });
        }
        let mut states = Vec::with_capacity(self.units.len());
        for s in &mut self.units {
            let fail = |call, error| CheckpointError::Unit { unit: s.name.clone(), call, error };
            s.unit.save_state(0).map_err(|e| fail("save_state", e))?;
            let bytes = s.unit.serialize_state(0).map_err(|e| fail("serialize_state", e))?;
            states.push(UnitState { name: s.name.clone(), bytes });
        }
        let mut lanes = LanesSnapshot::default();
        self.lanes.save(&mut lanes);
        Ok(Checkpoint {
            origin: origin.clone(),
            system: self.name.clone(),
            sequence,
            now: self.now,
            stop: self.stop,
            next_event: self.next_event,
            lanes,
            reached: self.scratch.reached.clone(),
            variable_step: self.scratch.variable_step,
            magnitude: self.scratch.magnitude.clone(),
            steps: self.summary.steps,
            rejected_steps: self.summary.rejected_steps,
            early_returns: self.summary.early_returns,
            recorders,
            units: states,
        })
    }

    /// Starts a run from a checkpoint instead of from the start time: like
    /// [`Master::begin`], but the recorders under `out_dir` are reopened and cut back to
    /// their checkpointed length, and after initialization every unit gets its
    /// checkpointed state. Call [`Master::advance`] and [`Master::finish`] as after
    /// `begin` (and `finish` also when this fails: it terminates what was initialized).
    pub fn resume(&mut self, out_dir: &Path, ck: &Checkpoint) -> Result<(), CheckpointError> {
        self.check_fits(ck)?;
        self.wall = Some(std::time::Instant::now());
        self.summary = crate::Summary { system: self.name.clone(), ..crate::Summary::default() };
        self.recorders.clear();
        for (plan, rec) in self.recorder_plans.iter().zip(&ck.recorders) {
            let path = out_dir.join(&plan.file);
            let r = crate::observe::recorder::CsvRecorder::reopen(&path, plan.columns.clone(), plan.every, &rec.mark)
                .map_err(|source| CheckpointError::Recorder { file: path.display().to_string(), source })?;
            self.recorders.push(r);
        }
        self.initialize()?;
        for (s, state) in self.units.iter_mut().zip(&ck.units) {
            let fail = |call, error| CheckpointError::Unit { unit: s.name.clone(), call, error };
            s.unit.deserialize_state(0, &state.bytes).map_err(|e| fail("deserialize_state", e))?;
            s.unit.restore_state(0).map_err(|e| fail("restore_state", e))?;
        }
        self.lanes.restore(&ck.lanes);
        self.now = ck.now;
        self.stop = ck.stop;
        self.next_event = ck.next_event;
        self.scratch.reached.clone_from(&ck.reached);
        self.scratch.variable_step = ck.variable_step;
        self.scratch.magnitude.clone_from(&ck.magnitude);
        self.scratch.terminate_requested = None;
        self.summary.steps = ck.steps;
        self.summary.rejected_steps = ck.rejected_steps;
        self.summary.early_returns = ck.early_returns;
        Ok(())
    }

    /// Refuses a checkpoint of another system: names, units, recorders and buffer sizes
    /// must match this master's.
    fn check_fits(&self, ck: &Checkpoint) -> Result<(), CheckpointError> {
        let mismatch = |reason: String| CheckpointError::Mismatch { system: ck.system.clone(), reason };
        if ck.system != self.name {
            return Err(mismatch(format!("this system is '{}'", self.name)));
        }
        let names: Vec<&str> = ck.units.iter().map(|u| u.name.as_str()).collect();
        if names != self.unit_names() {
            return Err(mismatch(format!("its units are {names:?}, this system's are {:?}", self.unit_names())));
        }
        let files: Vec<&Path> = ck.recorders.iter().map(|r| r.file.as_path()).collect();
        if files != self.recorder_files() {
            return Err(mismatch(format!("its recorders are {files:?}, this system's are {:?}", self.recorder_files())));
        }
        for (plan, rec) in self.recorder_plans.iter().zip(&ck.recorders) {
            if !plan.columns.iter().map(|c| &c.header).eq(&rec.columns) {
                return Err(mismatch(format!("recorder '{}' had the columns {:?}", rec.file.display(), rec.columns)));
            }
        }
        if !self.lanes.fits(&ck.lanes) {
            return Err(mismatch("its exchange buffers have other sizes (variables were added or removed)".into()));
        }
        if ck.reached.len() != self.units.len() || ck.now > ck.stop {
            return Err(mismatch("its clock does not fit this system".into()));
        }
        Ok(())
    }
}
