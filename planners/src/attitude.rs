//! Reference attitude commands from a commanded acceleration, eq. (2)–(3).
//!
//! With thrust along body z and yaw ψ fixed, the roll and pitch references that realise the
//! acceleration a are
//!   φ_c = arcsin( m(a_x sinψ − a_y cosψ) / ‖m(a + g e_z)‖ ),
//!   θ_c = arctan( (m a_x cosψ + m a_y sinψ) / (m a_z + m g) ).
//! The mass cancels; it is kept so the formulas read as in the paper.

use crate::geometry::Vec3;

/// (φ_c, θ_c) in radians for acceleration `a`, mass `m`, yaw `psi` and gravity `g`.
pub fn reference_attitude(a: &Vec3, m: f64, psi: f64, g: f64) -> (f64, f64) {
    let (s, c) = psi.sin_cos();
    let thrust = ((m * a.x).powi(2) + (m * a.y).powi(2) + (m * (a.z + g)).powi(2)).sqrt();
    let phi = (m * (a.x * s - a.y * c) / thrust).clamp(-1.0, 1.0).asin();
    let theta = ((m * a.x * c + m * a.y * s) / (m * a.z + m * g)).atan();
    (phi, theta)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hover_is_level_and_forward_acceleration_pitches_forward() {
        let (phi, theta) = reference_attitude(&Vec3::zeros(), 0.03, 0.0, 9.81);
        assert_eq!((phi, theta), (0.0, 0.0));
        let (phi, theta) = reference_attitude(&Vec3::new(1.0, 0.0, 0.0), 0.03, 0.0, 9.81);
        assert!(phi.abs() < 1e-15);
        assert!((theta - (1.0f64 / 9.81).atan()).abs() < 1e-12);
        // +y acceleration at zero yaw needs a negative roll (right-handed, z up).
        let (phi, _) = reference_attitude(&Vec3::new(0.0, 1.0, 0.0), 0.03, 0.0, 9.81);
        assert!((phi + (1.0 / (1.0f64 + 9.81 * 9.81).sqrt()).asin()).abs() < 1e-12);
    }
}
