//! REPORT rows of the flight experiment in simulation (Table 3, Fig. 18: `flight_sim`) and of
//! the model-mismatch study (`model_mismatch`). Every number is read from the results.

use super::claims::{holds, note, obstacle_claim, separation_claim, xi_pr_text, Verdict};
use super::data::{fmt_num, SummaryTable};
use crate::columns::summary as S;
use crate::error::{Error, Result};
use polars::prelude::*;
use sim::descriptive::mean;
use std::path::Path;

/// Table 3 of the paper: per UAV, mean and max computation time per step, ms (C++, Ipopt).
const TABLE3_MS: [(f64, f64); 3] = [(15.248, 39.117), (13.858, 39.035), (13.620, 38.989)];

/// The verdict of `flight_sim` or `model_mismatch`, `None` for any other experiment.
pub fn verdict(name: &str, t: &SummaryTable, dir: &Path) -> Option<Verdict> {
    match name {
        "flight_sim" => Some(flight_sim(t, dir)),
        "model_mismatch" => Some(model_mismatch(t)),
        _ => None,
    }
}

/// The small table Table 3 is read from, committed beside summary.csv so that every verdict
/// of REPORT is computable from committed files (steps.parquet is not committed).
pub const PER_UAV_TIMES_CSV: &str = "per_uav_times.csv";

/// The tables a section of these experiments reads beside summary.csv (the report keeps the
/// previous text of a section whose table is absent).
pub fn tables_read(name: &str) -> &'static [&'static str] {
    match name {
        "flight_sim" => &[PER_UAV_TIMES_CSV],
        _ => &[],
    }
}

/// Writes `per_uav_times.csv` of `flight_sim` from its steps.parquet where that is present (a
/// fresh run); a committed tree without Parquet keeps the committed CSV.
pub fn prepare(name: &str, dir: &Path) -> Result<()> {
    if name != "flight_sim" || !dir.join("steps.parquet").is_file() {
        return Ok(());
    }
    let mut text = String::from("planner,uav,mean_ms,max_ms\n");
    for (p, u, mean, max) in per_uav_times_from_steps(dir)? {
        text += &format!("{p},{u},{mean:.6},{max:.6}\n");
    }
    crate::results::output::write_file(&dir.join(PER_UAV_TIMES_CSV), text.as_bytes())
}

/// (planner, UAV 1-based, mean, max) of the per-step compute time in ms, from the committed
/// `per_uav_times.csv`.
fn per_uav_times(dir: &Path) -> Result<Vec<(String, i64, f64, f64)>> {
    let path = dir.join(PER_UAV_TIMES_CSV);
    let text = std::fs::read_to_string(&path).map_err(Error::io(format!("reading {}", path.display())))?;
    let bad = |k: usize, what: &str| Error::Run(format!("{}: line {}: expected {what}", path.display(), k + 1));
    let mut out = Vec::new();
    for (k, line) in text.lines().enumerate().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let [p, u, mean, max] = f[..] else { return Err(bad(k, "planner,uav,mean_ms,max_ms")) };
        let num = |s: &str, what: &str| s.parse::<f64>().map_err(|_| bad(k, what));
        out.push((
            p.to_string(),
            u.parse::<i64>().map_err(|_| bad(k, "an integer uav"))?,
            num(mean, "a number mean_ms")?,
            num(max, "a number max_ms")?,
        ));
    }
    Ok(out)
}

/// The same from steps.parquet (every step's compute time).
fn per_uav_times_from_steps(dir: &Path) -> Result<Vec<(String, i64, f64, f64)>> {
    let path = dir.join("steps.parquet");
    let file = std::fs::File::open(&path).map_err(Error::io(format!("reading {}", path.display())))?;
    let df = ParquetReader::new(file).finish().map_err(|e| Error::Run(format!("reading {}: {e}", path.display())))?;
    let col = |n: &str| df.column(n).map_err(|e| Error::Run(format!("{}: {e}", path.display())));
    let planners = col(S::PLANNER.name)?.str().map_err(|e| Error::Run(e.to_string()))?.clone();
    let uavs = col("uav")?.cast(&DataType::Int64).map_err(|e| Error::Run(e.to_string()))?;
    let uavs = uavs.i64().map_err(|e| Error::Run(e.to_string()))?;
    let times = col("compute_time_s")?.f64().map_err(|e| Error::Run(e.to_string()))?.clone();
    let mut acc: Vec<(String, i64, f64, f64, usize)> = Vec::new();
    for k in 0..df.height() {
        let (Some(p), Some(u), Some(t)) = (planners.get(k), uavs.get(k), times.get(k)) else { continue };
        let ms = t * 1e3;
        match acc.iter_mut().find(|a| a.0 == p && a.1 == u) {
            Some(a) => {
                a.2 += ms;
                a.3 = a.3.max(ms);
                a.4 += 1;
            }
            None => acc.push((p.to_string(), u, ms, ms, 1)),
        }
    }
    Ok(acc.into_iter().map(|(p, u, sum, max, n)| (p, u, sum / n as f64, max)).collect())
}

fn flight_sim(t: &SummaryTable, dir: &Path) -> Verdict {
    let times = per_uav_times(dir).unwrap_or_default();
    let mut table = String::from(
        "Table 3 — computation time per step and UAV (ms):\n\n| planner | UAV | mean | max | paper mean | paper max |\n|---|---|---|---|---|---|\n",
    );
    for (p, u, mean, max) in &times {
        let paper = if p == "dnmpc_ipopt" { TABLE3_MS.get(*u as usize - 1) } else { None };
        let cell = |x: Option<f64>| x.map_or("–".to_string(), |v| format!("{v:.3}"));
        table += &format!("| {p} | {u} | {mean:.3} | {max:.3} | {} | {} |\n", cell(paper.map(|x| x.0)), cell(paper.map(|x| x.1)));
    }
    let planners = t.strs(S::PLANNER.name);
    let col = |c: &str| t.f64s(c);
    let (reached, obs, sep, tm, tx) = (
        t.strs(S::REACHED.name),
        col(S::MIN_OBSTACLE_CLEARANCE.name),
        col(S::MIN_INTER_UAV_DISTANCE.name),
        col(S::TRACKING_ERROR_MEAN_M.name),
        col(S::TRACKING_ERROR_MAX_M.name),
    );
    table += &format!(
        "\nFig. 18 — the flights:\n\n| planner | reached | t_final (s) | min obstacle clearance (m) | min inter-UAV distance (m; {}) | tracking error mean / max (mm) |\n|---|---|---|---|---|---|\n",
        xi_pr_text(t)
    );
    for (k, p) in planners.iter().enumerate() {
        table += &format!(
            "| {p} | {} | {} | {} | {} | {:.2} / {:.2} |\n",
            reached[k],
            fmt_num(col(S::T_FINAL_S.name)[k]),
            fmt_num(obs[k]),
            fmt_num(sep[k]),
            tm[k] * 1e3,
            tx[k] * 1e3
        );
    }
    let ipopt_max = times.iter().filter(|x| x.0 == "dnmpc_ipopt").map(|x| x.3).fold(f64::NAN, f64::max);
    let native_max = times.iter().filter(|x| x.0 == "dnmpc").map(|x| x.3).fold(f64::NAN, f64::max);
    let ipopt_mean = mean(times.iter().filter(|x| x.0 == "dnmpc_ipopt").map(|x| x.2));
    Verdict {
        paper: "Table 3: per UAV 15.248/39.117, 13.858/39.035, 13.620/38.989 ms mean/max (three Crazyflie 2.1, NOKOV motion capture, \
                C++ with Ipopt and CppAD on an i7-10700); \"the maximum single-step computation times of all UAVs are below 40 ms\". \
                Fig. 18: the swarm reaches its targets around the cuboids (safety radius 0.4, inter-UAV 0.2)."
            .into(),
        comparison: table,
        claims: vec![
            holds(ipopt_max < 40.0, |y| {
                format!("Every UAV's largest single-step time with Ipopt is below 40 ms (Δ): {} (max {ipopt_max:.1} ms).", y)
            }),
            holds((7.1..=28.4).contains(&ipopt_mean), |y| {
                format!("Mean per-UAV time with Ipopt within 2× of the paper's ≈ 14.2 ms: {} ({ipopt_mean:.1} ms).", y)
            }),
            note(format!("The native solver's largest single-step time: {native_max:.2} ms.")),
            holds(reached.iter().all(|r| r == "true"), |y| format!("Every flight on the quadrotor plant reaches all targets: {}.", y)),
            separation_claim(t, "Inter-UAV separation on every flight"),
            obstacle_claim(
                t,
                "Every obstacle's safety radius kept on every flight",
                "a soft penalty lets UAVs inside it, as in simulation",
            ),
        ],
        ..Verdict::default()
    }
}

fn model_mismatch(t: &SummaryTable) -> Verdict {
    let planners = t.strs(S::PLANNER.name);
    let plants = t.strs(S::PLANT.name);
    let reached = t.strs(S::REACHED.name);
    let col = |c: &str| t.f64s(c);
    let (tf, tm, tx, sep, obs, eff, time, fe) = (
        col(S::T_FINAL_S.name),
        col(S::TRACKING_ERROR_MEAN_M.name),
        col(S::TRACKING_ERROR_MAX_M.name),
        col(S::MIN_INTER_UAV_DISTANCE.name),
        col(S::MIN_OBSTACLE_DISTANCE.name),
        col(S::CONTROL_EFFORT.name),
        col(super::timing_claims::cost_clock(t).column),
        col(S::RMS_FORMATION_ERROR.name),
    );
    let mut table = format!(
        "| planner | plant | reached | t_final (s) | tracking error mean / max (mm) | min inter-UAV | min obstacle | RMS formation error | control effort | {} time per replan, mean (ms) |\n|---|---|---|---|---|---|---|---|---|---|\n",
        super::timing_claims::cost_clock(t).name
    );
    for k in 0..t.height() {
        table += &format!(
            "| {} | {} | {} | {} | {:.2} / {:.2} | {} | {} | {} | {} | {:.3} |\n",
            planners[k],
            plants[k],
            reached[k],
            fmt_num(tf[k]),
            tm[k] * 1e3,
            tx[k] * 1e3,
            fmt_num(sep[k]),
            fmt_num(obs[k]),
            fmt_num(fe[k]),
            fmt_num(eff[k]),
            time[k] * 1e3
        );
    }
    let row = |p: &str, plant: &str| (0..t.height()).find(|&k| planners[k] == p && plants[k] == plant);
    let mut labels: Vec<&String> = Vec::new();
    for p in &planners {
        if !labels.contains(&p) {
            labels.push(p);
        }
    }
    let mut claims = Vec::new();
    for p in labels {
        let (Some(d), Some(q)) = (row(p, "double_integrator"), row(p, "quadrotor")) else { continue };
        claims.push(note(format!(
            "{p}: reaches the targets on the double integrator / quadrotor: {} / {}; tracking error {:.2} mm mean, {:.2} mm max on the quadrotor \
             (double integrator {:.1e}); min inter-UAV {} → {} m, min obstacle distance {} → {} m, time to goal {} → {} s, control effort {} → {} ({:+.1} %).",
            reached[d],
            reached[q],
            tm[q] * 1e3,
            tx[q] * 1e3,
            tx[d] * 1e3,
            fmt_num(sep[d]),
            fmt_num(sep[q]),
            fmt_num(obs[d]),
            fmt_num(obs[q]),
            fmt_num(tf[d]),
            fmt_num(tf[q]),
            fmt_num(eff[d]),
            fmt_num(eff[q]),
            100.0 * (eff[q] / eff[d] - 1.0)
        )));
    }
    Verdict {
        paper: "(beyond the paper: its planners are judged on the double integrator in simulation, and only DNMPC was flown.)".into(),
        comparison: table,
        claims,
        ..Verdict::default()
    }
}
