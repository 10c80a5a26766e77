//! The translational model: a double integrator with acceleration input.
//!
//! Two discretisations, on purpose (ERRATA formulas 8 and 10): planners *predict* with forward
//! Euler on the stage grid h = T/N (eq. 23), the closed-loop *plant* integrates exactly with the
//! input held for Δ.

use crate::geometry::Vec3;

/// One forward-Euler stage of eq. (23): η(τ_{q+1}) = η(τ_q) + h·[v, a].
#[inline]
pub fn euler_step(p: &Vec3, v: &Vec3, a: &Vec3, h: f64) -> (Vec3, Vec3) {
    (p + v * h, v + a * h)
}

/// Exact double-integrator motion over `dt` with constant acceleration `a`.
#[inline]
pub fn exact_step(p: &Vec3, v: &Vec3, a: &Vec3, dt: f64) -> (Vec3, Vec3) {
    (p + v * dt + a * (0.5 * dt * dt), v + a * dt)
}

/// The control-parameterization map of eq. (14) on the stage grid: stage q uses segment
/// k = ⌊q·M/N⌋ (0-based, ERRATA formula 8).
#[inline]
pub fn segment_of_stage(q: usize, stages: usize, segments: usize) -> usize {
    q * segments / stages
}

/// Clamps each component of `a` into the box [lo, hi].
#[inline]
pub fn clamp_box(a: &Vec3, lo: &Vec3, hi: &Vec3) -> Vec3 {
    Vec3::new(a.x.clamp(lo.x, hi.x), a.y.clamp(lo.y, hi.y), a.z.clamp(lo.z, hi.z))
}
