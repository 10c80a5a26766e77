//! What can go wrong with an external planner, said so that the user can fix it: every error
//! names the planner, the phase (hello, step k, bye) and what was wrong.

use std::fmt;

/// When it went wrong.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// Starting the program and the `hello` exchange.
    Hello,
    /// The `step` request of control step k and its `plan`.
    Step(usize),
}

impl fmt::Display for Phase {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Phase::Hello => write!(f, "at start-up (hello)"),
            Phase::Step(k) => write!(f, "at step {k}"),
        }
    }
}

/// What was wrong.
#[derive(Debug, Clone, PartialEq)]
pub enum Fault {
    /// The program could not be started (not found, not executable, bad `cwd`).
    Spawn(String),
    /// No complete reply line within the timeout.
    Timeout { seconds: f64 },
    /// The program did not take a request within the timeout (`written` of `total` bytes
    /// went): it stopped reading its stdin.
    NotReading { seconds: f64, written: usize, total: usize },
    /// The program ended (or closed its stdout) instead of answering.
    Exited { status: String },
    /// A reply line that is not one of the protocol's messages.
    Garbage { reason: String, excerpt: String },
    /// A well-formed message with wrong content (step, UAV count, lengths, non-finite numbers,
    /// protocol version).
    Invalid(String),
    /// The planner sent an `error` message.
    Reported(String),
    /// Writing a request failed for another reason than the program having ended.
    Io(String),
}

impl fmt::Display for Fault {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Fault::Spawn(e) => write!(f, "cannot start the program: {e}"),
            Fault::Timeout { seconds } => write!(f, "no reply within {seconds} s (timeout_s); the program was killed"),
            Fault::NotReading { seconds, written, total } => write!(
                f,
                "not reading its input: it took {written} of the request's {total} bytes within {seconds} s (timeout_s); the program was killed"
            ),
            Fault::Exited { status } => write!(f, "the program ended without replying ({status})"),
            Fault::Garbage { reason, excerpt } => write!(f, "reply is not a protocol message: {reason}; the line began: {excerpt:?}"),
            Fault::Invalid(e) => write!(f, "invalid reply: {e}"),
            Fault::Reported(e) => write!(f, "the planner reported an error: {e}"),
            Fault::Io(e) => write!(f, "talking to the program failed: {e}"),
        }
    }
}

/// An external planner's failure.
#[derive(Debug, Clone, PartialEq)]
pub struct ExternalError {
    /// The run's planner label.
    pub planner: String,
    pub phase: Phase,
    pub fault: Fault,
    /// The last lines the program wrote to stderr (a Python traceback, typically).
    pub stderr_tail: String,
}

impl fmt::Display for ExternalError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "external planner `{}` {}: {}", self.planner, self.phase, self.fault)?;
        if !self.stderr_tail.trim().is_empty() {
            write!(f, "\n  its stderr ended with:\n")?;
            for line in self.stderr_tail.trim_end().lines() {
                writeln!(f, "    | {line}")?;
            }
        }
        Ok(())
    }
}

impl std::error::Error for ExternalError {}
