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
                .map(|j| NeighbourInfo {
                    id: j,
                    trajectory: Trajectory::hover(states[j].p, states[j].v, s.horizon.stages, h).into(),
                    age_s: 0.0,
                })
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

/// Whether `pid` is gone or a zombie (a killed orphan waits for init to reap it).
fn dead(pid: u32) -> bool {
    match std::fs::read_to_string(format!("/proc/{pid}/stat")) {
        Err(_) => true,
        Ok(stat) => stat.rsplit(')').next().is_some_and(|rest| rest.trim_start().starts_with('Z')),
    }
}

/// Waits up to `limit` for the fixture's pid file; returns the grandchild's pid.
fn read_pid(path: &Path, limit: Duration) -> u32 {
    let t0 = Instant::now();
    loop {
        if let Ok(s) = std::fs::read_to_string(path) {
            return s.split_whitespace().last().unwrap().parse().unwrap();
        }
        assert!(t0.elapsed() < limit, "{} never appeared", path.display());
        std::thread::sleep(Duration::from_millis(10));
    }
}

/// Step `k`'s observation of `n` hovering UAVs in a row, every one hearing every other.
fn many_uavs(n: usize, stages: usize, h: f64) -> (Vec<UavState>, Vec<Vec<NeighbourInfo>>) {
    let states: Vec<UavState> =
        (0..n).map(|i| UavState { p: planners::Vec3::new(i as f64, 0.0, 1.0), v: planners::Vec3::zeros() }).collect();
    let neighbours = (0..n)
        .map(|i| {
            (0..n)
                .filter(|&j| j != i)
                .map(|j| NeighbourInfo { id: j, trajectory: Trajectory::hover(states[j].p, states[j].v, stages, h).into(), age_s: 0.0 })
                .collect()
        })
        .collect();
    (states, neighbours)
}

#[test]
fn a_planner_that_never_reads_is_killed_at_the_startup_deadline() {
    // Hello for 60 UAVs exceeds the 64 KiB pipe buffer, so the write itself blocks.
    let mut big = scenario();
    let one = big.uavs[0].clone();
    big.uavs = vec![one; 2000];
    let hello = hello(&big);
    let t0 = Instant::now();
    let e = Session::start("faulty", &spawn("deaf"), hello, Timeouts { startup: Duration::from_millis(500), step: TIMEOUTS.step })
        .err()
        .expect("a deaf planner cannot start");
    assert_eq!(e.phase, Phase::Hello);
    assert!(matches!(e.fault, Fault::NotReading { .. }), "{e}");
    assert!(e.to_string().contains("not reading its input") && e.to_string().contains("`faulty`"), "{e}");
    assert!(t0.elapsed() < Duration::from_secs(10), "{:?}", t0.elapsed());
}

#[test]
fn a_planner_that_stops_reading_is_killed_at_the_step_deadline() {
    let s = scenario();
    let timeouts = Timeouts { startup: Duration::from_secs(20), step: Duration::from_millis(500) };
    let mut session = Session::start("faulty", &spawn("stop_reading"), hello(&s), timeouts).unwrap();
    let pid = session.process_id().unwrap();
    let h = s.stage_step_s();
    let snaps = snapshots(&s.obstacles.iter().map(Obstacle::from_spec).collect::<Vec<_>>(), 0.0);
    let (few, few_nb) = many_uavs(3, s.horizon.stages, h);
    session.step(&Observation { step: 0, time_s: 0.0, states: &few, obstacles: &snaps, neighbours: &few_nb }).unwrap();
    // Step 1's request for 60 UAVs is megabytes: it cannot all go into the pipe.
    let (states, neighbours) = many_uavs(60, s.horizon.stages, h);
    let t0 = Instant::now();
    let e = session.step(&Observation { step: 1, time_s: 0.04, states: &states, obstacles: &snaps, neighbours: &neighbours }).unwrap_err();
    assert_eq!(e.phase, Phase::Step(1));
    assert!(matches!(e.fault, Fault::NotReading { seconds, .. } if seconds == 0.5), "{e}");
    assert!(e.to_string().contains("external planner `faulty` at step 1: not reading its input"), "{e}");
    assert!(t0.elapsed() < Duration::from_secs(10), "{:?}", t0.elapsed());
    assert!(dead(pid), "process {pid} left behind");
}

fn with_pid_file(mode: &str, dir: &Path) -> (Spawn, PathBuf) {
    let file = dir.join(format!("{mode}.pid"));
    let mut sp = spawn(mode);
    sp.env.insert("GRANDCHILD_PID_FILE".into(), file.display().to_string());
    (sp, file)
}

#[test]
fn grandchildren_die_with_the_planner_in_its_group_or_out_of_it() {
    let d = tempfile::tempdir().unwrap();
    for mode in ["grandchild", "detached_grandchild"] {
        let (sp, file) = with_pid_file(mode, d.path());
        let s = scenario();
        let session = Session::start("faulty", &sp, hello(&s), TIMEOUTS).unwrap();
        let pid = session.process_id().unwrap();
        let grandchild = read_pid(&file, Duration::from_secs(10));
        assert!(!dead(grandchild), "{mode}: the fixture's grandchild is not running");
        drop(session);
        let t0 = Instant::now();
        while !(dead(pid) && dead(grandchild)) && t0.elapsed() < Duration::from_secs(5) {
            std::thread::sleep(Duration::from_millis(10));
        }
        assert!(dead(pid), "{mode}: planner {pid} survived");
        assert!(dead(grandchild), "{mode}: grandchild {grandchild} survived its planner");
    }
}

#[test]
fn a_real_exit_is_reported_as_an_exit_while_a_grandchild_holds_stdout() {
    let d = tempfile::tempdir().unwrap();
    let (sp, file) = with_pid_file("exit_with_grandchild", d.path());
    let s = scenario();
    let mut session = Session::start("faulty", &sp, hello(&s), TIMEOUTS).unwrap();
    let (states, nb) = many_uavs(3, s.horizon.stages, s.stage_step_s());
    let snaps = snapshots(&s.obstacles.iter().map(Obstacle::from_spec).collect::<Vec<_>>(), 0.0);
    session.step(&Observation { step: 0, time_s: 0.0, states: &states, obstacles: &snaps, neighbours: &nb }).unwrap();
    let t0 = Instant::now();
    let e = session.step(&Observation { step: 1, time_s: 0.04, states: &states, obstacles: &snaps, neighbours: &nb }).unwrap_err();
    assert!(matches!(&e.fault, Fault::Exited { status } if status.contains("exit status: 3")), "{e}");
    assert!(t0.elapsed() < Duration::from_secs(5), "the exit took {:?} to notice (timeout_s is 20 s)", t0.elapsed());
    let grandchild = read_pid(&file, Duration::from_secs(5));
    let t0 = Instant::now();
    while !dead(grandchild) && t0.elapsed() < Duration::from_secs(5) {
        std::thread::sleep(Duration::from_millis(10));
    }
    assert!(dead(grandchild), "grandchild {grandchild} survived");
}

#[test]
fn the_stderr_log_keeps_head_and_tail_and_notes_the_cut() {
    use sim::external::process::{LOG_HEAD_BYTES, LOG_TAIL_BYTES};
    let d = tempfile::tempdir().unwrap();
    let log = d.path().join("external.stderr.log");
    let mut sp = spawn("spew");
    sp.stderr_log = Some(log.clone());
    sp.env.insert("SPEW_BYTES".into(), (20 << 20).to_string());
    let s = scenario();
    let mut session = Session::start("faulty", &sp, hello(&s), TIMEOUTS).unwrap();
    let (states, nb) = many_uavs(3, s.horizon.stages, s.stage_step_s());
    let snaps = snapshots(&s.obstacles.iter().map(Obstacle::from_spec).collect::<Vec<_>>(), 0.0);
    for step in 0..2 {
        session.step(&Observation { step, time_s: 0.04 * step as f64, states: &states, obstacles: &snaps, neighbours: &nb }).unwrap();
    }
    drop(session);
    let text = std::fs::read_to_string(&log).unwrap();
    assert!(text.len() <= LOG_HEAD_BYTES + LOG_TAIL_BYTES + 200, "log of {} bytes", text.len());
    assert!(text.starts_with("FIRST-LINE\n") && text.ends_with("LAST-LINE\n"), "head or tail lost");
    assert!(text.contains("bytes of stderr cut here"), "no note of the cut");
}

#[test]
fn an_absurd_solve_time_is_refused() {
    let e = fault_at_step_1("huge_solve_time");
    assert!(e.to_string().contains("uavs[0].solve_time_s") && e.to_string().contains("1e300"), "{e}");
}

#[test]
fn timeouts_of_any_size_are_range_checked_without_panicking() {
    let s = scenario();
    let ctx = planners::BuildContext { base_dir: Path::new(env!("CARGO_MANIFEST_DIR")).join("tests"), run_dir: None, allow_external: true };
    for (field, value) in [
        ("timeout_s", "1e300"),
        ("timeout_s", "inf"),
        ("startup_timeout_s", "1.9e19"),
        ("timeout_s", "-1"),
        ("timeout_s", "nan"),
        ("timeout_s", "0"),
    ] {
        let table: toml::Table =
            toml::from_str(&format!("command = [\"python3\", \"fixtures/fault_planner.py\", \"ok\"]\n{field} = {value}")).unwrap();
        let err = sim::registry::build("external", &s, &table, &ctx).err().unwrap_or_else(|| panic!("{field} = {value} accepted"));
        assert_eq!(err.field, field, "{field} = {value}: {err:?}");
    }
    let table: toml::Table = toml::from_str("command = [\"python3\", \"fixtures/fault_planner.py\", \"ok\"]\ntimeout_s = 86400").unwrap();
    assert!(sim::registry::build("external", &s, &table, &ctx).is_ok());
}
