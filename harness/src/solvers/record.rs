//! One solve's row (instance × backend) and its CSV form, shared by the Rust backends and by
//! peers outside Rust (`benches/peers/casadi_dnmpc.py` writes the same columns).
//!
//! Columns: `instance` (the set's id), `backend` (label), `status` (`converged`,
//! `max_iterations`, `stalled`, `stagnated`, `non_finite`, `failed`), `objective` (eq. 23 at
//! the returned point, as the backend's own code evaluates it), `objective_start` (at the
//! common start point), `iterations`, `evaluations` (objective evaluations; −1 when a peer
//! cannot count them), `solve_time_s` (median over `repeats` solves, the solve call alone), `repeats`,
//! `x` (the returned point σ_1x … σ_Mz ω, space-separated, exact round-trip digits).

use super::csv_file::{bad, format_point, CsvFile};
use crate::error::Result;
use planners::solver::Outcome;
use sim::cell::{Cell, Row};
use std::path::Path;

/// The outcome a `status` cell names, if any ([`Outcome::as_str`]).
fn outcome_of(status: &str) -> Option<Outcome> {
    Outcome::ALL.into_iter().find(|o| o.as_str() == status)
}

/// One solve of one instance by one backend.
#[derive(Debug, Clone, PartialEq)]
pub struct SolveRecord {
    pub instance: String,
    pub backend: String,
    pub status: String,
    pub objective: f64,
    pub objective_start: f64,
    pub iterations: i64,
    pub evaluations: i64,
    pub solve_time_s: f64,
    pub repeats: i64,
    pub x: Vec<f64>,
}

impl SolveRecord {
    /// Whether the backend reported that a stopping tolerance was met (`converged`, or the
    /// native solver's `stagnated`: the objective no longer falls, at a penalty's kink) with a
    /// finite objective. Whether the point is as good as the best is the comparison's test
    /// (`compare::Table::solved`).
    pub fn success(&self) -> bool {
        outcome_of(&self.status).is_some_and(Outcome::met_tolerance) && self.objective.is_finite()
    }

    pub fn row(&self) -> Row {
        vec![
            ("instance".into(), Cell::Str(self.instance.clone())),
            ("backend".into(), Cell::Str(self.backend.clone())),
            ("status".into(), Cell::Str(self.status.clone())),
            ("objective".into(), Cell::F64(self.objective)),
            ("objective_start".into(), Cell::F64(self.objective_start)),
            ("iterations".into(), Cell::I64(self.iterations)),
            ("evaluations".into(), Cell::I64(self.evaluations)),
            ("solve_time_s".into(), Cell::F64(self.solve_time_s)),
            ("repeats".into(), Cell::I64(self.repeats)),
            ("x".into(), Cell::Str(format_point(&self.x))),
        ]
    }
}

/// The columns [`read`] needs.
pub const COLUMNS: [&str; 10] =
    ["instance", "backend", "status", "objective", "objective_start", "iterations", "evaluations", "solve_time_s", "repeats", "x"];

/// Reads a runs CSV (ours or a peer's).
pub fn read(path: &Path) -> Result<Vec<SolveRecord>> {
    let f = CsvFile::read(path, &COLUMNS)?;
    let mut out = Vec::new();
    for r in f.records() {
        let status = r.str("status")?.to_string();
        if outcome_of(&status).is_none() {
            let all: Vec<&str> = Outcome::ALL.iter().map(|o| o.as_str()).collect();
            return Err(bad(path, "status", format!("`{status}` is not one of {}", all.join(", "))));
        }
        let backend = r.str("backend")?.to_string();
        super::config::check_label(&backend).map_err(|e| bad(path, "backend", e))?;
        out.push(SolveRecord {
            instance: r.str("instance")?.to_string(),
            backend,
            status,
            objective: r.f64("objective")?,
            objective_start: r.f64("objective_start")?,
            iterations: r.i64("iterations")?,
            evaluations: r.i64("evaluations")?,
            solve_time_s: r.f64("solve_time_s")?,
            repeats: r.i64("repeats")?,
            x: r.f64_list("x")?,
        });
    }
    Ok(out)
}

/// The rows as CSV bytes (the tables' one CSV writer).
pub fn csv(rows: &[SolveRecord]) -> Result<Vec<u8>> {
    let rows: Vec<Row> = rows.iter().map(SolveRecord::row).collect();
    let mut df = crate::results::tables::frame(&rows)?;
    Ok(crate::results::tables::csv_bytes(&mut df)?)
}
