//! `export_trajectories = true`: every run's per-UAV trajectories as files a flight stack
//! loads, in `results/<experiment>/export/`:
//! - `<run>_uav<i>_planned.csv`, `<run>_uav<i>_flown.csv`: time-stamped samples
//!   (`t,x,y,z,vx,vy,vz,ax,ay,az,yaw`, every Δ; `sim::export::samples`);
//! - `<run>_uav<i>_planned_crazyswarm.csv`, `<run>_uav<i>_flown_crazyswarm.csv`: the same as
//!   Crazyswarm piecewise polynomials fitted to at most 31 pieces, what one Crazyflie's
//!   trajectory memory holds (`sim::export::crazyswarm`; load with `uav_trajectory.Trajectory
//!   .loadcsv`, upload with `uploadTrajectory`, fly with `startTrajectory(relative=False)`);
//! - `index.md`: the files and each fit's largest position error against its samples.
//!
//! `<run>` is the planner label (with the run index when labels repeat, as in sweeps).

use crate::error::{Error, Result};
use crate::render::figures::file_safe;
use crate::results::entry::RunIdentity;
use crate::results::output::write_atomic;
use planners::Scenario;
use sim::export::crazyswarm::{self, ONBOARD_MAX_PIECES};
use sim::export::samples::{self, Sample};
use sim::records::RunRecord;
use std::path::{Path, PathBuf};

/// Writes the files of every run into `dir`; returns them.
pub fn write(dir: &Path, scenarios: &[Scenario], identities: &[RunIdentity], runs: &[RunRecord]) -> Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    let mut index = String::from(
        "# Trajectories for a flight stack\n\nPlanned = the state each plan started from and its commanded input; flown = the \
         true state and the applied input. `*_crazyswarm.csv`: Crazyswarm piecewise polynomials (≤ 31 pieces, one Crazyflie's \
         trajectory memory), absolute world coordinates.\n\n| run | UAV | kind | samples | pieces | max fit error (m) |\n|---|---|---|---|---|---|\n",
    );
    let repeated = |label: &str| runs.iter().filter(|r| r.planner == label).count() > 1;
    for (k, run) in runs.iter().enumerate() {
        let yaw = scenarios.get(k).or(scenarios.first()).map_or(0.0, |s| s.vehicle.yaw_rad);
        let name =
            if repeated(&run.planner) { format!("{}_{}", file_safe(&run.planner), identities[k].run) } else { file_safe(&run.planner) };
        for uav in 0..run.n_uavs {
            for (kind, s) in [("planned", sim::export::run::planned(run, uav, yaw)), ("flown", sim::export::run::flown(run, uav, yaw))] {
                if s.len() < 2 {
                    continue;
                }
                let stem = format!("{name}_uav{}_{kind}", uav + 1);
                let (pieces, err) = fit(&s)?;
                for (file, text) in
                    [(format!("{stem}.csv"), samples::write(&s)), (format!("{stem}_crazyswarm.csv"), crazyswarm::write(&pieces))]
                {
                    let path = dir.join(file);
                    write_atomic(&path, text.as_bytes())?;
                    out.push(path);
                }
                index += &format!("| {name} | {} | {kind} | {} | {} | {err:.2e} |\n", uav + 1, s.len(), pieces.len());
            }
        }
    }
    let path = dir.join("index.md");
    write_atomic(&path, index.as_bytes())?;
    out.push(path);
    Ok(out)
}

/// The onboard-sized Crazyswarm fit of `s` and its largest position error over the samples.
fn fit(s: &[Sample]) -> Result<(Vec<crazyswarm::Piece>, f64)> {
    let stride = crazyswarm::stride_for_memory(s.len(), ONBOARD_MAX_PIECES);
    let pieces = crazyswarm::fit(s, stride).map_err(|e| Error::Run(e.to_string()))?;
    let t0 = s[0].t;
    let err = s.iter().map(|x| (crazyswarm::evaluate(&pieces, x.t - t0).0 - x.p).norm()).fold(0.0, f64::max);
    Ok((pieces, err))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The export of a real closed-loop run reads back: samples exactly, the Crazyswarm file to
    /// its fit (knots exact), and the planned and flown files of a double-integrator run agree.
    #[test]
    fn a_flown_run_exports_and_reads_back() {
        let mut s = sim::scenarios::load("paper_3uav.toml");
        s.termination.time_cap_s = 3.0;
        let mut p = sim::registry::planner("dnmpc", &s, &toml::Table::new()).unwrap();
        let run = sim::runner::run(&s, p.as_mut(), "dnmpc", &Default::default(), &mut sim::runner::Quiet).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let id = RunIdentity { run: 0, sweep: None, peak_rss_bytes: None, timing: None };
        let files = write(dir.path(), std::slice::from_ref(&s), std::slice::from_ref(&id), std::slice::from_ref(&run)).unwrap();
        assert_eq!(files.len(), 3 * 2 * 2 + 1);
        let read = |f: &str| std::fs::read_to_string(dir.path().join(f)).unwrap();
        let planned = samples::read(&read("dnmpc_uav2_planned.csv")).unwrap();
        assert_eq!(planned, sim::export::run::planned(&run, 1, 0.0));
        let flown = samples::read(&read("dnmpc_uav2_flown.csv")).unwrap();
        assert_eq!(flown.len(), run.steps + 1);
        assert!(planned.iter().zip(&flown).all(|(a, b)| (a.p - b.p).norm() < 1e-12));
        let pieces = crazyswarm::read(&read("dnmpc_uav2_flown_crazyswarm.csv")).unwrap();
        assert!(pieces.len() <= ONBOARD_MAX_PIECES);
        let worst = flown.iter().map(|x| (crazyswarm::evaluate(&pieces, x.t).0 - x.p).norm()).fold(0.0, f64::max);
        assert!(worst < 5e-3, "{worst}");
        assert!(read("index.md").contains("| dnmpc | 2 | flown |"));
    }
}
