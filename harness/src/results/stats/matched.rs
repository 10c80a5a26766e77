//! Tests of success/failure outcomes of several planners on the same instances (matched binary
//! data): McNemar's exact test for two planners and Cochran's Q for k of them. Both look only
//! at the instances where the planners disagree, so N instances that every planner solves (or
//! fails) carry no evidence either way.

use statrs::distribution::{ChiSquared, ContinuousCDF};

/// McNemar's exact two-sided test: `b` instances where only the first planner succeeded, `c`
/// where only the second did. Under the null each discordant instance is a fair coin, so the p
/// is the two-sided binomial tail of min(b, c) in b + c trials (1 with no discordant instance).
pub fn mcnemar_exact(b: usize, c: usize) -> f64 {
    let n = b + c;
    if n == 0 {
        return 1.0;
    }
    let k = b.min(c);
    // Σ_{i ≤ k} C(n, i) / 2ⁿ, in logs so that large n does not overflow.
    let ln_half_n = -(n as f64) * std::f64::consts::LN_2;
    let mut ln_choose = 0.0;
    let mut tail = 0.0;
    for i in 0..=k {
        if i > 0 {
            ln_choose += ((n - i + 1) as f64).ln() - (i as f64).ln();
        }
        tail += (ln_choose + ln_half_n).exp();
    }
    (2.0 * tail).min(1.0)
}

/// Fewest paired observations at which a two-sided exact test whose most extreme outcome is
/// every observation of one sign (p = 2 / 2ⁿ) can reach p < `alpha`: McNemar's on the
/// discordant instances, and the Wilcoxon signed-rank test on the nonzero differences alike.
pub fn fewest_to_reach(alpha: f64) -> usize {
    (1..64).find(|&n| mcnemar_exact(n, 0) < alpha).unwrap_or(64)
}

/// Cochran's Q over `rows` (one per instance, one success flag per planner, every row the same
/// length k ≥ 2): the statistic and its χ²(k − 1) p. `None` when no instance discriminates
/// (every row all successes or all failures): the test is undefined there.
pub fn cochran_q(rows: &[Vec<bool>]) -> Option<(f64, f64)> {
    let k = rows.first()?.len();
    if k < 2 || rows.iter().any(|r| r.len() != k) {
        return None;
    }
    let col: Vec<f64> = (0..k).map(|j| rows.iter().filter(|r| r[j]).count() as f64).collect();
    let row: Vec<f64> = rows.iter().map(|r| r.iter().filter(|x| **x).count() as f64).collect();
    let total: f64 = row.iter().sum();
    let kf = k as f64;
    let denominator = kf * total - row.iter().map(|r| r * r).sum::<f64>();
    if denominator <= 0.0 {
        return None;
    }
    let q = (kf - 1.0) * (kf * col.iter().map(|c| c * c).sum::<f64>() - total * total) / denominator;
    let p = ChiSquared::new(kf - 1.0).map_or(f64::NAN, |d| 1.0 - d.cdf(q));
    Some((q, p))
}

/// Holm's step-down adjustment of `p` (the family-wise error of all the tests at once), in
/// the input's order.
pub fn holm(p: &[f64]) -> Vec<f64> {
    let m = p.len();
    let mut order: Vec<usize> = (0..m).collect();
    order.sort_by(|&a, &b| p[a].total_cmp(&p[b]));
    let mut adjusted = vec![f64::NAN; m];
    let mut running: f64 = 0.0;
    for (rank, &i) in order.iter().enumerate() {
        running = running.max(((m - rank) as f64 * p[i]).min(1.0));
        adjusted[i] = running;
    }
    adjusted
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mcnemar_is_the_two_sided_binomial_tail_of_the_discordant_pairs() {
        // statsmodels.stats.contingency_tables.mcnemar([[a, 1], [7, d]], exact=True): 0.0703125.
        assert!((mcnemar_exact(1, 7) - 0.0703125).abs() < 1e-12);
        assert!((mcnemar_exact(7, 1) - 0.0703125).abs() < 1e-12);
        assert!((mcnemar_exact(0, 6) - 0.03125).abs() < 1e-12);
        assert_eq!(mcnemar_exact(0, 0), 1.0);
        assert_eq!(mcnemar_exact(3, 3), 1.0);
        // 2 · Σ_{i ≤ 10} C(40, i) / 2⁴⁰ = 0.0022214337732 (exact rational arithmetic).
        assert!((mcnemar_exact(10, 30) - 0.0022214337732).abs() < 1e-12, "{}", mcnemar_exact(10, 30));
        assert_eq!(fewest_to_reach(0.05), 6);
    }

    #[test]
    fn cochran_q_matches_the_formula_worked_by_hand() {
        // Column totals 5, 3, 1 of N = 9 successes, row totals 2, 1, 2, 1, 3, 0:
        // Q = 2 (3 · 35 − 81) / (27 − 19) = 6, and χ²(2) gives p = e⁻³.
        let rows = vec![
            vec![true, true, false],
            vec![true, false, false],
            vec![true, true, false],
            vec![true, false, false],
            vec![true, true, true],
            vec![false, false, false],
        ];
        let (q, p) = cochran_q(&rows).unwrap();
        assert!((q - 6.0).abs() < 1e-12, "{q}");
        assert!((p - (-3.0f64).exp()).abs() < 1e-9, "{p}");
        // Nothing discriminates: no test.
        assert!(cochran_q(&[vec![true, true], vec![false, false]]).is_none());
        assert!(cochran_q(&[vec![true]]).is_none());
    }

    #[test]
    fn holm_steps_down_and_keeps_the_input_order() {
        let a = holm(&[0.01, 0.04, 0.03]);
        for (x, y) in a.iter().zip([0.03, 0.06, 0.06]) {
            assert!((x - y).abs() < 1e-12, "{a:?}");
        }
        assert_eq!(holm(&[0.9, 0.8]), vec![1.0, 1.0]);
        let b = holm(&[0.02, 0.5]);
        assert!((b[0] - 0.04).abs() < 1e-12 && (b[1] - 0.5).abs() < 1e-12, "{b:?}");
    }
}
