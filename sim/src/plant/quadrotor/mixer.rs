//! Motor allocation of the X configuration: motor thrusts ↔ (collective thrust, body torques).
//!
//! Motors (body FLU, lever l = arm/√2): 1 front-right (l, −l), 2 back-right (−l, −l),
//! 3 back-left (−l, l), 4 front-left (l, l); spin directions give yaw torques −κf, +κf, −κf, +κf.
//!   T = Σf,  τx = Σ y_i f_i,  τy = −Σ x_i f_i,  τz = κ Σ s_i f_i.
//! The four rows are orthogonal, so the inverse is the transpose scaled row by row.

use planners::scenario::plant::VehicleParams;
use planners::Vec3;

const X: [f64; 4] = [1.0, -1.0, -1.0, 1.0];
const Y: [f64; 4] = [-1.0, -1.0, 1.0, 1.0];
const SPIN: [f64; 4] = [-1.0, 1.0, -1.0, 1.0];

#[derive(Debug, Clone)]
pub struct Mixer {
    lever: f64,
    kappa: f64,
    min: f64,
    max: f64,
}

impl Mixer {
    pub fn new(p: &VehicleParams) -> Self {
        Self { lever: p.lever_m(), kappa: p.torque_per_thrust_m, min: p.motor_min_n, max: p.motor_max_n }
    }

    /// (collective thrust, body torque) produced by motor thrusts `f`.
    pub fn wrench(&self, f: &[f64; 4]) -> (f64, Vec3) {
        let mut t = 0.0;
        let mut tau = Vec3::zeros();
        for i in 0..4 {
            t += f[i];
            tau.x += self.lever * Y[i] * f[i];
            tau.y -= self.lever * X[i] * f[i];
            tau.z += self.kappa * SPIN[i] * f[i];
        }
        (t, tau)
    }

    /// Motor thrusts that realise (thrust, torque) within the motor limits as
    /// `powerDistributionCap` of crazyflie-firmware 2025.02 does it
    /// (`src/modules/src/power_distribution_quadrotor.c`): if a motor exceeds the maximum, all
    /// four are lowered by that excess (the torque is kept, thrust gives way), then each is
    /// raised to the minimum.
    pub fn motors(&self, thrust: f64, torque: &Vec3) -> [f64; 4] {
        let f: [f64; 4] = std::array::from_fn(|i| {
            thrust / 4.0 + torque.x * Y[i] / (4.0 * self.lever) - torque.y * X[i] / (4.0 * self.lever)
                + torque.z * SPIN[i] / (4.0 * self.kappa)
        });
        let excess = (f.iter().cloned().fold(f64::MIN, f64::max) - self.max).max(0.0);
        f.map(|x| (x - excess).max(self.min))
    }

    /// Largest collective thrust.
    pub fn max_thrust(&self) -> f64 {
        4.0 * self.max
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn allocation_inverts_the_wrench_inside_the_limits() {
        let m = Mixer::new(&VehicleParams::default());
        let tau = Vec3::new(1e-4, -2e-4, 3e-5);
        let f = m.motors(0.3, &tau);
        let (t, back) = m.wrench(&f);
        assert!((t - 0.3).abs() < 1e-12 && (back - tau).norm() < 1e-15);
        // a positive roll torque (about +x, right-handed) lifts the left side (motors 3, 4 at y > 0)
        let f = m.motors(0.3, &Vec3::new(1e-4, 0.0, 0.0));
        assert!(f[3] > f[0] && f[2] > f[1]);
        // saturation lowers all four equally: the torque survives, the thrust gives way
        let max = VehicleParams::default().motor_max_n;
        let f = m.motors(10.0, &Vec3::zeros());
        assert!(f.iter().all(|&x| (x - max).abs() < 1e-15));
        let f = m.motors(4.0 * max, &tau);
        let (t, back) = m.wrench(&f);
        assert!((back - tau).norm() < 1e-15 && t < 4.0 * max && (f.iter().cloned().fold(0.0, f64::max) - max).abs() < 1e-15);
    }
}
