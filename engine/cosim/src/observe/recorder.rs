//! CSV recorder: one row per recorded communication point.
//!
//! The header names each column `unit.var [unit]` (arrays as `unit.q[0]`, ...); time is
//! written in exact decimal seconds from integer nanoseconds. Rows go through a buffer that
//! is flushed at least every 100 ms of wall time, when the run ends, and when it fails, so
//! a run that stops mid-way keeps every completed row; at the end and on failure the file is
//! also synced to the disk (`fsync`).
//!
//! The buffer only ever holds whole rows and is written out at row boundaries, so when a
//! write fails (a full disk: `No space left on device`) the recorder knows where the last
//! complete row ends: it cuts the file back to there, drops the rows it could not write and
//! stops, refusing every later row. The file never ends in half a row, and never has a gap.

use crate::master::lanes::Lanes;
use crate::time::{Time, format_secs};
use crate::value::VarType;
use std::fs::File;
use std::io::{self, BufWriter, Read, Seek, SeekFrom, Write};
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

/// The buffer of a recorder that records: rows are written out in pieces of about this size.
const ROW_BUFFER: usize = 8 * 1024;

/// A CSV file being written.
///
/// A recorder whose file refused a write is *stopped*: its writer has no buffer (capacity 0,
/// which is how [`CsvRecorder::stopped`] tells) and [`CsvRecorder::record`] refuses every
/// further row; [`CsvRecorder::rewind`] to an earlier mark starts it again.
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
        // Readable too: after a failed write the recorder reads back where its last row ends.
        let file = std::fs::OpenOptions::new().read(true).write(true).create(true).truncate(true).open(path)?;
        let mut out = BufWriter::with_capacity(ROW_BUFFER, file);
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
    /// Data rows written so far (the header not counted); after a failed write, the rows
    /// the file keeps.
    pub fn rows(&self) -> u64 {
        self.rows
    }
    /// Whether a failed write stopped this recorder (see [`CsvRecorder`]).
    pub fn stopped(&self) -> bool {
        self.out.capacity() == 0
    }

    /// Writes a row if this communication point is one to record (`force` for the last).
    /// A stopped recorder refuses it.
    pub fn record(&mut self, t: Time, lanes: &Lanes, force: bool) -> io::Result<()> {
        if self.stopped() {
            return Err(io::Error::other("recording stopped after a failed write; the file ends at its last complete row"));
        }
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
        self.push_row()?;
        self.rows += 1;
        if self.last_flush.elapsed().as_millis() >= 100 {
            self.write_out()?;
        }
        Ok(())
    }

    /// Puts the row in `self.line` into the buffer, writing the buffer out first when the
    /// row does not fit, so that the buffer always starts at the beginning of a row. A row
    /// as long as the buffer or longer goes straight to the file.
    fn push_row(&mut self) -> io::Result<()> {
        if self.out.buffer().len() + self.line.len() > self.out.capacity() {
            self.write_out()?;
        }
        if self.line.len() < self.out.capacity() {
            // Fits in the buffer: no I/O, so this cannot fail half way.
            return self.out.write_all(self.line.as_bytes());
        }
        let row_start = self.out.get_mut().stream_position()?;
        let written = self.out.get_mut().write_all(self.line.as_bytes());
        written.map_err(|e| self.fail(row_start, 0, e))
    }

    /// Writes the buffered rows to the file, without syncing it. When that fails, the file
    /// is cut back to the end of its last complete row ([`CsvRecorder::fail`]).
    fn write_out(&mut self) -> io::Result<()> {
        self.last_flush = Instant::now();
        if self.out.buffer().is_empty() {
            return Ok(());
        }
        let row_start = self.out.get_mut().stream_position()?;
        let pending = row_ends(self.out.buffer()).0;
        let written = self.out.flush();
        written.map_err(|e| self.fail(row_start, pending, e))
    }

    /// After a write from `row_start` (where a row begins) failed, maybe half way: the file
    /// is cut back to the end of its last complete row and synced, of the `pending` rows
    /// counted but not yet in the file before the write only those it completed stay
    /// counted, and the recorder stops (its buffer, with the rows that could not be written,
    /// is dropped). Returns `error`, the cause; trouble while cutting is logged.
    fn fail(&mut self, row_start: u64, pending: u64, error: io::Error) -> io::Error {
        let cut = self.cut_to_last_row(row_start, pending);
        let stopped = self.rewrap(0);
        if let Err(e) = cut.and(stopped) {
            tracing::warn!(target: "mimic::recorder", "{}: cannot cut the file back to its last complete row: {e}", self.path.display());
        }
        error
    }

    /// Reads back what a failed write put in the file after `row_start`, cuts the file to
    /// the end of the last row in it that is complete (moving the write position there),
    /// syncs it and corrects the row count.
    fn cut_to_last_row(&mut self, row_start: u64, pending: u64) -> io::Result<()> {
        let file = self.out.get_mut();
        let end = file.stream_position()?;
        let mut tail = vec![0; end.saturating_sub(row_start) as usize];
        file.seek(SeekFrom::Start(row_start))?;
        file.read_exact(&mut tail)?;
        let (kept, kept_len) = row_ends(&tail);
        self.rows -= pending.saturating_sub(kept);
        let len = row_start + kept_len as u64;
        file.set_len(len)?;
        file.seek(SeekFrom::Start(len))?;
        file.sync_all()
    }

    /// Replaces the writer by one with a buffer of `capacity` bytes on the same file; what
    /// the old one still buffered is dropped, not written.
    fn rewrap(&mut self, capacity: usize) -> io::Result<()> {
        let file = self.out.get_ref().try_clone()?;
        let old = std::mem::replace(&mut self.out, BufWriter::with_capacity(capacity, file));
        drop(old.into_parts());
        Ok(())
    }

    /// Writes every buffered row to the file and syncs it to the disk (`fsync`): the master
    /// calls this when a run ends and when it fails, so that the rows survive a crash of
    /// the machine too. A stopped recorder has nothing to write (its file was cut back to
    /// its last complete row and synced when it stopped).
    pub fn flush(&mut self) -> io::Result<()> {
        if self.stopped() {
            return Ok(());
        }
        self.write_out()?;
        self.out.get_ref().sync_all()
    }

    /// Where the file stands now (everything buffered is written out first, not synced), for
    /// [`CsvRecorder::rewind`].
    pub fn mark(&mut self) -> io::Result<RecorderMark> {
        self.write_out()?;
        let bytes = self.out.get_mut().stream_position()?;
        Ok(RecorderMark { bytes, seen: self.seen, rows: self.rows })
    }

    /// Cuts the file back to `mark` (a mark of this recorder): the rows written since are
    /// removed and recording continues from there, as if they had never been written. A
    /// stopped recorder records again. A file shorter than the mark is refused
    /// (`InvalidData`).
    pub fn rewind(&mut self, mark: &RecorderMark) -> io::Result<()> {
        self.write_out()?;
        let file = self.out.get_mut();
        let len = file.metadata()?.len();
        if len < mark.bytes {
            return Err(io::Error::new(
                io::ErrorKind::InvalidData,
                format!("the file has {len} bytes, fewer than the mark's {}", mark.bytes),
            ));
        }
        file.set_len(mark.bytes)?;
        file.seek(SeekFrom::Start(mark.bytes))?;
        if self.stopped() {
            self.rewrap(ROW_BUFFER)?;
        }
        self.seen = mark.seen;
        self.rows = mark.rows;
        Ok(())
    }
}

/// The rows that end in `bytes`, which start at the beginning of a row, and the length of
/// those rows: the newlines outside quoted fields (a text field with a newline is quoted,
/// see `csv_field`) and the end of the last one.
fn row_ends(bytes: &[u8]) -> (u64, usize) {
    if !bytes.contains(&b'"') {
        let rows = bytes.iter().filter(|&&b| b == b'\n').count() as u64;
        return (rows, bytes.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1));
    }
    let mut quoted = false;
    let (mut rows, mut len) = (0, 0);
    for (i, &b) in bytes.iter().enumerate() {
        match b {
            b'"' => quoted = !quoted,
            b'\n' if !quoted => (rows, len) = (rows + 1, i + 1),
            _ => {}
        }
    }
    (rows, len)
}

#[cfg(test)]
mod row_end_tests {
    use super::row_ends;

    #[test]
    fn rows_end_at_newlines_outside_quotes() {
        assert_eq!(row_ends(b""), (0, 0));
        assert_eq!(row_ends(b"0,1\n0.1,2\n0.2,"), (2, 10));
        // A quoted text field with a newline and an escaped quote does not end its row.
        assert_eq!(row_ends(b"0,\"a\nb\"\n0.1,\"say \"\"hi\"\"\n"), (1, 8));
        assert_eq!(row_ends(b"0,\"a\nb\"\n0.1,\"say \"\"hi\"\"\"\n"), (2, 25));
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
