//! Demonstration files: CSV with a header and rows `demo, t, x1..xm` (`demo` an integer id;
//! rows of one demonstration contiguous, times increasing within it). `#` comments and blank
//! lines are skipped (read by [`mimic_cosim::csv`]).

use mimic_control::demo::Demonstration;
use mimic_cosim::csv::{self, CsvError, Layout};
use std::path::Path;

/// The columns of a demonstration file.
const LAYOUT: Layout = Layout { header: "demo, t, x1, .., xm", leading: "demo, t", min_columns: 3 };

/// Why a demonstration file cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum DemoFileError {
    /// Unreadable, or not a table of numbers `demo, t, x1..xm`.
    #[error(transparent)]
    Csv(#[from] CsvError),
    #[error("demonstrations {path}: {reason}")]
    Format { path: String, reason: String },
}

/// Reads the demonstrations and their dimension `m`.
pub fn read_demonstrations(path: &Path) -> Result<(Vec<Demonstration>, usize), DemoFileError> {
    let table = csv::read(path, "demonstrations", &LAYOUT)?;
    demonstrations(&table).map_err(|reason| DemoFileError::Format { path: path.display().to_string(), reason })
}

/// Parses the text of a demonstration file (for the tests of the format).
#[cfg(test)]
pub(crate) fn parse(text: &str) -> Result<(Vec<Demonstration>, usize), String> {
    demonstrations(&csv::parse(text, &LAYOUT)?)
}

/// The demonstrations of the table's rows (contiguous per `demo` id) and their dimension.
fn demonstrations(table: &csv::Table) -> Result<(Vec<Demonstration>, usize), String> {
    let m = table.columns() - 2;
    let mut demos: Vec<Demonstration> = Vec::new();
    let mut ids: Vec<i64> = Vec::new();
    for (line, row) in table.rows() {
        let id = row[0] as i64;
        if ids.last() != Some(&id) {
            if ids.contains(&id) {
                return Err(format!("line {line}: rows of demonstration {id} are not contiguous"));
            }
            ids.push(id);
            demos.push(Demonstration { times: Vec::new(), points: Vec::new() });
        }
        let d = demos.last_mut().expect("pushed above");
        d.times.push(row[1]);
        d.points.extend_from_slice(&row[2..]);
    }
    if demos.is_empty() {
        return Err("no rows".into());
    }
    Ok((demos, m))
}

#[cfg(test)]
mod tests {
    use super::parse;

    #[test]
    fn parses_contiguous_demonstrations() {
        let (d, m) = parse("demo,t,x,y\n0,0,1,2\n0,1,2,3\n# c\n1,0,5,6\n1,2,7,8\n").unwrap();
        assert_eq!((d.len(), m), (2, 2));
        assert_eq!(d[1].points, vec![5.0, 6.0, 7.0, 8.0]);
        assert_eq!(d[1].times, vec![0.0, 2.0]);
    }

    #[test]
    fn rejects_bad_files() {
        assert!(parse("").unwrap_err().contains("empty"));
        assert!(parse("demo,t\n").unwrap_err().contains("columns"));
        assert!(parse("demo,t,x\n0,0,a\n").unwrap_err().contains("'a'"));
        assert!(parse("demo,t,x\n0,0\n").unwrap_err().contains("columns"));
        assert!(parse("demo,t,x\n0,0,1\n1,0,1\n0,1,1\n").unwrap_err().contains("contiguous"));
        assert!(parse("demo,t,x\n").unwrap_err().contains("no rows"));
    }
}
