//! Writing to standard output without panicking. `println!` panics (exit 101) when stdout is
//! a closed pipe (`swarmbench list | head -1`) or a full disk (`> /dev/full`); these functions
//! return the error instead, as [`Error::Output`], and the caller decides: a closed pipe ends
//! `list` and `gen` normally (the reader has what it wanted, as with SIGPIPE), any other
//! failure is exit 1 with a message.

use crate::error::{Error, Result};
use std::io::Write;

/// Writes `text` to stdout and flushes it.
pub fn print(text: &str) -> Result<()> {
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes()).and_then(|_| out.flush()).map_err(Error::Output)
}

/// [`print`] with a newline.
pub fn println(text: &str) -> Result<()> {
    print(&format!("{text}\n"))
}

/// Writes a line to stderr, ignoring failure (there is nowhere left to report it).
pub fn eprintln(text: &str) {
    let _ = writeln!(std::io::stderr(), "{text}");
}
