//! The quadrotor plant in the closed loop: DNMPC flown on the Crazyflie model through the same
//! runner as every benchmark run.

use planners::scenario::plant::QuadrotorConfig;
use planners::scenario::PlantSpec;
use planners::Scenario;
use sim::metrics::{summarize, Summary};
use sim::records::RunRecord;
use sim::runner::{run, Quiet, RunOptions};
use sim::scenarios;

fn fly(s: &Scenario) -> RunRecord {
    let mut p = sim::registry::planner("dnmpc", s, &toml::Table::new()).unwrap();
    run(s, p.as_mut(), "dnmpc", &RunOptions::default(), &mut Quiet).unwrap()
}

fn with_plant(mut s: Scenario, plant: PlantSpec) -> Scenario {
    s.plant = plant;
    s
}

/// An explicit `[plant] kind = "double_integrator"` is today's plant, bit for bit.
#[test]
fn explicit_double_integrator_is_bit_identical_to_no_plant_section() {
    let path = scenarios::path("paper_3uav.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let mut a = Scenario::from_toml_str(&path, &text).unwrap();
    let mut b = Scenario::from_toml_str(&path, &format!("{text}\n[plant]\nkind = \"double_integrator\"\n")).unwrap();
    a.termination.time_cap_s = 4.0;
    b.termination.time_cap_s = 4.0;
    let (ra, rb) = (fly(&a), fly(&b));
    assert_eq!(ra.records.len(), rb.records.len());
    for (x, y) in ra.records.iter().zip(&rb.records) {
        assert_eq!((x.state, x.input), (y.state, y.input));
    }
}

/// With noise and delays off and a very fast inner loop, DNMPC on the quadrotor flies the
/// double-integrator flight: every position within 1 cm at every step of the whole 22.5 s
/// paper flight (measured: 6.0 mm), the same arrival step, and the one-step tracking error is
/// zero on the double integrator and below 1 mm on the ideal quadrotor (measured: 0.30 mm).
#[test]
fn ideal_quadrotor_reproduces_the_double_integrator_flight() {
    let s = scenarios::load("paper_3uav.toml");
    let di = fly(&s);
    let quad = fly(&with_plant(s.clone(), PlantSpec::Quadrotor(Box::new(QuadrotorConfig::ideal()))));
    let worst = di.records.iter().zip(&quad.records).map(|(a, b)| (a.state.p - b.state.p).norm()).fold(0.0, f64::max);
    assert!(di.reached && quad.reached);
    assert_eq!(di.steps, quad.steps);
    assert!(worst < 0.01, "worst position difference {worst} m");
    let (di_mean, di_max) = sim::tracking::summary(&di);
    let (q_mean, q_max) = sim::tracking::summary(&quad);
    assert!(di_max < 1e-12, "{di_mean} {di_max}");
    assert!(q_max < 1e-3, "{q_mean} {q_max}");
}

/// The Section 4.2 set-up on the firmware-faithful plant: DNMPC still reaches every target
/// and keeps the flight's radii (obstacle 0.4, inter-UAV 0.2) up to the soft penalty's grazing;
/// the mismatch shows in the tracking error (millimetres, not zero). Measured: reached at
/// 21.44 s, obstacle 0.383, inter-UAV 0.587, tracking error mean 1.6 mm, max 3.7 mm.
#[test]
fn dnmpc_flies_the_flight_scenario_on_the_crazyflie_model() {
    let s = scenarios::load("flight_3uav.toml");
    assert!(matches!(s.plant, PlantSpec::Quadrotor(_)));
    let r = fly(&s);
    let f: Summary = summarize(&r, &s);
    let (mean, max) = sim::tracking::summary(&r);
    assert!(f.reached, "{f:?}");
    assert!(f.min_obstacle_distance > 0.37, "{f:?}");
    assert!(f.min_inter_uav_distance > 0.18, "{f:?}");
    assert!(mean > 1e-4 && max < 0.05, "{mean} {max}");
}
