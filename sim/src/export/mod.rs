//! Trajectories a flight stack can load: every UAV's planned or flown trajectory as
//! time-stamped samples ([`samples`]: t, p, v, a, yaw) and as the piecewise polynomials of
//! the Crazyswarm / `uav_trajectories` tooling ([`crazyswarm`]).
//!
//! Both formats are text, written to and read from strings (the caller owns the files), and
//! both round-trip: f64 values are printed with Rust's shortest exact representation.

pub mod crazyswarm;
pub mod run;
pub mod samples;
pub mod septic;

use thiserror::Error;

/// A malformed export file: the line (1-based), what was expected and what was found.
#[derive(Debug, Error, PartialEq)]
pub enum ExportError {
    #[error("line {line}: {message}")]
    Parse { line: usize, message: String },
    #[error("{0}")]
    Invalid(String),
}

/// Parses one comma-separated line of exactly `n` numbers.
pub(crate) fn parse_row(line_no: usize, line: &str, n: usize) -> Result<Vec<f64>, ExportError> {
    let fields: Vec<&str> = line.trim_end_matches(',').split(',').map(str::trim).collect();
    if fields.len() != n {
        return Err(ExportError::Parse { line: line_no, message: format!("expected {n} comma-separated numbers, found {}", fields.len()) });
    }
    fields
        .iter()
        .enumerate()
        .map(|(col, f)| {
            f.parse::<f64>().ok().filter(|x| x.is_finite()).ok_or_else(|| ExportError::Parse {
                line: line_no,
                message: format!("column {}: expected a finite number, found {f:?}", col + 1),
            })
        })
        .collect()
}

/// Checks that the first line is `header` (case-insensitive, spaces ignored).
pub(crate) fn check_header(first: Option<&str>, header: &str) -> Result<(), ExportError> {
    let norm = |s: &str| s.trim().trim_start_matches('#').trim().trim_end_matches(',').replace(' ', "").to_ascii_lowercase();
    match first {
        Some(l) if norm(l) == norm(header) => Ok(()),
        Some(l) => Err(ExportError::Parse { line: 1, message: format!("expected the header {header:?}, found {l:?}") }),
        None => Err(ExportError::Parse { line: 1, message: "empty file".into() }),
    }
}
