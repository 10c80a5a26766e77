//! The second-order Butterworth low-pass the firmware filters its gyro with (`lpf2p`,
//! `src/utils/src/filter.c` of crazyflie-firmware 2025.02; cutoff `GYRO_LPF_CUTOFF_FREQ` at
//! the 1 kHz sensor rate): the bilinear transform of 1/(s²/ω_c² + √2 s/ω_c + 1) with the
//! cutoff pre-warped, run as a direct-form-II biquad and started at rest on its first input.

#[derive(Debug, Clone)]
pub struct Lpf2 {
    b0: f64,
    a1: f64,
    a2: f64,
    /// The two delay elements; `None` before the first sample.
    d: Option<(f64, f64)>,
}

impl Lpf2 {
    pub fn new(sample_hz: f64, cutoff_hz: f64) -> Self {
        let ohm = (std::f64::consts::PI * cutoff_hz / sample_hz).tan();
        let c = 1.0 + std::f64::consts::SQRT_2 * ohm + ohm * ohm;
        Self { b0: ohm * ohm / c, a1: 2.0 * (ohm * ohm - 1.0) / c, a2: (1.0 - std::f64::consts::SQRT_2 * ohm + ohm * ohm) / c, d: None }
    }

    pub fn apply(&mut self, x: f64) -> f64 {
        // at rest on x: both delay elements at x / (1 + a1 + a2)
        let (d1, d2) = self.d.unwrap_or_else(|| {
            let r = x / (1.0 + self.a1 + self.a2);
            (r, r)
        });
        let d0 = x - d1 * self.a1 - d2 * self.a2;
        self.d = Some((d0, d1));
        self.b0 * (d0 + 2.0 * d1 + d2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_dc_gain_and_minus_3_db_at_the_cutoff() {
        let mut f = Lpf2::new(1000.0, 80.0);
        assert!((f.apply(2.0) - 2.0).abs() < 1e-12);
        // a sine at the cutoff: amplitude 1/√2 once settled
        let mut f = Lpf2::new(1000.0, 80.0);
        let w = 2.0 * std::f64::consts::PI * 80.0;
        f.apply(0.0);
        let mut peak: f64 = 0.0;
        for k in 1..4000 {
            let y = f.apply((w * k as f64 / 1000.0).sin());
            if k > 2000 {
                peak = peak.max(y.abs());
            }
        }
        assert!((peak - std::f64::consts::FRAC_1_SQRT_2).abs() < 0.01, "{peak}");
    }
}
