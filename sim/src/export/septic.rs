//! Piecewise 7th-order ("septic") polynomials with C³ continuity, fitted by weighted least
//! squares: the representation `uav_trajectories` (github.com/whoenig/uav_trajectories,
//! `genTrajectory`) produces for the Crazyflie's high-level commander, whose `poly4d` pieces
//! are 8 coefficients per axis.
//!
//! Each piece is the Hermite polynomial of its two knots' (p, v, a, j): eight conditions for
//! eight coefficients. Neighbouring pieces share a knot's values, so position, velocity,
//! acceleration and jerk are continuous at every boundary whatever the values are. The
//! values are the least-squares fit to the data (see [`Datum`]) plus λ∫(d⁴p/dt⁴)²dt, which
//! fixes what the data leave free and keeps the pieces from oscillating. The normal equations
//! are banded (a piece couples two knots); they are solved by a banded Cholesky.

use nalgebra::{Matrix4, SMatrix, SVector, Vector4};

/// One sample of one axis: position `p` at `t` (s since the first knot), and optionally its
/// velocity `v` and the acceleration `a` held for `hold_s` after it (double-integrator
/// samples), which adds the position half-way through the hold and the acceleration there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Datum {
    pub t: f64,
    pub p: f64,
    pub v: Option<f64>,
    pub a: Option<f64>,
    pub hold_s: Option<f64>,
}

/// Weights: 1/σ² with σ = 1 mm (position), 10 mm/s (velocity), 0.1 m/s² (acceleration), and
/// the snap penalty λ (s⁷·m⁻²·…: small enough that the data decide).
const W_P: f64 = 1e6;
const W_V: f64 = 1e4;
const W_A: f64 = 1e2;
const LAMBDA_SNAP: f64 = 1e-7;
/// A tiny ridge on the knots' jerk, for a well-posed system when the data cannot see it.
const RIDGE_J: f64 = 1e-9;

/// The 8×8 map from scaled knot data (p₀, v₀h, a₀h², j₀h³, p₁, v₁h, a₁h², j₁h³) to the
/// coefficients of the polynomial in u = τ/h ∈ [0, 1].
fn hermite_basis() -> SMatrix<f64, 8, 8> {
    let mut m = SMatrix::<f64, 8, 8>::zeros();
    let first = [1.0, 1.0, 0.5, 1.0 / 6.0];
    for (k, &f) in first.iter().enumerate() {
        m[(k, k)] = f;
    }
    // at u = 1: Σ_k falling(k, d) ĉ_k = d-th scaled end value, d = 0..3
    let falling = |k: usize, d: usize| (0..d).map(|i| (k - i) as f64).product::<f64>();
    let a = Matrix4::from_fn(|d, j| falling(j + 4, d));
    let a_inv = a.try_inverse().expect("the Hermite system is regular");
    for col in 0..8 {
        // contribution of the start coefficients ĉ0..ĉ3 to the end conditions
        let c_low = Vector4::from_fn(|k, _| m[(k, col)]);
        let rhs = Vector4::from_fn(|d, _| {
            let end = if col >= 4 && col - 4 == d { 1.0 } else { 0.0 };
            end - (0..4).filter(|&k| k >= d).map(|k| falling(k, d) * c_low[k]).sum::<f64>()
        });
        let hi = a_inv * rhs;
        for k in 0..4 {
            m[(4 + k, col)] = hi[k];
        }
    }
    m
}

/// d-th derivative (w.r.t. u) of the monomials u⁰…u⁷ at u.
fn monomials(u: f64, d: usize) -> SVector<f64, 8> {
    SVector::<f64, 8>::from_fn(|k, _| if k < d { 0.0 } else { (0..d).map(|i| (k - i) as f64).product::<f64>() * u.powi((k - d) as i32) })
}

/// A symmetric positive-definite band matrix (half-bandwidth `w`) with its right-hand side.
struct Band {
    n: usize,
    w: usize,
    /// a[i][j - i] for j in i..=i+w.
    a: Vec<Vec<f64>>,
    b: Vec<f64>,
}

impl Band {
    fn new(n: usize, w: usize) -> Self {
        Self { n, w, a: vec![vec![0.0; w + 1]; n], b: vec![0.0; n] }
    }

    /// Adds weight · (rowᵀx − y)² for a row acting on unknowns `first..first + 8`.
    fn add_row(&mut self, first: usize, row: &SVector<f64, 8>, y: f64, weight: f64) {
        for i in 0..8 {
            self.b[first + i] += weight * row[i] * y;
            for j in i..8 {
                self.a[first + i][j - i] += weight * row[i] * row[j];
            }
        }
    }

    fn solve(mut self) -> Vec<f64> {
        let (n, w) = (self.n, self.w);
        // in place: a becomes the upper Cholesky factor U (A = UᵀU)
        for i in 0..n {
            for k in i.saturating_sub(w)..i {
                let uki = self.a[k][i - k];
                if uki == 0.0 {
                    continue;
                }
                for j in i..(k + w + 1).min(n) {
                    let ukj = self.a[k][j - k];
                    self.a[i][j - i] -= uki * ukj;
                }
            }
            let d = self.a[i][0].max(f64::MIN_POSITIVE).sqrt();
            for j in 0..=w.min(n - 1 - i) {
                self.a[i][j] /= d;
            }
        }
        // Uᵀ y = b, then U x = y
        let mut y = self.b;
        for i in 0..n {
            for k in i.saturating_sub(w)..i {
                y[i] -= self.a[k][i - k] * y[k];
            }
            y[i] /= self.a[i][0];
        }
        for i in (0..n).rev() {
            for j in i + 1..(i + w + 1).min(n) {
                y[i] -= self.a[i][j - i] * y[j];
            }
            y[i] /= self.a[i][0];
        }
        y
    }
}

/// Fits one axis: `knots` are increasing times (the first ≤ every datum's t, the last ≥);
/// returns each piece's eight coefficients in ascending powers of τ = t − knot.
pub fn fit(knots: &[f64], data: &[Datum]) -> Vec<[f64; 8]> {
    let basis = hermite_basis();
    let n_pieces = knots.len() - 1;
    let mut band = Band::new(4 * knots.len(), 7);
    let piece_of = |t: f64| knots.partition_point(|&k| k <= t).clamp(1, n_pieces) - 1;
    // the row (over the piece's 8 knot unknowns) of the d-th time derivative at time t
    let row = |i: usize, t: f64, d: usize| -> SVector<f64, 8> {
        let h = knots[i + 1] - knots[i];
        let u = (t - knots[i]) / h;
        let scale = SVector::<f64, 8>::from_fn(|r, _| h.powi((r % 4) as i32));
        (basis.transpose() * monomials(u, d)).component_mul(&scale) / h.powi(d as i32)
    };
    for x in data {
        let i = piece_of(x.t);
        band.add_row(4 * i, &row(i, x.t, 0), x.p, W_P);
        if let Some(v) = x.v {
            band.add_row(4 * i, &row(i, x.t, 1), v, W_V);
            if let (Some(a), Some(h)) = (x.a, x.hold_s) {
                let tm = x.t + 0.5 * h;
                let j = piece_of(tm);
                band.add_row(4 * j, &row(j, tm, 0), x.p + v * 0.5 * h + a * h * h / 8.0, W_P);
                band.add_row(4 * j, &row(j, tm, 2), a, W_A);
            }
        }
    }
    // λ ∫ snap² per piece, by 4-point Gauss–Legendre (exact: snap² has degree 6)
    let gauss = [(0.069_431_844_202_973_7, 0.173_927_422_568_727), (0.330_009_478_207_571_9, 0.326_072_577_431_273)];
    for i in 0..n_pieces {
        let h = knots[i + 1] - knots[i];
        for &(u, w) in &gauss {
            for uu in [u, 1.0 - u] {
                band.add_row(4 * i, &row(i, knots[i] + uu * h, 4), 0.0, LAMBDA_SNAP * w * h);
            }
        }
    }
    for k in 0..knots.len() {
        band.a[4 * k + 3][0] += RIDGE_J;
    }
    let x = band.solve();
    (0..n_pieces)
        .map(|i| {
            let h = knots[i + 1] - knots[i];
            let d = SVector::<f64, 8>::from_fn(|r, _| x[4 * i + r] * h.powi((r % 4) as i32));
            let c_hat = basis * d;
            std::array::from_fn(|k| c_hat[k] / h.powi(k as i32))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_hermite_basis_meets_its_end_conditions() {
        let m = hermite_basis();
        for col in 0..8 {
            let c = m.column(col);
            for d in 0..4 {
                let at0: f64 = (0..8).map(|k| monomials(0.0, d)[k] * c[k]).sum();
                let at1: f64 = (0..8).map(|k| monomials(1.0, d)[k] * c[k]).sum();
                let want0 = if col == d { [1.0, 1.0, 1.0, 1.0][d] } else { 0.0 };
                let want1 = if col == 4 + d { 1.0 } else { 0.0 };
                assert!((at0 - want0).abs() < 1e-12 && (at1 - want1).abs() < 1e-9, "col {col} d {d}: {at0} {at1}");
            }
        }
    }

    #[test]
    fn a_septic_is_reproduced_and_the_band_solver_matches_a_dense_one() {
        // data from one 7th-order polynomial: the fit recovers it (to the snap penalty's pull)
        let f = |t: f64| 0.3 + 0.2 * t - 0.1 * t * t + 0.02 * t.powi(3) + 1e-3 * t.powi(5);
        let df = |t: f64| 0.2 - 0.2 * t + 0.06 * t * t + 5e-3 * t.powi(4);
        let data: Vec<Datum> =
            (0..=40).map(|k| k as f64 * 0.1).map(|t| Datum { t, p: f(t), v: Some(df(t)), a: None, hold_s: None }).collect();
        let pieces = fit(&[0.0, 1.3, 2.6, 4.0], &data);
        let knots = [0.0, 1.3, 2.6, 4.0];
        for x in &data {
            let i = knots.partition_point(|&k| k <= x.t).clamp(1, 3) - 1;
            let tau = x.t - knots[i];
            let p: f64 = pieces[i].iter().rev().fold(0.0, |acc, &c| acc * tau + c);
            assert!((p - x.p).abs() < 1e-6, "t {}: {p} vs {}", x.t, x.p);
        }
        // the band solver against nalgebra's dense Cholesky on a random SPD band system
        let n = 24;
        let mut band = Band::new(n, 7);
        let mut dense = nalgebra::DMatrix::<f64>::zeros(n, n);
        let mut rhs = nalgebra::DVector::<f64>::zeros(n);
        for first in (0..n - 7).step_by(4) {
            for r in 0..10 {
                let row = SVector::<f64, 8>::from_fn(|i, _| ((first * 31 + r * 7 + i * 13) % 17) as f64 / 17.0 - 0.4);
                let y = (r as f64).sin();
                band.add_row(first, &row, y, 1.0);
                for i in 0..8 {
                    rhs[first + i] += row[i] * y;
                    for j in 0..8 {
                        dense[(first + i, first + j)] += row[i] * row[j];
                    }
                }
            }
        }
        let want = dense.cholesky().unwrap().solve(&rhs);
        let got = band.solve();
        for i in 0..n {
            assert!((got[i] - want[i]).abs() < 1e-9 * want.amax().max(1.0), "{i}: {} vs {}", got[i], want[i]);
        }
    }
}
