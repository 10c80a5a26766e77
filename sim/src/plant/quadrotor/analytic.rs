//! The cascade's closed loop derived from the firmware gains alone, for the tests: the
//! linearised single-axis transfer function of angle PID → rate PID → motor lag → inertia,
//! with the firmware's sensing (gyro Butterworth, estimator hold) and the discrete loops'
//! delays, and its step response by numerical inverse Laplace transform (fixed Talbot,
//! J. Abate & P. Valkó, *Multi-precision Laplace transform inversion*, IJNME 60, 2004).
//! Nothing here runs the simulator's code: the tests compare its step responses against this.

use nalgebra::Complex;

type C = Complex<f64>;

const DEG: f64 = 180.0 / std::f64::consts::PI;

/// One axis of the cascade in the firmware's units and the vehicle's SI constants.
#[derive(Debug, Clone, Copy)]
pub struct Axis {
    /// Angle PID (deg → deg/s); kd acts on the measured angle.
    pub angle: (f64, f64, f64),
    /// Rate PID (deg/s → control units); kd acts on the measured rate.
    pub rate: (f64, f64, f64),
    /// Torque per control unit, N·m.
    pub torque_per_unit: f64,
    /// The axis's entry of the inverse inertia tensor, 1/(kg·m²).
    pub inv_inertia: f64,
    /// Motor time constant, s.
    pub motor_tau_s: f64,
    /// Control-loop period (both PIDs), s.
    pub loop_period_s: f64,
    /// Gyro low-pass cutoff, Hz (0: none).
    pub gyro_lpf_hz: f64,
    /// Estimator attitude period, s (0: continuous).
    pub estimator_period_s: f64,
}

impl Axis {
    /// θ(s)/θ_sp(s).
    pub fn closed_loop(&self, s: C) -> C {
        let t = self.loop_period_s;
        let one = C::new(1.0, 0.0);
        let delay = |d: f64| (-s * d).exp();
        // a PID sampled at period t: the integral includes the current sample (advance t/2),
        // the backward difference lags by t/2
        let integ = |ki: f64| delay(-t / 2.0) * ki / s;
        let deriv = |kd: f64| delay(t / 2.0) * kd * s;
        let (akp, aki, akd) = self.angle;
        let (rkp, rki, rkd) = self.rate;
        let lpf = if self.gyro_lpf_hz > 0.0 {
            let wc = 2.0 * std::f64::consts::PI * self.gyro_lpf_hz;
            one / (s * s / (wc * wc) + s * std::f64::consts::SQRT_2 / wc + one)
        } else {
            one
        };
        // torque → rate: the zero-order hold of the loop output (t/2), motors, inertia
        let plant = delay(t / 2.0) * self.torque_per_unit * self.inv_inertia / ((s * self.motor_tau_s + one) * s);
        // rate loop (rad/s in, rad/s out; the firmware's deg/s units cancel in DEG)
        let c_rate = (integ(rki) + rkp) * DEG;
        let d_rate = deriv(rkd) * DEG;
        let rate_cl = plant * c_rate / (one + plant * (c_rate + d_rate) * lpf);
        // the estimator's hold, as the controller samples it: mean age (T_est − t)/2
        let est = if self.estimator_period_s > 0.0 { delay((self.estimator_period_s - t) / 2.0) } else { one };
        let c_angle = integ(aki) + akp;
        let d_angle = deriv(akd);
        let open = rate_cl / s;
        open * c_angle / (one + open * (c_angle + d_angle) * est)
    }
}

/// f(t) from its Laplace transform `f` by the fixed Talbot method with `m` nodes.
pub fn inverse_laplace(f: impl Fn(C) -> C, t: f64, m: usize) -> f64 {
    let r = 2.0 * m as f64 / (5.0 * t);
    let mut sum = 0.5 * (f(C::new(r, 0.0)) * (r * t).exp()).re;
    for k in 1..m {
        let th = k as f64 * std::f64::consts::PI / m as f64;
        let cot = th.cos() / th.sin();
        let s = C::new(r * th * cot, r * th);
        let sigma = th + (th * cot - 1.0) * cot;
        sum += ((s * t).exp() * f(s) * C::new(1.0, sigma)).re;
    }
    r / m as f64 * sum
}

/// The unit-step response of `h` at `t`.
pub fn step(h: impl Fn(C) -> C, t: f64) -> f64 {
    inverse_laplace(|s| h(s) / s, t, 32)
}

/// The first time the unit-step response of `h` reaches `level`, to 1e-6 s (scanning at
/// 1 ms, then bisecting).
pub fn first_crossing(h: impl Fn(C) -> C + Copy, level: f64, t_max: f64) -> Option<f64> {
    let mut prev = 1e-3;
    let mut t = 2e-3;
    while t <= t_max {
        if step(h, t) >= level {
            let (mut lo, mut hi) = (prev, t);
            while hi - lo > 1e-6 {
                let mid = 0.5 * (lo + hi);
                if step(h, mid) >= level {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            return Some(hi);
        }
        prev = t;
        t += 1e-3;
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn talbot_inverts_known_transforms() {
        // 1/(s+1) → e^{-t}; 1/(s² + 1) → sin t; e^{-0.1 s}/(s(s+2)) → (1 − e^{-2(t−0.1)})/2
        for t in [0.05, 0.3, 1.0, 4.0] {
            assert!((inverse_laplace(|s| 1.0 / (s + 1.0), t, 32) - (-t).exp()).abs() < 1e-9);
            assert!((inverse_laplace(|s| 1.0 / (s * s + 1.0), t, 32) - t.sin()).abs() < 1e-8);
        }
        let d = |s: C| (-s * 0.1).exp() / (s + 2.0);
        assert!((step(d, 0.5) - 0.5 * (1.0 - (-0.8f64).exp())).abs() < 1e-6);
    }

    #[test]
    fn the_outer_pi_loop_alone_reaches_63_percent_at_0157_s() {
        // an ideal inner loop: θ/θ_sp = (6s + 3)/(s² + 6s + 3)
        let h = |s: C| (s * 6.0 + 3.0) / (s * s + s * 6.0 + 3.0);
        let t63 = first_crossing(h, 1.0 - (-1.0f64).exp(), 1.0).unwrap();
        assert!((t63 - 0.157).abs() < 1e-3, "{t63}");
    }
}
