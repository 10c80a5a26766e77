//! The Wilson score interval for a binomial proportion (Wilson 1927; Brown, Cai & DasGupta
//! 2001 recommend it over the Wald interval, which collapses to a point at 0 or n successes —
//! the usual case here: a planner that never collides over a handful of runs).

use statrs::distribution::{ContinuousCDF, Normal};

/// The two-sided normal quantile z_{1−(1−confidence)/2} (1.959964 for 0.95).
pub fn z_two_sided(confidence: f64) -> f64 {
    Normal::standard().inverse_cdf(1.0 - (1.0 - confidence) / 2.0)
}

/// The Wilson score interval (low, high) of `successes` out of `n` at `confidence`;
/// (NaN, NaN) for n = 0.
///
///   centre = (p̂ + z²/2n) / (1 + z²/n),  half-width = z/(1 + z²/n) · √(p̂(1 − p̂)/n + z²/4n²).
pub fn wilson_interval(successes: u64, n: u64, confidence: f64) -> (f64, f64) {
    if n == 0 {
        return (f64::NAN, f64::NAN);
    }
    let z = z_two_sided(confidence);
    let (k, n) = (successes as f64, n as f64);
    let p = k / n;
    let z2 = z * z;
    let denom = 1.0 + z2 / n;
    let centre = (p + z2 / (2.0 * n)) / denom;
    let half = z / denom * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    // The bounds are exactly 0 at k = 0 and 1 at k = n (centre ∓ half leaves a rounding
    // residue there, e.g. 6.9e-18 for 0 of 36).
    let lo = if successes == 0 { 0.0 } else { (centre - half).max(0.0) };
    let hi = if successes as f64 == n { 1.0 } else { (centre + half).min(1.0) };
    (lo, hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    // Reference values from statsmodels 0.15.0 (SciPy 1.17.1, NumPy 2.4.6, Python venv in
    // /tmp/stats/venv):
    //   from statsmodels.stats.proportion import proportion_confint
    //   proportion_confint(k, n, alpha=0.05, method="wilson")
    // printed with repr(). Cross-checked against the closed form above in the same session.
    const REFERENCE: &[(u64, u64, f64, f64)] = &[
        // (k, n, low, high)
        (0, 1, 0.0, 0.7934506856227627),
        (1, 1, 0.2065493143772374, 1.0),
        (0, 5, 0.0, 0.43448246478317487),
        (3, 5, 0.2307242812760129, 0.8823792257673522),
        (5, 5, 0.5655175352168252, 1.0),
        (1, 10, 0.017876213095072924, 0.40415002679523854),
        (7, 20, 0.18119182410108203, 0.5671457233147638),
        (0, 36, 6.938893903907228e-18, 0.0964186285944637),
        (36, 36, 0.9035813714055363, 1.0),
        (17, 50, 0.22436949222500085, 0.47846173949767395),
        (493, 1000, 0.46209940740448396, 0.5239541672143138),
    ];

    #[test]
    fn matches_statsmodels_wilson() {
        for &(k, n, lo, hi) in REFERENCE {
            let (l, h) = wilson_interval(k, n, 0.95);
            assert!((l - lo).abs() < 1e-12 && (h - hi).abs() < 1e-12, "k={k} n={n}: ({l}, {h}) vs statsmodels ({lo}, {hi})");
        }
    }

    #[test]
    fn z_and_degenerate_cases() {
        // scipy.stats.norm.ppf(0.975) = 1.959963984540054
        assert!((z_two_sided(0.95) - 1.959963984540054).abs() < 1e-12);
        let (l, h) = wilson_interval(0, 0, 0.95);
        assert!(l.is_nan() && h.is_nan());
        // Never a zero-width interval at the extremes (the Wald interval's failure).
        let (l, h) = wilson_interval(0, 5, 0.95);
        assert!(l == 0.0 && h > 0.4);
        let (l, h) = wilson_interval(5, 5, 0.95);
        assert!(h == 1.0 && l < 0.6);
    }
}
