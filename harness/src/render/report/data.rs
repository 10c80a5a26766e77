//! Reading an experiment's summary back for the report.

use crate::columns::summary as S;
use crate::error::{Error, Result};
use polars::prelude::*;
use std::path::Path;

/// An experiment's summary.csv as columns.
pub struct SummaryTable {
    pub df: DataFrame,
}

impl SummaryTable {
    pub fn read(path: &Path) -> Result<Self> {
        let df = CsvReadOptions::default()
            .with_has_header(true)
            .try_into_reader_with_file_path(Some(path.to_path_buf()))?
            .finish()
            .map_err(|e| Error::Run(format!("reading {}: {e}", path.display())))?;
        Ok(Self { df })
    }

    /// A numeric column as f64 (NaN for missing values or a missing column).
    pub fn f64s(&self, name: &str) -> Vec<f64> {
        match self.df.column(name).and_then(|c| c.cast(&DataType::Float64)) {
            Ok(c) => c.f64().map(|ca| (0..ca.len()).map(|i| ca.get(i).unwrap_or(f64::NAN)).collect()).unwrap_or_default(),
            Err(_) => vec![f64::NAN; self.df.height()],
        }
    }

    /// A column as strings.
    pub fn strs(&self, name: &str) -> Vec<String> {
        match self.df.column(name).and_then(|c| c.cast(&DataType::String)) {
            Ok(c) => c.str().map(|ca| (0..ca.len()).map(|i| ca.get(i).unwrap_or("").to_string()).collect()).unwrap_or_default(),
            Err(_) => vec![String::new(); self.df.height()],
        }
    }

    /// Row index of the run labelled `planner` (first match).
    pub fn row_of(&self, planner: &str) -> Option<usize> {
        self.strs(S::PLANNER.name).iter().position(|p| p == planner)
    }

    pub fn value(&self, planner: &str, column: &str) -> Option<f64> {
        self.row_of(planner).map(|r| self.f64s(column)[r])
    }

    pub fn height(&self) -> usize {
        self.df.height()
    }
}

/// Whether `xs` never increases (within a relative tolerance).
pub fn non_increasing(xs: &[f64], rel: f64) -> bool {
    xs.windows(2).all(|w| w[1] <= w[0] + rel * w[0].abs())
}

/// Whether `xs` never decreases (within a relative tolerance).
pub fn non_decreasing(xs: &[f64], rel: f64) -> bool {
    xs.windows(2).all(|w| w[1] >= w[0] - rel * w[0].abs())
}

/// "yes" / "no".
pub fn yes(b: bool) -> &'static str {
    if b {
        "yes"
    } else {
        "no"
    }
}

/// Numbers joined for a sentence.
pub fn list(xs: &[f64]) -> String {
    xs.iter().map(|x| crate::results::tables::fmt_num(*x)).collect::<Vec<_>>().join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn monotonicity_with_tolerance() {
        assert!(non_increasing(&[3.0, 2.0, 2.0, 1.0], 0.0));
        assert!(!non_increasing(&[3.0, 2.0, 2.5], 0.01));
        assert!(non_increasing(&[3.0, 3.001], 0.01));
        assert!(non_decreasing(&[1.0, 1.0, 4.0], 0.0));
    }
}
