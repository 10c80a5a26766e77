//! REPORT section of `flight_sim_sensitivity`: flight_sim with one real-flight error source
//! changed at a time, and which effect breaks which guarantee of the flight (inter-UAV
//! distance ≥ ξ_pr = 0.2, obstacle distance ≥ the 0.4 safety radius, arrival within the time
//! cap, tracking error). Every number is read from the summary.

use super::claims::{holds, note, Verdict};
use super::data::SummaryTable;
use crate::results::tables::fmt_num;

/// The flight's inter-UAV safety radius ξ_pr and obstacle safety radius (flight_3uav.toml).
const XI_PR: f64 = 0.2;
const OBSTACLE_RADIUS: f64 = 0.4;
/// The variant every other one is compared with.
const NOMINAL: &str = "flight_3uav";

/// The verdict of `flight_sim_sensitivity`, `None` for any other experiment.
pub fn verdict(name: &str, t: &SummaryTable) -> Option<Verdict> {
    (name == "flight_sim_sensitivity").then(|| sensitivity(t))
}

/// The guarantees one flight violates, in words ("none" if it keeps them all).
fn broken(reached: bool, sep: f64, obs: f64) -> Vec<&'static str> {
    let mut out = Vec::new();
    if sep < XI_PR {
        out.push("inter-UAV ≥ 0.2");
    }
    if obs < OBSTACLE_RADIUS {
        out.push("obstacle ≥ 0.4");
    }
    if !reached {
        out.push("arrival");
    }
    out
}

fn sensitivity(t: &SummaryTable) -> Verdict {
    let (planners, scenarios, reached, outcome) = (t.strs("planner"), t.strs("scenario"), t.strs("reached"), t.strs("outcome"));
    let col = |c: &str| t.f64s(c);
    let (sep, obs, tm, tx, tf) = (
        col("min_inter_uav_distance"),
        col("min_obstacle_distance"),
        col("tracking_error_mean_m"),
        col("tracking_error_max_m"),
        col("t_final_s"),
    );
    let variant = |k: usize| scenarios[k].strip_prefix("flight_3uav_").unwrap_or("nominal").to_string();
    let mut table = String::from(
        "| variant | planner | reached | outcome | t_final (s) | min inter-UAV (ξ_pr 0.2) | min obstacle (radius 0.4) | tracking error mean / max (mm) | guarantees broken |\n|---|---|---|---|---|---|---|---|---|\n",
    );
    for k in 0..t.height() {
        let b = broken(reached[k] == "true", sep[k], obs[k]);
        table += &format!(
            "| {} | {} | {} | {} | {} | {} | {} | {:.2} / {:.2} | {} |\n",
            variant(k),
            planners[k],
            reached[k],
            outcome[k],
            fmt_num(tf[k]),
            fmt_num(sep[k]),
            fmt_num(obs[k]),
            tm[k] * 1e3,
            tx[k] * 1e3,
            if b.is_empty() { "none".to_string() } else { b.join(", ") }
        );
    }
    let mut claims = Vec::new();
    let nominal = |p: &str| (0..t.height()).find(|&k| planners[k] == p && scenarios[k] == NOMINAL);
    for k in 0..t.height() {
        if scenarios[k] == NOMINAL {
            continue;
        }
        let Some(n) = nominal(&planners[k]) else { continue };
        let before = broken(reached[n] == "true", sep[n], obs[n]);
        let after = broken(reached[k] == "true", sep[k], obs[k]);
        let new: Vec<&str> = after.iter().filter(|g| !before.contains(g)).copied().collect();
        let kept: Vec<&str> = before.iter().filter(|g| !after.contains(g)).copied().collect();
        let mut text = format!(
            "{} on {}: tracking error {:.2} → {:.2} mm mean, {:.2} → {:.2} mm max; min inter-UAV {} → {}, min obstacle {} → {}; ",
            planners[k],
            variant(k),
            tm[n] * 1e3,
            tm[k] * 1e3,
            tx[n] * 1e3,
            tx[k] * 1e3,
            fmt_num(sep[n]),
            fmt_num(sep[k]),
            fmt_num(obs[n]),
            fmt_num(obs[k])
        );
        text += &match (new.is_empty(), kept.is_empty()) {
            (true, true) => "breaks no guarantee the nominal flight keeps.".to_string(),
            (false, _) => format!("breaks {}.", new.join(", ")),
            (true, false) => format!("keeps {} that the nominal flight breaks.", kept.join(", ")),
        };
        claims.push(note(text));
    }
    let all_arrive = reached.iter().all(|r| r == "true");
    claims.push(holds(all_arrive, |y| format!("Every variant arrives within the time cap: {y}.")));
    let min_sep = sep.iter().copied().fold(f64::INFINITY, f64::min);
    claims.push(holds(min_sep >= XI_PR, |y| format!("Inter-UAV distance ≥ 0.2 on every variant: {y} (min {}).", fmt_num(min_sep))));
    let min_obs = obs.iter().copied().fold(f64::INFINITY, f64::min);
    claims
        .push(holds(min_obs >= OBSTACLE_RADIUS, |y| format!("Obstacle distance ≥ 0.4 on every variant: {y} (min {}).", fmt_num(min_obs))));
    Verdict {
        paper: "(beyond the paper: Section 4.2 reports one flight and no error budget. Each row changes one effect of flight_3uav's \
                Crazyflie plant: thrust map scale, battery sag without the firmware's compensation, downwash off, motion-capture noise × 5.)"
            .into(),
        comparison: table,
        claims,
    }
}
