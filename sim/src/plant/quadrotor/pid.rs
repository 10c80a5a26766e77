//! One discrete PID as crazyflie-firmware 2025.02's `pidUpdate` (`src/utils/src/pid.c`)
//! computes it: e = desired − measured, output kp·e + kd·(−Δmeasured/dt) + ki·∫e dt with the
//! integral clamped to ±limit before use. The derivative acts on the measurement, so a
//! setpoint step gives no derivative kick.

use planners::scenario::plant::Pid;

#[derive(Debug, Clone, Default)]
pub struct PidState {
    integral: f64,
    prev_measured: Option<f64>,
}

impl PidState {
    /// One update towards `desired` from `measured` over `dt`; `error` is desired − measured
    /// as the caller computes it (angle wrapping), `delta` how to difference two measurements
    /// (wrapping again for yaw). The first update has no derivative (`pidReset` sets the
    /// previous measurement to the current one when a setpoint mode starts).
    pub fn update(&mut self, pid: &Pid, error: f64, measured: f64, dt: f64, delta: impl Fn(f64, f64) -> f64) -> f64 {
        let d = self.prev_measured.map_or(0.0, |p| -delta(measured, p) / dt);
        self.prev_measured = Some(measured);
        self.integral = (self.integral + error * dt).clamp(-pid.i_limit, pid.i_limit);
        pid.kp * error + pid.kd * d + pid.ki * self.integral
    }
}

/// The plain difference of two measurements.
pub fn plain(now: f64, prev: f64) -> f64 {
    now - prev
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integral_is_clamped_and_derivative_acts_on_the_measurement() {
        let pid = Pid { kp: 1.0, ki: 10.0, kd: 0.5, i_limit: 0.1 };
        let mut s = PidState::default();
        assert_eq!(s.update(&pid, 1.0, 0.0, 0.01, plain), 1.0 + 10.0 * 0.01);
        for _ in 0..100 {
            s.update(&pid, 1.0, 0.0, 0.01, plain);
        }
        assert!((s.update(&pid, 1.0, 0.0, 0.01, plain) - (1.0 + 10.0 * 0.1)).abs() < 1e-12);
        // a setpoint step (error 1 → 2, measurement unchanged): no derivative kick
        assert!((s.update(&pid, 2.0, 0.0, 0.01, plain) - (2.0 + 1.0)).abs() < 1e-12);
        // the measurement rising by 0.01 in 0.01 s: D = −kd · 1
        assert!((s.update(&pid, 1.99, 0.01, 0.01, plain) - (1.99 + 1.0 - 0.5)).abs() < 1e-12);
    }
}
