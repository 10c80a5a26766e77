//! The Wilcoxon signed-rank test of paired differences d_i = a_i − b_i, two-sided, with the
//! method chosen as SciPy's `scipy.stats.wilcoxon(a, b)` chooses it by default
//! (`zero_method="wilcox"`, `correction=False`, `method="auto"`, SciPy 1.17), so a reader can
//! reproduce every p-value in `paired.csv` with one SciPy call:
//!
//! - zeros (a_i = b_i) are dropped before ranking (Wilcoxon's own rule); |d| is ranked with
//!   average ranks for ties; W⁺ = Σ ranks of the positive d_i;
//! - n ≤ 50 (n counts the zeros, as SciPy does) with no ties and no zeros: **exact** — the
//!   null distribution of W⁺ over the 2^n sign patterns, p = 2·min(P(W⁺ ≥ w), P(W⁺ ≤ w)),
//!   clipped at 1;
//! - n ≤ 13 with ties or zeros: **permutation** — the same sign-flip distribution enumerated
//!   over the actual (average) ranks, so it is exact for the tied data (SciPy's
//!   `PermutationMethod` with its default 9999 resamples enumerates all 2^n ≤ 8192 patterns);
//! - otherwise: **normal approximation** z = (W⁺ − n'(n'+1)/4)/σ with the tie-corrected
//!   σ² = (n'(n'+1)(2n'+1) − Σ(t³ − t)/2)/24 (n' nonzero differences, t the tie-group sizes),
//!   no continuity correction, p = 2·Φ(−|z|).
//!
//! The reported statistic is min(W⁺, W⁻), as SciPy reports for the two-sided test.

use statrs::distribution::{ContinuousCDF, Normal};

/// Largest n for the exact null distribution (SciPy's `method="auto"` threshold).
pub const EXACT_MAX_N: usize = 50;
/// Largest n for enumerating sign flips when there are ties or zeros (SciPy: 2^13 < 9999).
pub const PERMUTATION_MAX_N: usize = 13;

/// How the p-value was computed (the `wilcoxon_method` column).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    Exact,
    Permutation,
    Normal,
}

impl Method {
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Exact => "exact",
            Self::Permutation => "permutation",
            Self::Normal => "normal",
        }
    }
}

/// The result of the test.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SignedRank {
    /// min(W⁺, W⁻).
    pub statistic: f64,
    /// Two-sided p-value; NaN when every difference is zero (nothing to rank).
    pub p_value: f64,
    pub method: Method,
}

/// Average ranks (1-based) of `x`, and the sizes of its tie groups (> 1 only).
fn average_ranks(x: &[f64]) -> (Vec<f64>, Vec<usize>) {
    let mut idx: Vec<usize> = (0..x.len()).collect();
    idx.sort_by(|&i, &j| x[i].total_cmp(&x[j]));
    let mut ranks = vec![0.0; x.len()];
    let mut ties = Vec::new();
    let mut start = 0;
    while start < idx.len() {
        let mut end = start + 1;
        while end < idx.len() && x[idx[end]] == x[idx[start]] {
            end += 1;
        }
        // Ranks start+1 … end share their mean.
        let r = (start + 1 + end) as f64 / 2.0;
        for &k in &idx[start..end] {
            ranks[k] = r;
        }
        if end - start > 1 {
            ties.push(end - start);
        }
        start = end;
    }
    (ranks, ties)
}

/// Null distribution of W⁺ for n untied nonzero ranks: counts[w] = number of subsets of
/// {1, …, n} with sum w (of 2^n).
fn exact_counts(n: usize) -> Vec<f64> {
    let max = n * (n + 1) / 2;
    let mut counts = vec![0.0; max + 1];
    counts[0] = 1.0;
    for k in 1..=n {
        for w in (k..=max).rev() {
            counts[w] += counts[w - k];
        }
    }
    // Exact in f64: the counts are at most 2^50 < 2^53.
    counts
}

/// The two-sided test of the differences `d` (non-finite entries must have been dropped).
/// `None` for an empty sample.
pub fn signed_rank(d: &[f64]) -> Option<SignedRank> {
    if d.is_empty() {
        return None;
    }
    let n = d.len();
    let nonzero: Vec<f64> = d.iter().copied().filter(|x| *x != 0.0).collect();
    let zeros = n - nonzero.len();
    let abs: Vec<f64> = nonzero.iter().map(|x| x.abs()).collect();
    let (ranks, ties) = average_ranks(&abs);
    let w_plus: f64 = nonzero.iter().zip(&ranks).filter(|(x, _)| **x > 0.0).map(|(_, r)| r).sum();
    let w_minus: f64 = nonzero.iter().zip(&ranks).filter(|(x, _)| **x < 0.0).map(|(_, r)| r).sum();
    let statistic = w_plus.min(w_minus);
    let method = if n > EXACT_MAX_N {
        Method::Normal
    } else if ties.is_empty() && zeros == 0 {
        Method::Exact
    } else if n <= PERMUTATION_MAX_N {
        Method::Permutation
    } else {
        Method::Normal
    };
    if nonzero.is_empty() {
        return Some(SignedRank { statistic, p_value: f64::NAN, method });
    }
    let p_value = match method {
        Method::Exact => {
            let counts = exact_counts(n);
            let total: f64 = counts.iter().sum();
            // W⁺ is an integer here (no ties).
            let w = w_plus.round() as usize;
            let cdf: f64 = counts[..=w].iter().sum::<f64>() / total;
            let sf: f64 = counts[w..].iter().sum::<f64>() / total;
            (2.0 * cdf.min(sf)).min(1.0)
        }
        Method::Permutation => {
            // Every sign pattern of the nonzero ranks (zeros only double each pattern).
            let m = ranks.len();
            let tol = (w_plus * 1e-12).abs();
            let (mut le, mut ge) = (0u64, 0u64);
            for mask in 0u32..(1 << m) {
                let t: f64 = (0..m).filter(|k| mask & (1 << k) != 0).map(|k| ranks[k]).sum();
                le += u64::from(t <= w_plus + tol);
                ge += u64::from(t >= w_plus - tol);
            }
            let total = (1u64 << m) as f64;
            (2.0 * (le as f64 / total).min(ge as f64 / total)).min(1.0)
        }
        Method::Normal => {
            let c = nonzero.len() as f64;
            let tie: f64 = ties.iter().map(|&t| (t * t * t - t) as f64).sum();
            let se = ((c * (c + 1.0) * (2.0 * c + 1.0) - tie / 2.0) / 24.0).sqrt();
            let z = (w_plus - c * (c + 1.0) / 4.0) / se;
            2.0 * Normal::standard().cdf(-z.abs())
        }
    };
    Some(SignedRank { statistic, p_value, method })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// (a, b, statistic, p-value, method) from SciPy 1.17.1 (NumPy 2.4.6, Python venv in
    /// /tmp/stats/venv): `r = scipy.stats.wilcoxon(a, b)` — defaults zero_method="wilcox",
    /// correction=False, alternative="two-sided", method="auto" — printed as
    /// `repr(r.statistic), repr(r.pvalue)`. The method is the branch SciPy 1.17.1's
    /// `_wilcoxon_nd` takes for that input (n ≤ 50 and no ties/zeros: exact; n ≤ 13 with
    /// ties/zeros: PermutationMethod; else asymptotic); each case also matches
    /// `wilcoxon(a, b, method=...)` with that method named explicitly.
    struct Case {
        a: &'static [f64],
        b: &'static [f64],
        statistic: f64,
        p: f64,
        method: Method,
    }

    include!("wilcoxon_reference.rs");

    #[test]
    fn matches_scipy_wilcoxon() {
        for (k, c) in CASES.iter().enumerate() {
            let d: Vec<f64> = c.a.iter().zip(c.b).map(|(a, b)| a - b).collect();
            let r = signed_rank(&d).unwrap();
            assert_eq!(r.method, c.method, "case {k}");
            assert!((r.statistic - c.statistic).abs() < 1e-9, "case {k}: statistic {} vs SciPy {}", r.statistic, c.statistic);
            assert!((r.p_value - c.p).abs() <= 1e-10 * c.p.max(1e-300) + 1e-14, "case {k}: p {} vs SciPy {}", r.p_value, c.p);
        }
    }

    #[test]
    fn exact_distribution_and_edge_cases() {
        // n = 3: sums 0..6 of subsets of {1,2,3}: 1,1,1,2,1,1,1.
        assert_eq!(exact_counts(3), vec![1.0, 1.0, 1.0, 2.0, 1.0, 1.0, 1.0]);
        assert_eq!(exact_counts(20).iter().sum::<f64>(), (1u64 << 20) as f64);
        assert!(signed_rank(&[]).is_none());
        let all_zero = signed_rank(&[0.0, 0.0]).unwrap();
        assert!(all_zero.p_value.is_nan());
        // The smallest exact p-value for n = 5, all differences of one sign: 2/32.
        let r = signed_rank(&[1.0, 2.0, 3.0, 4.0, 5.0]).unwrap();
        assert_eq!((r.method, r.statistic, r.p_value), (Method::Exact, 0.0, 0.0625));
        // Antisymmetric in the order of the pair.
        let d = [0.3, -1.2, 2.5, 0.7, 1.1, -0.2, 3.0];
        let neg: Vec<f64> = d.iter().map(|x| -x).collect();
        assert_eq!(signed_rank(&d).unwrap(), signed_rank(&neg).unwrap());
    }
}
