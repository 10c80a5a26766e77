//! Fault tests of the external-planner session: each misbehaviour gives its own clear error
//! (planner, step, what was wrong) and leaves no process behind.

use planners::obstacle::{snapshots, Obstacle};
use planners::planner::{NeighbourInfo, Observation, UavState};
use planners::trajectory::Trajectory;
use planners::Scenario;
use sim::external::messages::{Hello, ScenarioConstants, Software, PROTOCOL_VERSION};
use sim::external::process::Spawn;
use sim::external::{ExternalError, Fault, Phase, Session, Timeouts};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn scenario() -> Scenario {
    Scenario::load(&root().join("experiments/scenarios/paper_3uav.toml")).unwrap()
}

fn hello(s: &Scenario) -> Hello {
    Hello {
        protocol: PROTOCOL_VERSION,
        harness: Software { name: "swarmbench".into(), version: "test".into() },
        label: "faulty".into(),
        scenario: ScenarioConstants::from_scenario(s),
        params: serde_json::json!({}),
    }
}

fn spawn(mode: &str) -> Spawn {
    Spawn {
        command: vec!["python3".into(), "fixtures/fault_planner.py".into(), mode.into()],
        cwd: Path::new(env!("CARGO_MANIFEST_DIR")).join("tests"),
        env: Default::default(),
        stderr_log: None,
    }
}

const TIMEOUTS: Timeouts = Timeouts { startup: Duration::from_secs(20), step: Duration::from_secs(20) };

/// Whether the process `pid` still exists (a reaped child's /proc entry is gone).
fn alive(pid: u32) -> bool {
    Path::new(&format!("/proc/{pid}")).exists()
}

/// Runs steps 0, 1, 2 with hover broadcasts and returns the first error, with the program's id.
fn fly(mode: &str, timeouts: Timeouts) -> (Result<(), ExternalError>, Option<u32>) {
    let s = scenario();
    let mut session = match Session::start("faulty", &spawn(mode), hello(&s), timeouts) {
        Ok(x) => x,
        Err(e) => return (Err(e), None),
    };
    let pid = session.process_id();
    let states: Vec<UavState> = s.uavs.iter().map(|u| UavState { p: u.position, v: u.velocity }).collect();
    let obstacles: Vec<Obstacle> = s.obstacles.iter().map(Obstacle::from_spec).collect();
    let snaps = snapshots(&obstacles, 0.0);
    let h = s.stage_step_s();
    let neighbours: Vec<Vec<NeighbourInfo>> = (0..states.len())
        .map(|i| {
            (0..states.len())
                .filter(|&j| j != i)
                .map(|j| NeighbourInfo { id: j, trajectory: Trajectory::hover(states[j].p, states[j].v, s.horizon.stages, h), age_s: 0.0 })
                .collect()
        })
        .collect();
    for step in 0..3 {
        let obs = Observation { step, time_s: step as f64 * 0.04, states: &states, obstacles: &snaps, neighbours: &neighbours };
        if let Err(e) = session.step(&obs) {
            return (Err(e), pid);
        }
    }
    (Ok(()), pid)
}

fn fault_at_step_1(mode: &str) -> ExternalError {
    let (r, pid) = fly(mode, TIMEOUTS);
    let e = r.expect_err(mode);
    assert_eq!(e.phase, Phase::Step(1), "{e}");
    assert!(e.to_string().starts_with("external planner `faulty` at step 1: "), "{e}");
    assert!(!alive(pid.unwrap()), "{mode}: process {pid:?} left behind");
    e
}

#[test]
fn a_good_planner_flies_and_exits() {
    let (r, pid) = fly("ok", TIMEOUTS);
    r.unwrap();
    // The session was dropped at the end of `fly`: bye sent, program exited or killed.
    assert!(!alive(pid.unwrap()));
}

#[test]
fn crash_names_the_exit_and_shows_the_traceback() {
    let e = fault_at_step_1("crash");
    assert!(matches!(&e.fault, Fault::Exited { status } if status.contains("exit status: 1")), "{e}");
    assert!(e.stderr_tail.contains("RuntimeError: boom"), "{e}");
    assert!(e.to_string().contains("| RuntimeError: boom"), "{e}");
}

#[test]
fn garbage_is_quoted() {
    let e = fault_at_step_1("garbage");
    assert!(matches!(&e.fault, Fault::Garbage { excerpt, .. } if excerpt == "this is not json"), "{e}");
    assert!(e.to_string().contains("not JSON"), "{e}");
}

#[test]
fn timeout_kills_the_program() {
    let started = Instant::now();
    let (r, pid) = fly("timeout", Timeouts { startup: Duration::from_secs(20), step: Duration::from_millis(300) });
    let e = r.unwrap_err();
    assert_eq!(e.phase, Phase::Step(1));
    assert_eq!(e.fault, Fault::Timeout { seconds: 0.3 });
    assert!(e.to_string().contains("no reply within 0.3 s"), "{e}");
    assert!(!alive(pid.unwrap()));
    assert!(started.elapsed() < Duration::from_secs(15), "{:?}", started.elapsed());
}

#[test]
fn wrong_uav_count_is_named() {
    let e = fault_at_step_1("wrong_count");
    assert!(e.to_string().contains("`uavs` has 2 plans, expected one per UAV: 3"), "{e}");
}

#[test]
fn nan_is_refused_with_a_hint() {
    let e = fault_at_step_1("nan");
    assert!(matches!(e.fault, Fault::Garbage { .. }), "{e}");
    assert!(e.to_string().contains("JSON has no NaN or Infinity"), "{e}");
}

#[test]
fn a_reply_for_another_step_is_refused() {
    let e = fault_at_step_1("wrong_step");
    assert!(e.to_string().contains("`step` is 8, expected 1"), "{e}");
}

#[test]
fn a_reported_error_is_passed_on() {
    let e = fault_at_step_1("error");
    assert_eq!(e.fault, Fault::Reported("cannot plan: the solver is unlicensed".into()));
}

#[test]
fn exit_before_hello() {
    let (r, _) = fly("no_hello", TIMEOUTS);
    let e = r.unwrap_err();
    assert_eq!(e.phase, Phase::Hello);
    assert!(matches!(&e.fault, Fault::Exited { status } if status.contains("exit status: 4")), "{e}");
    assert!(e.stderr_tail.contains("exiting before hello"), "{e}");
}

#[test]
fn protocol_version_mismatch() {
    let (r, _) = fly("bad_version", TIMEOUTS);
    let e = r.unwrap_err();
    assert_eq!(e.phase, Phase::Hello);
    assert!(e.to_string().contains("protocol version 99, this harness speaks 1"), "{e}");
}

#[test]
fn missing_program() {
    let mut sp = spawn("ok");
    sp.command[0] = "./no-such-planner".into();
    let e = Session::start("faulty", &sp, hello(&scenario()), TIMEOUTS).err().unwrap();
    assert!(matches!(e.fault, Fault::Spawn(_)), "{e}");
    assert!(e.to_string().contains("no-such-planner"), "{e}");
}

#[test]
fn a_planner_ignoring_bye_is_killed() {
    let (r, pid) = fly("ignore_bye", TIMEOUTS);
    r.unwrap();
    assert!(!alive(pid.unwrap()));
}
