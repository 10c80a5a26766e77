//! The model-mismatch study: the same planners on the double integrator and on the quadrotor.

use super::data::steps;
use super::panel::{Panel, PanelFigure, RefLine, Series};
use super::style::{Dash, SeriesStyle};
use crate::error::Result;
use sim::records::RunRecord;
use std::path::{Path, PathBuf};

/// One flown run of the study: its planner label, whether the plant was the quadrotor, the run.
pub struct MismatchRun<'a> {
    pub planner: &'a str,
    pub quadrotor: bool,
    pub run: &'a RunRecord,
}

/// Three panels over time, one colour per planner, solid on the quadrotor and dashed on the
/// double integrator: the one-step plan-vs-flight error (`sim::tracking`, the largest over
/// the UAVs at each step; identically 0 on the undisturbed double integrator, so only the
/// quadrotor lines are drawn), the smallest inter-UAV distance against ξ_pr, and the smallest
/// distance to an obstacle axis against the safety radius.
pub fn mismatch(stem: &Path, title: &str, runs: &[MismatchRun], xi_pr: f64, obstacle_radius: f64) -> Result<Vec<PathBuf>> {
    let mut planners: Vec<&str> = Vec::new();
    for r in runs {
        if !planners.contains(&r.planner) {
            planners.push(r.planner);
        }
    }
    let style = |r: &MismatchRun| {
        let k = planners.iter().position(|p| *p == r.planner).unwrap_or(0);
        SeriesStyle { dash: if r.quadrotor { Dash::Solid } else { Dash::Dashed }, ..SeriesStyle::nth(k) }
    };
    let label = |r: &MismatchRun| format!("{} ({})", r.planner, if r.quadrotor { "quadrotor" } else { "double integrator" });
    let per_step = |run: &RunRecord, f: &dyn Fn(&sim::records::StepRecord) -> f64| -> Vec<(f64, f64)> {
        steps(run).map(|s| (s[0].time_s, s.iter().map(f).fold(f64::INFINITY, f64::min))).collect()
    };
    let mut tracking = Panel::over_time("one-step plan-vs-flight error (largest over the UAVs)", "error (mm)");
    let mut separation = Panel::over_time("smallest inter-UAV distance", "distance (m)").with_ref(RefLine::threshold("ξ_pr", xi_pr, "m"));
    let mut clearance = Panel::over_time("smallest distance to an obstacle axis", "distance (m)").with_ref(RefLine::threshold(
        "safety radius",
        obstacle_radius,
        "m",
    ));
    for r in runs {
        if r.quadrotor {
            let mut worst: Vec<(f64, f64)> = Vec::new();
            for e in sim::tracking::one_step_errors(r.run) {
                match worst.last_mut() {
                    Some(last) if last.0 == e.time_s => last.1 = last.1.max(e.error_m * 1e3),
                    _ => worst.push((e.time_s, e.error_m * 1e3)),
                }
            }
            tracking.series.push(Series::line(r.planner, style(r), worst));
        }
        separation.series.push(Series::line(label(r), style(r), per_step(r.run, &|x| x.min_neighbour_distance)));
        clearance.series.push(Series::line(label(r), style(r), per_step(r.run, &|x| x.min_obstacle_distance)));
    }
    PanelFigure::column(title, vec![tracking, separation, clearance]).write(stem, 1600, 480)
}
