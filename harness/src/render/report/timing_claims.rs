//! Verdicts on compute time that know the noise. A timing figure is read on the CPU clock
//! (`compute_per_replan_cpu_mean_s`: what descheduling does not inflate) where the summary
//! has it, else on the wall clock (results written before the CPU columns), and the clock is
//! named in the sentence. In the timing mode (`[timing]`) each figure is the median over its
//! repeats with a bootstrap interval; a comparison then holds or fails only when the whole
//! interval of the ratio lies on one side of the threshold, and is "not resolved" when it
//! straddles it. The ratio's interval is the conservative one from the two figures'
//! intervals: [lo_a ÷ hi_b, hi_a ÷ lo_b]. A figure flown once has a point for an interval.

use super::data::{fmt_num, SummaryTable};
use crate::columns::summary as S;

/// The verdict word of a comparison whose interval straddles its threshold.
pub const NOT_RESOLVED: &str = "not resolved";

/// Which per-replan time column a verdict reads, with its interval columns.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Clock {
    pub column: &'static str,
    lo: &'static str,
    hi: &'static str,
    /// "CPU" or "wall", for the sentence.
    pub name: &'static str,
}

const CPU: Clock = Clock {
    column: S::COMPUTE_PER_REPLAN_CPU_MEAN_S.name,
    lo: S::COMPUTE_PER_REPLAN_CPU_MEAN_LO_S.name,
    hi: S::COMPUTE_PER_REPLAN_CPU_MEAN_HI_S.name,
    name: "CPU",
};
const WALL: Clock = Clock {
    column: S::COMPUTE_PER_REPLAN_MEAN_S.name,
    lo: S::COMPUTE_PER_REPLAN_MEAN_LO_S.name,
    hi: S::COMPUTE_PER_REPLAN_MEAN_HI_S.name,
    name: "wall",
};

/// The clock a compute-cost verdict reads in `t`: CPU where the summary has it.
pub fn cost_clock(t: &SummaryTable) -> Clock {
    if t.has(CPU.column) && t.f64s(CPU.column).iter().any(|v| v.is_finite()) {
        CPU
    } else {
        WALL
    }
}

/// The wall clock, for the second reading beside a CPU verdict.
pub fn wall_clock() -> Clock {
    WALL
}

/// A figure with its interval (a point where it was flown once).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    pub point: f64,
    pub lo: f64,
    pub hi: f64,
}

impl Interval {
    /// Row `row`'s value of `clock` with its repeat interval.
    pub fn at(t: &SummaryTable, row: usize, clock: Clock) -> Self {
        let get = |c: &str| t.f64s(c).get(row).copied().unwrap_or(f64::NAN);
        let point = get(clock.column);
        let or_point = |v: f64| if v.is_finite() { v } else { point };
        Self { point, lo: or_point(get(clock.lo)), hi: or_point(get(clock.hi)) }
    }

    /// The run labelled `planner` (NaN if absent).
    pub fn of(t: &SummaryTable, planner: &str, clock: Clock) -> Self {
        t.row_of(planner).map_or(Self::point(f64::NAN), |r| Self::at(t, r, clock))
    }

    pub fn point(v: f64) -> Self {
        Self { point: v, lo: v, hi: v }
    }

    /// Every row's interval, in row order.
    pub fn column(t: &SummaryTable, clock: Clock) -> Vec<Self> {
        (0..t.height()).map(|r| Self::at(t, r, clock)).collect()
    }

    /// self ÷ other, with the conservative interval of the quotient (both positive).
    pub fn over(self, other: Self) -> Self {
        Self { point: self.point / other.point, lo: self.lo / other.hi, hi: self.hi / other.lo }
    }

    pub fn is_finite(&self) -> bool {
        self.point.is_finite() && self.lo.is_finite() && self.hi.is_finite()
    }

    /// "0.87 [0.80, 0.95]", or the point alone when the interval is one.
    pub fn text(&self) -> String {
        if self.lo == self.hi {
            fmt_num(self.point)
        } else {
            format!("{} [{}, {}]", fmt_num(self.point), fmt_num(self.lo), fmt_num(self.hi))
        }
    }
}

/// A three-way reading of a timing comparison.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reading {
    Holds,
    Fails,
    NotResolved,
}

impl Reading {
    pub fn word(self) -> &'static str {
        match self {
            Self::Holds => "yes",
            Self::Fails => "no",
            Self::NotResolved => NOT_RESOLVED,
        }
    }

    /// Holds only if every part holds; fails if any part fails; otherwise not resolved.
    pub fn all(parts: impl IntoIterator<Item = Self>) -> Self {
        let mut out = Self::Holds;
        for p in parts {
            match p {
                Self::Fails => return Self::Fails,
                Self::NotResolved => out = Self::NotResolved,
                Self::Holds => {}
            }
        }
        out
    }
}

/// ratio ≤ threshold, read on its interval.
pub fn at_most(r: Interval, threshold: f64) -> Reading {
    if r.hi <= threshold {
        Reading::Holds
    } else if r.lo > threshold {
        Reading::Fails
    } else {
        Reading::NotResolved
    }
}

/// ratio ≥ threshold, read on its interval.
pub fn at_least(r: Interval, threshold: f64) -> Reading {
    if r.lo >= threshold {
        Reading::Holds
    } else if r.hi < threshold {
        Reading::Fails
    } else {
        Reading::NotResolved
    }
}

/// The margin of a ratio's interval from its threshold, in words: how far its near end lies
/// from the threshold (× above or below), or that the interval straddles it.
pub fn margin(r: Interval, threshold: f64) -> String {
    if r.lo > threshold {
        format!("the interval lies ×{} above {}", fmt_num(r.lo / threshold), fmt_num(threshold))
    } else if r.hi < threshold {
        format!("the interval lies ×{} below {}", fmt_num(threshold / r.hi), fmt_num(threshold))
    } else if r.hi == threshold || r.lo == threshold {
        format!("the interval ends at {}", fmt_num(threshold))
    } else {
        format!("the interval straddles {}", fmt_num(threshold))
    }
}

/// "on the CPU clock, median of 5 flights" or "on the wall clock, one flight".
pub fn basis(t: &SummaryTable, clock: Clock) -> String {
    let repeats = t.f64s(S::TIMING_REPEATS.name).into_iter().filter(|v| v.is_finite()).fold(1.0, f64::max);
    if repeats > 1.0 {
        format!("{} time per replan, median of {} flights with a 95 % bootstrap interval", clock.name, repeats)
    } else {
        format!("{} time per replan, one flight", clock.name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn iv(point: f64, lo: f64, hi: f64) -> Interval {
        Interval { point, lo, hi }
    }

    #[test]
    fn a_comparison_resolves_only_when_its_interval_clears_the_threshold() {
        assert_eq!(at_most(iv(0.9, 0.8, 0.95), 1.0), Reading::Holds);
        assert_eq!(at_most(iv(1.1, 1.05, 1.2), 1.0), Reading::Fails);
        assert_eq!(at_most(iv(0.98, 0.9, 1.1), 1.0), Reading::NotResolved);
        assert_eq!(at_least(iv(6.0, 5.5, 7.0), 5.0), Reading::Holds);
        assert_eq!(at_least(iv(4.0, 3.0, 4.9), 5.0), Reading::Fails);
        assert_eq!(at_least(iv(5.1, 4.9, 5.3), 5.0), Reading::NotResolved);
        assert_eq!(Reading::all([Reading::Holds, Reading::NotResolved]), Reading::NotResolved);
        assert_eq!(Reading::all([Reading::NotResolved, Reading::Fails]), Reading::Fails);
        assert_eq!(Reading::all([]), Reading::Holds);
    }

    #[test]
    fn the_margin_says_where_the_interval_lies() {
        assert!(margin(iv(0.9, 0.8, 0.95), 1.0).contains("below"), "{}", margin(iv(0.9, 0.8, 0.95), 1.0));
        assert!(margin(iv(1.2, 1.1, 1.3), 1.0).contains("above"));
        assert!(margin(iv(1.0, 0.9, 1.1), 1.0).contains("straddles"));
    }

    #[test]
    fn the_ratio_interval_is_the_conservative_quotient() {
        let r = iv(2.0, 1.8, 2.2).over(iv(1.0, 0.9, 1.1));
        assert_eq!(r.point, 2.0);
        assert!((r.lo - 1.8 / 1.1).abs() < 1e-12 && (r.hi - 2.2 / 0.9).abs() < 1e-12, "{r:?}");
        assert_eq!(Interval::point(3.0).text(), "3");
        assert!(r.text().contains('['));
    }
}
