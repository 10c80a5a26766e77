//! Test support shared by the registry-wide tests.

// Each test binary that includes this module uses a part of it.
#![allow(dead_code)]

use std::path::Path;

/// The smallest parameter table each registered planner builds with: empty (all defaults),
/// except `external`, which needs a program (the repository's Python APF example).
pub fn minimal_params(kind: &str) -> toml::Table {
    match kind {
        "external" => {
            let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/external/apf_planner.py");
            let command = toml::Value::Array(vec!["python3".into(), script.display().to_string().into()]);
            toml::Table::from_iter([("command".to_string(), command)])
        }
        _ => toml::Table::new(),
    }
}

/// A build context that allows external planners, rooted at this crate's folder.
pub fn context() -> planners::BuildContext {
    planners::BuildContext { base_dir: Path::new(env!("CARGO_MANIFEST_DIR")).to_path_buf(), run_dir: None, allow_external: true }
}

/// `n` UAVs evenly on a horizontal circle of `radius` m about (0, 0, 1), each flying to the
/// antipodal point; the paper scenario's horizon, bounds and ξ_pr, no obstacles, no formation.
/// A small rotation of the circle keeps the swap off the axes.
pub fn circle_swap(n: usize, radius: f64, time_cap_s: f64) -> planners::Scenario {
    let mut s = sim::scenarios::load("paper_3uav.toml");
    s.name = format!("circle_swap_{n}");
    s.obstacles.clear();
    s.formation = Default::default();
    s.termination.time_cap_s = time_cap_s;
    let u0 = s.uavs[0].clone();
    s.uavs = (0..n)
        .map(|k| {
            let a = 0.1 + 2.0 * std::f64::consts::PI * k as f64 / n as f64;
            let p = planners::Vec3::new(radius * a.cos(), radius * a.sin(), 1.0);
            let mut u = u0.clone();
            u.position = p;
            u.velocity = planners::Vec3::zeros();
            u.target_position = planners::Vec3::new(-p.x, -p.y, 1.0);
            u.target_velocity = planners::Vec3::zeros();
            u
        })
        .collect();
    s
}
