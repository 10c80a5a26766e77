//! Tables: rows of named cells turned into Polars frames and written as CSV, Parquet or
//! Markdown. Summary and step tables share this one path, so their column order and types are
//! defined once, where the row is built.

use crate::error::{Error, Result};
use polars::prelude::*;
use sim::cell::{Cell, Row};
use std::path::Path;

/// Builds a frame from rows that all have the same columns in the same order.
pub fn frame(rows: &[Row]) -> PolarsResult<DataFrame> {
    let Some(first) = rows.first() else {
        return Ok(DataFrame::empty());
    };
    let mut columns = Vec::with_capacity(first.len());
    for (c, (name, proto)) in first.iter().enumerate() {
        let cell = |r: &Row| -> Cell {
            debug_assert_eq!(&r[c].0, name, "rows with different columns");
            r[c].1.clone()
        };
        let name: PlSmallStr = name.as_str().into();
        let col = match proto {
            Cell::Str(_) => Column::new(
                name,
                rows.iter()
                    .map(|r| match cell(r) {
                        Cell::Str(s) => s,
                        _ => String::new(),
                    })
                    .collect::<Vec<_>>(),
            ),
            Cell::F64(_) => Column::new(
                name,
                rows.iter()
                    .map(|r| match cell(r) {
                        Cell::F64(x) => x,
                        _ => f64::NAN,
                    })
                    .collect::<Vec<_>>(),
            ),
            Cell::I64(_) => Column::new(
                name,
                rows.iter()
                    .map(|r| match cell(r) {
                        Cell::I64(x) => x,
                        _ => 0,
                    })
                    .collect::<Vec<_>>(),
            ),
            Cell::Bool(_) => Column::new(name, rows.iter().map(|r| matches!(cell(r), Cell::Bool(true))).collect::<Vec<_>>()),
            Cell::F64List(_) => {
                let lists: Vec<Series> = rows
                    .iter()
                    .map(|r| match cell(r) {
                        Cell::F64List(v) => Series::new(PlSmallStr::EMPTY, v),
                        _ => Series::new(PlSmallStr::EMPTY, Vec::<f64>::new()),
                    })
                    .collect();
                Series::new(name, lists).into()
            }
        };
        columns.push(col);
    }
    DataFrame::new_infer_height(columns)
}

/// The frame as CSV bytes.
pub fn csv_bytes(df: &mut DataFrame) -> PolarsResult<Vec<u8>> {
    let mut buf = Vec::new();
    CsvWriter::new(&mut buf).include_header(true).finish(df)?;
    Ok(buf)
}

/// The frame as Parquet bytes.
pub fn parquet_bytes(df: &mut DataFrame) -> PolarsResult<Vec<u8>> {
    let mut buf = Vec::new();
    ParquetWriter::new(&mut buf).finish(df)?;
    Ok(buf)
}

/// Formats a number for humans: 4 significant digits, scientific when tiny or huge.
pub fn fmt_num(x: f64) -> String {
    if !x.is_finite() {
        return x.to_string();
    }
    if x == 0.0 {
        return "0".into();
    }
    let a = x.abs();
    if x.fract() == 0.0 && a < 1e6 {
        return format!("{x:.0}");
    }
    if !(1e-3..1e6).contains(&a) {
        format!("{x:.3e}")
    } else {
        let digits = (3 - a.log10().floor() as i32).max(0) as usize;
        format!("{x:.digits$}")
    }
}

/// A Markdown table of the listed columns of `rows` (all columns if `columns` is empty).
pub fn markdown(rows: &[Row], columns: &[&str]) -> String {
    let Some(first) = rows.first() else {
        return String::from("(no rows)\n");
    };
    let idx: Vec<usize> = if columns.is_empty() {
        (0..first.len()).collect()
    } else {
        columns.iter().filter_map(|c| first.iter().position(|(n, _)| n == c)).collect()
    };
    let mut out = String::new();
    out += &format!("| {} |\n", idx.iter().map(|&i| first[i].0.as_str()).collect::<Vec<_>>().join(" | "));
    out += &format!("|{}\n", idx.iter().map(|_| "---|").collect::<String>());
    for r in rows {
        let cells: Vec<String> = idx
            .iter()
            .map(|&i| match &r[i].1 {
                Cell::Str(s) => s.clone(),
                Cell::F64(x) => fmt_num(*x),
                Cell::I64(x) => x.to_string(),
                Cell::Bool(b) => b.to_string(),
                Cell::F64List(v) => format!("[{} values]", v.len()),
            })
            .collect();
        out += &format!("| {} |\n", cells.join(" | "));
    }
    out
}

/// Reads a Parquet file written by [`parquet_bytes`].
pub fn read_parquet(path: &Path) -> Result<DataFrame> {
    let f = std::fs::File::open(path).map_err(Error::io(format!("opening {}", path.display())))?;
    ParquetReader::new(f).finish().map_err(|e| Error::Run(format!("reading {}: {e}", path.display())))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_round_trips_through_csv_and_parquet() {
        let rows: Vec<Row> = (0..3)
            .map(|k| {
                vec![
                    ("planner".into(), Cell::Str(format!("p{k}"))),
                    ("x".into(), Cell::F64(k as f64 * 0.5)),
                    ("n".into(), Cell::I64(k)),
                    ("ok".into(), Cell::Bool(k % 2 == 0)),
                    ("d".into(), Cell::F64List(vec![k as f64; k as usize + 1])),
                ]
            })
            .collect();
        let mut df = frame(&rows).unwrap();
        assert_eq!(df.shape(), (3, 5));
        let pq = parquet_bytes(&mut df).unwrap();
        let back = ParquetReader::new(std::io::Cursor::new(pq)).finish().unwrap();
        assert!(back.equals(&df));
        let mut flat = df.drop("d").unwrap();
        let csv = String::from_utf8(csv_bytes(&mut flat).unwrap()).unwrap();
        assert_eq!(csv.lines().next().unwrap(), "planner,x,n,ok");
        assert_eq!(csv.lines().nth(2).unwrap(), "p1,0.5,1,false");
        assert!(markdown(&rows, &["planner", "x"]).contains("| p2 | 1 |"));
        assert!(markdown(&rows, &["planner", "x"]).contains("| p1 | 0.5000 |"));
        assert_eq!(fmt_num(2.5e-5), "2.500e-5");
    }
}
