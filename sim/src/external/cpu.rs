//! CPU time of an external planner's program, read from the OS, for the step's CPU-time
//! column: the harness's own thread CPU time over a round trip covers only its side of the
//! protocol (writing the observation, parsing the reply), while the planning runs in another
//! process.

/// Seconds the process `pid` has run on a CPU, summed over its threads: the first field of
/// each `/proc/<pid>/task/<tid>/schedstat` (nanoseconds, scheduler-accurate, unlike the
/// clock-tick `utime` of `/proc/<pid>/stat`). NaN where the OS does not give it (no procfs,
/// the process gone). Processes the program starts itself are not counted: a planner that
/// forks workers reports only its own process's CPU time.
pub fn process_cpu_s(pid: u32) -> f64 {
    let Ok(tasks) = std::fs::read_dir(format!("/proc/{pid}/task")) else { return f64::NAN };
    let mut ns: u64 = 0;
    for task in tasks.flatten() {
        let Ok(text) = std::fs::read_to_string(task.path().join("schedstat")) else { continue };
        match text.split_whitespace().next().and_then(|f| f.parse::<u64>().ok()) {
            Some(v) => ns += v,
            None => return f64::NAN,
        }
    }
    ns as f64 * 1e-9
}

#[cfg(test)]
mod tests {
    use super::*;

    /// This process's CPU time is read, and grows with work done on one of its threads.
    #[test]
    fn reads_a_process_cpu_time_and_it_grows_with_work() {
        let me = std::process::id();
        let before = process_cpu_s(me);
        assert!(before.is_finite() && before > 0.0, "{before}");
        let start = std::time::Instant::now();
        let mut x = 1u64;
        while start.elapsed().as_secs_f64() < 0.02 {
            x = std::hint::black_box(x.wrapping_mul(2862933555777941757).wrapping_add(3));
        }
        let after = process_cpu_s(me);
        assert!(after - before >= 5e-3, "{before} → {after}");
        assert!(process_cpu_s(u32::MAX).is_nan());
    }
}
