//! ORCA's linear programs in the plane (van den Berg et al. 2011, §5.2; RVO2's three).
//!
//! The velocity must lie in the speed disc and in every half-plane. [`solve`] adds the
//! half-planes one at a time (randomized incremental LP without the shuffle, as RVO2: the
//! order is obstacles first, then neighbours nearest first); when the current optimum violates
//! one, the new optimum lies on its line and is found by clipping that line to the disc and the
//! earlier half-planes ([`on_line`]). If the half-planes leave nothing, [`least_violation`]
//! keeps the obstacle half-planes hard and finds the velocity that minimises the largest
//! distance by which it violates a neighbour's half-plane (the paper's fallback, §5.2).

use super::lines::{det, Line, EPS, V2};

/// The objective: the point nearest a velocity, or the point farthest along a unit direction.
#[derive(Debug, Clone, Copy)]
pub enum Goal {
    Nearest(V2),
    Along(V2),
}

/// The optimum of `goal` on the line of `lines[k]` within the disc of radius `max` and the
/// half-planes `lines[..k]`, or `None` if that part of the line is empty.
fn on_line(lines: &[Line], k: usize, max: f64, goal: Goal) -> Option<V2> {
    let l = &lines[k];
    // The chord of the disc: l.point + t·l.direction for t in [lo, hi].
    let b = l.point.dot(&l.direction);
    let disc = b * b + max * max - l.point.norm_squared();
    if disc < 0.0 {
        return None;
    }
    let (mut lo, mut hi) = (-b - disc.sqrt(), -b + disc.sqrt());
    for m in &lines[..k] {
        let denom = det(&l.direction, &m.direction);
        let num = det(&m.direction, &(l.point - m.point));
        if denom.abs() <= EPS {
            // Parallel: either all of line k is admitted by m or none of it.
            if num < 0.0 {
                return None;
            }
            continue;
        }
        let t = num / denom;
        if denom >= 0.0 {
            hi = hi.min(t);
        } else {
            lo = lo.max(t);
        }
        if lo > hi {
            return None;
        }
    }
    let t = match goal {
        Goal::Along(d) => {
            if d.dot(&l.direction) > 0.0 {
                hi
            } else {
                lo
            }
        }
        Goal::Nearest(v) => l.direction.dot(&(v - l.point)).clamp(lo, hi),
    };
    Some(l.point + l.direction * t)
}

/// The optimum of `goal` in the disc of radius `max` and all `lines`, into `result`. Returns
/// `lines.len()` on success, else the index of the first half-plane that left nothing, with
/// `result` the optimum of the ones before it.
pub fn solve(lines: &[Line], max: f64, goal: Goal, result: &mut V2) -> usize {
    *result = match goal {
        Goal::Along(d) => d * max,
        Goal::Nearest(v) if v.norm_squared() > max * max => v.normalize() * max,
        Goal::Nearest(v) => v,
    };
    for k in 0..lines.len() {
        if lines[k].violation(result) > 0.0 {
            match on_line(lines, k, max, goal) {
                Some(x) => *result = x,
                None => return k,
            }
        }
    }
    lines.len()
}

/// With `lines[..hard]` kept hard and `result` feasible for them, the velocity in the disc that
/// minimises the largest violation of `lines[hard..]`, starting from line `from` (the first
/// [`solve`] could not add). Each violated line k is handled in the space of the violation:
/// the earlier soft lines become their bisectors with k, and the point farthest into k's
/// half-plane among them is the one that reduces the largest violation.
pub fn least_violation(lines: &[Line], hard: usize, from: usize, max: f64, result: &mut V2) {
    let mut worst = 0.0;
    for k in from..lines.len() {
        let lk = &lines[k];
        if lk.violation(result) <= worst {
            continue;
        }
        let mut projected: Vec<Line> = lines[..hard].to_vec();
        // An obstacle line (k < hard) is projected against the obstacle lines alone.
        for lj in lines.get(hard..k).unwrap_or(&[]) {
            let d = det(&lk.direction, &lj.direction);
            let point = if d.abs() <= EPS {
                if lk.direction.dot(&lj.direction) > 0.0 {
                    // Same direction: the nearer-in one binds everywhere k does.
                    continue;
                }
                (lk.point + lj.point) * 0.5
            } else {
                lk.point + lk.direction * (det(&lj.direction, &(lk.point - lj.point)) / d)
            };
            projected.push(Line { point, direction: (lj.direction - lk.direction).normalize() });
        }
        let keep = *result;
        let inward = V2::new(-lk.direction.y, lk.direction.x);
        if solve(&projected, max, Goal::Along(inward), result) < projected.len() {
            // Infeasible only by rounding: the current point satisfies them by construction.
            *result = keep;
        }
        worst = lk.violation(result);
    }
}
