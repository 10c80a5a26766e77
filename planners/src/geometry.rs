//! Small geometric helpers shared by the model, the cost terms and the metrics.

/// A 3-D vector (position, velocity or acceleration) in the Earth-fixed frame, z up.
pub type Vec3 = nalgebra::Vector3<f64>;

/// The horizontal (x-y) part of `v`, as a 3-D vector with z = 0.
///
/// Obstacles are vertical cylinders (ERRATA, formula 5): distances to them and their
/// normals live in the horizontal plane.
#[inline]
pub fn horizontal(v: &Vec3) -> Vec3 {
    Vec3::new(v.x, v.y, 0.0)
}

/// Horizontal distance between `p` and a vertical axis through `axis` (x, y).
#[inline]
pub fn horizontal_distance(p: &Vec3, axis: &[f64; 2]) -> f64 {
    (p.x - axis[0]).hypot(p.y - axis[1])
}
