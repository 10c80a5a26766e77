//! Which figures an experiment gets. A plain experiment gets every run figure (paper
//! Figs. 3–7, 11, 12). A sweep gets its sweep chart — the summary metrics against the swept
//! value, one line per planner, averaged over seeds (Figs. 8, 9, 13) — and the trajectory cost
//! and formation error of a few runs overlaid (Figs. 10, 14), with their x-y paths. Runs on
//! the quadrotor plant also get their per-UAV computation time per step (Fig. 18c), and a
//! sweep over scenarios that differ in their plant gets the model-mismatch figure.

use crate::error::Result;
use crate::experiment::Experiment;
use crate::render::figures::{
    compute_time, cost_and_formation, mismatch, trajectories_xy, write_run_figures, xy_series, MismatchRun, NamedSeries, SeriesPanel,
};
use crate::results::entry::RunIdentity;
use crate::results::tables::fmt_num;
use planners::Scenario;
use sim::cell::Cell;
use sim::metrics::Summary;
use sim::records::RunRecord;
use std::path::{Path, PathBuf};

/// How many runs a sweep overlays at most: the first ones (e.g. the 0, 5, 10 and 15 ms delays,
/// the 10 ms run being the paper's Fig. 14).
const OVERLAY: usize = 4;

/// The axis label of a swept column.
pub fn axis_label(column: &str) -> String {
    match column {
        "segments" => "M (control segments)".into(),
        "beta2" => "β2 (formation weight)".into(),
        "delay_s" => "communication delay d_c (s)".into(),
        "loss_probability" => "broadcast loss probability p".into(),
        other => other.replace('_', " "),
    }
}

fn value_text(c: &Cell) -> String {
    match c {
        Cell::F64(x) => fmt_num(*x),
        Cell::Str(s) => s.clone(),
        Cell::I64(i) => i.to_string(),
        Cell::Bool(b) => b.to_string(),
        Cell::F64List(_) => String::new(),
    }
}

/// One line per planner of `metric` against the swept value, averaged over seeds.
fn lines(identities: &[RunIdentity], summaries: &[Summary], metric: impl Fn(&Summary) -> f64) -> Vec<NamedSeries> {
    let mut labels: Vec<&str> = Vec::new();
    for s in summaries {
        if !labels.contains(&s.planner.as_str()) {
            labels.push(&s.planner);
        }
    }
    labels
        .iter()
        .map(|l| {
            let mut pts: Vec<(f64, f64, usize)> = Vec::new();
            for (id, s) in identities.iter().zip(summaries).filter(|(_, s)| s.planner == *l) {
                let Some((_, Cell::F64(x))) = &id.sweep else { continue };
                match pts.iter_mut().find(|p| p.0 == *x) {
                    Some(p) => {
                        p.1 += metric(s);
                        p.2 += 1;
                    }
                    None => pts.push((*x, metric(s), 1)),
                }
            }
            NamedSeries { name: l.to_string(), points: pts.into_iter().map(|(x, y, n)| (x, y / n as f64)).collect() }
        })
        .collect()
}

/// Writes the experiment's figures into `dir`; returns the files.
pub fn write(
    dir: &Path,
    exp: &Experiment,
    scenarios: &[Scenario],
    identities: &[RunIdentity],
    runs: &[RunRecord],
    summaries: &[Summary],
) -> Result<Vec<PathBuf>> {
    let Some(sweep) = &exp.sweep else {
        // A family flies many scenarios: the run figures show the first one's runs, on it.
        let (scenario, runs) = match (&exp.family, scenarios.first()) {
            (Some(_), Some(first)) => (first, &runs[..scenarios.iter().take_while(|s| s.name == first.name).count()]),
            _ => (&exp.scenario, runs),
        };
        let mut out = write_run_figures(dir, scenario, runs)?;
        out.extend(flight_figures(dir, scenario, runs)?);
        return Ok(out);
    };
    let mut out = mismatch_figure(dir, exp, scenarios, runs)?;
    if summaries.iter().any(|s| s.n_uavs != summaries[0].n_uavs) {
        // A sweep over swarm sizes; its first scenario's flight figures too where that swarm
        // is small enough to draw whole (five_uav_line's Fig. 15 beside its 3-UAV case).
        let mut out = scaling(dir, exp, summaries)?;
        if let Some(first) = scenarios.first().filter(|s| s.n_uavs() <= crate::render::figures::budget::MAX_UAV_SERIES) {
            let own = &runs[..scenarios.iter().take_while(|s| s.name == first.name).count()];
            out.extend(write_run_figures(dir, first, own)?);
            out.extend(flight_figures(dir, first, own)?);
        }
        return Ok(out);
    }
    let column = sweep.column();
    let numeric = identities.iter().all(|id| matches!(&id.sweep, Some((_, Cell::F64(_)))));
    if numeric {
        let mut panels = vec![
            SeriesPanel { y_label: "average trajectory cost".into(), series: lines(identities, summaries, |s| s.avg_trajectory_cost) },
            SeriesPanel {
                y_label: "accumulated trajectory cost Σ J·Δ".into(),
                series: lines(identities, summaries, |s| s.accumulated_trajectory_cost),
            },
            SeriesPanel { y_label: "mean compute time per UAV (s)".into(), series: lines(identities, summaries, |s| s.avg_step_time_s) },
        ];
        if column.starts_with("beta") {
            panels = vec![
                SeriesPanel { y_label: "J_tgt (unweighted)".into(), series: lines(identities, summaries, |s| s.j_tgt) },
                SeriesPanel { y_label: "J_form (unweighted)".into(), series: lines(identities, summaries, |s| s.j_form) },
            ];
        }
        out.extend(xy_series(
            &dir.join("sweep"),
            &format!("{}: against {}", exp.name, axis_label(column)),
            &axis_label(column),
            &panels,
            false,
        )?);
    }
    // A few runs of the first seed overlaid, relabelled by their swept value.
    let first_seed = runs.first().map(|r| r.seed).unwrap_or(0);
    let chosen: Vec<RunRecord> = {
        runs.iter()
            .zip(identities)
            .filter(|(r, _)| r.seed == first_seed)
            .take(OVERLAY)
            .map(|(r, id)| {
                let mut r = r.clone();
                if let Some((c, v)) = &id.sweep {
                    r.planner = format!("{} {c} = {}", r.planner, value_text(v));
                }
                r
            })
            .collect()
    };
    let scenario = scenarios.first().unwrap_or(&exp.scenario);
    out.extend(cost_and_formation(
        &dir.join("cost_formation"),
        &format!("{}: trajectory cost and formation error", exp.name),
        &chosen,
        &scenario.formation_offsets(),
    )?);
    out.extend(trajectories_xy(&dir.join("trajectories_xy"), &format!("{}: x-y paths", exp.name), &chosen, scenario)?);
    Ok(out)
}

/// Fig. 18c for runs flown by quadrotors: each UAV's computation time per step.
fn flight_figures(dir: &Path, scenario: &Scenario, runs: &[RunRecord]) -> Result<Vec<PathBuf>> {
    if scenario.plant.is_double_integrator() {
        return Ok(Vec::new());
    }
    let mut out = Vec::new();
    for run in runs {
        let prefix = if runs.len() > 1 { format!("{}_", crate::render::figures::file_safe(&run.planner)) } else { String::new() };
        let title = format!("{} on {}: computation time per step and UAV", run.planner, run.scenario);
        out.extend(compute_time(&dir.join(format!("{prefix}compute_time")), &title, run)?);
    }
    Ok(out)
}

/// The model-mismatch figure when the swept scenarios differ in their `[plant]`: every run,
/// coloured by planner, solid on the quadrotor, dashed on the double integrator.
fn mismatch_figure(dir: &Path, exp: &Experiment, scenarios: &[Scenario], runs: &[RunRecord]) -> Result<Vec<PathBuf>> {
    let kinds: Vec<&str> = scenarios.iter().map(|s| s.plant.kind()).collect();
    if kinds.len() != runs.len() || kinds.iter().all(|k| *k == kinds[0]) {
        return Ok(Vec::new());
    }
    let study: Vec<MismatchRun> = runs
        .iter()
        .zip(scenarios)
        .map(|(r, s)| MismatchRun { planner: &r.planner, quadrotor: !s.plant.is_double_integrator(), run: r })
        .collect();
    let radius = exp.scenario.obstacles.iter().map(|o| o.radius).fold(f64::INFINITY, f64::min);
    let title = format!("{}: the same planners on the double integrator and on the quadrotor", exp.name);
    mismatch(&dir.join("mismatch"), &title, &study, exp.scenario.safety.xi_pr, radius)
}

/// A sweep over swarm sizes: per-UAV and whole-swarm step times against n, log-log.
fn scaling(dir: &Path, exp: &Experiment, summaries: &[Summary]) -> Result<Vec<PathBuf>> {
    let pts = |f: &dyn Fn(&Summary) -> f64| -> Vec<(f64, f64)> { summaries.iter().map(|s| (s.n_uavs as f64, f(s))).collect() };
    let named = |name: &str, f: &dyn Fn(&Summary) -> f64| NamedSeries { name: name.into(), points: pts(f) };
    let panels = [
        SeriesPanel {
            y_label: "per-UAV compute time (s)".into(),
            series: vec![
                named("mean", &|s| s.avg_step_time_s),
                named("median", &|s| s.median_step_time_s),
                named("p99", &|s| s.p99_step_time_s),
            ],
        },
        SeriesPanel {
            y_label: "whole-swarm step wall time (s)".into(),
            series: vec![named("mean", &|s| s.avg_step_wall_time_s), named("p99", &|s| s.p99_step_wall_time_s)],
        },
    ];
    xy_series(&dir.join("scaling"), &format!("{}: step time against swarm size", exp.name), "number of UAVs n", &panels, true)
}
