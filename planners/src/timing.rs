//! The one timing boundary of swarmbench: what "compute time" means for every planner.
//!
//! A UAV's compute time runs from the moment its planner starts on that UAV's observation to
//! the moment its [`UavPlan`] exists: problem building, neighbour and obstacle preparation, the
//! solve, the tracker and any fallback included. A centralized planner has one joint time per
//! step, reported once (on every UAV's plan, marked joint). The boundary is enforced by the
//! types: a [`UavPlan`] can only be made by [`time_uav`] or [`time_joint`], so no planner can
//! time itself over a different span (or forget to), and the runner reads the same quantity
//! from every planner. [`time_solver`] measures the solver-only part, where a planner has one,
//! for the separate `solver_time_s` column.
//!
//! Time a thread spends blocked on a process-wide resource that only exists because several
//! runs share one process — the lock that serializes Ipopt, whose MUMPS is not thread-safe
//! (`ipopt::problem`) — is not compute time: a UAV's own computer would not wait for another
//! run's solve. [`excluding_wait`] measures such a wait and every boundary here subtracts what
//! its thread waited inside it. Without this, two Ipopt-backed runs of a parallel experiment
//! (pinned to two CPUs) would time each other's solves (docs/performance.md has the measured
//! inflation). Waits on threads the planner spawns
//! itself are not seen (none of the Ipopt-backed planners solves on its own threads).
//!
//! Every boundary measures two clocks over the same span ([`Elapsed`]):
//! - wall time, the real-time question (does a plan exist within Δ?), which includes the time
//!   the OS gave this thread's core to another process;
//! - the thread's CPU time (`CLOCK_THREAD_CPUTIME_ID`), the compute-cost question, which does
//!   not: a descheduled millisecond is not the planner's. It leaves out blocked waits (a lock,
//!   a sleep) by construction and CPU time of threads the planner spawns itself (none of the
//!   in-process planners plans on threads of its own inside a boundary; DNMPC's per-UAV
//!   parallelism puts each UAV's boundary on the thread that plans it).

use crate::plan::Plan;
use std::cell::Cell;
use std::time::Instant;

/// Seconds of CPU time this thread has run, from `CLOCK_THREAD_CPUTIME_ID` (nanosecond
/// resolution on Linux). NaN if the clock is unavailable, so that a missing reading is never
/// mistaken for zero work.
pub fn thread_cpu_s() -> f64 {
    let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: clock_gettime writes one timespec into the valid, exclusively borrowed `ts`.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    if rc == 0 {
        ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9
    } else {
        f64::NAN
    }
}

/// One span measured on both clocks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Elapsed {
    /// Wall seconds, less this thread's booked waits ([`excluding_wait`]).
    pub wall_s: f64,
    /// CPU seconds of this thread over the span.
    pub cpu_s: f64,
}

impl Elapsed {
    /// Both clocks at zero: the span of work that did not run (a cached solution).
    pub const ZERO: Self = Self { wall_s: 0.0, cpu_s: 0.0 };
}

thread_local! {
    /// Seconds this thread has waited in [`excluding_wait`] since it started.
    static WAITED_S: Cell<f64> = const { Cell::new(0.0) };
}

/// Runs `wait` (the acquisition of a process-wide lock) and books its duration as excluded
/// from every timing boundary that encloses it on this thread.
pub fn excluding_wait<T>(wait: impl FnOnce() -> T) -> T {
    let start = Instant::now();
    let out = wait();
    let waited = start.elapsed().as_secs_f64();
    WAITED_S.with(|w| w.set(w.get() + waited));
    out
}

/// A running pair of clocks; the wall clock leaves out this thread's [`excluding_wait`] time.
struct Clock {
    start: Instant,
    cpu_at_start: f64,
    waited_at_start: f64,
}

impl Clock {
    fn start() -> Self {
        Self { start: Instant::now(), cpu_at_start: thread_cpu_s(), waited_at_start: WAITED_S.with(Cell::get) }
    }

    fn elapsed(&self) -> Elapsed {
        let wall = self.start.elapsed().as_secs_f64();
        let cpu = thread_cpu_s() - self.cpu_at_start;
        let waited = WAITED_S.with(Cell::get) - self.waited_at_start;
        Elapsed { wall_s: (wall - waited).max(0.0), cpu_s: cpu.max(0.0) }
    }
}

/// One UAV's plan with its harness-defined compute time. Made only by [`time_uav`] and
/// [`time_joint`]; reads as its [`Plan`] through `Deref`.
#[derive(Debug, Clone, PartialEq)]
pub struct UavPlan {
    plan: Plan,
    compute: Elapsed,
    joint: bool,
}

impl UavPlan {
    /// Seconds from the start of this UAV's (or, if [`Self::is_joint`], the whole swarm's)
    /// planning to the plan's existence.
    pub fn compute_time_s(&self) -> f64 {
        self.compute.wall_s
    }

    /// CPU seconds of the same span: the thread's, or for an external planner the program's
    /// (its threads' CPU time over the step, [`UavPlan::with_cpu_s`]).
    pub fn compute_cpu_s(&self) -> f64 {
        self.compute.cpu_s
    }

    /// The plan with its CPU time replaced: an external planner's step spends its CPU time in
    /// another process, which the harness reads from the OS and books here.
    pub fn with_cpu_s(self, cpu_s: f64) -> Self {
        Self { compute: Elapsed { cpu_s, ..self.compute }, ..self }
    }

    /// Whether [`Self::compute_time_s`] is one joint solve shared by every UAV of the step.
    pub fn is_joint(&self) -> bool {
        self.joint
    }

    /// The plan itself.
    pub fn into_plan(self) -> Plan {
        self.plan
    }
}

impl std::ops::Deref for UavPlan {
    type Target = Plan;
    fn deref(&self) -> &Plan {
        &self.plan
    }
}

/// Runs one UAV's planning `work` and times it.
pub fn time_uav(work: impl FnOnce() -> Plan) -> UavPlan {
    time_uav_with(|| (work(), ())).0
}

/// [`time_uav`] for work that also yields a by-product made on the way (e.g. the NLP instance
/// kept for `--dump-instances`), returned beside the plan and timed with it.
pub fn time_uav_with<T>(work: impl FnOnce() -> (Plan, T)) -> (UavPlan, T) {
    let clock = Clock::start();
    let (plan, extra) = work();
    (UavPlan { plan, compute: clock.elapsed(), joint: false }, extra)
}

/// Runs a centralized planner's joint `work` (one plan per UAV) and gives every plan the joint
/// time, marked joint.
pub fn time_joint(work: impl FnOnce() -> Vec<Plan>) -> Vec<UavPlan> {
    let clock = Clock::start();
    let plans = work();
    let t = clock.elapsed();
    plans.into_iter().map(|plan| UavPlan { plan, compute: t, joint: true }).collect()
}

/// Runs a solver call and returns its result with the time it took (the `solver_time_s` and
/// `solver_cpu_time_s` columns: the numerical solve alone, without problem building or
/// fallback).
pub fn time_solver<T>(solve: impl FnOnce() -> T) -> (T, Elapsed) {
    let clock = Clock::start();
    let out = solve();
    (out, clock.elapsed())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::SolveStatus;
    use crate::trajectory::Trajectory;
    use crate::Vec3;

    fn plan() -> Plan {
        Plan {
            input: Vec3::zeros(),
            prediction: Trajectory::hover(Vec3::zeros(), Vec3::zeros(), 2, 0.1),
            iterations: 0,
            status: SolveStatus::Converged,
            objective: f64::NAN,
            solver_time: None,
            evaluations: 0,
            replanned: true,
        }
    }

    #[test]
    fn uav_time_covers_the_work() {
        let p = time_uav(|| {
            std::thread::sleep(std::time::Duration::from_millis(3));
            plan()
        });
        assert!(p.compute_time_s() >= 3e-3, "{}", p.compute_time_s());
        assert!(!p.is_joint());
    }

    /// A wait booked with `excluding_wait` inside a boundary is left out of it, and only of
    /// the boundaries on the waiting thread.
    #[test]
    fn a_booked_wait_is_not_compute_time() {
        let ms = std::time::Duration::from_millis;
        let p = time_uav(|| {
            std::thread::sleep(ms(3));
            excluding_wait(|| std::thread::sleep(ms(50)));
            plan()
        });
        assert!(p.compute_time_s() >= 3e-3 && p.compute_time_s() < 40e-3, "{}", p.compute_time_s());
        let (_, solver) = time_solver(|| excluding_wait(|| std::thread::sleep(ms(20))));
        assert!(solver.wall_s < 15e-3, "{solver:?}");
        let other = std::thread::spawn(move || {
            time_uav(|| {
                std::thread::sleep(ms(20));
                plan()
            })
        });
        assert!(other.join().unwrap().compute_time_s() >= 20e-3);
    }

    /// CPU time counts work and leaves out sleeping: a spin of ≥ 5 ms of wall time is ≥ 2 ms
    /// of CPU time (a loaded machine may take some of the core), and a 30 ms sleep adds almost
    /// none of it.
    #[test]
    fn cpu_time_counts_work_not_sleep() {
        let p = time_uav(|| {
            let start = Instant::now();
            let mut x = 0u64;
            while start.elapsed().as_secs_f64() < 5e-3 {
                x = std::hint::black_box(x.wrapping_mul(6364136223846793005).wrapping_add(1));
            }
            plan()
        });
        assert!(p.compute_cpu_s() >= 2e-3 && p.compute_cpu_s() <= p.compute_time_s() + 1e-4, "{p:?}");
        let slept = time_uav(|| {
            std::thread::sleep(std::time::Duration::from_millis(30));
            plan()
        });
        assert!(slept.compute_time_s() >= 30e-3 && slept.compute_cpu_s() < 10e-3, "{slept:?}");
        let booked = slept.clone().with_cpu_s(1.5);
        assert_eq!((booked.compute_cpu_s(), booked.compute_time_s()), (1.5, slept.compute_time_s()));
    }

    #[test]
    fn joint_time_is_shared_and_marked() {
        let ps = time_joint(|| vec![plan(), plan(), plan()]);
        assert_eq!(ps.len(), 3);
        assert!(ps.iter().all(|p| p.is_joint() && p.compute_time_s() == ps[0].compute_time_s()));
    }
}
