//! CSV recorder: one row per recorded communication point.
//!
//! The header names each column `unit.var [unit]` (arrays as `unit.q[0]`, ...); time is
//! written in exact decimal seconds from integer nanoseconds. Rows go through a buffer that
//! is flushed at least every 100 ms of wall time, when the run ends, and when it fails, so
//! a run that stops mid-way keeps every completed row.

use crate::master::lanes::Lanes;
use crate::time::{Time, format_secs};
use crate::value::VarType;
use std::fs::File;
use std::io::{self, BufWriter, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// One recorded scalar: where it sits in the lanes' signal buffers.
#[derive(Clone, Debug)]
pub struct Column {
    /// The column header, `unit.var [unit]` or `unit.q[0] [rad]`.
    pub header: String,
    /// The lane the value is in.
    pub ty: VarType,
    /// Its offset in that lane's `signals`.
    pub offset: usize,
}

/// A CSV file being written.
pub struct CsvRecorder {
    path: PathBuf,
    out: BufWriter<File>,
    columns: Vec<Column>,
    every: u64,
    seen: u64,
    rows: u64,
    last_flush: Instant,
    line: String,
}

impl CsvRecorder {
    /// Creates the file (and its directory), writes the header `time [s],...` and flushes
    /// it. `every` is the recording interval in communication points (0 counts as 1).
    pub fn create(path: &Path, columns: Vec<Column>, every: u64) -> io::Result<Self> {
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir)?;
        }
        let mut out = BufWriter::new(File::create(path)?);
        let header: Vec<String> = std::iter::once("time [s]".to_string()).chain(columns.iter().map(|c| csv_field(&c.header))).collect();
        writeln!(out, "{}", header.join(","))?;
        out.flush()?;
        Ok(CsvRecorder {
            path: path.to_path_buf(),
            out,
            columns,
            every: every.max(1),
            seen: 0,
            rows: 0,
            last_flush: Instant::now(),
            line: String::with_capacity(256),
        })
    }

    /// The file's path.
    pub fn path(&self) -> &Path {
        &self.path
    }
    /// Data rows written so far (the header not counted).
    pub fn rows(&self) -> u64 {
        self.rows
    }

    /// Writes a row if this communication point is one to record (`force` for the last).
    pub fn record(&mut self, t: Time, lanes: &Lanes, force: bool) -> io::Result<()> {
        let due = self.seen.is_multiple_of(self.every) || force;
        self.seen += 1;
        if !due {
            return Ok(());
        }
        use std::fmt::Write as _;
        self.line.clear();
        self.line.push_str(&format_secs(t.0));
        for c in &self.columns {
            self.line.push(',');
            let _ = match c.ty {
                VarType::F64 => write!(self.line, "{}", lanes.f64.signals[c.offset]),
                VarType::I64 => write!(self.line, "{}", lanes.i64.signals[c.offset]),
                VarType::Bool => write!(self.line, "{}", lanes.bool.signals[c.offset] as u8),
                VarType::Str => write!(self.line, "{}", csv_field(&lanes.str.signals[c.offset])),
                VarType::Bytes => {
                    for b in &lanes.bytes.signals[c.offset] {
                        let _ = write!(self.line, "{b:02x}");
                    }
                    Ok(())
                }
            };
        }
        self.line.push('\n');
        self.out.write_all(self.line.as_bytes())?;
        self.rows += 1;
        if self.last_flush.elapsed().as_millis() >= 100 {
            self.flush()?;
        }
        Ok(())
    }

    /// Writes every buffered row to the file.
    pub fn flush(&mut self) -> io::Result<()> {
        self.last_flush = Instant::now();
        self.out.flush()
    }

    /// Where the file stands now (everything buffered is flushed first), for [`CsvRecorder::rewind`].
    pub fn mark(&mut self) -> io::Result<RecorderMark> {
        self.flush()?;
        let bytes = self.out.get_mut().stream_position()?;
        Ok(RecorderMark { bytes, seen: self.seen, rows: self.rows })
    }

    /// Cuts the file back to `mark` (a mark of this recorder): the rows written since are
    /// removed and recording continues from there, as if they had never been written.
    pub fn rewind(&mut self, mark: &RecorderMark) -> io::Result<()> {
        self.flush()?;
        let file = self.out.get_mut();
        file.set_len(mark.bytes)?;
        file.seek(SeekFrom::Start(mark.bytes))?;
        self.seen = mark.seen;
        self.rows = mark.rows;
        Ok(())
    }
}

/// A position in a recorder's file: bytes written, communication points seen, rows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct RecorderMark {
    bytes: u64,
    seen: u64,
    rows: u64,
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) { format!("\"{}\"", s.replace('"', "\"\"")) } else { s.to_string() }
}

impl CsvRecorder {
    /// Flushes and fsyncs the file, and returns where it stands: after this the rows up to
    /// the mark survive a crash of the process or the machine (for checkpoints).
    pub fn sync(&mut self) -> io::Result<RecorderMark> {
        let mark = self.mark()?;
        self.out.get_ref().sync_data()?;
        Ok(mark)
    }

    /// Reopens a file written by an earlier run at `mark` (a mark of that run's recorder
    /// with these columns): the file is cut back to the mark and recording goes on from
    /// there. A file shorter than the mark is refused (`InvalidData`): rows the
    /// checkpoint counts on are missing.
    pub fn reopen(path: &Path, columns: Vec<Column>, every: u64, mark: &RecorderMark) -> io::Result<Self> {
        let mut file = std::fs::OpenOptions::new().read(true).write(true).open(path)?;
        let len = file.metadata()?.len();
        if len < mark.bytes {
            return Err(io::Error::new(
                io::ErrorKind::InvalidData,
                format!("the recording has {len} bytes, the checkpoint counts on {}: rows are missing", mark.bytes),
            ));
        }
        file.set_len(mark.bytes)?;
        file.seek(SeekFrom::Start(mark.bytes))?;
        Ok(CsvRecorder {
            path: path.to_path_buf(),
            out: BufWriter::new(file),
            columns,
            every: every.max(1),
            seen: mark.seen,
            rows: mark.rows,
            last_flush: Instant::now(),
            line: String::with_capacity(256),
        })
    }
}
