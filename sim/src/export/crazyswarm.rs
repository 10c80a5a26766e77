//! The Crazyswarm piecewise-polynomial trajectory file, as `uav_trajectories`
//! (github.com/whoenig/uav_trajectories) writes it and Crazyswarm's
//! `uav_trajectory.Trajectory.loadcsv` / `Crazyflie.uploadTrajectory` read it
//! (github.com/USC-ACTLab/crazyswarm): a header line
//! `Duration,x^0,…,x^7,y^0,…,y^7,z^0,…,z^7,yaw^0,…,yaw^7`, then one row per piece: its
//! duration (s) and, per axis x, y, z, yaw, eight polynomial coefficients in ascending
//! powers of the time since the piece's start. The loaders read the first 33 columns and
//! skip the first row. Pieces play back to back; positions are absolute (world frame), so a
//! flight script uses `startTrajectory(..., relative=False)`.
//!
//! The Crazyflie stores uploaded pieces in a 4 KB trajectory memory: "4k allows us to store
//! 31 poly4d pieces" (crazyflie-firmware 2025.02, `src/modules/src/crtp_commander_high_level.c`
//! line 82, `TRAJECTORY_MEMORY_SIZE 4096`). [`stride_for_memory`] picks the knot spacing that
//! fits.
//!
//! Fitting ([`super::septic`]): 7th-order pieces in the Hermite form of `uav_trajectories`
//! (position, velocity, acceleration and jerk at both ends of each piece, shared by the
//! neighbours: C³ across pieces by construction, so the high-level commander's acceleration
//! feed-forward never jumps at a boundary). The knot values are the weighted least-squares
//! fit to the samples' positions and velocities, to the position half-way to the next sample
//! under its held acceleration, and to that acceleration, with a small penalty on ∫snap²
//! that fixes what the data leave free.

use super::samples::Sample;
use super::{check_header, parse_row, septic, ExportError};
use planners::Vec3;
use std::fmt::Write;

/// Pieces one Crazyflie's trajectory memory holds (4096 B / 132 B per `poly4d`).
pub const ONBOARD_MAX_PIECES: usize = 31;

/// One polynomial piece: duration and coefficients (x, y, z, yaw) × 8, ascending powers.
#[derive(Debug, Clone, PartialEq)]
pub struct Piece {
    pub duration: f64,
    pub coeffs: [[f64; 8]; 4],
}

pub fn header() -> String {
    let mut h = String::from("Duration");
    for axis in ["x", "y", "z", "yaw"] {
        for k in 0..8 {
            let _ = write!(h, ",{axis}^{k}");
        }
    }
    h
}

/// The smallest knot stride (in samples) that keeps `n_samples` within `max_pieces` pieces.
pub fn stride_for_memory(n_samples: usize, max_pieces: usize) -> usize {
    n_samples.saturating_sub(1).div_ceil(max_pieces.max(1)).max(1)
}

/// C³ 7th-order pieces with knots at every `stride`-th sample (and the last one), fitted to
/// all the samples ([`super::septic::fit`]); yaw is fitted the same way.
pub fn fit(samples: &[Sample], stride: usize) -> Result<Vec<Piece>, ExportError> {
    if samples.len() < 2 {
        return Err(ExportError::Invalid(format!("a trajectory needs at least 2 samples, got {}", samples.len())));
    }
    for w in samples.windows(2) {
        let h = w[1].t - w[0].t;
        if h.is_nan() || h <= 0.0 {
            return Err(ExportError::Invalid(format!("sample times must increase (t = {} then {})", w[0].t, w[1].t)));
        }
    }
    let stride = stride.max(1);
    let mut knots: Vec<usize> = (0..samples.len()).step_by(stride).collect();
    if *knots.last().expect("non-empty") != samples.len() - 1 {
        knots.push(samples.len() - 1);
    }
    let t0 = samples[0].t;
    let knot_t: Vec<f64> = knots.iter().map(|&k| samples[k].t - t0).collect();
    let axes: Vec<Vec<[f64; 8]>> = (0..4)
        .map(|ax| {
            let data: Vec<septic::Datum> = samples
                .iter()
                .enumerate()
                .map(|(k, x)| {
                    let (p, v, a) = if ax < 3 { (x.p[ax], x.v[ax], x.a[ax]) } else { (x.yaw, 0.0, 0.0) };
                    let next = samples.get(k + 1).map(|n| n.t - x.t);
                    septic::Datum { t: x.t - t0, p, v: (ax < 3).then_some(v), a: (ax < 3).then_some(a), hold_s: next }
                })
                .collect();
            septic::fit(&knot_t, &data)
        })
        .collect();
    Ok((0..knot_t.len() - 1)
        .map(|i| Piece { duration: knot_t[i + 1] - knot_t[i], coeffs: std::array::from_fn(|ax| axes[ax][i]) })
        .collect())
}

/// The file text: header, then one row per piece.
pub fn write(pieces: &[Piece]) -> String {
    let mut s = header();
    s.push('\n');
    for p in pieces {
        let _ = write!(s, "{}", p.duration);
        for axis in &p.coeffs {
            for c in axis {
                let _ = write!(s, ",{c}");
            }
        }
        s.push('\n');
    }
    s
}

/// Parses the text [`write`] (or `uav_trajectories`) produces.
pub fn read(text: &str) -> Result<Vec<Piece>, ExportError> {
    let mut lines = text.lines();
    check_header(lines.next(), &header())?;
    let mut out = Vec::new();
    for (i, line) in lines.enumerate().filter(|(_, l)| !l.trim().is_empty()) {
        let r = parse_row(i + 2, line, 33)?;
        if r[0] <= 0.0 {
            return Err(ExportError::Parse { line: i + 2, message: format!("Duration must be > 0, found {}", r[0]) });
        }
        let coeffs = std::array::from_fn(|ax| std::array::from_fn(|k| r[1 + 8 * ax + k]));
        out.push(Piece { duration: r[0], coeffs });
    }
    Ok(out)
}

/// Position and yaw at time `t` since the trajectory's start (clamped to its span).
pub fn evaluate(pieces: &[Piece], t: f64) -> (Vec3, f64) {
    let mut start = 0.0;
    for (i, p) in pieces.iter().enumerate() {
        if t <= start + p.duration || i + 1 == pieces.len() {
            let tau = (t - start).clamp(0.0, p.duration);
            let poly = |c: &[f64; 8]| c.iter().rev().fold(0.0, |acc, &k| acc * tau + k);
            return (Vec3::new(poly(&p.coeffs[0]), poly(&p.coeffs[1]), poly(&p.coeffs[2])), poly(&p.coeffs[3]));
        }
        start += p.duration;
    }
    (Vec3::zeros(), 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use planners::dynamics::exact_step;

    /// A double-integrator flight sampled every Δ = 0.04 s under a smooth acceleration.
    fn flight(n: usize) -> Vec<Sample> {
        let (mut p, mut v) = (Vec3::new(0.04, -3.02, 1.0), Vec3::zeros());
        (0..n)
            .map(|k| {
                let t = k as f64 * 0.04;
                let a = Vec3::new(0.5 * (0.7 * t).sin(), 0.3 * (0.3 * t).cos(), 0.1 * (1.1 * t).sin());
                let s = Sample { t, p, v, a, yaw: 0.0 };
                (p, v) = exact_step(&p, &v, &a, 0.04);
                s
            })
            .collect()
    }

    #[test]
    fn header_has_the_33_columns_of_the_tooling() {
        let h = header();
        assert_eq!(h.split(',').count(), 33);
        assert!(h.starts_with("Duration,x^0,x^1") && h.ends_with("yaw^6,yaw^7"));
    }

    /// What `uav_trajectory.py` (whoenig/uav_trajectories, `scripts/uav_trajectory.py`;
    /// Crazyswarm's copy is the same) does with a file: `loadcsv` reads the first 33 columns
    /// of every row after the header; `Trajectory.eval(t)` walks the pieces, takes the first
    /// with t < start + duration and evaluates each axis with Horner's rule at t − start,
    /// derivatives from the differentiated coefficient lists. Re-implemented on the text.
    fn uav_trajectory_eval(text: &str, t: f64) -> Option<[[f64; 3]; 4]> {
        let rows: Vec<Vec<f64>> = text
            .lines()
            .skip(1)
            .filter(|l| !l.trim().is_empty())
            .map(|l| l.split(',').take(33).map(|x| x.trim().parse().unwrap()).collect())
            .collect();
        let horner = |p: &[f64], t: f64| p.iter().rev().fold(0.0, |x, &c| x * t + c);
        let deriv = |p: &[f64]| (0..p.len() - 1).map(|i| (i + 1) as f64 * p[i + 1]).collect::<Vec<f64>>();
        let mut current = 0.0;
        for r in &rows {
            if t < current + r[0] {
                let tau = t - current;
                let mut out = [[0.0; 3]; 4]; // [p, v, a, j] × (x, y, z)
                for ax in 0..3 {
                    let p0 = r[1 + 8 * ax..9 + 8 * ax].to_vec();
                    let p1 = deriv(&p0);
                    let p2 = deriv(&p1);
                    let p3 = deriv(&p2);
                    for (d, p) in [p0, p1, p2, p3].iter().enumerate() {
                        out[d][ax] = horner(p, tau);
                    }
                }
                return Some(out);
            }
            current += r[0];
        }
        None // uav_trajectory.py asserts t <= duration and returns None at t = duration
    }

    /// Fit errors against the continuous double-integrator motion the samples describe, and
    /// the largest jump of (p, v, a, j) across piece boundaries, all as uav_trajectory.py
    /// evaluates the file text.
    fn errors(samples: &[Sample], text: &str) -> ([f64; 3], [f64; 4]) {
        let mut e = [0.0f64; 3];
        let t0 = samples[0].t;
        for w in samples.windows(2) {
            let (x, h) = (&w[0], w[1].t - w[0].t);
            for frac in [0.0, 0.25, 0.5, 0.75] {
                let tau = frac * h;
                let Some(got) = uav_trajectory_eval(text, x.t - t0 + tau) else { continue };
                let p = x.p + x.v * tau + x.a * (0.5 * tau * tau);
                let v = x.v + x.a * tau;
                e[0] = e[0].max((Vec3::from(got[0]) - p).norm());
                e[1] = e[1].max((Vec3::from(got[1]) - v).norm());
                if frac > 0.0 {
                    e[2] = e[2].max((Vec3::from(got[2]) - x.a).norm());
                }
            }
        }
        let pieces = read(text).unwrap();
        let mut jump = [0.0f64; 4];
        let mut start = 0.0;
        for w in pieces.windows(2) {
            start += w[0].duration;
            let end_of = |p: &Piece, tau: f64, d: usize| -> Vec3 {
                Vec3::from_fn(|ax, _| {
                    let mut c = p.coeffs[ax].to_vec();
                    for _ in 0..d {
                        c = (0..c.len() - 1).map(|i| (i + 1) as f64 * c[i + 1]).collect();
                    }
                    c.iter().rev().fold(0.0, |x, &k| x * tau + k)
                })
            };
            let next = uav_trajectory_eval(text, start).unwrap();
            for d in 0..4 {
                jump[d] = jump[d].max((end_of(&w[0], w[0].duration, d) - Vec3::from(next[d])).norm());
            }
        }
        (e, jump)
    }

    #[test]
    fn fitted_to_the_onboard_memory_within_5_mm_and_c3_at_every_boundary() {
        let s = flight(565); // the paper run's length, 22.6 s
        let stride = stride_for_memory(s.len(), ONBOARD_MAX_PIECES);
        let text = write(&fit(&s, stride).unwrap());
        let back = read(&text).unwrap();
        assert!(back.len() <= ONBOARD_MAX_PIECES && back.len() >= 30, "{}", back.len());
        let (e, jump) = errors(&s, &text);
        // measured: position 0.03 mm, velocity 0.4 mm/s, acceleration 0.03 m/s² (against
        // the held, piecewise-constant input); jumps ≤ 1e-12
        assert!(e[0] < 5e-3, "position {}", e[0]);
        assert!(e[1] < 0.02, "velocity {}", e[1]);
        assert!(e[2] < 0.1, "acceleration {}", e[2]);
        assert!(jump[2] < 1e-6 && jump[3] < 1e-6 && jump[0] < 1e-9 && jump[1] < 1e-8, "{jump:?}");
        // uav_trajectory.py's own evaluation agrees with ours
        for x in &s[..s.len() - 1] {
            let got = uav_trajectory_eval(&text, x.t).unwrap();
            assert!((Vec3::from(got[0]) - evaluate(&back, x.t).0).norm() < 1e-12);
        }
    }

    #[test]
    fn every_sample_a_knot_still_fits_and_stays_c3() {
        let s = flight(101);
        let text = write(&fit(&s, 1).unwrap());
        assert_eq!(read(&text).unwrap().len(), 100);
        let (e, jump) = errors(&s, &text);
        assert!(e[0] < 1e-4 && jump[2] < 1e-6, "{e:?} {jump:?}");
    }

    /// A bang-bang flight (±0.5 m/s² switching every second, the planner's extreme): the
    /// C³ pieces cannot follow the steps in acceleration exactly, yet stay within 5 mm.
    #[test]
    fn bang_bang_acceleration_stays_within_5_mm() {
        let (mut p, mut v) = (Vec3::zeros(), Vec3::zeros());
        let s: Vec<Sample> = (0..565)
            .map(|k| {
                let t = k as f64 * 0.04;
                let a = Vec3::new(if (t as i64) % 2 == 0 { 0.5 } else { -0.5 }, 0.0, 0.0);
                let x = Sample { t, p, v, a, yaw: 0.0 };
                (p, v) = exact_step(&p, &v, &a, 0.04);
                x
            })
            .collect();
        let text = write(&fit(&s, stride_for_memory(s.len(), ONBOARD_MAX_PIECES)).unwrap());
        let (e, jump) = errors(&s, &text);
        assert!(e[0] < 5e-3, "position {}", e[0]);
        assert!(jump[2] < 1e-6, "{jump:?}");
    }

    #[test]
    fn malformed_files_are_rejected_with_the_line() {
        let s = flight(10);
        let text = write(&fit(&s, 3).unwrap());
        let short = text.lines().take(2).collect::<Vec<_>>().join("\n") + "\n1,2,3\n";
        let e = read(&short).unwrap_err().to_string();
        assert!(e.contains("line 3") && e.contains("33"), "{e}");
        assert!(read("duration,x\n").is_err());
        assert!(fit(&s[..1], 1).is_err());
    }
}
