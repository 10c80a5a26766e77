//! Per-UAV solves of one Jacobi step on scoped threads.
//!
//! The agents are cut into blocks of [`BLOCK`] consecutive UAVs that the threads draw from a
//! shared queue, one block at a time: a UAV's solve costs from a few µs (near its target) to
//! a few ms (cold start, among obstacles), so fixed equal shares leave one thread idle while
//! the other finishes the expensive UAVs, and on a shared machine a descheduled thread would
//! hold up the whole step. Each block is a `&mut` slice handed to exactly one thread (every
//! workspace and backend stays with one thread while it solves, no locking around the
//! solve); results are put back in UAV order, and a UAV's result depends only on its own
//! agent and the shared step data, so the outcome is the sequential loop's, bit for bit,
//! whatever thread solved which block. Threads are spawned per step (std::thread::scope,
//! the calling thread works too): no pool to keep, and ~20 µs per spawn, amortised once a
//! thread gets a few UAVs — below that the step runs on the calling thread.

use std::sync::Mutex;

/// UAVs per thread below which a step is not split (a spawn costs about one solve).
const MIN_UAVS_PER_THREAD: usize = 4;

/// UAVs per block drawn from the queue: small enough that the last block is a small share of
/// the step (8 UAVs ≈ 1–2 ms of solving at worst), large enough that the queue's lock is
/// taken rarely (one lock per 8 solves).
const BLOCK: usize = 8;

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
    // The queue: (first UAV index, its agents, its items), in UAV order.
    let queue = Mutex::new(agents.chunks_mut(BLOCK).zip(items.chunks(BLOCK)).enumerate().map(|(b, (ag, it))| (b * BLOCK, ag, it)));
    let worker = || {
        let mut done: Vec<(usize, Vec<R>)> = Vec::new();
        loop {
            // A poisoned lock means another worker panicked; the scope re-raises that panic.
            let next = queue.lock().unwrap_or_else(|e| e.into_inner()).next();
            let Some((start, ag, it)) = next else { break };
            done.push((start, ag.iter_mut().zip(it).enumerate().map(|(k, (a, x))| f(start + k, x, a)).collect()));
        }
        done
    };
    let mut blocks: Vec<(usize, Vec<R>)> = std::thread::scope(|scope| {
        let handles: Vec<_> = (1..threads).map(|_| scope.spawn(worker)).collect();
        let mut all = worker();
        // A panic in a solve is a bug; propagate it as the sequential loop would.
        for h in handles {
            all.extend(h.join().unwrap_or_else(|e| std::panic::resume_unwind(e)));
        }
        all
    });
    blocks.sort_unstable_by_key(|(start, _)| *start);
    blocks.into_iter().flat_map(|(_, r)| r).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blocks_keep_order_and_own_their_agents() {
        for threads in [1, 2, 3, 7] {
            for n in [0, 1, 7, 8, 9, 23, 100] {
                let mut agents: Vec<u64> = (0..n).collect();
                let items: Vec<u64> = (100..100 + n).collect();
                let out = map_chunks(&mut agents, &items, threads, |i, x, a| {
                    *a += 1;
                    (i as u64, *x)
                });
                assert_eq!(out, (0..n).map(|i| (i, 100 + i)).collect::<Vec<_>>(), "threads = {threads}, n = {n}");
                assert_eq!(agents, (1..n + 1).collect::<Vec<_>>(), "every agent updated exactly once");
            }
        }
        assert_eq!(thread_count(1, 1000), 1);
        assert_eq!(thread_count(8, 9), 2);
        assert!(thread_count(0, 1000) >= 1);
    }

    /// Uneven work (one block far more expensive) still gives the results in UAV order.
    #[test]
    fn uneven_blocks_are_reassembled_in_order() {
        let n = 64;
        let mut agents = vec![0u64; n];
        let items: Vec<usize> = (0..n).collect();
        let out = map_chunks(&mut agents, &items, 2, |i, x, a| {
            if i < BLOCK {
                std::thread::sleep(std::time::Duration::from_millis(2));
            }
            *a = *x as u64 * 3;
            i
        });
        assert_eq!(out, (0..n).collect::<Vec<_>>());
        assert_eq!(agents, (0..n as u64).map(|x| x * 3).collect::<Vec<_>>());
    }
}
