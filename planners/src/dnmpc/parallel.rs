//! Per-UAV solves of one Jacobi step on scoped threads.
//!
//! Each thread owns a contiguous chunk of the agents (so every workspace and backend stays
//! with one thread, no locking) and the matching instances; results are concatenated in UAV
//! order, so the outcome is the sequential loop's, bit for bit. Threads are spawned per step
//! (std::thread::scope): no pool to keep, and ~20 µs per spawn, amortised once a chunk holds
//! a few UAVs — below that the step runs on the calling thread.

/// UAVs per thread below which a step is not split (a spawn costs about one solve).
const MIN_UAVS_PER_THREAD: usize = 4;

/// Threads to use for `n` UAVs when `requested` (0 = available parallelism) are allowed.
pub fn thread_count(requested: usize, n: usize) -> usize {
    let allowed = if requested == 0 { std::thread::available_parallelism().map_or(1, |p| p.get()) } else { requested };
    allowed.min(n / MIN_UAVS_PER_THREAD).max(1)
}

/// `f(i, &items[i], &mut agents[i])` for every i, on `threads` threads, results in order.
pub fn map_chunks<A: Send, I: Sync, R: Send>(
    agents: &mut [A],
    items: &[I],
    threads: usize,
    f: impl Fn(usize, &I, &mut A) -> R + Sync,
) -> Vec<R> {
    debug_assert_eq!(agents.len(), items.len());
    let n = agents.len();
    if threads <= 1 || n < 2 {
        return agents.iter_mut().zip(items).enumerate().map(|(i, (a, it))| f(i, it, a)).collect();
    }
    let chunk = n.div_ceil(threads);
    let f = &f;
    std::thread::scope(|scope| {
        let handles: Vec<_> = agents
            .chunks_mut(chunk)
            .zip(items.chunks(chunk))
            .enumerate()
            .map(|(c, (ag, it))| {
                scope.spawn(move || ag.iter_mut().zip(it).enumerate().map(|(k, (a, x))| f(c * chunk + k, x, a)).collect::<Vec<R>>())
            })
            .collect();
        // A panic in a solve is a bug; propagate it as the sequential loop would.
        handles.into_iter().flat_map(|h| h.join().unwrap_or_else(|e| std::panic::resume_unwind(e))).collect()
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chunks_keep_order_and_own_their_agents() {
        for threads in [1, 2, 3, 7] {
            let mut agents: Vec<u64> = (0..23).collect();
            let items: Vec<u64> = (100..123).collect();
            let out = map_chunks(&mut agents, &items, threads, |i, x, a| {
                *a += 1;
                (i as u64, *x)
            });
            assert_eq!(out, (0..23).map(|i| (i, 100 + i)).collect::<Vec<_>>(), "threads = {threads}");
            assert_eq!(agents, (1..24).collect::<Vec<_>>());
        }
        assert_eq!(thread_count(1, 1000), 1);
        assert_eq!(thread_count(8, 9), 2);
        assert!(thread_count(0, 1000) >= 1);
    }
}
