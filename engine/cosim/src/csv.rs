//! Numeric CSV data files of units (reference trajectories, demonstrations): one header line,
//! then rows of numbers separated by commas, as many as the header has columns; blank lines
//! and `#` comments are skipped. Each unit interprets the columns itself (`t, x1..xm`,
//! `demo, t, x1..xm`, ...); errors name the file and the line.

use std::path::Path;

/// The columns a data file must start with, for messages and the header check.
#[derive(Clone, Copy, Debug)]
pub struct Layout<'a> {
    /// The header as documented, e.g. `"t, x1, .., xm"`.
    pub header: &'a str,
    /// The leading columns, e.g. `"t"` or `"demo, t"`; at least one coordinate column follows.
    pub leading: &'a str,
    /// Fewest columns (the leading ones plus one coordinate).
    pub min_columns: usize,
}

/// A parsed file: its header and its rows of numbers, with their line numbers.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    header: String,
    columns: usize,
    values: Vec<f64>,
    lines: Vec<usize>,
}

impl Table {
    /// The header line as written.
    pub fn header(&self) -> &str {
        &self.header
    }
    /// Columns per row.
    pub fn columns(&self) -> usize {
        self.columns
    }
    /// Number of rows.
    pub fn len(&self) -> usize {
        self.lines.len()
    }
    /// Whether the file has no rows.
    pub fn is_empty(&self) -> bool {
        self.lines.is_empty()
    }
    /// Row `k` (from 0).
    pub fn row(&self, k: usize) -> &[f64] {
        &self.values[k * self.columns..(k + 1) * self.columns]
    }
    /// The line of row `k` in the file (from 1).
    pub fn line(&self, k: usize) -> usize {
        self.lines[k]
    }
    /// `(line, row)` pairs in file order.
    pub fn rows(&self) -> impl Iterator<Item = (usize, &[f64])> {
        self.lines.iter().copied().zip(self.values.chunks_exact(self.columns))
    }
}

/// Why a data file cannot be used; `what` names the file's role ("reference file", ...).
#[derive(Debug, thiserror::Error)]
pub enum CsvError {
    /// The file cannot be read.
    #[error("cannot read {what} {path}: {source}")]
    Io {
        /// The file's role.
        what: String,
        /// The file, as given.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The text is not a table of numbers of this layout.
    #[error("{what} {path}: {reason}")]
    Format {
        /// The file's role.
        what: String,
        /// The file, as given.
        path: String,
        /// What is wrong, and on which line.
        reason: String,
    },
}

/// Reads the file at `path` (its role `what` in messages).
pub fn read(path: &Path, what: &str, layout: &Layout) -> Result<Table, CsvError> {
    let shown = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| CsvError::Io { what: what.into(), path: shown.clone(), source })?;
    parse(&text, layout).map_err(|reason| CsvError::Format { what: what.into(), path: shown, reason })
}

/// Parses the text of a data file.
pub fn parse(text: &str, layout: &Layout) -> Result<Table, String> {
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let (_, header) = lines.next().ok_or_else(|| format!("empty; expected a header '{}'", layout.header))?;
    let columns = header.split(',').count();
    if columns < layout.min_columns {
        let noun = if columns == 1 { "column" } else { "columns" };
        return Err(format!("header '{header}' has {columns} {noun}; expected {} and at least one coordinate", layout.leading));
    }
    let (mut values, mut numbers) = (Vec::new(), Vec::new());
    for (no, line) in lines {
        let cells: Vec<&str> = line.split(',').collect();
        if cells.len() != columns {
            return Err(format!("line {} has {} columns; the header has {columns}", no + 1, cells.len()));
        }
        for (k, c) in cells.iter().enumerate() {
            let x: f64 = c.trim().parse().map_err(|_| format!("line {}, column {}: '{}' is not a number", no + 1, k + 1, c.trim()))?;
            values.push(x);
        }
        numbers.push(no + 1);
    }
    Ok(Table { header: header.to_string(), columns, values, lines: numbers })
}

#[cfg(test)]
mod tests {
    use super::*;

    const TX: Layout = Layout { header: "t, x1, .., xm", leading: "t", min_columns: 2 };

    #[test]
    fn reads_rows_with_their_lines() {
        let t = parse("# c\nt,x,y\n0,1,2\n\n 0.5 , 3,4\n", &TX).unwrap();
        assert_eq!((t.header(), t.columns(), t.len()), ("t,x,y", 3, 2));
        assert_eq!(t.row(1), &[0.5, 3.0, 4.0]);
        assert_eq!(t.rows().map(|(l, _)| l).collect::<Vec<_>>(), vec![3, 5]);
        assert!(parse("t,x\n", &TX).unwrap().is_empty());
    }

    #[test]
    fn errors_name_the_line_and_column() {
        assert_eq!(parse("", &TX).unwrap_err(), "empty; expected a header 't, x1, .., xm'");
        assert_eq!(parse("t\n0\n", &TX).unwrap_err(), "header 't' has 1 column; expected t and at least one coordinate");
        assert_eq!(parse("t,x\n0,1,2\n", &TX).unwrap_err(), "line 2 has 3 columns; the header has 2");
        assert_eq!(parse("t,x\n0, a\n", &TX).unwrap_err(), "line 2, column 2: 'a' is not a number");
        let e = read(Path::new("/no/such.csv"), "reference file", &TX).unwrap_err().to_string();
        assert!(e.starts_with("cannot read reference file /no/such.csv: "), "{e}");
    }
}
