//! Demonstration files: CSV with a header and rows `demo, t, x1..xm` (`demo` an integer id;
//! rows of one demonstration contiguous, times increasing within it). `#` comments and blank
//! lines are skipped.

use mimic_control::demo::Demonstration;
use std::path::Path;

/// Why a demonstration file cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum DemoFileError {
    #[error("cannot read demonstrations {path}: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
    #[error("demonstrations {path}: {reason}")]
    Format { path: String, reason: String },
}

/// Reads the demonstrations and their dimension `m`.
pub fn read_demonstrations(path: &Path) -> Result<(Vec<Demonstration>, usize), DemoFileError> {
    let shown = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| DemoFileError::Io {
        path: shown.clone(),
        source,
    })?;
    parse(&text).map_err(|reason| DemoFileError::Format {
        path: shown,
        reason,
    })
}

pub(crate) fn parse(text: &str) -> Result<(Vec<Demonstration>, usize), String> {
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let (_, header) = lines
        .next()
        .ok_or("empty; expected a header 'demo, t, x1, .., xm'")?;
    let cols = header.split(',').count();
    if cols < 3 {
        return Err(format!(
            "header '{header}' has {cols} columns; expected demo, t and at least one coordinate"
        ));
    }
    let m = cols - 2;
    let mut demos: Vec<Demonstration> = Vec::new();
    let mut ids: Vec<i64> = Vec::new();
    for (no, line) in lines {
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        if cells.len() != cols {
            return Err(format!(
                "line {} has {} columns; the header has {cols}",
                no + 1,
                cells.len()
            ));
        }
        let num = |k: usize| -> Result<f64, String> {
            cells[k].parse::<f64>().map_err(|_| {
                format!(
                    "line {}, column {}: '{}' is not a number",
                    no + 1,
                    k + 1,
                    cells[k]
                )
            })
        };
        let id = num(0)? as i64;
        if ids.last() != Some(&id) {
            if ids.contains(&id) {
                return Err(format!(
                    "line {}: rows of demonstration {id} are not contiguous",
                    no + 1
                ));
            }
            ids.push(id);
            demos.push(Demonstration {
                times: Vec::new(),
                points: Vec::new(),
            });
        }
        let d = demos.last_mut().expect("pushed above");
        d.times.push(num(1)?);
        for k in 2..cols {
            d.points.push(num(k)?);
        }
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
        assert!(
            parse("demo,t,x\n0,0,1\n1,0,1\n0,1,1\n")
                .unwrap_err()
                .contains("contiguous")
        );
        assert!(parse("demo,t,x\n").unwrap_err().contains("no rows"));
    }
}
