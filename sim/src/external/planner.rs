//! `kind = "external"`: the planner is another program (see the module docs of
//! [`super`]). Building it only checks the parameters and that the program exists; the run's
//! first step starts the program — after printing its command line, since an experiment file
//! that names one runs that program with the user's rights — and exchanges `hello`. Each
//! `plan` is one `step` → `plan` round trip, timed by the harness as one joint
//! compute time ([`planners::timing::time_joint`]); the program's own reported solve times
//! go to `solver_time_s`, so the difference is the protocol's overhead. The step's CPU time is
//! the harness thread's over the round trip plus the program's over the same span
//! ([`super::cpu::process_cpu_s`]).

use super::error::{ExternalError, Fault, Phase};
use super::messages::{ByeReason, Hello, ScenarioConstants, Software, PROTOCOL_VERSION};
use super::process::Spawn;
use super::session::{Session, Timeouts};
use super::validate::{CheckedPlan, MAX_TIMEOUT_S};
use planners::planner::{BuildContext, Complexity, Observation, Plan, Planner, PlannerKind, PlannerParams, UavPlan};
use planners::scenario::validate::{at_most, positive};
use planners::timing::Elapsed;
use planners::{FieldError, Scenario};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Duration;

/// The environment switch that refuses external planners, like `swarmbench run --no-external`.
pub const NO_EXTERNAL_ENV: &str = "SWARMBENCH_NO_EXTERNAL";

/// Whether the environment switch [`NO_EXTERNAL_ENV`] is on (set and not empty or `0`).
pub fn disabled_by_env() -> bool {
    std::env::var_os(NO_EXTERNAL_ENV).is_some_and(|v| !v.is_empty() && v != "0")
}

/// The registry's kind.
pub struct ExternalKind;

/// `[planner.params]` of an external planner.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ExternalParams {
    /// The program and its arguments, e.g. `["python3", "planner.py"]`; run without a shell.
    /// A relative program path with a `/` is relative to `cwd`; a bare name is found on PATH.
    pub command: Vec<String>,
    /// Working folder of the program, relative to the experiment file's folder (default: that
    /// folder).
    pub cwd: Option<PathBuf>,
    /// Variables added to the program's environment.
    pub env: BTreeMap<String, String>,
    /// Passed through unchanged as `hello.params`: the program's own parameters.
    pub params: toml::Table,
    /// Seconds the program may take to answer one step before it is killed and the run fails.
    pub timeout_s: f64,
    /// Seconds it may take to start and answer `hello`.
    pub startup_timeout_s: f64,
    /// Further files the planner's behaviour depends on (its modules, data), relative to
    /// `cwd`: their contents enter the experiment's fingerprint, as do the program's and every
    /// argument of `command` that names a file.
    pub fingerprint: Vec<PathBuf>,
}

impl Default for ExternalParams {
    fn default() -> Self {
        Self {
            command: Vec::new(),
            cwd: None,
            env: BTreeMap::new(),
            params: toml::Table::new(),
            timeout_s: 10.0,
            startup_timeout_s: 30.0,
            fingerprint: Vec::new(),
        }
    }
}

impl PlannerParams for ExternalParams {
    fn validate(&self) -> Result<(), FieldError> {
        if self.command.is_empty() || self.command[0].is_empty() {
            return Err(FieldError::new("command", "expected the program and its arguments, e.g. [\"python3\", \"my_planner.py\"]"));
        }
        for (field, x) in [("timeout_s", self.timeout_s), ("startup_timeout_s", self.startup_timeout_s)] {
            positive(field, x)?;
            at_most(field, x, MAX_TIMEOUT_S, "s")?;
        }
        Ok(())
    }
}

impl PlannerKind for ExternalKind {
    const NAME: &'static str = "external";
    const SUMMARY: &'static str =
        "another program (any language) speaking the JSON-lines protocol of sim/protocol/ on stdin/stdout; runs it with your rights";
    type Params = ExternalParams;

    /// Checks that the program can be found but does not start it: experiment files are built
    /// once when loaded (to check every entry) and again per run. The program starts at the
    /// run's first step.
    fn build(s: &Scenario, p: ExternalParams, ctx: &BuildContext) -> Result<Box<dyn Planner>, FieldError> {
        if !ctx.allow_external {
            return Err(refused());
        }
        let cwd = working_dir(&p, &ctx.base_dir);
        if !cwd.is_dir() {
            return Err(FieldError::new("cwd", format!("{} is not a folder", cwd.display())));
        }
        find_program(&p.command[0], &cwd).map_err(|e| FieldError::new("command[0]", e))?;
        input_files(&p, &cwd)?;
        let stderr_log = ctx.run_dir.as_ref().map(|d| d.join(STDERR_LOG));
        let spawn = Spawn { command: p.command.clone(), cwd, env: p.env.clone(), stderr_log };
        let hello = Hello {
            protocol: PROTOCOL_VERSION,
            harness: Software { name: "swarmbench".into(), version: env!("CARGO_PKG_VERSION").into() },
            label: ctx.run_dir.as_ref().and_then(|d| d.file_name()).map(|n| n.to_string_lossy().into_owned()).unwrap_or_default(),
            scenario: ScenarioConstants::from_scenario(s),
            params: serde_json::to_value(&p.params).map_err(|e| FieldError::new("params", e.to_string()))?,
        };
        let seconds = |field: &str, x: f64| Duration::try_from_secs_f64(x).map_err(|e| FieldError::new(field, format!("{x} s: {e}")));
        let timeouts = Timeouts { startup: seconds("startup_timeout_s", p.startup_timeout_s)?, step: seconds("timeout_s", p.timeout_s)? };
        Ok(Box::new(External { state: State::NotStarted { spawn, hello: Box::new(hello), timeouts }, failure: None }))
    }
}

/// The file in the run's folder that receives the program's stderr.
pub const STDERR_LOG: &str = "external.stderr.log";

/// Why external planners are refused.
pub fn refused() -> FieldError {
    FieldError::new(
        "kind",
        format!("external planners run other programs and are disabled here (swarmbench run --no-external or {NO_EXTERNAL_ENV}=1)"),
    )
}

/// The program a command names: a path (relative to `cwd`) that exists, or a name on PATH.
fn find_program(program: &str, cwd: &Path) -> Result<PathBuf, String> {
    if program.contains('/') {
        let p = cwd.join(program);
        return if p.is_file() { Ok(p) } else { Err(format!("{} does not exist", p.display())) };
    }
    let path = std::env::var_os("PATH").unwrap_or_default();
    std::env::split_paths(&path).map(|d| d.join(program)).find(|p| p.is_file()).ok_or_else(|| format!("`{program}` is not on PATH"))
}

/// The files an external planner's behaviour depends on: every word of `command` that names
/// a file relative to `cwd` (the program given as a path, a script argument) and the
/// `fingerprint` list. An interpreter found on PATH (`python3`) is not among them: it is the
/// machine's, like the compiler, and shards run on different machines must still merge. A
/// `fingerprint` entry that does not exist is an error naming it.
pub fn input_files(p: &ExternalParams, cwd: &Path) -> Result<Vec<PathBuf>, FieldError> {
    let mut files: Vec<PathBuf> =
        p.command.iter().enumerate().filter(|(k, a)| *k > 0 || a.contains('/')).map(|(_, a)| cwd.join(a)).filter(|f| f.is_file()).collect();
    for (k, f) in p.fingerprint.iter().enumerate() {
        let path = cwd.join(f);
        if !path.is_file() {
            return Err(FieldError::new(format!("fingerprint[{k}]"), format!("{} is not a file", path.display())));
        }
        files.push(path);
    }
    Ok(files)
}

/// The working folder of an external planner with `p` in an experiment file in `base`.
pub fn working_dir(p: &ExternalParams, base: &Path) -> PathBuf {
    let base = if base.as_os_str().is_empty() { Path::new(".") } else { base };
    match &p.cwd {
        Some(c) => base.join(c),
        None => base.to_path_buf(),
    }
}

/// A planner program before and after its start.
enum State {
    NotStarted {
        spawn: Spawn,
        hello: Box<Hello>,
        timeouts: Timeouts,
    },
    Running(Session),
    /// It failed (to start, or later); the run is over.
    Failed,
}

/// An external planner.
pub struct External {
    state: State,
    failure: Option<ExternalError>,
}

impl External {
    /// The operating system's id of the program while it runs.
    pub fn process_id(&self) -> Option<u32> {
        match &self.state {
            State::Running(s) => s.process_id(),
            _ => None,
        }
    }

    /// Starts the program if it has not been; prints its command line first.
    fn session(&mut self) -> Result<&mut Session, ExternalError> {
        if matches!(self.state, State::NotStarted { .. }) {
            let State::NotStarted { spawn, hello, timeouts } = std::mem::replace(&mut self.state, State::Failed) else { unreachable!() };
            eprintln!("swarmbench: starting external planner: {} (in {})", spawn.display(), spawn.cwd.display());
            self.state = State::Running(Session::start(&spawn.display(), &spawn, *hello, timeouts)?);
        }
        match &mut self.state {
            State::Running(s) => Ok(s),
            _ => Err(ExternalError {
                planner: String::new(),
                phase: Phase::Hello,
                fault: Fault::Invalid("the planner already failed earlier in this run".into()),
                stderr_tail: String::new(),
            }),
        }
    }
}

impl From<CheckedPlan> for Plan {
    fn from(c: CheckedPlan) -> Self {
        Plan {
            input: c.input,
            prediction: c.prediction,
            iterations: c.iterations,
            status: c.status,
            objective: c.objective,
            // The program's own report is a wall time; its CPU time is not reported per UAV.
            solver_time: c.own_time_s.map(|wall_s| Elapsed { wall_s, cpu_s: f64::NAN }),
            evaluations: c.evaluations,
            replanned: c.replanned,
        }
    }
}

impl Planner for External {
    fn plan(&mut self, obs: &Observation<'_>) -> Vec<UavPlan> {
        // Starting the program and `hello` are not part of any step's compute time.
        let session = match self.session() {
            Ok(s) => s,
            Err(e) => {
                self.failure = Some(e);
                return Vec::new();
            }
        };
        let mut failure = None;
        let pid = session.process_id();
        let program_cpu = || pid.map_or(f64::NAN, super::cpu::process_cpu_s);
        let program_before = program_cpu();
        let plans = planners::timing::time_joint(|| match session.step(obs) {
            Ok(step) => step.plans.into_iter().map(Plan::from).collect(),
            Err(e) => {
                failure = Some(e);
                Vec::new()
            }
        });
        let program_s = program_cpu() - program_before;
        let plans = plans.into_iter().map(|p| {
            let cpu = p.compute_cpu_s() + program_s;
            p.with_cpu_s(cpu)
        });
        let plans: Vec<UavPlan> = plans.collect();
        if failure.is_some() {
            self.state = State::Failed;
            self.failure = failure;
        }
        plans
    }

    fn failure(&mut self) -> Option<String> {
        self.failure.take().map(|e| e.to_string())
    }

    fn complexity(&self) -> Complexity {
        let reported = match &self.state {
            State::Running(s) => s.complexity.clone(),
            _ => None,
        };
        reported.unwrap_or_else(|| Complexity {
            decision_vars: 0,
            constraints: 0,
            complexity: 0.0,
            expression: "not reported by the external planner".into(),
        })
    }
}

impl Drop for External {
    fn drop(&mut self) {
        if let State::Running(s) = &mut self.state {
            s.finish(ByeReason::Finished);
        }
    }
}
