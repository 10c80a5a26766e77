//! Performance profiles (Dolan & Moré, "Benchmarking optimization software with performance
//! profiles", Math. Program. 91, 2002): for each series s (a solver, a planner) and instance
//! p with cost t_{p,s} (solve time, say), the ratio r_{p,s} = t_{p,s} / min_s t_{p,s}, and the
//! profile ρ_s(τ) = |{p : r_{p,s} ≤ τ}| / n_p, the fraction of instances s handles within a
//! factor τ of the best. ρ_s(1) is the fraction on which s is the best; ρ_s(τ → ∞) its success
//! rate. A failure (`None`) has ratio +∞ (Dolan & Moré's r_M, larger than every ratio), so it
//! is never counted; an instance no series handles stays in n_p and caps every profile below 1.
//!
//! Generic over what is compared: input is per-series, per-instance values, lower is better,
//! with failures as `None` (a value that is not finite and > 0 counts as a failure too).

use super::data::Points;
use super::panel::{Panel, PanelFigure, Scale, Series};
use super::style::SeriesStyle;
use crate::error::Result;
use std::path::{Path, PathBuf};

/// One series: a label and one value per instance (the same instance order in every series).
#[derive(Debug, Clone, PartialEq)]
pub struct ProfileInput {
    pub label: String,
    pub values: Vec<Option<f64>>,
}

fn usable(v: Option<f64>) -> Option<f64> {
    v.filter(|x| x.is_finite() && *x > 0.0)
}

/// r_{p,s} for every series (outer) and instance (inner); +∞ for failures and for instances
/// no series handles. Series of different lengths are compared over the shortest.
pub fn ratios(series: &[ProfileInput]) -> Vec<Vec<f64>> {
    let n = series.iter().map(|s| s.values.len()).min().unwrap_or(0);
    let best: Vec<f64> = (0..n).map(|p| series.iter().filter_map(|s| usable(s.values[p])).fold(f64::INFINITY, f64::min)).collect();
    series.iter().map(|s| (0..n).map(|p| usable(s.values[p]).map_or(f64::INFINITY, |v| v / best[p])).collect()).collect()
}

/// ρ(τ): the fraction of `ratios` that are ≤ τ (0 for an empty list).
pub fn rho(ratios: &[f64], tau: f64) -> f64 {
    if ratios.is_empty() {
        return 0.0;
    }
    ratios.iter().filter(|r| **r <= tau).count() as f64 / ratios.len() as f64
}

/// The largest finite ratio over all series (1 when there is none).
pub fn max_ratio(ratios: &[Vec<f64>]) -> f64 {
    ratios.iter().flatten().copied().filter(|r| r.is_finite()).fold(1.0, f64::max)
}

/// ρ as a step line from τ = 1 to `tau_max`: a vertical rise at every distinct ratio.
pub fn step_points(ratios: &[f64], tau_max: f64) -> Points {
    let mut finite: Vec<f64> = ratios.iter().copied().filter(|r| r.is_finite()).collect();
    finite.sort_by(|a, b| a.total_cmp(b));
    let mut pts = vec![(1.0, rho(ratios, 1.0))];
    for r in finite.into_iter().filter(|r| *r > 1.0) {
        let y = rho(ratios, r);
        let prev = pts.last().map_or(0.0, |p| p.1);
        if y > prev {
            pts.push((r, prev));
            pts.push((r, y));
        }
    }
    let last = pts.last().map_or(0.0, |p| p.1);
    pts.push((tau_max.max(1.0), last));
    pts
}

/// Draws the profiles of `series` into `<stem>.png` and `<stem>.svg`: τ on a log axis from 1
/// to a little past the largest finite ratio, ρ_s(τ) on [0, 1]. `what` names the compared
/// quantity in the x label (e.g. "solve time").
pub fn draw(stem: &Path, title: &str, what: &str, series: &[ProfileInput]) -> Result<Vec<PathBuf>> {
    let r = ratios(series);
    let tau_max = max_ratio(&r) * 1.5;
    let lines = series.iter().zip(&r).enumerate().map(|(k, (s, rs))| {
        let solved = rs.iter().filter(|x| x.is_finite()).count();
        Series::line(format!("{} ({solved}/{})", s.label, rs.len()), SeriesStyle::nth(k), step_points(rs, tau_max))
    });
    let panel = Panel {
        title: String::new(),
        x_label: format!("τ ({what} / best {what} on the instance, log scale)"),
        y_label: "fraction of instances within τ × best".into(),
        x_scale: Scale::Log,
        ..Panel::default()
    }
    .with_series(lines.collect::<Vec<_>>());
    PanelFigure::column(title, vec![panel]).write(stem, 1500, 700)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn input(label: &str, v: &[Option<f64>]) -> ProfileInput {
        ProfileInput { label: label.into(), values: v.to_vec() }
    }

    #[test]
    fn ratios_and_profile_by_hand() {
        // Instance 0: a best (1), b twice as slow. Instance 1: b best (3), a failed.
        // Instance 2: both fail. Instance 3: a 4, b 1 (a 4× slower).
        let s = [input("a", &[Some(1.0), None, None, Some(4.0)]), input("b", &[Some(2.0), Some(3.0), None, Some(1.0)])];
        let r = ratios(&s);
        assert_eq!(r[0], vec![1.0, f64::INFINITY, f64::INFINITY, 4.0]);
        assert_eq!(r[1], vec![2.0, 1.0, f64::INFINITY, 1.0]);
        assert_eq!((rho(&r[0], 1.0), rho(&r[0], 3.9), rho(&r[0], 4.0), rho(&r[0], 1e9)), (0.25, 0.25, 0.5, 0.5));
        assert_eq!((rho(&r[1], 1.0), rho(&r[1], 2.0)), (0.5, 0.75));
        assert_eq!(max_ratio(&r), 4.0);
        assert_eq!(step_points(&r[0], 6.0), vec![(1.0, 0.25), (4.0, 0.25), (4.0, 0.5), (6.0, 0.5)]);
        // Zero, negative or non-finite values are failures.
        let r = ratios(&[input("a", &[Some(0.0), Some(f64::NAN)]), input("b", &[Some(2.0), Some(1.0)])]);
        assert_eq!(r[0], vec![f64::INFINITY, f64::INFINITY]);
        assert_eq!(r[1], vec![1.0, 1.0]);
    }

    #[test]
    fn draws_png_and_svg_with_labelled_axes() {
        let d = tempfile::tempdir().unwrap();
        let s = [input("fast", &[Some(1e-5), Some(2e-5), None]), input("slow", &[Some(1e-3), Some(1e-5), Some(0.1)])];
        let files = draw(&d.path().join("profile"), "performance profile", "solve time", &s).unwrap();
        assert_eq!(files.len(), 2);
        let svg = std::fs::read_to_string(d.path().join("profile.svg")).unwrap();
        assert!(svg.contains("fraction of instances") && svg.contains("solve time") && svg.contains("fast (2/3)"), "labels missing");
        assert!(std::fs::metadata(d.path().join("profile.png")).unwrap().len() > 1000);
    }
}
