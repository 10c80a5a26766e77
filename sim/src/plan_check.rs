//! Every plan, from a built-in or an external planner, checked against what the harness knows:
//! its prediction starts at the state the planner observed, and its positions, velocities and
//! inputs obey the double integrator on the stage grid (h = T/N). A prediction that breaks
//! either is not a plan of this UAV — it would be broadcast to the neighbours and scored as if
//! flown — so the run stops with a planner error naming the planner, step, UAV and node.
//!
//! The model admits both discretizations the planners use: velocity v[q+1] = v[q] + h·a[q]
//! exactly, position p[q+1] = p[q] + h·v[q] + c·h²·a[q] with c anywhere in [0, ½] (forward
//! Euler: c = 0; exact integration of the held input: c = ½). Tolerances are relative to the
//! numbers' size (rounding of the planners' own arithmetic), far below any fake.

use planners::planner::UavState;
use planners::trajectory::Trajectory;
use planners::Vec3;

/// Relative tolerance of every comparison (|x| ≥ 1 scales it, below it is absolute).
pub const RELATIVE_TOLERANCE: f64 = 1e-6;

fn tol(scale: f64) -> f64 {
    RELATIVE_TOLERANCE * (1.0 + scale)
}

/// `name` is only formatted on a failure: the check runs for every node of every plan, and
/// naming each node up front was 1.4 % of a 10,000-UAV run's instructions.
fn within(name: impl FnOnce() -> String, got: &Vec3, want: &Vec3, slack: &Vec3, scale: f64) -> Result<(), String> {
    for k in 0..3 {
        let d = (got[k] - want[k]).abs();
        if d.is_nan() || d > slack[k] + tol(scale) {
            return Err(format!("{}[{k}] is {:e}, expected {:e} (off by {d:e})", name(), got[k], want[k]));
        }
    }
    Ok(())
}

/// Checks UAV `uav`'s `prediction` against the observed `start` on stage step `h`.
pub fn check_prediction(prediction: &Trajectory, start: &UavState, h: f64) -> Result<(), String> {
    let (p, v, a) = (&prediction.p, &prediction.v, &prediction.a);
    let zero = Vec3::zeros();
    within(|| "prediction.p[0]".into(), &p[0], &start.p, &zero, start.p.norm())
        .map_err(|e| format!("{e}: the prediction must start at the observed position"))?;
    within(|| "prediction.v[0]".into(), &v[0], &start.v, &zero, start.v.norm())
        .map_err(|e| format!("{e}: the prediction must start at the observed velocity"))?;
    for q in 0..a.len() {
        let dv = a[q] * h;
        let scale_v = v[q].norm() + dv.norm();
        within(|| format!("prediction.v[{}]", q + 1), &v[q + 1], &(v[q] + dv), &zero, scale_v)
            .map_err(|e| format!("{e}: v[q+1] = v[q] + h·a[q] with h = {h} s"))?;
        let half = a[q] * (0.25 * h * h);
        let band = half.map(f64::abs);
        let scale_p = p[q].norm() + (v[q] * h).norm();
        within(|| format!("prediction.p[{}]", q + 1), &p[q + 1], &(p[q] + v[q] * h + half), &band, scale_p)
            .map_err(|e| format!("{e}: p[q+1] = p[q] + h·v[q] + c·h²·a[q], 0 ≤ c ≤ ½, with h = {h} s"))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rollouts_pass_and_fakes_fail() {
        let s = UavState { p: Vec3::new(1.0, -2.0, 3.0), v: Vec3::new(0.5, 0.0, -0.1) };
        let a: Vec<Vec3> = (0..10).map(|q| Vec3::new(0.1 * q as f64, -0.3, 0.2)).collect();
        let h = 0.2;
        let euler = Trajectory::rollout(s.p, s.v, a.clone(), h);
        check_prediction(&euler, &s, h).unwrap();
        let mut exact = euler.clone();
        for q in 0..a.len() {
            let (pn, vn) = planners::dynamics::exact_step(&exact.p[q], &exact.v[q], &a[q], h);
            exact.p[q + 1] = pn;
            exact.v[q + 1] = vn;
        }
        check_prediction(&exact, &s, h).unwrap();
        // Starting elsewhere.
        let away = Trajectory::rollout(s.p + Vec3::new(0.0, 0.01, 0.0), s.v, a.clone(), h);
        assert!(check_prediction(&away, &s, h).unwrap_err().contains("observed position"));
        // Positions that do not follow the velocities (a prediction sitting on the target).
        let mut fake = euler.clone();
        for x in fake.p.iter_mut().skip(1) {
            *x = Vec3::new(5.0, 5.0, 5.0);
        }
        assert!(check_prediction(&fake, &s, h).unwrap_err().contains("prediction.p[1]"));
        // Inputs that do not match the velocities.
        let mut fake = euler.clone();
        fake.a[3] = Vec3::zeros();
        assert!(check_prediction(&fake, &s, h).unwrap_err().contains("prediction.v[4]"));
    }
}
