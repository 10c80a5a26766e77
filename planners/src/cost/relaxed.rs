//! The relaxed constraint term shared by the velocity (eq. 16) and inter-UAV (eq. 21)
//! penalties (ERRATA formula 2):
//!
//!   E(g, ω) = ω^(−α) · max(0, g − ω^γ·W)²
//!
//! for a constraint g ≤ 0. ω^(−α) is the penalty weight (ERRATA formula 1: the exponent is
//! negative, so the weight grows as δ·ω^β drives ω down) and ω^γ·W the relaxation.

use crate::scenario::Penalty;

/// E and its first and second partial derivatives in g and ω.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Relaxed {
    pub value: f64,
    pub dg: f64,
    pub domega: f64,
    pub dgg: f64,
    pub dgw: f64,
    pub dww: f64,
}

/// The powers of ω that E needs, ω^γ·W and ω^(−α), for one ω and penalty.
///
/// Why: every active relaxed term at every stage of one objective evaluation needs the same
/// two powers of the one ω, and recomputing them per term made `powf` 12–17 % of a solve's
/// instructions. [`crate::cost::StageModel::relaxed`] keeps the last ones and recomputes them
/// only when ω or the penalty differs (the key is part of the value, so a stale copy is never
/// used).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OmegaPowers {
    omega: f64,
    alpha: f64,
    gamma: f64,
    w: f64,
    /// ω^γ·W.
    relax: f64,
    /// ω^(−α).
    weight: f64,
}

impl OmegaPowers {
    /// Fits no ω (a NaN key): the first use computes.
    pub const NONE: Self = Self { omega: f64::NAN, alpha: f64::NAN, gamma: f64::NAN, w: f64::NAN, relax: f64::NAN, weight: f64::NAN };

    pub fn new(omega: f64, p: &Penalty) -> Self {
        Self { omega, alpha: p.alpha, gamma: p.gamma, w: p.w, relax: p.w * omega.powf(p.gamma), weight: omega.powf(-p.alpha) }
    }

    /// These powers, recomputed first if they were made for another ω or penalty.
    #[inline]
    pub fn at(&mut self, omega: f64, p: &Penalty) -> &Self {
        if !(self.omega == omega && self.alpha == p.alpha && self.gamma == p.gamma && self.w == p.w) {
            *self = Self::new(omega, p);
        }
        self
    }
}

/// Evaluates E(g, ω) with its derivatives; all zero where the relaxed constraint holds.
#[inline]
pub fn relaxed(g: f64, omega: f64, p: &Penalty) -> Relaxed {
    // The relaxation ω^γ·W is positive: a satisfied constraint (g ≤ 0) is inactive whatever
    // ω is, and most are, so skip the powers.
    if g <= 0.0 {
        return Relaxed::default();
    }
    relaxed_with(g, &OmegaPowers::new(omega, p))
}

/// E(g, ω) with ω's powers given (ω is theirs); all zero where the relaxed constraint holds.
#[inline]
pub fn relaxed_with(g: f64, pw: &OmegaPowers) -> Relaxed {
    let (omega, a, c, relax, wa) = (pw.omega, pw.alpha, pw.gamma, pw.relax, pw.weight);
    let r = g - relax;
    if r <= 0.0 {
        return Relaxed::default();
    }
    let wa1 = wa / omega; // ω^(−α−1)
    let wa2 = wa1 / omega; // ω^(−α−2)
    let cw_over = c * relax / omega; // γ·W·ω^(γ−1)
    Relaxed {
        value: wa * r * r,
        dg: 2.0 * wa * r,
        dgg: 2.0 * wa,
        domega: -a * wa1 * r * r - 2.0 * wa * cw_over * r,
        dgw: -2.0 * a * wa1 * r - 2.0 * wa * cw_over,
        dww: a * (a + 1.0) * wa2 * r * r + 2.0 * (2.0 * a - c + 1.0) * wa1 * cw_over * r + 2.0 * wa * cw_over * cw_over,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pen() -> Penalty {
        Penalty { alpha: 1.5, gamma: 3.0, w: 0.3, beta: 3.0, delta: 1e8, omega_min: 1e-6, omega_max: 1.0 }
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let p = pen();
        for &(g, om) in &[(0.2, 0.5), (0.05, 0.1), (0.3, 0.9), (1e-3, 1e-2)] {
            let e = relaxed(g, om, &p);
            let hg = 1e-7;
            let hw = 1e-7 * om;
            let fg = |g: f64, om: f64| relaxed(g, om, &p);
            let num_dg = (fg(g + hg, om).value - fg(g - hg, om).value) / (2.0 * hg);
            let num_dw = (fg(g, om + hw).value - fg(g, om - hw).value) / (2.0 * hw);
            let num_dgw = (fg(g, om + hw).dg - fg(g, om - hw).dg) / (2.0 * hw);
            let num_dww = (fg(g, om + hw).domega - fg(g, om - hw).domega) / (2.0 * hw);
            let num_dgg = (fg(g + hg, om).dg - fg(g - hg, om).dg) / (2.0 * hg);
            for (name, a, n) in
                [("dg", e.dg, num_dg), ("dω", e.domega, num_dw), ("dgω", e.dgw, num_dgw), ("dωω", e.dww, num_dww), ("dgg", e.dgg, num_dgg)]
            {
                let rel = (a - n).abs() / a.abs().max(n.abs()).max(1e-12);
                assert!(rel < 1e-6, "{name} at g={g}, ω={om}: {a} vs {n} ({rel:.1e})");
            }
        }
    }

    #[test]
    fn zero_when_the_relaxed_constraint_holds() {
        let p = pen();
        assert_eq!(relaxed(-0.1, 1e-3, &p), Relaxed::default());
        // Within the relaxation margin ω^γ·W the term is still zero.
        assert_eq!(relaxed(0.29, 1.0, &p).value, 0.0);
        assert!(relaxed(0.31, 1.0, &p).value > 0.0);
    }
    #[test]
    fn memoised_powers_follow_omega_and_the_penalty() {
        let p = pen();
        let q = Penalty { alpha: 2.0, gamma: 2.5, ..p };
        let mut m = crate::cost::StageModel::default();
        for (om, pn) in [(0.5, &p), (0.5, &p), (0.1, &p), (0.1, &q), (0.5, &p)] {
            for g in [0.35, 0.6] {
                assert_eq!(m.relaxed(g, om, pn), relaxed(g, om, pn), "g={g} ω={om}");
            }
        }
        assert_eq!(m.relaxed(-0.2, 0.5, &p), Relaxed::default());
    }
}
