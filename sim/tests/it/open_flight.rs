//! DNMPC with the OpEn PANOC backend (`backend = "open"`, OpEn's recommended settings) flown
//! through the benchmark's closed loop on the paper scenario, against the native backend.
//! The summaries and a per-step table are written to `$CARGO_TARGET_TMPDIR/open_flight.txt`.
//!
//! At every step of the OpEn flight, each UAV's instance (its warm start is PANOC's own
//! previous plan) is solved again by PANOC and by native from the same start, and both points
//! are scored by the one objective: PANOC ends above native by more than 1 % on ~13 % of the
//! solves, up to 3× over the stretch where UAV 3 flies into the obstacle at (−1, −1.45).
//! There PANOC's plans keep v_y just above v_max, so each next warm start has the velocity
//! penalty active (curvature ~1e7), PANOC's Lipschitz estimate L is inflated, and its exit
//! test ‖γ·FPR‖ < 1e-5 is met after 2 iterations with the obstacle's gradient unresolved
//! (`planners/tests/it/open_stall.rs` pins one such instance; `open_panoc::backend` documents it).
//!
//! Asserted: both flights reach the targets with every solve usable; native keeps the
//! obstacle radius within 0.03 m (0.477 from an axis of radius 0.5); the OpEn flight comes
//! within 0.30 of an axis (measured 0.240), and at its closest step native from the same
//! instance finds an objective at least 20 % lower. The tight rule (`open = { tolerance =
//! 1e-9, restarts = 3 }`) was flown once too: reached at 24.7 s, min obstacle distance 0.24,
//! 1196 of its 1686 solves at the 500-iteration cap (~20 ms a solve).
#![cfg(feature = "open")]

use planners::cost::Need;
use planners::nlp::objective::evaluate;
use planners::nlp::solve::{cold_start, UavNlp};
use planners::nlp::{Instance, Workspace};
use planners::open_panoc::{OpenSettings, Panoc};
use planners::solver::{Backend, Native, Settings};
use sim::metrics::{summarize, Summary};
use sim::records::RunRecord;
use sim::runner::{run, Observer, Quiet, RunOptions};
use sim::scenarios;
use std::fmt::Write;

/// Per step and UAV of the flight: (step, uav, objective at PANOC's point, at native's).
#[derive(Default)]
struct SameStart {
    rows: Vec<(usize, usize, f64, f64)>,
}

impl Observer for SameStart {
    fn planned(&mut self, step: usize, planner: &dyn planners::Planner) -> sim::Result<()> {
        for (i, v) in planner.last_instances().into_iter().enumerate() {
            let inst: Instance = serde_json::from_value(v).expect("instance JSON");
            let mut ws = Workspace::for_instance(&inst);
            let x0 = inst.warm_start.clone().unwrap_or_else(|| cold_start(&inst));
            let dim = x0.len();
            let mut f = |backend: &mut dyn Backend| {
                let mut x = x0.clone();
                backend.solve(&mut UavNlp { inst: &inst, ws: &mut ws }, &mut x);
                evaluate(&inst, &x, Need::Value, &mut ws)
            };
            let fo = f(&mut Panoc::new(dim, OpenSettings::default()));
            let fnat = f(&mut Native::new(dim, Settings::default()));
            self.rows.push((step, i, fo, fnat));
        }
        Ok(())
    }
}

fn fly(backend: &str, observer: &mut dyn Observer) -> (RunRecord, Summary) {
    let s = scenarios::load("paper_3uav.toml");
    let params: toml::Table = toml::from_str(&format!("backend = \"{backend}\"")).unwrap();
    let mut p = sim::registry::planner("dnmpc", &s, &params).unwrap();
    p.keep_instances(true);
    let rec = run(&s, p.as_mut(), "dnmpc", &RunOptions::default(), observer).unwrap();
    let f = summarize(&rec, &s);
    assert!(f.reached && f.t_final_s < s.termination.time_cap_s, "{backend}: {f:?}");
    assert_eq!(f.solver_failures, 0, "{backend}: {f:?}");
    (rec, f)
}

#[test]
fn dnmpc_with_open_panoc_reaches_the_paper_targets_but_cuts_into_an_obstacle() {
    let mut same = SameStart::default();
    let (rec, open) = fly("open", &mut same);
    let (_, native) = fly("native", &mut Quiet);

    let gap = |fo: f64, fnat: f64| (fo - fnat) / fnat.abs().max(1e-12);
    let above = same.rows.iter().filter(|r| gap(r.2, r.3) > 1e-2).count();
    let closest = rec.records.iter().min_by(|a, b| a.min_obstacle_distance.total_cmp(&b.min_obstacle_distance)).unwrap();
    let at_closest = same.rows.iter().find(|r| r.0 == closest.step && r.1 == closest.uav).unwrap();
    let mut table = String::new();
    for (step, uav, fo, fnat) in &same.rows {
        let _ = writeln!(table, "{step:5} {uav} open {fo:.6e} native {fnat:.6e} rel gap {:+.2e}", gap(*fo, *fnat));
    }
    let _ = std::fs::write(
        std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("open_flight.txt"),
        format!(
            "open flight:\n{open:#?}\nnative flight:\n{native:#?}\n\
             OpEn flight, same-start solves: {} of {} with PANOC above native by > 1e-2 relative; \
             closest approach step {} UAV {} at {:.4} m: open {:.6e}, native {:.6e}\n\n{table}",
            above,
            same.rows.len(),
            closest.step,
            closest.uav,
            closest.min_obstacle_distance,
            at_closest.2,
            at_closest.3
        ),
    );

    assert!(native.min_obstacle_distance > 0.47, "native flight: {native:?}");
    assert!(open.min_obstacle_distance < 0.30, "the OpEn flight no longer cuts in: update open_panoc's doc ({open:?})");
    assert!(at_closest.3 < 0.8 * at_closest.2, "at the closest step native {} vs open {}", at_closest.3, at_closest.2);
    assert!(above * 20 > same.rows.len(), "{above} of {} solves above native by > 1 %", same.rows.len());
}
