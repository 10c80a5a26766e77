//! The firmware's rate-PID units in SI. The rate PIDs output int16 control units that the
//! legacy power distribution adds to each motor's PWM (±roll/2, ±pitch/2, ±yaw); with the
//! linear map thrust = PWM/65535 · motor_max (a stated linearisation) a unit is a torque.
//! Gains, rates and their firmware sources: `planners::scenario::plant::gains`.

use planners::scenario::plant::{Gains, Pid, VehicleParams};

/// The rate PIDs' gains converted to SI: torque (N·m) per rad/s, per rad, per rad/s².
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RateGainsSi {
    pub kp: [f64; 3],
    pub ki: [f64; 3],
    pub kd: [f64; 3],
    /// Torque limit per axis, N·m.
    pub limit: [f64; 3],
}

impl RateGainsSi {
    /// Torque per firmware control unit on each axis: the legacy power distribution adds
    /// ±u/2 PWM (roll, pitch) or ±u PWM (yaw) to each of four motors; a PWM count is
    /// motor_max/65535 N; roll/pitch act through the lever arm/√2, yaw through κ.
    pub fn torque_per_unit(v: &VehicleParams) -> [f64; 3] {
        let n_per_pwm = v.motor_max_n / 65535.0;
        let rp = 4.0 * 0.5 * n_per_pwm * v.lever_m();
        [rp, rp, 4.0 * n_per_pwm * v.torque_per_thrust_m]
    }

    pub fn new(g: &Gains, v: &VehicleParams) -> Self {
        let per_unit = Self::torque_per_unit(v);
        let deg = 180.0 / std::f64::consts::PI;
        let f = |sel: fn(&Pid) -> f64| std::array::from_fn(|i| sel(&g.rate[i]) * deg * per_unit[i]);
        Self { kp: f(|p| p.kp), ki: f(|p| p.ki), kd: f(|p| p.kd), limit: std::array::from_fn(|i| g.output_limit * per_unit[i]) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn firmware_roll_rate_gain_in_si() {
        let v = VehicleParams::default();
        let si = RateGainsSi::new(&Gains::default(), &v);
        // 250 · (180/π) · 2 · (0.1597/65535) · 0.0325 ≈ 2.27e-3 N·m per rad/s: ≈ 137/s over Ixx
        let bw = si.kp[0] / v.inertia_kg_m2[0];
        assert!((bw - 137.0).abs() < 1.0, "{bw}");
    }
}
