//! A run as the results hold it: sim's record of the flight, and the experiment's bookkeeping
//! the harness keeps around it (which run of the expansion, at which sweep value, and the
//! process's memory high-water mark after it).

use sim::cell::Cell;
use sim::records::RunRecord;

/// The experiment's bookkeeping of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunIdentity {
    /// Index of the run in the experiment's expansion (the `run` column; shards keep it).
    pub run: usize,
    /// (column, value) of the experiment's swept parameter, if any.
    pub sweep: Option<(String, Cell)>,
    /// The process's peak resident set (VmHWM) read right after the run; a high-water mark
    /// of the whole process, so it covers earlier runs of the same process too.
    pub peak_rss_bytes: Option<u64>,
    /// Its repeats in an experiment's timing mode (`[timing]`);
    /// `None`: flown once.
    pub timing: Option<crate::results::repeats::RepeatTiming>,
}

impl RunIdentity {
    /// The `peak_rss_mib` column: [`Self::peak_rss_bytes`] in MiB, NaN if unknown.
    pub fn peak_rss_mib(&self) -> f64 {
        self.peak_rss_bytes.map_or(f64::NAN, |b| b as f64 / (1024.0 * 1024.0))
    }
}

/// One run: its bookkeeping and sim's record.
#[derive(Debug, Clone)]
pub struct RunEntry {
    pub identity: RunIdentity,
    pub record: RunRecord,
}
