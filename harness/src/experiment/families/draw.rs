//! The rules every family instance keeps, and the re-draw loop that enforces them: a draw
//! that breaks one is thrown away and counted, never repaired (repairing would bias the
//! distribution towards the rule's boundary).

use planners::geometry::horizontal_distance;
use planners::neighbours::min_pair_distance;
use planners::{FieldError, Scenario, Vec3};

/// Draws tried per instance before a family gives up (the parameters then leave almost no
/// valid scenario, and the error says so).
pub const MAX_DRAWS: usize = 100_000;

/// Why `s` is not a valid family member, or `None`: two safety circles overlap, a start or a
/// target lies inside a safety circle, two UAVs are closer than ξ_pr at the start or at the
/// targets, or the scenario fails validation.
pub fn problems(s: &Scenario) -> Option<String> {
    for (a, o) in s.obstacles.iter().enumerate() {
        for (b, p) in s.obstacles.iter().enumerate().skip(a + 1) {
            let d = (o.center[0] - p.center[0]).hypot(o.center[1] - p.center[1]);
            if d < o.radius + p.radius {
                return Some(format!("the safety circles of obstacle[{a}] and obstacle[{b}] overlap ({d:.3} m apart)"));
            }
        }
    }
    for (i, u) in s.uavs.iter().enumerate() {
        for (l, o) in s.obstacles.iter().enumerate() {
            for (what, p) in [("start", &u.position), ("target", &u.target_position)] {
                if horizontal_distance(p, &o.center) < o.radius {
                    return Some(format!("uav[{i}]'s {what} is inside the safety circle of obstacle[{l}]"));
                }
            }
        }
    }
    for (what, pts) in [
        ("starts", s.uavs.iter().map(|u| u.position).collect::<Vec<Vec3>>()),
        ("targets", s.uavs.iter().map(|u| u.target_position).collect()),
    ] {
        let d = min_pair_distance(&pts);
        if d < s.safety.xi_pr {
            return Some(format!("two UAVs' {what} are {d:.3} m apart, closer than xi_pr = {}", s.safety.xi_pr));
        }
    }
    planners::scenario::validate::scenario(s).err().map(|e| format!("{}: {}", e.field, e.reason))
}

/// Draws with `draw` until a draw has no [`problems`]; returns it and the number of draws
/// thrown away. `field` names the parameter to blame when [`MAX_DRAWS`] draws all fail.
pub fn redraw(field: &str, mut draw: impl FnMut() -> Result<Scenario, FieldError>) -> Result<(Scenario, usize), FieldError> {
    let mut last = String::new();
    for rejected in 0..MAX_DRAWS {
        let s = draw()?;
        match problems(&s) {
            None => return Ok((s, rejected)),
            Some(p) => last = p,
        }
    }
    Err(FieldError::new(
        field,
        format!("{MAX_DRAWS} draws in a row broke a family rule (last: {last}); expected parameters that leave room for valid scenarios"),
    ))
}

/// A time cap that lets the slowest UAV fly its straight line at the smallest speed bound
/// twice over, plus 20 s (`gen`'s rule), rounded up to whole seconds.
pub fn time_cap_s(s: &Scenario) -> f64 {
    let v = s.bounds.v_max.iter().chain(s.bounds.v_min.iter()).map(|x| x.abs()).fold(f64::INFINITY, f64::min).max(1e-3);
    let longest = s.uavs.iter().map(|u| (u.target_position - u.position).norm()).fold(0.0, f64::max);
    (2.0 * longest / v + 20.0).ceil()
}
