//! The sensitivities of the forward-Euler prediction to the control segments.
//!
//! With stage q using segment k(q) = ⌊qM/N⌋, the prediction is linear in σ:
//! p(τ_q) = p_0 + q·h·v_0 + Σ_k S_p[q][k]·σ_k and v(τ_q) = v_0 + Σ_k S_v[q][k]·σ_k, with the
//! same scalar coefficients on every axis and for every UAV. The single-UAV objective and the
//! joint (centralized) objective both map stage derivatives to σ through this one table.

use crate::dynamics::segment_of_stage;

/// S_p, S_v and the segment of each stage, for one (N, M, h).
#[derive(Debug, Clone, PartialEq)]
pub struct Sensitivities {
    pub stages: usize,
    pub segments: usize,
    pub h: f64,
    seg: Vec<usize>,
    /// S_p[q][k] and S_v[q][k], row-major N × M.
    sp: Vec<f64>,
    sv: Vec<f64>,
}

impl Sensitivities {
    pub fn new(stages: usize, segments: usize, h: f64) -> Self {
        let seg: Vec<usize> = (0..stages).map(|q| segment_of_stage(q, stages, segments)).collect();
        let mut sp = vec![0.0; stages * segments];
        let mut sv = vec![0.0; stages * segments];
        for q in 0..stages {
            for r in 0..q {
                let k = seg[r];
                sv[q * segments + k] += h;
                sp[q * segments + k] += h * h * (q - 1 - r) as f64;
            }
        }
        Self { stages, segments, h, seg, sp, sv }
    }

    /// The segment k(q) stage q uses.
    #[inline]
    pub fn segment(&self, q: usize) -> usize {
        self.seg[q]
    }

    /// Coefficients of σ_l in (p, v, a) at stage q; σ_l with l > k(q) does not reach stage q.
    #[inline]
    pub fn coef(&self, q: usize, l: usize) -> [f64; 3] {
        let m = self.segments;
        [self.sp[q * m + l], self.sv[q * m + l], if l == self.seg[q] { 1.0 } else { 0.0 }]
    }
}
