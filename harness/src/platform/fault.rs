//! Fault injection for the crash tests: with `SWARMBENCH_FAULT_AFTER_OPS=k` the process ends
//! right after its k-th file operation, as a kill would (no destructors, no buffered output,
//! exit code [`EXIT_CODE`]). Every write, rename, removal, fsync and folder creation of a
//! results folder goes through [`op`], so a test can interrupt a real run at every point.
//! With the variable set, `swarmbench` also reports the number of operations at exit
//! (`swarmbench: fault injection: N file operations`), so a test knows the range of k.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::OnceLock;

/// The variable that arms the switch.
pub const VAR: &str = "SWARMBENCH_FAULT_AFTER_OPS";
/// The exit code of an injected fault.
pub const EXIT_CODE: i32 = 86;

static OPS: AtomicU64 = AtomicU64::new(0);

fn limit() -> Option<u64> {
    static LIMIT: OnceLock<Option<u64>> = OnceLock::new();
    *LIMIT.get_or_init(|| std::env::var(VAR).ok().and_then(|v| v.trim().parse().ok()))
}

/// Whether fault injection is armed.
pub fn armed() -> bool {
    limit().is_some()
}

/// Records one completed file operation (`what` names it for the abort message); ends the
/// process if it is the k-th.
pub fn op(what: &dyn std::fmt::Display) {
    let n = OPS.fetch_add(1, Ordering::SeqCst) + 1;
    if limit() == Some(n) {
        use std::io::Write;
        let _ = writeln!(std::io::stderr(), "swarmbench: fault injection: ending after file operation {n} ({what})");
        // SAFETY: _exit ends the process at once; nothing is touched afterwards.
        unsafe { libc::_exit(EXIT_CODE) };
    }
}

/// File operations so far.
pub fn count() -> u64 {
    OPS.load(Ordering::SeqCst)
}
