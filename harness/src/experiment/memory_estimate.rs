//! How much memory an experiment's kept records will take, checked before any run starts:
//! each run streams its records to steps.parquet and to its summary as it goes, but keeps
//! those its figures draw (every UAV's up to 30 UAVs, or with exported trajectories; else 30
//! UAVs') until the figures are written, so an experiment larger than the machine would fail
//! only after hours, or take the machine down.
//!
//! The estimate is Σ over runs of steps × kept UAVs × bytes per UAV-step, with steps = time
//! cap / Δ (the most a run can fly). Bytes per UAV-step: the record itself, and with
//! `record_predictions` its N + 1 predicted positions and its obstacle and neighbour distance
//! lists. The formula follows the record layout; it is not fitted to a measured peak RSS, and
//! it leaves out what does not grow with the steps (the planner's and the communication's
//! state, one batch of step rows).

use super::RunSpec;
use sim::records::StepRecord;

/// The share of the machine's memory an experiment may take.
pub const MAX_SHARE_OF_RAM: f64 = 0.5;

/// Estimated peak bytes per UAV-step of one run.
pub fn bytes_per_uav_step(run: &RunSpec, record_predictions: bool) -> f64 {
    let s = &run.scenario;
    let base = std::mem::size_of::<StepRecord>() as f64;
    let lists = if record_predictions {
        // 24 bytes per predicted position, 8 per distance, 16 of allocator overhead per list.
        24.0 * (s.horizon.stages + 1) as f64 + 8.0 * (s.obstacles.len() + s.n_uavs().saturating_sub(1)) as f64 + 48.0
    } else {
        0.0
    };
    base + lists
}

/// Kept UAV-steps of one run at most (its time cap in control periods, times the UAVs whose
/// records it keeps, `kept_uavs`).
pub fn uav_steps(run: &RunSpec, kept_uavs: usize) -> f64 {
    let s = &run.scenario;
    (s.termination.time_cap_s / s.horizon.control_period_s).round() * kept_uavs as f64
}

/// The estimated peak of `runs`' kept records, in bytes; `kept_uavs(run)` says how many UAVs'
/// records a run keeps.
pub fn estimate(runs: &[&RunSpec], kept_uavs: &dyn Fn(&RunSpec) -> usize, record_predictions: bool) -> f64 {
    runs.iter().map(|r| uav_steps(r, kept_uavs(r)) * bytes_per_uav_step(r, record_predictions)).sum()
}

/// MemTotal of /proc/meminfo in bytes (`None` where there is none).
pub fn total_ram() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemTotal:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024.0)
}

/// Refuses `runs` when their estimate exceeds [`MAX_SHARE_OF_RAM`] of `ram` bytes; the error
/// gives the estimate, how it is made, and the options that shrink it.
pub fn check(runs: &[&RunSpec], kept_uavs: &dyn Fn(&RunSpec) -> usize, record_predictions: bool, ram: f64) -> Result<f64, String> {
    let need = estimate(runs, kept_uavs, record_predictions);
    if need <= MAX_SHARE_OF_RAM * ram {
        return Ok(need);
    }
    let steps: f64 = runs.iter().map(|r| uav_steps(r, kept_uavs(r))).sum();
    let gib = |b: f64| b / (1u64 << 30) as f64;
    let mut options = Vec::new();
    if record_predictions {
        let lean = estimate(runs, kept_uavs, false);
        options.push(format!("`record_predictions = false` in the experiment file ({:.1} GiB)", gib(lean)));
    }
    let shards = (need / (MAX_SHARE_OF_RAM * ram)).ceil().max(2.0) as usize;
    options.push(format!(
        "`swarmbench run --shard I/{shards}` for I = 0..{shards} and `swarmbench merge` (each shard holds about 1/{shards})"
    ));
    options.push("fewer sweep values, instances or seeds, or a shorter time_cap_s".into());
    Err(format!(
        "the {} runs would hold about {:.1} GiB of step records ({:.3e} UAV-steps at up to {:.0} bytes each), more than {:.0} % of this machine's {:.1} GiB; shrink it with {}",
        runs.len(),
        gib(need),
        steps,
        runs.iter().map(|r| bytes_per_uav_step(r, record_predictions)).fold(0.0, f64::max),
        MAX_SHARE_OF_RAM * 100.0,
        gib(ram),
        options.join(", or ")
    ))
}
