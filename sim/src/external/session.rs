//! One conversation with a planner program: start it, `hello`, one `step` → `plan` per control
//! step, `bye`. Any failure kills the program at once and is reported as an [`ExternalError`];
//! the session then refuses further steps.

use super::error::{ExternalError, Fault, Phase};
use super::messages::{
    Bye, ByeReason, ErrorReply, Hello, HelloReply, NeighbourMsg, PlanReply, Reply, Request, Software, StepRequest, PROTOCOL_VERSION,
};
use super::process::{Process, RecvError, SendError, Spawn};
use super::validate::{check, CheckedStep, Grid};
use planners::planner::{Complexity, Observation};
use std::time::{Duration, Instant};

/// How long a planner gets to exit by itself after `bye` before it is killed.
const BYE_GRACE: Duration = Duration::from_secs(2);
/// How much of a garbage line an error message quotes.
const EXCERPT_CHARS: usize = 160;

/// Timeouts of one session.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Timeouts {
    /// For the `hello` reply (the program's start-up included).
    pub startup: Duration,
    /// For each `plan` reply.
    pub step: Duration,
}

/// A live planner program that has answered `hello`.
pub struct Session {
    label: String,
    process: Option<Process>,
    timeouts: Timeouts,
    grid: Grid,
    /// What the program said it is.
    pub planner: Software,
    /// The problem size it reported, if any.
    pub complexity: Option<Complexity>,
}

impl Session {
    /// Starts the program and exchanges `hello`.
    pub fn start(label: &str, spawn: &Spawn, hello: Hello, timeouts: Timeouts) -> Result<Self, ExternalError> {
        let fail = |fault, stderr_tail| ExternalError { planner: label.to_string(), phase: Phase::Hello, fault, stderr_tail };
        let grid = Grid { stages: hello.scenario.horizon.stages, h: hello.scenario.horizon.stage_s };
        let mut process = Process::start(spawn).map_err(|e| fail(Fault::Spawn(e), String::new()))?;
        let line = serde_json::to_vec(&Request::Hello(Box::new(hello))).map_err(|e| fail(Fault::Io(e.to_string()), String::new()))?;
        let reply = exchange(&mut process, &line, timeouts.startup).and_then(|l| parse_reply(&l));
        let reply: Result<HelloReply, Fault> = match reply {
            Ok(Reply::Hello(h)) if h.protocol == PROTOCOL_VERSION => Ok(h),
            Ok(Reply::Hello(h)) => {
                Err(Fault::Invalid(format!("the planner speaks protocol version {}, this harness speaks {PROTOCOL_VERSION}", h.protocol)))
            }
            Ok(Reply::Error(e)) => Err(Fault::Reported(e.message)),
            Ok(Reply::Plan(_)) => Err(Fault::Invalid("expected a `hello` message, got `plan`".into())),
            Err(f) => Err(f),
        };
        match reply {
            Ok(h) => {
                Ok(Self { label: label.to_string(), process: Some(process), timeouts, grid, planner: h.planner, complexity: h.complexity })
            }
            Err(fault) => {
                process.kill();
                Err(fail(fault, process.stderr_tail()))
            }
        }
    }

    /// The operating system's id of the program, while it runs.
    pub fn process_id(&self) -> Option<u32> {
        self.process.as_ref().map(Process::id)
    }

    /// Sends step `obs.step` and returns the checked plans.
    pub fn step(&mut self, obs: &Observation<'_>) -> Result<CheckedStep, ExternalError> {
        let phase = Phase::Step(obs.step);
        let Some(process) = self.process.as_mut() else {
            return Err(self.error(phase, Fault::Invalid("the planner already failed earlier in this run".into()), String::new()));
        };
        let request = Request::Step(StepRequest {
            step: obs.step,
            time_s: obs.time_s,
            uavs: obs.states,
            obstacles: obs.obstacles,
            neighbours: obs
                .neighbours
                .iter()
                .map(|nbs| {
                    nbs.iter()
                        .map(|nb| NeighbourMsg {
                            id: nb.id,
                            age_s: nb.age_s,
                            p: &nb.trajectory.p,
                            v: &nb.trajectory.v,
                            a: &nb.trajectory.a,
                        })
                        .collect()
                })
                .collect(),
        });
        let result = serde_json::to_vec(&request)
            .map_err(|e| Fault::Io(e.to_string()))
            .and_then(|line| exchange(process, &line, self.timeouts.step))
            .and_then(|line| parse_reply(&line))
            .and_then(|reply| match reply {
                Reply::Plan(p) => check(p, obs.step, obs.states, self.grid).map_err(Fault::Invalid),
                Reply::Error(e) => Err(Fault::Reported(e.message)),
                Reply::Hello(_) => Err(Fault::Invalid("expected a `plan` message, got `hello`".into())),
            });
        result.map_err(|fault| {
            let mut process = self.process.take().expect("checked above");
            process.kill();
            self.error(phase, fault, process.stderr_tail())
        })
    }

    /// Sends `bye`, gives the program a moment to exit, and kills it if it has not.
    pub fn finish(&mut self, reason: ByeReason) {
        if let Some(mut process) = self.process.take() {
            if let Ok(line) = serde_json::to_vec(&Request::Bye(Bye { reason })) {
                let _ = process.send(&line, Instant::now().checked_add(BYE_GRACE));
            }
            process.finish(BYE_GRACE);
        }
    }

    fn error(&self, phase: Phase, fault: Fault, stderr_tail: String) -> ExternalError {
        ExternalError { planner: self.label.clone(), phase, fault, stderr_tail }
    }
}

impl Drop for Session {
    fn drop(&mut self) {
        self.finish(ByeReason::Finished);
    }
}

/// Writes one request line and waits for one reply line, both within `timeout`: a program
/// that stops reading its input is caught like one that stops answering.
fn exchange(process: &mut Process, line: &[u8], timeout: Duration) -> Result<Vec<u8>, Fault> {
    // A deadline beyond what `Instant` can hold is no deadline.
    let deadline = Instant::now().checked_add(timeout);
    match process.send(line, deadline) {
        Ok(()) => {}
        Err(SendError::Timeout { written, total }) => {
            return Err(Fault::NotReading { seconds: timeout.as_secs_f64(), written, total });
        }
        // A closed pipe means the program is gone: report how it ended, not EPIPE.
        Err(e) => {
            let why = match e {
                SendError::Io(m) => m,
                _ => "the program closed its stdin".into(),
            };
            return match process.recv(Some(Instant::now())) {
                Err(RecvError::Closed(status)) => Err(Fault::Exited { status }),
                _ => Err(Fault::Io(format!("writing the request: {why}"))),
            };
        }
    }
    process.recv(deadline).map_err(|e| match e {
        RecvError::Timeout => Fault::Timeout { seconds: timeout.as_secs_f64() },
        RecvError::Closed(status) => Fault::Exited { status },
        RecvError::TooLong => {
            Fault::Garbage { reason: format!("a line longer than {} bytes", super::process::MAX_LINE_BYTES), excerpt: String::new() }
        }
        RecvError::Io(e) => Fault::Io(format!("reading the reply: {e}")),
    })
}

/// Parses one reply line: JSON first, then its `type`, then that message's fields (so errors
/// can say which field of which message is wrong).
pub fn parse_reply(line: &[u8]) -> Result<Reply, Fault> {
    let text = std::str::from_utf8(line).map_err(|e| garbage(format!("not UTF-8 ({e})"), &String::from_utf8_lossy(line)))?;
    let value: serde_json::Value = serde_json::from_str(text).map_err(|e| {
        let hint = if ["NaN", "Infinity"].iter().any(|w| text.contains(w)) {
            " — JSON has no NaN or Infinity: every number must be finite (Python: json.dumps(..., allow_nan=False) finds the culprit)"
        } else {
            ""
        };
        garbage(format!("not JSON: {e}{hint}"), text)
    })?;
    let Some(kind) = value.get("type").and_then(|t| t.as_str()).map(str::to_string) else {
        return Err(garbage("expected a JSON object with a string field `type`".into(), text));
    };
    let mut obj = value;
    if let Some(map) = obj.as_object_mut() {
        map.remove("type");
    }
    fn fields<T: serde::de::DeserializeOwned>(kind: &str, v: serde_json::Value) -> Result<T, Fault> {
        serde_path_to_error::deserialize(v).map_err(|e| {
            let path = e.path().to_string();
            let at = if path == "." { String::new() } else { format!(" at `{path}`") };
            Fault::Invalid(format!("`{kind}` message{at}: {}", e.into_inner()))
        })
    }
    match kind.as_str() {
        "hello" => fields::<HelloReply>(&kind, obj).map(Reply::Hello),
        "plan" => fields::<PlanReply>(&kind, obj).map(Reply::Plan),
        "error" => fields::<ErrorReply>(&kind, obj).map(Reply::Error),
        other => Err(garbage(format!("unknown message type `{other}`, expected `hello`, `plan` or `error`"), text)),
    }
}

fn garbage(reason: String, text: &str) -> Fault {
    Fault::Garbage { reason, excerpt: text.chars().take(EXCERPT_CHARS).collect() }
}
