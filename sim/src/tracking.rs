//! Plan-vs-flight tracking error: how far each UAV's flight strays from what its planner's
//! model promised for the step.
//!
//! At step k the planner commands the input a_k from the state it was given (p̂_k, v̂_k, the
//! measured state); the double-integrator model every planner predicts with promises
//! p̂_k + v̂_k·Δ + ½·a_k·Δ² at t_k + Δ. The error is the distance from that promise to the
//! true position at t_k + Δ. On the exact double integrator without disturbance it is zero up
//! to rounding; on the quadrotor it is the model mismatch (attitude and motor lag, link delay)
//! plus the sensing error the plan started from.

use crate::records::{RunRecord, StepRecord};
use planners::dynamics::exact_step;
use planners::{UavState, Vec3};

/// One UAV's error at one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackingError {
    pub step: usize,
    pub time_s: f64,
    pub uav: usize,
    pub error_m: f64,
}

/// The one-step errors, taken step by step: a step's errors are known once the next step's
/// true states (or the run's final states) are.
#[derive(Debug, Clone)]
pub struct Tracker {
    n_uavs: usize,
    control_period_s: f64,
    /// (step, time, UAV, promised position) of the last step taken.
    promised: Vec<(usize, f64, usize, Vec3)>,
    steps: usize,
    /// Whether every step so far had one record per UAV in UAV order, steps in order.
    complete: bool,
    sum: f64,
    count: usize,
    max: f64,
}

impl Tracker {
    pub fn new(n_uavs: usize, control_period_s: f64) -> Self {
        Self { n_uavs, control_period_s, promised: Vec::new(), steps: 0, complete: true, sum: 0.0, count: 0, max: 0.0 }
    }

    /// Takes the next step's records (UAV order); calls `each` with the previous step's errors.
    pub fn push_step(&mut self, records: &[StepRecord], each: impl FnMut(TrackingError)) {
        let in_order = records.len() == self.n_uavs && records.iter().enumerate().all(|(i, r)| r.uav == i && r.step == self.steps);
        self.complete &= in_order;
        let states: Vec<UavState> = records.iter().map(|r| r.state).collect();
        self.settle(&states, each);
        let dt = self.control_period_s;
        self.promised.extend(records.iter().map(|r| (r.step, r.time_s, r.uav, exact_step(&r.measured.p, &r.measured.v, &r.input, dt).0)));
        self.steps += 1;
    }

    fn settle(&mut self, next: &[UavState], mut each: impl FnMut(TrackingError)) {
        for (step, time_s, uav, p) in self.promised.drain(..) {
            let Some(nx) = next.get(uav) else { continue };
            let e = TrackingError { step, time_s, uav, error_m: (nx.p - p).norm() };
            self.sum += e.error_m;
            self.count += 1;
            self.max = self.max.max(e.error_m);
            each(e);
        }
    }

    /// Settles the last step against the final states of a run of `steps` steps; (mean, max)
    /// of the errors, (NaN, NaN) without steps or when the records were not one per UAV and
    /// step in order.
    pub fn finish(&mut self, final_states: &[UavState], steps: usize, each: impl FnMut(TrackingError)) -> (f64, f64) {
        self.settle(final_states, each);
        if !self.complete || self.steps != steps || self.count == 0 {
            return (f64::NAN, f64::NAN);
        }
        (self.sum / self.count as f64, self.max)
    }
}

/// The one-step errors of every UAV at every step of `run` (the last step's against the
/// run's final states); none unless the run holds every UAV's record at every step.
pub fn one_step_errors(run: &RunRecord) -> Vec<TrackingError> {
    let mut t = Tracker::new(run.n_uavs, run.control_period_s);
    let mut out = Vec::with_capacity(run.records.len());
    for step in run.records.chunks(run.n_uavs.max(1)) {
        t.push_step(step, |e| out.push(e));
    }
    let (mean, _) = t.finish(&run.final_states, run.steps, |e| out.push(e));
    if mean.is_nan() {
        out.clear();
    }
    out
}

/// (mean, max) of the one-step errors of a run; (NaN, NaN) without steps.
pub fn summary(run: &RunRecord) -> (f64, f64) {
    let mut t = Tracker::new(run.n_uavs, run.control_period_s);
    for step in run.records.chunks(run.n_uavs.max(1)) {
        t.push_step(step, |_| {});
    }
    t.finish(&run.final_states, run.steps, |_| {})
}
