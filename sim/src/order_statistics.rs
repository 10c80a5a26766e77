//! Exact order statistics of a column of values that may not fit in memory: a run of 10,000
//! UAVs over 700 steps has 7·10⁶ compute times, 100,000 UAVs 7·10⁷.
//!
//! Values are kept in memory up to a limit and then spilled, in blocks, to an unnamed
//! temporary file (created in `std::env::temp_dir()`, i.e. `$TMPDIR`, and unlinked at once, so
//! that a crash leaves nothing behind). A quantile is then found exactly, not estimated, by
//! radix selection over the file: one pass counts the values per 16-bit prefix of their
//! order-preserving bit pattern, which names the prefix holding the wanted rank; the next pass
//! narrows within that prefix, until the values left fit in memory and are sorted. Each pass
//! reads the file once and holds 2¹⁶ counters; a quantile costs two or three passes.
//!
//! The mean is the sum in insertion order over the count, the same with or without a spill.

use std::fs::File;
use std::io::{BufReader, BufWriter, Read, Seek, SeekFrom, Write};

/// How many values stay in memory before a column spills to disk (8 MiB of f64).
pub const IN_MEMORY_VALUES: usize = 1 << 20;

/// A column of values and its running sum, count and maximum.
#[derive(Debug)]
pub struct ValueColumn {
    memory: Vec<f64>,
    spill: Option<Spill>,
    limit: usize,
    sum: f64,
    count: usize,
    max: f64,
}

#[derive(Debug)]
struct Spill {
    file: BufWriter<File>,
    count: usize,
}

/// The statistics of a column the summary reports.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ColumnStats {
    pub count: usize,
    /// Sum in insertion order ÷ count; NaN without values.
    pub mean: f64,
    pub median: f64,
    /// Nearest-rank 99th percentile.
    pub p99: f64,
    pub max: f64,
}

impl Default for ValueColumn {
    fn default() -> Self {
        Self::with_limit(IN_MEMORY_VALUES)
    }
}

impl ValueColumn {
    /// A column that spills once it holds `limit` values in memory (tests use small limits).
    pub fn with_limit(limit: usize) -> Self {
        Self { memory: Vec::new(), spill: None, limit: limit.max(1), sum: 0.0, count: 0, max: f64::NAN }
    }

    pub fn push(&mut self, x: f64) -> std::io::Result<()> {
        self.sum += x;
        self.count += 1;
        self.max = if self.count == 1 { x } else { f64_max_total(self.max, x) };
        self.memory.push(x);
        if self.memory.len() >= self.limit {
            self.flush()?;
        }
        Ok(())
    }

    /// Whether any values went to disk.
    pub fn spilled(&self) -> bool {
        self.spill.is_some()
    }

    fn flush(&mut self) -> std::io::Result<()> {
        let spill = match &mut self.spill {
            Some(s) => s,
            None => self.spill.insert(Spill { file: BufWriter::with_capacity(1 << 16, anonymous_file()?), count: 0 }),
        };
        for x in &self.memory {
            spill.file.write_all(&x.to_le_bytes())?;
        }
        spill.count += self.memory.len();
        self.memory.clear();
        Ok(())
    }

    /// Mean, median, p99 and max (the max of the values in `f64::total_cmp` order, as the
    /// last of the sorted values).
    pub fn stats(mut self) -> std::io::Result<ColumnStats> {
        let n = self.count;
        if n == 0 {
            let nan = f64::NAN;
            return Ok(ColumnStats { count: 0, mean: nan, median: nan, p99: nan, max: nan });
        }
        let mean = self.sum / n as f64;
        let p99_rank = crate::descriptive::percentile_rank(n, 99.0);
        let ranks = if n % 2 == 1 { vec![n / 2, p99_rank] } else { vec![n / 2 - 1, n / 2, p99_rank] };
        let picked: Vec<f64> = if self.spill.is_none() {
            self.memory.sort_by(f64::total_cmp);
            ranks.iter().map(|&r| self.memory[r]).collect()
        } else {
            self.flush()?;
            let spill = self.spill.take().expect("flushed");
            let mut file = spill.file.into_inner().map_err(|e| e.into_error())?;
            ranks.iter().map(|&r| select(&mut file, n, r, self.limit)).collect::<std::io::Result<_>>()?
        };
        let median = if n % 2 == 1 { picked[0] } else { 0.5 * (picked[0] + picked[1]) };
        Ok(ColumnStats { count: n, mean, median, p99: picked[picked.len() - 1], max: self.max })
    }
}

/// The larger of two values in `f64::total_cmp` order (what the last sorted value is).
fn f64_max_total(a: f64, b: f64) -> f64 {
    if b.total_cmp(&a).is_gt() {
        b
    } else {
        a
    }
}

/// A temporary file without a name: created in the temporary folder and unlinked at once.
fn anonymous_file() -> std::io::Result<File> {
    static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let k = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let path = std::env::temp_dir().join(format!("swarmbench-values-{}-{k}", std::process::id()));
    let file = std::fs::OpenOptions::new().read(true).write(true).create_new(true).open(&path).map_err(|e| {
        std::io::Error::new(e.kind(), format!("creating the spill file {} (set TMPDIR to a writable folder): {e}", path.display()))
    })?;
    // Unlinked while open: the data lives until the file is closed, and a crash leaves nothing.
    let _ = std::fs::remove_file(&path);
    Ok(file)
}

/// The order-preserving key of a value: `f64::total_cmp` order as unsigned integer order.
fn key(x: f64) -> u64 {
    let b = x.to_bits() as i64;
    ((b ^ (((b >> 63) as u64) >> 1) as i64) as u64) ^ (1 << 63)
}

/// Calls `f` with every value of the file, in order.
fn each_value(file: &mut File, mut f: impl FnMut(f64)) -> std::io::Result<()> {
    file.seek(SeekFrom::Start(0))?;
    let mut reader = BufReader::with_capacity(1 << 16, &mut *file);
    let mut buf = [0u8; 8];
    loop {
        match reader.read_exact(&mut buf) {
            Ok(()) => f(f64::from_le_bytes(buf)),
            Err(e) if e.kind() == std::io::ErrorKind::UnexpectedEof => return Ok(()),
            Err(e) => return Err(e),
        }
    }
}

/// The value of 0-based rank `rank` (in `total_cmp` order) among the `n` values of the file.
fn select(file: &mut File, n: usize, rank: usize, fits: usize) -> std::io::Result<f64> {
    // Values whose key starts with `prefix` (its top `bits` bits) hold the rank at `rank` among
    // them; `left` of them.
    let (mut prefix, mut bits, mut rank, mut left) = (0u64, 0u32, rank, n);
    while left > fits && bits < 64 {
        let shift = 64 - bits - 16;
        let mut counts = vec![0usize; 1 << 16];
        each_value(file, |x| {
            let k = key(x);
            if bits == 0 || k >> (64 - bits) == prefix {
                counts[((k >> shift) & 0xffff) as usize] += 1;
            }
        })?;
        let mut below = 0;
        let digit = counts
            .iter()
            .position(|&c| {
                below += c;
                below > rank
            })
            .expect("rank below the count");
        rank -= below - counts[digit];
        left = counts[digit];
        prefix = (prefix << 16) | digit as u64;
        bits += 16;
    }
    let mut kept = Vec::with_capacity(left);
    each_value(file, |x| {
        if bits == 0 || key(x) >> (64 - bits) == prefix {
            kept.push(x);
        }
    })?;
    kept.sort_by(f64::total_cmp);
    Ok(kept[rank])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::descriptive::{median, percentile};

    /// Spilled or not, the statistics are those of the sorted values.
    #[test]
    fn spilled_statistics_are_exact() {
        // Timings-like values: many equal ones, a spread, negatives and a NaN-free tail.
        let mut xs: Vec<f64> = (0..20_011u64).map(|k| ((k * 7919) % 1000) as f64 * 1e-6 + (k % 3) as f64 * 1e-9).collect();
        xs.extend([3.5e-3, -1.0, 0.0, -0.0, 1e-300, 2.0]);
        xs.extend(std::iter::repeat_n(1.25e-4, 5000));
        for limit in [7, 1000, 1 << 20] {
            for len in [1, 2, 99, 100, 101, xs.len() - 1, xs.len()] {
                let mut c = ValueColumn::with_limit(limit);
                for &x in &xs[..len] {
                    c.push(x).unwrap();
                }
                assert_eq!(c.spilled(), len >= limit);
                let s = c.stats().unwrap();
                let mut sorted = xs[..len].to_vec();
                sorted.sort_by(f64::total_cmp);
                assert_eq!(s.count, len);
                assert_eq!(s.median.to_bits(), median(&sorted).to_bits(), "limit {limit} len {len}");
                assert_eq!(s.p99.to_bits(), percentile(&sorted, 99.0).to_bits(), "limit {limit} len {len}");
                assert_eq!(s.max.to_bits(), sorted[len - 1].to_bits());
                let sum: f64 = xs[..len].iter().fold(0.0, |a, x| a + x);
                assert_eq!(s.mean.to_bits(), (sum / len as f64).to_bits());
            }
        }
        let empty = ValueColumn::default().stats().unwrap();
        assert!(empty.mean.is_nan() && empty.median.is_nan() && empty.p99.is_nan() && empty.max.is_nan());
    }

    #[test]
    fn keys_follow_total_order() {
        let xs = [f64::NEG_INFINITY, -2.0, -1e-300, -0.0, 0.0, 1e-300, 1.0, f64::INFINITY];
        for w in xs.windows(2) {
            assert!(key(w[0]) < key(w[1]), "{} {}", w[0], w[1]);
        }
    }
}
