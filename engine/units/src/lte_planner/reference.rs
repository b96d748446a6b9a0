//! The reference trajectory of the planner: a CSV file with a header and columns `t, x1..xm`
//! (read by [`mimic_cosim::csv`]).

use mimic_cosim::csv::{self, CsvError, Layout};
use mimic_lte::Trajectory;
use std::path::Path;

/// The columns of a reference file.
const LAYOUT: Layout = Layout { header: "t, x1, .., xm", leading: "t", min_columns: 2 };

/// Why a reference file cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum ReferenceError {
    /// Unreadable, or not a table of numbers `t, x1..xm`.
    #[error(transparent)]
    Csv(#[from] CsvError),
    #[error("reference file {path}: {source}")]
    Trajectory { path: String, source: mimic_lte::LteError },
}

/// Reads `t, x1..xm` rows (after one header line; blank lines and `#` comments skipped).
pub fn read_csv(path: &Path) -> Result<Trajectory, ReferenceError> {
    let table = csv::read(path, "reference file", &LAYOUT)?;
    trajectory(&table).map_err(|source| ReferenceError::Trajectory { path: path.display().to_string(), source })
}

/// What [`parse_csv`] found wrong (for the tests of the format).
#[cfg(test)]
pub(crate) enum ParseError {
    Format(String),
    Lte(mimic_lte::LteError),
}

/// Parses the CSV text (see [`read_csv`]).
#[cfg(test)]
pub(crate) fn parse_csv(text: &str) -> Result<Trajectory, ParseError> {
    let table = csv::parse(text, &LAYOUT).map_err(ParseError::Format)?;
    trajectory(&table).map_err(ParseError::Lte)
}

/// The trajectory of the table's rows: times from the first column, points from the others.
fn trajectory(table: &csv::Table) -> Result<Trajectory, mimic_lte::LteError> {
    let m = table.columns() - 1;
    let (mut times, mut points) = (Vec::with_capacity(table.len()), Vec::with_capacity(table.len() * m));
    for (_, row) in table.rows() {
        times.push(row[0]);
        points.extend_from_slice(&row[1..]);
    }
    Trajectory::new(points, times, m)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_header_rows_and_comments() {
        let t = parse_csv("t,x,y\n# c\n0,1,2\n\n0.5,3,4\n").ok().unwrap();
        assert_eq!((t.len(), t.dim()), (2, 2));
        assert_eq!(t.points(), &[1.0, 2.0, 3.0, 4.0]);
        assert_eq!(t.times(), &[0.0, 0.5]);
    }

    #[test]
    fn rejects_bad_rows_and_time() {
        assert!(matches!(parse_csv("t,x\n0,1,2\n"), Err(ParseError::Format(m)) if m.contains("3 columns")));
        assert!(matches!(parse_csv("t,x\n0,a\n"), Err(ParseError::Format(m)) if m.contains("'a'")));
        assert!(matches!(parse_csv("t\n0\n"), Err(ParseError::Format(_))));
        assert!(matches!(parse_csv("t,x\n0,1\n0,2\n"), Err(ParseError::Lte(mimic_lte::LteError::NonIncreasingTime { .. }))));
    }
}
