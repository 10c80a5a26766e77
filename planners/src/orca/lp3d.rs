//! ORCA's linear programs in 3-D velocity space (RVO2-3D's four): the velocity in the speed
//! ball and every half-space nearest the preferred one, by the incremental method of
//! [`super::lp`] one dimension up ([`solve`]: a violated half-space puts the optimum on its
//! plane, a 2-D problem on that plane; a violated plane there puts it on a line). When the
//! half-spaces leave nothing, [`least_violation`] keeps the first `hard` of them (the
//! cylinders') and minimises the largest violation of the rest.

use super::lines::EPS;
use super::planes::{Plane, V3};

/// The objective in 3-D: the point nearest a velocity, or farthest along a unit direction.
#[derive(Debug, Clone, Copy)]
pub enum Goal3 {
    Nearest(V3),
    Along(V3),
}

/// A line in space: `point` + t·`direction` (unit).
#[derive(Debug, Clone, Copy)]
struct Line3 {
    point: V3,
    direction: V3,
}

/// The optimum on `line` within the ball of radius `max` and the half-spaces `planes`.
fn on_line(planes: &[Plane], line: &Line3, max: f64, goal: Goal3) -> Option<V3> {
    let b = line.point.dot(&line.direction);
    let disc = b * b + max * max - line.point.norm_squared();
    if disc < 0.0 {
        return None;
    }
    let (mut lo, mut hi) = (-b - disc.sqrt(), -b + disc.sqrt());
    for pl in planes {
        let num = (pl.point - line.point).dot(&pl.normal);
        let denom = line.direction.dot(&pl.normal);
        if denom * denom <= EPS {
            // Parallel: the line is wholly in the half-space or wholly out of it.
            if num > 0.0 {
                return None;
            }
            continue;
        }
        let t = num / denom;
        if denom >= 0.0 {
            lo = lo.max(t);
        } else {
            hi = hi.min(t);
        }
        if lo > hi {
            return None;
        }
    }
    let t = match goal {
        Goal3::Along(d) => {
            if d.dot(&line.direction) > 0.0 {
                hi
            } else {
                lo
            }
        }
        Goal3::Nearest(v) => line.direction.dot(&(v - line.point)).clamp(lo, hi),
    };
    Some(line.point + line.direction * t)
}

/// The optimum on the plane of `planes[k]` within the ball and the half-spaces `planes[..k]`.
fn on_plane(planes: &[Plane], k: usize, max: f64, goal: Goal3) -> Option<V3> {
    let pk = &planes[k];
    let offset = pk.point.dot(&pk.normal);
    if offset * offset > max * max {
        return None;
    }
    // The plane cuts the ball in the disc about `centre` of radius √(max² − offset²).
    let disc_r_sq = max * max - offset * offset;
    let centre = pk.normal * offset;
    let mut result = match goal {
        Goal3::Along(d) => {
            let in_plane = d - pk.normal * d.dot(&pk.normal);
            if in_plane.norm_squared() <= EPS {
                centre
            } else {
                centre + in_plane * (disc_r_sq / in_plane.norm_squared()).sqrt()
            }
        }
        Goal3::Nearest(v) => {
            let foot = v + pk.normal * (pk.point - v).dot(&pk.normal);
            if foot.norm_squared() > max * max {
                let off = foot - centre;
                centre + off * (disc_r_sq / off.norm_squared()).sqrt()
            } else {
                foot
            }
        }
    };
    for j in 0..k {
        let pj = &planes[j];
        if pj.violation(&result) > 0.0 {
            let cross = pj.normal.cross(&pk.normal);
            if cross.norm_squared() <= EPS {
                // Parallel to plane k and excluding the current point: excludes all of it.
                return None;
            }
            let direction = cross.normalize();
            let across = direction.cross(&pk.normal);
            let point = pk.point + across * ((pj.point - pk.point).dot(&pj.normal) / across.dot(&pj.normal));
            result = on_line(&planes[..j], &Line3 { point, direction }, max, goal)?;
        }
    }
    Some(result)
}

/// The optimum of `goal` in the ball of radius `max` and all `planes`, into `result`; returns
/// `planes.len()`, or the index of the first half-space that left nothing.
pub fn solve(planes: &[Plane], max: f64, goal: Goal3, result: &mut V3) -> usize {
    *result = match goal {
        Goal3::Along(d) => d * max,
        Goal3::Nearest(v) if v.norm_squared() > max * max => v.normalize() * max,
        Goal3::Nearest(v) => v,
    };
    for k in 0..planes.len() {
        if planes[k].violation(result) > 0.0 {
            match on_plane(planes, k, max, goal) {
                Some(x) => *result = x,
                None => return k,
            }
        }
    }
    planes.len()
}

/// With `planes[..hard]` hard and `result` feasible for them, the velocity in the ball that
/// minimises the largest violation of `planes[hard..]`, from `from` on (as
/// [`super::lp::least_violation`]: earlier soft half-spaces become their bisectors with the
/// violated one, and the point farthest into it among them is taken).
pub fn least_violation(planes: &[Plane], hard: usize, from: usize, max: f64, result: &mut V3) {
    let mut worst = 0.0;
    for k in from..planes.len() {
        let pk = &planes[k];
        if pk.violation(result) <= worst {
            continue;
        }
        let mut projected: Vec<Plane> = planes[..hard].to_vec();
        for pj in planes.get(hard..k).unwrap_or(&[]) {
            let cross = pj.normal.cross(&pk.normal);
            let point = if cross.norm_squared() <= EPS {
                if pk.normal.dot(&pj.normal) > 0.0 {
                    continue;
                }
                (pk.point + pj.point) * 0.5
            } else {
                let across = cross.cross(&pk.normal);
                pk.point + across * ((pj.point - pk.point).dot(&pj.normal) / across.dot(&pj.normal))
            };
            projected.push(Plane { point, normal: (pj.normal - pk.normal).normalize() });
        }
        let keep = *result;
        if solve(&projected, max, Goal3::Along(pk.normal), result) < projected.len() {
            *result = keep;
        }
        worst = pk.violation(result);
    }
}
