//! A run's summary taken step by step as the records stream past (the harness's path: the
//! records are not kept, the time columns spill to disk) is the summary of the same records
//! kept in memory, to the bit, on the paper scenario's flights.

use planners::Scenario;
use sim::metrics::{summarize, RunTally, Summary};
use sim::records::StepRecord;
use sim::runner::{run, Keep, Observer, RunOptions};
use sim::scenarios;

/// A tally whose time columns spill after 50 values, so that a paper flight (≈ 1700 UAV-steps)
/// has its medians and percentiles selected from the disk.
struct Streamed<'s> {
    tally: RunTally<'s>,
    steps: usize,
}

impl Observer for Streamed<'_> {
    fn recorded(&mut self, step: &[StepRecord]) -> sim::Result<()> {
        self.steps += 1;
        self.tally.push_step(step).map_err(sim::Error::io("spilling"))
    }
}

/// The streamed and the in-memory summary of one flight.
fn both(kind: &str, s: &Scenario, keep: Keep) -> (Summary, Option<Summary>, usize) {
    let mut p = sim::registry::planner(kind, s, &toml::Table::new()).unwrap();
    let mut obs = Streamed { tally: RunTally::with_limit(s, s.n_uavs(), s.horizon.control_period_s, 50), steps: 0 };
    let opts = RunOptions { keep: keep.clone(), ..RunOptions::default() };
    let rec = run(s, p.as_mut(), kind, &opts, &mut obs).unwrap();
    assert_eq!(obs.steps, rec.steps);
    let in_memory = (keep == Keep::All).then(|| summarize(&rec, s));
    let kept = rec.records.len();
    (obs.tally.finish(&rec).unwrap(), in_memory, kept)
}

/// Every field, bit for bit: `Debug` prints each float's shortest round-trip form, and NaN as
/// NaN (which `==` would call unequal).
fn same(a: &Summary, b: &Summary) -> bool {
    format!("{a:?}") == format!("{b:?}")
}

#[test]
fn streamed_summaries_equal_in_memory_ones_on_the_paper_flights() {
    let s = scenarios::load("paper_3uav.toml");
    for kind in ["dnmpc", "cnmpc", "luis_qp"] {
        let (streamed, in_memory, kept) = both(kind, &s, Keep::All);
        let in_memory = in_memory.unwrap();
        assert!(same(&streamed, &in_memory), "{kind}:\n{streamed:?}\n{in_memory:?}");
        assert_eq!(kept, streamed.steps * s.n_uavs());
        // The spill was exercised: more UAV-steps than the in-memory limit of the tally.
        assert!(kept > 50, "{kind}: {kept}");
        // The summary says something of the flight (not a default): it reached, with a cost.
        assert!(streamed.reached && streamed.avg_trajectory_cost > 0.0 && streamed.median_step_time_s > 0.0, "{kind}: {streamed:?}");
    }
}

#[test]
fn a_run_that_keeps_one_uav_summarizes_the_same_flight() {
    let s = scenarios::load("paper_3uav.toml");
    let (all, _, _) = both("dnmpc", &s, Keep::All);
    let (thin, _, kept) = both("dnmpc", &s, Keep::Uavs(vec![1]));
    assert_eq!(kept, thin.steps, "one UAV's records per step");
    // The same flight (the planner is deterministic); only the timing columns may differ.
    let strip = Summary::without_times;
    assert!(same(&strip(&all), &strip(&thin)), "\n{all:?}\n{thin:?}");
}
