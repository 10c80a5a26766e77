//! Runs in parallel without sharing a CPU: one rayon worker per CPU the process may use, each
//! worker pinned to its own CPU (`sched_setaffinity`), so two runs never time-slice one core.
//!
//! Why: compute-time columns are compared between planners. Letting the scheduler move runs
//! between cores, or run more runs than cores, makes one run's step time depend on another's.
//! A pinned worker runs one run at a time on its own core; the runs still share the last-level
//! cache and memory bandwidth, which the README quantifies (same flights serial vs pinned).
//! A planner's own threads (e.g. DNMPC's `threads = 0`) inherit the worker's affinity, so they
//! stay on its core too (`std::thread::available_parallelism` then reports 1).

use serde::Serialize;

/// How the runs of an experiment shared the machine: recorded in `manifest.json`, so a reader
/// of a timing column knows what else ran beside it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Isolation {
    /// Runs in flight at once (1: one after another).
    pub workers: usize,
    /// The CPU each worker was pinned to (empty when runs went one at a time, unpinned).
    pub pinned_cpus: Vec<usize>,
    /// The same in words.
    pub description: String,
}

impl Isolation {
    /// One run at a time on the calling thread, wherever the scheduler puts it.
    pub fn serial() -> Self {
        Self { workers: 1, pinned_cpus: Vec::new(), description: "one run at a time (serial)".into() }
    }
}

/// The CPUs this process may run on, in increasing order (empty if the kernel will not say).
pub fn allowed_cpus() -> Vec<usize> {
    // SAFETY: `set` is a plain bit set the kernel fills; its size is passed with it.
    unsafe {
        let mut set: libc::cpu_set_t = std::mem::zeroed();
        if libc::sched_getaffinity(0, std::mem::size_of::<libc::cpu_set_t>(), &mut set) != 0 {
            return Vec::new();
        }
        (0..libc::CPU_SETSIZE as usize).filter(|&c| libc::CPU_ISSET(c, &set)).collect()
    }
}

/// Pins the calling thread to `cpu`.
pub fn pin_current_thread(cpu: usize) -> std::io::Result<()> {
    // SAFETY: as in `allowed_cpus`; `cpu` < CPU_SETSIZE is checked before CPU_SET.
    unsafe {
        if cpu >= libc::CPU_SETSIZE as usize {
            return Err(std::io::Error::other(format!("cpu {cpu} is beyond CPU_SETSIZE")));
        }
        let mut set: libc::cpu_set_t = std::mem::zeroed();
        libc::CPU_SET(cpu, &mut set);
        if libc::sched_setaffinity(0, std::mem::size_of::<libc::cpu_set_t>(), &set) != 0 {
            return Err(std::io::Error::last_os_error());
        }
    }
    Ok(())
}

/// A pool of `jobs` workers (at most one per allowed CPU; `None`: one per allowed CPU), worker
/// k pinned to the k-th allowed CPU, and what it guarantees. Fewer than two usable CPUs or
/// `jobs = 1` gives `None`: run serially.
pub fn pinned_pool(jobs: Option<usize>) -> std::io::Result<Option<(rayon::ThreadPool, Isolation)>> {
    let cpus = allowed_cpus();
    let workers = jobs.unwrap_or(cpus.len()).min(cpus.len());
    if workers < 2 {
        return Ok(None);
    }
    let chosen: Vec<usize> = cpus[..workers].to_vec();
    let for_workers = chosen.clone();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(workers)
        .thread_name(|k| format!("swarmbench-run-{k}"))
        .start_handler(move |k| {
            // A worker that cannot be pinned still runs; the manifest then overstates the
            // isolation, so say so on stderr (it does not happen on Linux with an allowed CPU).
            if let Err(e) = pin_current_thread(for_workers[k]) {
                eprintln!("swarmbench: could not pin run worker {k} to CPU {}: {e}", for_workers[k]);
            }
        })
        .build()
        .map_err(std::io::Error::other)?;
    let description = format!(
        "{workers} runs at a time, worker k pinned to CPU {} (sched_setaffinity): no two runs share a core; they share the last-level cache and memory bandwidth",
        chosen.iter().map(|c| c.to_string()).collect::<Vec<_>>().join(", ")
    );
    Ok(Some((pool, Isolation { workers, pinned_cpus: chosen, description })))
}

/// One worker pinned to the last allowed CPU (the first takes more of the machine's
/// interrupts), for the timing mode's serial flights; unpinned, and said so, where the kernel
/// gives no CPU list.
pub fn single_pinned_pool() -> std::io::Result<(rayon::ThreadPool, Isolation)> {
    let cpu = allowed_cpus().last().copied();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .thread_name(|_| "swarmbench-timing".into())
        .start_handler(move |_| {
            if let Some(c) = cpu
                && let Err(e) = pin_current_thread(c)
            {
                eprintln!("swarmbench: could not pin the timing worker to CPU {c}: {e}");
            }
        })
        .build()
        .map_err(std::io::Error::other)?;
    let isolation = match cpu {
        Some(c) => Isolation {
            workers: 1,
            pinned_cpus: vec![c],
            description: format!("timing mode: one flight at a time, pinned to CPU {c} (sched_setaffinity), in a seeded interleaved order"),
        },
        None => Isolation { workers: 1, pinned_cpus: Vec::new(), description: "timing mode: one flight at a time, unpinned".into() },
    };
    Ok((pool, isolation))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_worker_runs_on_its_own_cpu_only() {
        let cpus = allowed_cpus();
        assert!(!cpus.is_empty(), "sched_getaffinity reported no CPU");
        let Some((pool, iso)) = pinned_pool(None).unwrap() else {
            // A one-CPU machine runs serially; nothing to pin.
            assert_eq!(cpus.len(), 1);
            return;
        };
        assert_eq!(iso.workers, cpus.len());
        // Each worker reports the affinity it runs with: exactly its own CPU.
        let seen: Vec<Vec<usize>> = pool.broadcast(|_| allowed_cpus());
        let mut got: Vec<usize> = seen
            .iter()
            .map(|s| {
                assert_eq!(s.len(), 1, "a worker may run on {s:?}");
                s[0]
            })
            .collect();
        got.sort_unstable();
        assert_eq!(got, iso.pinned_cpus);
        // The pool does not change the calling thread's affinity.
        assert_eq!(allowed_cpus(), cpus);
    }

    #[test]
    fn one_job_or_one_cpu_means_serial() {
        assert!(pinned_pool(Some(1)).unwrap().is_none());
        assert!(pinned_pool(Some(0)).unwrap().is_none());
    }
}
