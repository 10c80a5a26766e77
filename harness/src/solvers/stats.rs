//! The comparison's statistics: shifted geometric means as qpbenchmark reports them, and
//! objectives relative to the best found. (Performance-profile ratios are in
//! [`crate::render::figures::performance_profile`], which the scenario-family figures share.)

/// The shifted geometric mean of non-negative values, exp(mean ln(v + sh)) − sh.
///
/// This is qpbenchmark's definition (Caron et al., github.com/qpsolvers/qpbenchmark:
/// `qpbenchmark/shgeom.py`, after Mittelmann's benchmarks, plato.asu.edu/ftp/shgeom.html), used
/// there as follows (`qpbenchmark/results.py`, `report.py`): computation times in seconds with
/// shift sh = 10, a failed solve counted at the time limit, and each solver's mean divided by
/// the best solver's, so the best is 1.0. The shift keeps tiny times from dominating (a
/// geometric mean would reward 1 µs vs 2 µs as much as 1 s vs 2 s); with sh = 10 s and solves
/// of microseconds to milliseconds every ratio is close to 1, which is why the comparison also
/// reports a shift at the scale of these solves. `None` for an empty list, a negative value or
/// a shift ≤ 0.
pub fn shifted_geometric_mean(values: &[f64], shift: f64) -> Option<f64> {
    if values.is_empty() || shift.is_nan() || shift <= 0.0 || values.iter().any(|v| v.is_nan() || *v < 0.0) {
        return None;
    }
    let mean_log = values.iter().map(|v| (v + shift).ln()).sum::<f64>() / values.len() as f64;
    Some(mean_log.exp() - shift)
}

/// Each value divided by the smallest of them (qpbenchmark's normalisation of the means).
pub fn relative_to_best(means: &[f64]) -> Vec<f64> {
    let best = means.iter().copied().filter(|m| m.is_finite()).fold(f64::INFINITY, f64::min);
    means.iter().map(|m| m / best).collect()
}

/// (f − best) / |best|: how much worse an objective is than the best found on the instance
/// (0 for the best itself, NaN when f is not finite). The objectives of eq. (23) are sums of
/// squares plus δω^β, positive; |best| is floored at machine epsilon to stay finite.
pub fn relative_gap(f: f64, best: f64) -> f64 {
    if !f.is_finite() || !best.is_finite() {
        return f64::NAN;
    }
    (f - best) / best.abs().max(f64::EPSILON)
}

/// Whether a gap counts as worse than the best: above `tolerance`, or unknown (NaN: no
/// finite objective).
pub fn worse(gap: f64, tolerance: f64) -> bool {
    gap.is_nan() || gap > tolerance
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shifted_geometric_mean_by_hand() {
        // sh = 1: (1+1)(3+1)(7+1) = 64, cube root 4, minus 1.
        assert!((shifted_geometric_mean(&[1.0, 3.0, 7.0], 1.0).unwrap() - 3.0).abs() < 1e-12);
        // Equal values: the mean is the value whatever the shift.
        assert!((shifted_geometric_mean(&[2.5; 4], 10.0).unwrap() - 2.5).abs() < 1e-12);
        // A large shift tends to the arithmetic mean, a small one to the geometric mean.
        let v = [1e-5, 1e-3];
        assert!((shifted_geometric_mean(&v, 1e6).unwrap() - 5.05e-4).abs() < 1e-9);
        assert!((shifted_geometric_mean(&v, 1e-12).unwrap() - 1e-4).abs() < 1e-9);
        assert_eq!(shifted_geometric_mean(&[], 1.0), None);
        assert_eq!(shifted_geometric_mean(&[-1.0], 1.0), None);
        assert_eq!(shifted_geometric_mean(&[1.0], 0.0), None);
        assert_eq!(relative_to_best(&[2.0, 1.0, 4.0]), vec![2.0, 1.0, 4.0]);
    }

    #[test]
    fn relative_gap_by_hand() {
        assert_eq!(relative_gap(1.5, 1.5), 0.0);
        assert!((relative_gap(1.5 + 3e-6, 1.5) - 2e-6).abs() < 1e-15);
        assert!(relative_gap(f64::NAN, 1.0).is_nan());
        assert!((relative_gap(-0.9, -1.0) - 0.1).abs() < 1e-12);
    }
}
