//! The reference trajectory of the planner: a CSV file with a header and columns `t, x1..xm`.

use mimic_lte::Trajectory;
use std::path::Path;

/// Why a reference file cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum ReferenceError {
    #[error("cannot read reference file {path}: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
    #[error("reference file {path}: {reason}")]
    Format { path: String, reason: String },
    #[error("reference file {path}: {source}")]
    Trajectory {
        path: String,
        source: mimic_lte::LteError,
    },
}

/// Reads `t, x1..xm` rows (after one header line; blank lines and `#` comments skipped).
pub fn read_csv(path: &Path) -> Result<Trajectory, ReferenceError> {
    let shown = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| ReferenceError::Io {
        path: shown.clone(),
        source,
    })?;
    parse_csv(&text).map_err(|e| match e {
        ParseError::Format(reason) => ReferenceError::Format {
            path: shown,
            reason,
        },
        ParseError::Lte(source) => ReferenceError::Trajectory {
            path: shown,
            source,
        },
    })
}

pub(crate) enum ParseError {
    Format(String),
    Lte(mimic_lte::LteError),
}

/// Parses the CSV text (see [`read_csv`]).
pub(crate) fn parse_csv(text: &str) -> Result<Trajectory, ParseError> {
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let (_, header) = lines
        .next()
        .ok_or_else(|| ParseError::Format("empty; expected a header 't, x1, .., xm'".into()))?;
    let cols = header.split(',').count();
    if cols < 2 {
        return Err(ParseError::Format(format!(
            "header '{header}' has {cols} column(s); expected t and at least one coordinate"
        )));
    }
    let m = cols - 1;
    let (mut times, mut points) = (Vec::new(), Vec::new());
    for (no, line) in lines {
        let cells: Vec<&str> = line.split(',').collect();
        if cells.len() != cols {
            return Err(ParseError::Format(format!(
                "line {} has {} columns; the header has {cols}",
                no + 1,
                cells.len()
            )));
        }
        for (k, c) in cells.iter().enumerate() {
            let x: f64 = c.trim().parse().map_err(|_| {
                ParseError::Format(format!(
                    "line {}, column {}: '{}' is not a number",
                    no + 1,
                    k + 1,
                    c.trim()
                ))
            })?;
            if k == 0 {
                times.push(x)
            } else {
                points.push(x)
            }
        }
    }
    Trajectory::new(points, times, m).map_err(ParseError::Lte)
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
        assert!(
            matches!(parse_csv("t,x\n0,1,2\n"), Err(ParseError::Format(m)) if m.contains("3 columns"))
        );
        assert!(matches!(parse_csv("t,x\n0,a\n"), Err(ParseError::Format(m)) if m.contains("'a'")));
        assert!(matches!(parse_csv("t\n0\n"), Err(ParseError::Format(_))));
        assert!(matches!(
            parse_csv("t,x\n0,1\n0,2\n"),
            Err(ParseError::Lte(
                mimic_lte::LteError::NonIncreasingTime { .. }
            ))
        ));
    }
}
