//! From one term's stage model to the joint decision vector.
//!
//! Each cost term of [`crate::cost`] is written over one UAV's stage variables (p, v, a, ω).
//! The joint stage vector stacks every UAV's (p, v, a) and the one ω: index 9u + 3c + axis for
//! UAV u and component c ∈ {p, v, a}, and 9n for ω. A [`Placement`] says where a term's 10
//! variables land there: an own term of UAV u lands on u; a pair term of (i, j), a function of
//! p_i − p_j, lands on p_i with sign +1 and on p_j with sign −1 (so its gradient in p_j is minus
//! that in p_i and its curvature couples both: [H, −H; −H, H]). [`map_to_x`] then applies the
//! sensitivities, which are the same for every UAV's own segments.

use crate::cost::{Need, StageModel, NZ, P, W};
use crate::nlp::sensitivity::Sensitivities;
use nalgebra::{DMatrix, DVector};

/// Where each of a term's 10 stage variables lands in the joint stage vector, with a sign.
pub struct Placement {
    to: [[(usize, f64); 2]; NZ],
    len: [usize; NZ],
}

impl Placement {
    /// An own term of UAV u among n.
    pub fn own(u: usize, n: usize) -> Self {
        let mut to = [[(0, 0.0); 2]; NZ];
        for (r, t) in to.iter_mut().enumerate().take(W) {
            t[0] = (9 * u + r, 1.0);
        }
        to[W][0] = (9 * n, 1.0);
        Self { to, len: [1; NZ] }
    }

    /// A term of UAV i that depends on p_i − p_j (and on i's own v, a, ω).
    pub fn pair(i: usize, j: usize, n: usize) -> Self {
        let mut pl = Self::own(i, n);
        for r in P..P + 3 {
            pl.to[r][1] = (9 * j + r, -1.0);
            pl.len[r] = 2;
        }
        pl
    }

    /// Adds `st`'s gradient (and curvature) into the joint stage gradient `g` (and `hs`).
    pub fn scatter(&self, st: &StageModel, need: Need, g: &mut DVector<f64>, hs: &mut DMatrix<f64>) {
        for r in 0..NZ {
            let gr = st.grad[r];
            if gr != 0.0 {
                for &(a, s) in &self.to[r][..self.len[r]] {
                    g[a] += s * gr;
                }
            }
        }
        if need < Need::Hessian {
            return;
        }
        for r in 0..NZ {
            for c in 0..NZ {
                let hrc = st.hess[(r, c)];
                if hrc == 0.0 {
                    continue;
                }
                for &(a, sa) in &self.to[r][..self.len[r]] {
                    for &(b, sb) in &self.to[c][..self.len[c]] {
                        hs[(a, b)] += sa * sb * hrc;
                    }
                }
            }
        }
    }
}

/// Adds h times the joint stage derivatives (g, hs) at stage q to the derivatives in
/// x = (σ^0_1…σ^0_M, …, σ^{n−1}_1…σ^{n−1}_M, ω), σ^u_l at index 3(u·M + l) + axis.
#[allow(clippy::too_many_arguments)]
pub fn map_to_x(
    sens: &Sensitivities,
    n: usize,
    q: usize,
    g: &DVector<f64>,
    hs: &DMatrix<f64>,
    need: Need,
    grad: &mut DVector<f64>,
    hess: &mut DMatrix<f64>,
) {
    let (m, h) = (sens.segments, sens.h);
    let (iw, jw) = (3 * m * n, 9 * n);
    let k = sens.segment(q);
    let xi = |u: usize, l: usize, ax: usize| 3 * (u * m + l) + ax;
    let zi = |u: usize, c: usize, ax: usize| 9 * u + 3 * c + ax;
    for u in 0..n {
        for l in 0..=k {
            let cf = sens.coef(q, l);
            for ax in 0..3 {
                let s: f64 = (0..3).map(|c| cf[c] * g[zi(u, c, ax)]).sum();
                grad[xi(u, l, ax)] += h * s;
            }
        }
    }
    grad[iw] += h * g[jw];
    if need < Need::Hessian {
        return;
    }
    for u1 in 0..n {
        for l1 in 0..=k {
            let c1 = sens.coef(q, l1);
            for u2 in 0..n {
                for l2 in 0..=k {
                    let c2 = sens.coef(q, l2);
                    for ax in 0..3 {
                        for bx in 0..3 {
                            let mut s = 0.0;
                            for (a, &ca) in c1.iter().enumerate() {
                                if ca == 0.0 {
                                    continue;
                                }
                                for (b, &cb) in c2.iter().enumerate() {
                                    s += ca * cb * hs[(zi(u1, a, ax), zi(u2, b, bx))];
                                }
                            }
                            hess[(xi(u1, l1, ax), xi(u2, l2, bx))] += h * s;
                        }
                    }
                }
            }
            for ax in 0..3 {
                let s: f64 = (0..3).map(|c| c1[c] * hs[(zi(u1, c, ax), jw)]).sum();
                hess[(xi(u1, l1, ax), iw)] += h * s;
                hess[(iw, xi(u1, l1, ax))] += h * s;
            }
        }
    }
    hess[(iw, iw)] += h * hs[(jw, jw)];
}
