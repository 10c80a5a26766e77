//! Finite but meaningless magnitudes are rejected with the field and the documented range
//! (`planners::scenario::validate::limits`). Each case here was accepted before: some hung in
//! the spatial grid (x = 1e120, a Gaussian variance of 1e300), some ran to exit 0 with an
//! infinite cost (1e308 in `horizon_s` or a position), δ = 1e300 reported "converged".

use planners::Scenario;
use std::path::Path;

const PAPER: &str = include_str!("../../../experiments/scenarios/paper_3uav.toml");

fn rejects(from: &str, to: &str, field: &str, range: &str) {
    assert!(PAPER.contains(from), "test bug: `{from}` not in the scenario");
    let text = PAPER.replacen(from, to, 1);
    let err = Scenario::from_toml_str(Path::new("s.toml"), &text).expect_err(to).to_string();
    assert!(err.contains(field), "error does not name `{field}`: {err}");
    assert!(err.contains(range), "error does not give the range `{range}`: {err}");
}

#[test]
fn huge_positions_and_speeds() {
    rejects("position = [0.04, -3.02, 1.0]", "position = [1e120, -3.02, 1.0]", "uav[0].position[0]", "1e5");
    rejects("position = [0.04, -3.02, 1.0]", "position = [0.04, -3.02, 1e308]", "uav[0].position[2]", "1e5");
    rejects("target_position = [0.84, 2.0, 1.0]", "target_position = [0.84, 2e6, 1.0]", "uav[1].target_position[1]", "1e5");
    rejects("velocity = [0.0, 0.0, 0.0]", "velocity = [0.0, 5e3, 0.0]", "uav[0].velocity[1]", "1e3");
    rejects("v_max = [0.4, 0.4, 0.4]", "v_max = [0.4, 1e9, 0.4]", "bounds.v_max[1]", "1e3");
    rejects("a_max = [0.5, 0.5, 0.1]", "a_max = [0.5, 0.5, 1e300]", "bounds.a_max[2]", "1e3");
    rejects("center = [1.0, 0.34]", "center = [1e200, 0.34]", "obstacle[2].center[0]", "1e5");
    rejects("theta = [1.6, 0.0, 0.0]", "theta = [1.6, 1e10, 0.0]", "formation.offset[3].theta[1]", "2e5");
}

#[test]
fn huge_horizons_weights_and_penalties() {
    rejects("horizon_s = 0.8", "horizon_s = 1e308", "horizon.horizon_s", "1e3");
    rejects("time_cap_s = 60.0", "time_cap_s = 1e300", "termination.time_cap_s", "");
    rejects("beta2 = 0.7", "beta2 = 1e300", "weights.beta2", "1e6");
    rejects("delta = 1e8", "delta = 1e300", "penalty.delta", "1e12");
    rejects("alpha = 1.5", "alpha = 400.0", "penalty.alpha", "2e1");
    rejects("omega_min = 1e-6", "omega_min = 1e-300", "penalty.omega_min", "1e-12");
    rejects("D = 100.0", "D = 1e100", "obstacle_penalty.D", "1e9");
    rejects("xi_pr = 0.35", "xi_pr = 1e200", "safety.xi_pr", "1e5");
    rejects("gravity_m_s2 = 9.81", "gravity_m_s2 = 1e10", "vehicle.gravity_m_s2", "1e3");
}

#[test]
fn huge_disturbances_and_radii() {
    let gauss = format!("{PAPER}\n[disturbance]\nkind = \"gaussian\"\nvariance = 1e300\nclip = 1e300\naxes = [0]\n");
    let err = Scenario::from_toml_str(Path::new("s.toml"), &gauss).unwrap_err().to_string();
    assert!(err.contains("disturbance.variance") && err.contains("1e6"), "{err}");
    let comm = format!("{PAPER}\n[communication]\nradius_m = 1e300\n");
    let err = Scenario::from_toml_str(Path::new("s.toml"), &comm).unwrap_err().to_string();
    assert!(err.contains("communication.radius_m") && err.contains("1e5"), "{err}");
}

#[test]
fn the_range_edges_are_accepted() {
    for (from, to) in
        [("position = [0.04, -3.02, 1.0]", "position = [1e5, -3.02, 1.0]"), ("delta = 1e8", "delta = 1e12"), ("beta2 = 0.7", "beta2 = 1e6")]
    {
        let text = PAPER.replacen(from, to, 1);
        Scenario::from_toml_str(Path::new("s.toml"), &text).unwrap_or_else(|e| panic!("{to}: {e}"));
    }
}
