//! Shared set-up of the criterion benches: scenario files, the runner's first observation,
//! planners from the registry, and DNMPC instances at three phases of the paper flight for any
//! number of segments M.

#![allow(dead_code)]

use planners::geometry::horizontal_distance;
use planners::nlp::Instance;
use planners::obstacle::{snapshots, Obstacle, ObstacleSnapshot};
use planners::trajectory::Trajectory;
use planners::{Complexity, NeighbourInfo, Observation, Planner, Scenario, UavPlan, UavState};
use sim::runner::{run, Quiet, RunOptions};
use std::path::Path;

pub const DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../planners/tests/data/paper_3uav_instances");

/// The three phases of the paper flight and the step (Δ = 0.04 s) each is taken at: the cold
/// start at t = 0 (hover broadcasts), among the obstacles (t = 8 s), near the targets (t = 20 s).
pub const PHASES: [(&str, usize); 3] = [("start", 0), ("obstacles", 200), ("targets", 500)];

/// A scenario of `experiments/scenarios`.
pub fn scenario(name: &str) -> Scenario {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../experiments/scenarios").join(name);
    Scenario::load(&file).expect("scenario loads")
}

/// A checked-in M = 2 instance of the paper run.
pub fn load(step: usize, uav: usize) -> Instance {
    Instance::load(&Path::new(DATA).join(format!("step{step:05}_uav{uav}.json"))).expect("instance")
}

/// A planner from the registry with the given parameter table (TOML text).
pub fn planner(kind: &str, s: &Scenario, params: &str) -> Box<dyn Planner> {
    let table: toml::Table = toml::from_str(params).expect("params");
    sim::registry::planner(kind, s, &table).expect("planner builds")
}

/// The runner's observation at t = 0: obstacle snapshots, hover broadcasts of every other UAV.
pub struct FirstObservation {
    pub states: Vec<UavState>,
    pub obstacles: Vec<ObstacleSnapshot>,
    pub neighbours: Vec<Vec<NeighbourInfo>>,
}

impl FirstObservation {
    pub fn new(s: &Scenario) -> Self {
        let n = s.n_uavs();
        let states: Vec<UavState> = s.uavs.iter().map(|u| UavState { p: u.position, v: u.velocity }).collect();
        let obstacles: Vec<Obstacle> = s.obstacles.iter().map(Obstacle::from_spec).collect();
        let hover: Vec<Trajectory> = states.iter().map(|st| Trajectory::hover(st.p, st.v, s.horizon.stages, s.stage_step_s())).collect();
        let neighbours = (0..n)
            .map(|i| {
                (0..n)
                    .filter(|&j| j != i)
                    .map(|j| NeighbourInfo { id: j, trajectory: std::sync::Arc::new(hover[j].clone()), age_s: 0.0 })
                    .collect()
            })
            .collect();
        Self { states, obstacles: snapshots(&obstacles, 0.0), neighbours }
    }

    pub fn get(&self) -> Observation<'_> {
        Observation { step: 0, time_s: 0.0, states: &self.states, obstacles: &self.obstacles, neighbours: &self.neighbours }
    }
}

/// Delegates to a planner and keeps UAV `uav`'s NLP instance at the given steps (the last
/// step flown stands in for a step the flight did not reach).
struct Recorder<'a> {
    inner: &'a mut dyn Planner,
    uav: usize,
    steps: Vec<usize>,
    step: usize,
    kept: Vec<Option<Instance>>,
    last: Option<Instance>,
}

impl Planner for Recorder<'_> {
    fn plan(&mut self, obs: &Observation<'_>) -> Vec<UavPlan> {
        let plans = self.inner.plan(obs);
        let inst: Instance = serde_json::from_value(self.inner.last_instances().swap_remove(self.uav)).expect("instance JSON");
        if let Some(k) = self.steps.iter().position(|&s| s == self.step) {
            self.kept[k] = Some(inst.clone());
        }
        self.last = Some(inst);
        self.step += 1;
        plans
    }
    fn complexity(&self) -> Complexity {
        self.inner.complexity()
    }
}

/// UAV 1's DNMPC instances at [`PHASES`] of the paper flight flown with M segments (the
/// closed loop of `sim::runner::run`, DNMPC with default parameters), with each one's
/// distance to the nearest obstacle axis and to its target, for the record.
pub fn paper_instances(segments: usize) -> Vec<(&'static str, Instance)> {
    let mut s = scenario("paper_3uav.toml");
    s.horizon.segments = segments;
    let last_step = PHASES.iter().map(|p| p.1).max().unwrap();
    s.termination.time_cap_s = (last_step as f64 + 0.5) * s.horizon.control_period_s;
    let mut dnmpc = planner("dnmpc", &s, "");
    dnmpc.keep_instances(true);
    let mut rec = Recorder {
        inner: dnmpc.as_mut(),
        uav: 1,
        steps: PHASES.iter().map(|p| p.1).collect(),
        step: 0,
        kept: vec![None; PHASES.len()],
        last: None,
    };
    run(&s, &mut rec, "dnmpc", &RunOptions::default(), &mut Quiet).expect("flight");
    let last = rec.last.take().expect("at least one step");
    PHASES
        .iter()
        .zip(rec.kept)
        .map(|(&(phase, _), inst)| {
            let inst = inst.unwrap_or_else(|| last.clone());
            describe(phase, segments, &inst);
            (phase, inst)
        })
        .collect()
}

/// One line on stderr: where the instance's UAV is.
pub fn describe(phase: &str, segments: usize, inst: &Instance) {
    let d_obs = inst.obstacles.iter().map(|o| horizontal_distance(&inst.state.p, &o.center)).fold(f64::INFINITY, f64::min);
    let d_tgt = (inst.state.p - inst.target.p).norm();
    eprintln!("M = {segments:2} {phase:9}: obstacle axis {d_obs:.2} m, target {d_tgt:.2} m, warm start {}", inst.warm_start.is_some());
}
