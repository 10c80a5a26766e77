//! Reading the plain CSV tables this module writes (the instance index, per-solve rows) and the
//! ones a peer outside Rust writes in the same columns: header line, comma-separated fields,
//! no quoting (labels and ids are checked to contain no comma, quote or newline). Every error
//! names the file, the line and the column.

use crate::error::{Error, Result};
use planners::{FieldError, InputError};
use std::path::{Path, PathBuf};

/// A CSV file read into memory.
#[derive(Debug, Clone)]
pub struct CsvFile {
    pub path: PathBuf,
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

/// One data row of a [`CsvFile`], with typed access by column name.
#[derive(Debug, Clone, Copy)]
pub struct Record<'a> {
    file: &'a CsvFile,
    /// 1-based line number in the file.
    line: usize,
    fields: &'a [String],
}

/// A bad-input error for `field` of `file`.
pub fn bad(file: &Path, field: impl Into<String>, reason: impl Into<String>) -> Error {
    Error::Input(InputError::field(file, FieldError::new(field, reason)))
}

/// Whether `s` can be written as a field without quoting.
pub fn plain_field(s: &str) -> bool {
    !s.contains([',', '"', '\n', '\r'])
}

impl CsvFile {
    /// Reads `path`; `required` columns must all be present.
    pub fn read(path: &Path, required: &[&str]) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(Error::io(format!("reading {}", path.display())))?;
        let mut lines = text.lines();
        let header: Vec<String> = lines.next().unwrap_or("").split(',').map(|s| s.trim().to_string()).collect();
        for col in required {
            if !header.iter().any(|h| h == col) {
                return Err(bad(path, format!("column {col}"), format!("missing from the header (has: {})", header.join(", "))));
            }
        }
        let mut rows = Vec::new();
        for (k, line) in lines.enumerate() {
            if line.trim().is_empty() {
                continue;
            }
            if line.contains('"') {
                return Err(bad(path, format!("line {}", k + 2), "quoted fields are not supported"));
            }
            let fields: Vec<String> = line.split(',').map(|s| s.to_string()).collect();
            if fields.len() != header.len() {
                return Err(bad(path, format!("line {}", k + 2), format!("expected {} fields, got {}", header.len(), fields.len())));
            }
            rows.push(fields);
        }
        Ok(Self { path: path.to_path_buf(), header, rows })
    }

    /// The data rows in file order.
    pub fn records(&self) -> impl Iterator<Item = Record<'_>> {
        self.rows.iter().enumerate().map(move |(k, f)| Record { file: self, line: k + 2, fields: f })
    }

    pub fn has_column(&self, name: &str) -> bool {
        self.header.iter().any(|h| h == name)
    }
}

impl<'a> Record<'a> {
    fn err(&self, col: &str, reason: impl Into<String>) -> Error {
        bad(&self.file.path, format!("line {}, column {col}", self.line), reason)
    }

    /// The raw text of column `col`.
    pub fn str(&self, col: &str) -> Result<&'a str> {
        match self.file.header.iter().position(|h| h == col) {
            Some(i) => Ok(self.fields[i].as_str()),
            None => Err(self.err(col, "no such column")),
        }
    }

    /// A number (`NaN` and `inf` allowed: a failed solve has no objective).
    pub fn f64(&self, col: &str) -> Result<f64> {
        let s = self.str(col)?.trim();
        s.parse().map_err(|_| self.err(col, format!("expected a number, got `{s}`")))
    }

    /// An integer.
    pub fn i64(&self, col: &str) -> Result<i64> {
        let s = self.str(col)?.trim();
        s.parse().map_err(|_| self.err(col, format!("expected an integer, got `{s}`")))
    }

    /// Space-separated numbers (a point x).
    pub fn f64_list(&self, col: &str) -> Result<Vec<f64>> {
        let s = self.str(col)?;
        s.split_whitespace()
            .map(|t| t.parse().map_err(|_| self.err(col, format!("expected numbers separated by spaces, got `{t}`"))))
            .collect()
    }
}

/// A point as one field: numbers separated by spaces, each printed so that it reads back
/// exactly (Rust's `{}` of an f64 is the shortest round-trip representation).
pub fn format_point(x: &[f64]) -> String {
    x.iter().map(|v| v.to_string()).collect::<Vec<_>>().join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_typed_fields_and_names_the_line_and_column_of_bad_ones() {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("t.csv");
        let x = [0.1, -1.0 / 3.0, 1e-300];
        std::fs::write(&p, format!("a,b,x\nfoo,NaN,{}\nbar,2.5,\n", format_point(&x))).unwrap();
        let f = CsvFile::read(&p, &["a", "b"]).unwrap();
        let r: Vec<_> = f.records().collect();
        assert_eq!(r[0].str("a").unwrap(), "foo");
        assert!(r[0].f64("b").unwrap().is_nan());
        assert_eq!(r[0].f64_list("x").unwrap(), x);
        assert!(r[1].f64_list("x").unwrap().is_empty());
        let e = r[1].i64("b").unwrap_err().to_string();
        assert!(e.contains("line 3") && e.contains("column b") && e.contains("t.csv"), "{e}");
        let e = CsvFile::read(&p, &["c"]).unwrap_err().to_string();
        assert!(e.contains("column c"), "{e}");
        std::fs::write(&p, "a,b\n1\n").unwrap();
        assert!(CsvFile::read(&p, &[]).unwrap_err().to_string().contains("expected 2 fields"));
    }
}
