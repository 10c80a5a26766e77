//! What a figure may cost. At 2000 UAVs the unbounded figures took 7.5 of a run's 7.7 minutes
//! and 5.8 GB (two SVGs of 0.7–0.8 GB): one line per UAV and per pair, every step a point.
//! So every figure draws at most [`MAX_UAV_SERIES`] UAVs (evenly spaced, first and last
//! included), at most [`MAX_POINTS`] points per line (min/max per bucket, so spikes and
//! extremes stay visible), and per-pair panels only up to [`PAIR_PLOTS_MAX_UAVS`] UAVs (above,
//! the inter-UAV panel shows the closest pair per step and the formation panel is left out).
//! What is left out is said on stderr, once per figure set ([`note_for`]).

use super::data::Points;
use planners::Vec3;

/// Most UAV lines (or paths) one figure draws.
pub const MAX_UAV_SERIES: usize = 30;
/// Most points one line keeps.
pub const MAX_POINTS: usize = 2000;
/// Largest swarm whose per-pair lines (n(n−1)/2 of them) are drawn.
pub const PAIR_PLOTS_MAX_UAVS: usize = 10;

/// The UAVs (0-based) a figure of an `n`-UAV run draws: all, or [`MAX_UAV_SERIES`] evenly spaced.
pub fn shown_uavs(n: usize) -> Vec<usize> {
    if n <= MAX_UAV_SERIES {
        return (0..n).collect();
    }
    let k = MAX_UAV_SERIES;
    let mut v: Vec<usize> = (0..k).map(|m| m * (n - 1) / (k - 1)).collect();
    v.dedup();
    v
}

/// Whether per-pair panels are drawn for an `n`-UAV run.
pub fn pair_plots(n: usize) -> bool {
    n <= PAIR_PLOTS_MAX_UAVS
}

/// At most [`MAX_POINTS`] points: the first and last, and per bucket its smallest and largest y
/// in x order.
pub fn decimate(points: Points) -> Points {
    if points.len() <= MAX_POINTS {
        return points;
    }
    let buckets = (MAX_POINTS - 2) / 2;
    let inner = &points[1..points.len() - 1];
    let mut out = Vec::with_capacity(MAX_POINTS);
    out.push(points[0]);
    for b in 0..buckets {
        let chunk = &inner[b * inner.len() / buckets..(b + 1) * inner.len() / buckets];
        let lo = chunk.iter().enumerate().min_by(|a, b| a.1 .1.total_cmp(&b.1 .1));
        let hi = chunk.iter().enumerate().max_by(|a, b| a.1 .1.total_cmp(&b.1 .1));
        if let (Some((i, &p)), Some((j, &q))) = (lo, hi) {
            if i == j {
                out.push(p);
            } else if i < j {
                out.extend([p, q]);
            } else {
                out.extend([q, p]);
            }
        }
    }
    out.push(points[points.len() - 1]);
    out
}

/// At most [`MAX_POINTS`] points of a path, evenly strided, first and last kept.
pub fn decimate_path(points: Vec<Vec3>) -> Vec<Vec3> {
    if points.len() <= MAX_POINTS {
        return points;
    }
    let n = points.len();
    (0..MAX_POINTS).map(|m| points[m * (n - 1) / (MAX_POINTS - 1)]).collect()
}

/// The sentence saying what the figures of an `n`-UAV run leave out (`None`: nothing).
pub fn note_for(n: usize) -> Option<String> {
    let mut parts = Vec::new();
    if n > MAX_UAV_SERIES {
        parts.push(format!("{} of the {n} UAVs' lines drawn", shown_uavs(n).len()));
    }
    if !pair_plots(n) {
        parts.push(format!("per-pair panels skipped above {PAIR_PLOTS_MAX_UAVS} UAVs (closest pair shown instead)"));
    }
    (!parts.is_empty()).then(|| format!("figures: {}; lines decimated to at most {MAX_POINTS} points", parts.join("; ")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounded_sizes_keep_ends_and_extremes() {
        assert_eq!(shown_uavs(5), vec![0, 1, 2, 3, 4]);
        let s = shown_uavs(2000);
        assert_eq!((s.len(), s[0], *s.last().unwrap()), (MAX_UAV_SERIES, 0, 1999));
        let pts: Points = (0..100_000).map(|k| (k as f64, if k == 54_321 { 9.0 } else { (k as f64).sin() })).collect();
        let d = decimate(pts.clone());
        assert!(d.len() <= MAX_POINTS);
        assert_eq!((d[0], *d.last().unwrap()), (pts[0], pts[99_999]));
        assert!(d.contains(&(54_321.0, 9.0)), "the spike survives");
        assert!(d.windows(2).all(|w| w[0].0 < w[1].0), "x order kept");
        assert_eq!(decimate_path(vec![Vec3::zeros(); 10_000]).len(), MAX_POINTS);
        assert!(note_for(3).is_none() && note_for(2000).unwrap().contains("30 of the 2000"));
    }
}
