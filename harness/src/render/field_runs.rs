//! The field's benchmark read back (docs/field-benchmark.md): per run the facts its figures
//! ([`super::field_figures`]) and its REPORT section ([`super::report::field`]) are drawn from,
//! and per (planner, n) the counts of its success-against-n table. One reading for both, from
//! a summary row at run time or from a `summary.csv` at report time, so that the figures and
//! the report cannot disagree.
//!
//! A run succeeds here as it does in the report's claims: outcome `success`, which allows a graze
//! within the safety tolerance (1 mm unless the scenario says otherwise) and nothing deeper. A
//! run also counts as arrived without contact when it reached the targets with no bodies
//! touching (whatever its intrusions). A run stopped by the experiment's compute safety net
//! ([`sim::compute_limit`]) is not completed: counted on its own, neither a success nor a
//! failure of the planner, never dropped.

use crate::columns::summary as S;
use crate::results::stats::groups::{number, text, value};
use sim::cell::Row;
use sim::outcome::Outcome;
use sim::safety::Safety;

/// One run of the field's benchmark.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldRun {
    pub planner: String,
    /// The family's kind (the `family` column).
    pub family: String,
    pub n: usize,
    /// The family member and the seed: runs of different planners on one key fly the same
    /// scenario.
    pub instance: i64,
    pub seed: i64,
    /// Outcome `success` (a graze within the tolerance allowed).
    pub success: bool,
    /// Reached the targets without contact (safety grade other than `contact`).
    pub arrived_without_contact: bool,
    /// Stopped by the compute safety net (outcome `not_completed`).
    pub not_completed: bool,
    /// Time until the last UAV arrived, s (NaN unless the run succeeded).
    pub makespan_s: f64,
    /// Mean compute per replan of a UAV, s (every run that has one: runs not completed too, they
    /// are the slow ones).
    pub compute_per_replan_s: f64,
}

impl FieldRun {
    /// From a run's cells: `str_of` and `num_of` read a column ("" and NaN when absent).
    pub fn read(str_of: impl Fn(&str) -> String, num_of: impl Fn(&str) -> f64) -> Self {
        let outcome = Outcome::parse(&str_of(S::OUTCOME.name));
        let safety = Safety::parse(&str_of(S::SAFETY.name));
        let success = outcome == Some(Outcome::Success);
        let reached = str_of(S::REACHED.name) == "true" || success;
        Self {
            planner: str_of(S::PLANNER.name),
            family: str_of(S::FAMILY.name),
            n: num_of(S::N_UAVS.name).max(0.0) as usize,
            instance: num_of(S::INSTANCE.name) as i64,
            seed: num_of(S::SEED.name) as i64,
            success,
            arrived_without_contact: reached && safety.is_some_and(|g| g != Safety::Contact),
            not_completed: outcome == Some(Outcome::NotCompleted),
            makespan_s: if success { num_of(S::MAKESPAN_S.name) } else { f64::NAN },
            compute_per_replan_s: num_of(S::COMPUTE_PER_REPLAN_MEAN_S.name),
        }
    }

    /// From a summary row.
    pub fn of_row(row: &Row) -> Self {
        Self::read(|c| value(row, c).map(text).unwrap_or_default(), |c| number(row, c))
    }

    /// The instance a run flew: (n, instance, seed).
    pub fn key(&self) -> (usize, i64, i64) {
        (self.n, self.instance, self.seed)
    }
}

/// The text columns [`FieldRun::read`] reads.
pub const TEXT_COLUMNS: [&str; 5] = [S::PLANNER.name, S::FAMILY.name, S::OUTCOME.name, S::SAFETY.name, S::REACHED.name];
/// The numeric columns [`FieldRun::read`] reads.
pub const NUMBER_COLUMNS: [&str; 5] =
    [S::N_UAVS.name, S::INSTANCE.name, S::SEED.name, S::MAKESPAN_S.name, S::COMPUTE_PER_REPLAN_MEAN_S.name];

/// One cell of the success-against-n table: a planner at one n.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FieldCell {
    pub planner: String,
    pub n: usize,
    pub runs: usize,
    pub successes: usize,
    pub arrived_without_contact: usize,
    pub not_completed: usize,
}

/// The planners of `runs` in order of first appearance.
pub fn planners(runs: &[FieldRun]) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for r in runs {
        if !out.contains(&r.planner) {
            out.push(r.planner.clone());
        }
    }
    out
}

/// The swarm sizes of `runs`, ascending.
pub fn sizes(runs: &[FieldRun]) -> Vec<usize> {
    let mut out: Vec<usize> = runs.iter().map(|r| r.n).collect();
    out.sort_unstable();
    out.dedup();
    out
}

/// The runs of `planner` at `n`.
pub fn at<'a>(runs: &'a [FieldRun], planner: &str, n: usize) -> Vec<&'a FieldRun> {
    runs.iter().filter(|r| r.planner == planner && r.n == n).collect()
}

/// The cell of `planner` at `n`, `None` where it flew no run there.
pub fn cell(runs: &[FieldRun], planner: &str, n: usize) -> Option<FieldCell> {
    let here = at(runs, planner, n);
    (!here.is_empty()).then(|| FieldCell {
        planner: planner.to_string(),
        n,
        runs: here.len(),
        successes: here.iter().filter(|r| r.success).count(),
        arrived_without_contact: here.iter().filter(|r| r.arrived_without_contact).count(),
        not_completed: here.iter().filter(|r| r.not_completed).count(),
    })
}

impl FieldCell {
    /// "k/N", with the runs not completed named: "k/N (c not completed)".
    pub fn text(&self) -> String {
        with_not_completed(format!("{}/{}", self.successes, self.runs), self.not_completed)
    }

    /// "a/N" arrived without contact, with the runs not completed named.
    pub fn arrived_text(&self) -> String {
        with_not_completed(format!("{}/{}", self.arrived_without_contact, self.runs), self.not_completed)
    }
}

fn with_not_completed(base: String, not_completed: usize) -> String {
    if not_completed > 0 {
        format!("{base} ({not_completed} not completed)")
    } else {
        base
    }
}

/// The median of the finite values (NaN for none).
pub fn median(values: impl IntoIterator<Item = f64>) -> f64 {
    let mut v: Vec<f64> = values.into_iter().filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let m = v.len() / 2;
    if v.len() % 2 == 1 {
        v[m]
    } else {
        0.5 * (v[m - 1] + v[m])
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use sim::cell::Cell;

    /// A summary row of the field's benchmark.
    pub fn row(planner: &str, n: i64, instance: i64, outcome: &str, safety: &str, failure: &str, makespan: f64) -> Row {
        vec![
            (S::PLANNER.name.into(), Cell::Str(planner.into())),
            (S::FAMILY.name.into(), Cell::Str("antipodal".into())),
            (S::INSTANCE.name.into(), Cell::I64(instance)),
            (S::N_UAVS.name.into(), Cell::I64(n)),
            (S::SEED.name.into(), Cell::I64(0)),
            (S::OUTCOME.name.into(), Cell::Str(outcome.into())),
            (S::SAFETY.name.into(), Cell::Str(safety.into())),
            (S::FAILURE.name.into(), Cell::Str(failure.into())),
            (S::REACHED.name.into(), Cell::Str((outcome == "success" || failure == "reached").to_string())),
            (S::MAKESPAN_S.name.into(), Cell::F64(makespan)),
            (S::COMPUTE_PER_REPLAN_MEAN_S.name.into(), Cell::F64(1e-3 * n as f64)),
        ]
    }

    pub fn not_completed_failure() -> String {
        sim::compute_limit::not_completed_text(5.0, 5.1, 3.0, 75, 40.0)
    }

    #[test]
    fn success_allows_a_graze_contact_is_counted_apart_and_a_run_not_completed_is_its_own_count() {
        let rows = [
            row("a", 4, 0, "success", "clear", "", 10.0),
            row("a", 4, 1, "success", "graze", "", 11.0),
            row("a", 4, 2, "not_completed", "clear", &not_completed_failure(), f64::NAN),
            row("a", 4, 3, "intrusion", "intrusion", "reached", f64::NAN),
            row("a", 4, 4, "collision", "contact", "reached", f64::NAN),
            row("a", 8, 0, "timeout", "clear", "", f64::NAN),
        ];
        let runs: Vec<FieldRun> = rows.iter().map(FieldRun::of_row).collect();
        assert_eq!(runs.iter().map(|r| r.success).collect::<Vec<_>>(), [true, true, false, false, false, false]);
        assert_eq!(runs[1].makespan_s, 11.0, "a graze within the tolerance is a success");
        let c = cell(&runs, "a", 4).unwrap();
        assert_eq!((c.successes, c.arrived_without_contact, c.not_completed, c.runs), (2, 3, 1, 5));
        assert_eq!(c.text(), "2/5 (1 not completed)");
        assert_eq!(c.arrived_text(), "3/5 (1 not completed)");
        assert_eq!(cell(&runs, "a", 8).unwrap().text(), "0/1");
        assert!(cell(&runs, "a", 16).is_none() && cell(&runs, "b", 4).is_none());
        assert_eq!((planners(&runs), sizes(&runs)), (vec!["a".to_string()], vec![4, 8]));
        assert_eq!(median([3.0, f64::NAN, 1.0, 2.0, 10.0]), 2.5);
    }
}
