//! Which summary columns identify what a run flew, and how runs are grouped for the rate and
//! paired tables. Works on summary rows ([`Row`]s as `crate::results::rows::summary_row` builds them, or as read
//! back from `summary.parquet`), with whichever of the key columns exist, so the same code
//! serves experiments with or without sweeps, scenario families and instances.

use crate::columns::summary as S;
use sim::cell::{Cell, Row};

/// The columns that say which scenario instance a run flew, in key order, when present:
/// a scenario family and the instance's index in it.
pub const INSTANCE_COLUMNS: [&str; 2] = [S::FAMILY.name, S::INSTANCE.name];

/// The group value of the rows pooled over every group.
pub const ALL: &str = "all";

/// The grouping and pairing columns of one experiment's summary.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Layout {
    /// The tables report one set of rows per distinct value of these (plus one pooled set):
    /// `family` and the swept parameter's column, those that exist.
    pub group_columns: Vec<String>,
    /// Runs of two planners are paired when they agree on all of these: `family`,
    /// `instance`, the sweep column and `seed`, those that exist.
    pub key_columns: Vec<String>,
}

impl Layout {
    /// The layout of `rows`; `sweep_column` names the swept parameter's column, if any.
    pub fn of(rows: &[Row], sweep_column: Option<&str>) -> Self {
        let has = |c: &str| rows.first().is_some_and(|r| value(r, c).is_some());
        let sweep = sweep_column.filter(|c| has(c));
        let family = has(S::FAMILY.name).then_some(S::FAMILY.name);
        let group_columns = family.into_iter().chain(sweep).map(String::from).collect();
        let key_columns = INSTANCE_COLUMNS
            .iter()
            .copied()
            .filter(|c| has(c))
            .chain(sweep)
            .chain(has(S::SEED.name).then_some(S::SEED.name))
            .map(String::from)
            .collect();
        Self { group_columns, key_columns }
    }
}

/// The cell of column `col`, if the row has it.
pub fn value<'r>(row: &'r Row, col: &str) -> Option<&'r Cell> {
    row.iter().find(|(n, _)| n == col).map(|(_, c)| c)
}

/// A number cell as f64 (NaN if absent or not a number).
pub fn number(row: &Row, col: &str) -> f64 {
    match value(row, col) {
        Some(Cell::F64(x)) => *x,
        Some(Cell::I64(x)) => *x as f64,
        _ => f64::NAN,
    }
}

/// A cell as text (group and key values are compared and written as text).
pub fn text(c: &Cell) -> String {
    match c {
        Cell::Str(s) => s.clone(),
        Cell::F64(x) => x.to_string(),
        Cell::I64(x) => x.to_string(),
        Cell::Bool(b) => b.to_string(),
        Cell::F64List(v) => format!("{v:?}"),
    }
}

/// The values of `cols` in `row`, as text ("" where a column is absent).
pub fn values_of(row: &Row, cols: &[String]) -> Vec<String> {
    cols.iter().map(|c| value(row, c).map(text).unwrap_or_default()).collect()
}

/// The `planner` labels in order of first appearance (the experiment's order).
pub fn planners(rows: &[Row]) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for r in rows {
        let p = value(r, S::PLANNER.name).map(text).unwrap_or_default();
        if !out.contains(&p) {
            out.push(p);
        }
    }
    out
}

/// One set of rows the tables report on: its group values (one per group column, `all` for
/// the pooled set) and the indices of its rows.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Group {
    pub values: Vec<String>,
    pub rows: Vec<usize>,
}

/// The groups of `rows` in order of first appearance, then — when there are group columns —
/// the pooled group of every row, with `all` as each group value.
pub fn groups(rows: &[Row], layout: &Layout) -> Vec<Group> {
    let mut out: Vec<Group> = Vec::new();
    for (k, r) in rows.iter().enumerate() {
        let v = values_of(r, &layout.group_columns);
        match out.iter_mut().find(|g| g.values == v) {
            Some(g) => g.rows.push(k),
            None => out.push(Group { values: v, rows: vec![k] }),
        }
    }
    if !layout.group_columns.is_empty() {
        out.push(Group { values: vec![ALL.to_string(); layout.group_columns.len()], rows: (0..rows.len()).collect() });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(planner: &str, extra: &[(&str, Cell)], seed: i64) -> Row {
        let mut r: Row = vec![(S::PLANNER.name.into(), Cell::Str(planner.into()))];
        r.extend(extra.iter().map(|(n, c)| (n.to_string(), c.clone())));
        r.push((S::SEED.name.into(), Cell::I64(seed)));
        r
    }

    #[test]
    fn layout_uses_the_columns_that_exist() {
        let plain = vec![row("a", &[], 0)];
        assert_eq!(Layout::of(&plain, None), Layout { group_columns: vec![], key_columns: vec![S::SEED.name.into()] });
        // A sweep column named but absent from the rows is ignored.
        assert_eq!(Layout::of(&plain, Some("segments")).key_columns, vec![S::SEED.name.to_string()]);
        let swept = vec![row("a", &[("loss_probability", Cell::F64(0.1))], 0)];
        let l = Layout::of(&swept, Some("loss_probability"));
        assert_eq!(l.group_columns, vec!["loss_probability".to_string()]);
        assert_eq!(l.key_columns, vec!["loss_probability".to_string(), S::SEED.name.into()]);
        let fam = vec![row("a", &[(S::FAMILY.name, Cell::Str("grid".into())), (S::INSTANCE.name, Cell::I64(3))], 0)];
        let l = Layout::of(&fam, None);
        assert_eq!(l.group_columns, vec![S::FAMILY.name.to_string()]);
        assert_eq!(l.key_columns, vec![S::FAMILY.name.to_string(), S::INSTANCE.name.into(), S::SEED.name.into()]);
    }

    #[test]
    fn groups_in_order_then_pooled() {
        let rows: Vec<Row> = [0.1, 0.2, 0.1].iter().map(|x| row("a", &[("p", Cell::F64(*x))], 0)).collect();
        let g = groups(&rows, &Layout::of(&rows, Some("p")));
        assert_eq!(g.len(), 3);
        assert_eq!((g[0].values.clone(), g[0].rows.clone()), (vec!["0.1".to_string()], vec![0, 2]));
        assert_eq!((g[2].values.clone(), g[2].rows.clone()), (vec![ALL.to_string()], vec![0, 1, 2]));
        let flat = vec![row("b", &[], 1), row("a", &[], 1)];
        assert_eq!(groups(&flat, &Layout::of(&flat, None)).len(), 1);
        assert_eq!(planners(&flat), vec!["b".to_string(), "a".into()]);
    }
}
