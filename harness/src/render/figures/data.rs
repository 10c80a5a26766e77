//! Reading plot series out of a [`RunRecord`]: the one place that knows how records are laid
//! out (one record per UAV and step, steps in order, neighbours listed with self omitted).

use planners::Vec3;
use sim::records::{RunRecord, StepRecord};

/// A named series of (x, y) points.
pub type Points = Vec<(f64, f64)>;

/// Label of UAV `i` (0-based), numbered from 1 as in the paper.
pub fn uav_label(i: usize) -> String {
    format!("UAV {}", i + 1)
}

/// Label of the unordered pair (i, j), 0-based indices.
pub fn pair_label(i: usize, j: usize) -> String {
    format!("UAV {}–{}", i + 1, j + 1)
}

/// Every unordered pair i < j of `n` UAVs.
pub fn pairs(n: usize) -> Vec<(usize, usize)> {
    (0..n).flat_map(|i| (i + 1..n).map(move |j| (i, j))).collect()
}

/// UAV `i`'s records, in step order (the runner writes each step's records in UAV order, so
/// they are strided; a filter keeps this right for any other layout, such as a large run
/// that kept only the drawn UAVs' records).
pub fn uav_records(run: &RunRecord, i: usize) -> impl Iterator<Item = &StepRecord> {
    let n = run.n_uavs.max(1);
    let strided = run.has_every_record() && run.records.get(i).is_some_and(|r| r.uav == i);
    let (start, step) = if strided { (i, n) } else { (0, 1) };
    run.records.iter().skip(start).step_by(step).filter(move |r| r.uav == i)
}

/// (time, f(record)) of UAV `i` at every step.
pub fn per_step(run: &RunRecord, i: usize, f: impl Fn(&StepRecord) -> f64) -> Points {
    uav_records(run, i).map(|r| (r.time_s, f(r))).collect()
}

/// The records of each step, all UAVs together (the runner writes them in UAV order).
pub fn steps(run: &RunRecord) -> impl Iterator<Item = &[StepRecord]> {
    run.records.chunks(run.n_uavs.max(1))
}

/// (time, f(record of i, record of j)) at every step for the pair (i, j).
pub fn per_step_pair(run: &RunRecord, i: usize, j: usize, f: impl Fn(&StepRecord, &StepRecord) -> f64) -> Points {
    steps(run).filter(|s| s.len() > i.max(j)).map(|s| (s[i].time_s, f(&s[i], &s[j]))).collect()
}

/// Index of UAV `j` in UAV `i`'s `neighbour_distances` (self omitted).
pub fn neighbour_index(i: usize, j: usize) -> usize {
    if j < i {
        j
    } else {
        j - 1
    }
}

/// The positions UAV `i` flew through: the state at every step, then the final state.
pub fn path(run: &RunRecord, i: usize) -> Vec<Vec3> {
    let mut p: Vec<Vec3> = uav_records(run, i).map(|r| r.state.p).collect();
    if let Some(f) = run.final_states.get(i) {
        p.push(f.p);
    }
    p
}

/// Smallest and largest finite value of `xs`, or `None` if there is none.
pub fn finite_range(xs: impl IntoIterator<Item = f64>) -> Option<(f64, f64)> {
    xs.into_iter().filter(|x| x.is_finite()).fold(None, |acc, x| match acc {
        None => Some((x, x)),
        Some((lo, hi)) => Some((lo.min(x), hi.max(x))),
    })
}

/// Compact number for labels: at most 4 significant decimals, no trailing zeros.
pub fn num(v: f64) -> String {
    let s = format!("{v:.4}");
    let s = if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s };
    if s == "-0" {
        "0".into()
    } else {
        s
    }
}
