//! Every planner flown through the one closed loop the benchmark uses (`sim::runner::run`):
//! the exact double-integrator plant, the ideal communication model, the harness's metrics.
//! These were the planners' own flight tests before the loop had one home.

use planners::Scenario;
use sim::metrics::{summarize, Summary};
use sim::runner::{run, Quiet, RunOptions};
use sim::scenarios;

fn flight(kind: &str, s: &Scenario, params: toml::Table) -> Summary {
    let mut p = sim::registry::planner(kind, s, &params).unwrap_or_else(|e| panic!("{kind}: {e}"));
    let rec = run(s, p.as_mut(), kind, &RunOptions::default(), &mut Quiet).unwrap();
    summarize(&rec, s)
}

#[test]
fn cnmpc_reaches_the_paper_targets_keeping_separation() {
    let s = scenarios::load("paper_3uav.toml");
    let f = flight("cnmpc", &s, toml::Table::new());
    assert!(f.reached, "{f:?}");
    assert!(f.min_inter_uav_distance >= s.safety.xi_pr - 1e-3, "{f:?}");
    assert!(f.min_obstacle_distance >= 0.46, "{f:?}");
    assert_eq!(f.solver_failures, 0, "{f:?}");
}

#[test]
fn luis_qp_reaches_the_targets_without_obstacles() {
    let mut s = scenarios::load("paper_3uav.toml");
    s.obstacles.clear();
    let f = flight("luis_qp", &s, toml::Table::new());
    assert!(f.reached, "{f:?}");
    assert!(f.min_inter_uav_distance >= s.safety.xi_pr - 0.05, "{f:?}");
    assert_eq!(f.decision_vars, 45, "{f:?}");
    // 6K rows per box: acceleration, workspace position, velocity (K = 15).
    assert_eq!(f.constraints, 270, "{f:?}");
}

/// The skeleton a newcomer copies (`planners/src/template/`) flies through the registry
/// like any planner and arrives, so the page cannot go stale.
#[test]
fn the_template_planner_reaches_the_targets_without_obstacles() {
    let mut s = scenarios::load("paper_3uav.toml");
    s.obstacles.clear();
    let f = flight("template", &s, toml::Table::new());
    assert!(f.reached, "{f:?}");
    assert_eq!(f.outcome.as_str(), "success", "{f:?}");
    assert!(f.t_final_s < s.termination.time_cap_s, "{f:?}");
    assert!(f.min_inter_uav_distance >= s.safety.xi_pr, "{f:?}");
    // A gain the law cannot fly with is an error naming the field.
    let e = sim::registry::planner("template", &s, &toml::toml! { k_p = -1.0 }).err().expect("k_p < 0 accepted");
    assert_eq!(e.field, "k_p");
}

#[test]
fn hybrid_astar_reaches_the_paper_targets_safely() {
    let s = scenarios::load("paper_3uav.toml");
    let f = flight("hybrid_astar", &s, toml::Table::new());
    assert!(f.reached, "{f:?}");
    assert!(f.t_final_s < s.termination.time_cap_s, "{f:?}");
    assert!(f.min_obstacle_distance >= 0.5, "{f:?}");
    assert!(f.min_inter_uav_distance >= s.safety.xi_pr, "{f:?}");
    assert_eq!(f.solver_failures, 0, "no `no_path` step: {f:?}");
}

/// The full luis_nlp flight (~18.5 s simulated) is the slowest test of the suite (about a
/// minute on two shared cores), kept because it is the only check that the stagewise
/// baseline reaches its targets. The Euler prediction vs the exact plant may leave the
/// separation short of ξ_pr by 1e-3.
#[cfg(feature = "ipopt")]
#[test]
fn luis_nlp_reaches_the_paper_targets_without_losing_separation() {
    let s = scenarios::load("paper_3uav.toml");
    let f = flight("luis_nlp", &s, toml::Table::new());
    assert!(f.reached, "{f:?}");
    assert!(f.min_inter_uav_distance >= s.safety.xi_pr - 1e-3, "{f:?}");
    assert_eq!(f.solver_failures, 0, "{f:?}");
}

/// Jacobi updates on 1 and on 3 threads fly bit-identical flights (each UAV's solve depends
/// only on its own agent and the broadcasts): 15 UAVs, three copies of the 5-UAV line.
#[test]
fn parallel_jacobi_flies_the_sequential_flight_bit_for_bit() {
    let mut s = scenarios::load("five_uav_line.toml");
    let base = s.uavs.clone();
    for k in 1..3 {
        s.uavs.extend(base.iter().map(|u| {
            let mut u = u.clone();
            u.position.x += 10.0 * k as f64;
            u.target_position.x += 10.0 * k as f64;
            u
        }));
    }
    s.termination.time_cap_s = 0.6;
    let fly = |threads: i64| {
        let mut p = sim::registry::planner("dnmpc", &s, &toml::toml! { threads = threads }).unwrap();
        run(&s, p.as_mut(), "dnmpc", &RunOptions::default(), &mut Quiet).unwrap()
    };
    let (seq, par) = (fly(1), fly(3));
    assert_eq!(seq.records.len(), 15 * 15);
    for (a, b) in seq.records.iter().zip(&par.records) {
        assert_eq!((a.input, &a.prediction, a.iterations, a.status), (b.input, &b.prediction, b.iterations, b.status), "step {}", a.step);
    }
    assert_eq!(seq.final_states, par.final_states);
}
