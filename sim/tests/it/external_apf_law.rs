//! The Python APF example (examples/external/apf_planner.py) computes the Rust `apf` law: on
//! many observations — UAVs near obstacles and each other, a moving obstacle, neighbours
//! broadcasting curved, aged trajectories — its inputs and predictions equal the Rust ones.

use planners::apf::{backup, ApfParams, Envelope};
use planners::obstacle::{snapshots, Obstacle};
use planners::planner::{NeighbourInfo, Observation, UavState};
use planners::trajectory::Trajectory;
use planners::{Scenario, Vec3};
use sim::external::messages::{Hello, ScenarioConstants, Software, PROTOCOL_VERSION};
use sim::external::process::Spawn;
use sim::external::{Session, Timeouts};
use std::path::Path;
use std::time::Duration;

/// A small deterministic generator (no rand dependency in `sim`).
struct Lcg(u64);
impl Lcg {
    fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn sym(&mut self, s: f64) -> f64 {
        (2.0 * self.unit() - 1.0) * s
    }
    fn v3(&mut self, s: f64) -> Vec3 {
        Vec3::new(self.sym(s), self.sym(s), self.sym(s))
    }
}

#[test]
fn python_apf_law_equals_the_rust_law() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let s = Scenario::load(&root.join("experiments/scenarios/paper_3uav_moving.toml")).unwrap();
    let hello = Hello {
        protocol: PROTOCOL_VERSION,
        harness: Software { name: "swarmbench".into(), version: "test".into() },
        label: "apf_py".into(),
        scenario: ScenarioConstants::from_scenario(&s),
        params: serde_json::json!({}),
    };
    let spawn = Spawn {
        command: vec!["python3".into(), "examples/external/apf_planner.py".into()],
        cwd: root.clone(),
        env: Default::default(),
        stderr_log: None,
    };
    let t = Duration::from_secs(30);
    let mut py = Session::start("apf_py", &spawn, hello, Timeouts { startup: t, step: t }).unwrap();
    let prm = ApfParams::default();
    let env = Envelope::from_scenario(&s);
    let targets: Vec<UavState> = s.uavs.iter().map(|u| UavState { p: u.target_position, v: u.target_velocity }).collect();
    let obstacles: Vec<Obstacle> = s.obstacles.iter().map(Obstacle::from_spec).collect();
    let h = s.stage_step_s();
    let n = s.n_uavs();
    let mut rng = Lcg(7);
    let (mut worst, mut compared) = (0.0f64, 0usize);
    for step in 0..200 {
        let t = step as f64 * 0.137;
        // UAVs around the obstacle field, some close to an axis or to each other.
        let states: Vec<UavState> = (0..n)
            .map(|i| {
                let o = &s.obstacles[(step + i) % s.obstacles.len()];
                let r = o.radius + rng.unit() * 0.4;
                let th = rng.sym(std::f64::consts::PI);
                let p = Vec3::new(o.center[0] + r * th.cos(), o.center[1] + r * th.sin(), 1.0 + rng.sym(0.3));
                UavState { p, v: rng.v3(0.45) }
            })
            .collect();
        let snaps = snapshots(&obstacles, t);
        let neighbours: Vec<Vec<NeighbourInfo>> = (0..n)
            .map(|i| {
                (0..n)
                    .filter(|&j| j != i)
                    .map(|j| {
                        let a = (0..s.horizon.stages).map(|_| rng.v3(0.5)).collect();
                        let tr = Trajectory::rollout(states[j].p, states[j].v, a, h);
                        let age_s = if rng.unit() < 0.5 { 0.0 } else { rng.unit() * 0.3 };
                        NeighbourInfo { id: j, trajectory: tr.aged(age_s).into(), age_s }
                    })
                    .collect()
            })
            .collect();
        let obs = Observation { step, time_s: t, states: &states, obstacles: &snaps, neighbours: &neighbours };
        let got = py.step(&obs).unwrap();
        for (i, plan) in got.plans.iter().enumerate() {
            let (input, pred) = backup(&obs, i, &targets[i], &env, &s.horizon, &prm);
            let d = |a: &Vec3, b: &Vec3| (a - b).amax();
            worst = worst.max(d(&input, &plan.input));
            for q in 0..=s.horizon.stages {
                worst = worst.max(d(&pred.p[q], &plan.prediction.p[q])).max(d(&pred.v[q], &plan.prediction.v[q]));
            }
            for q in 0..s.horizon.stages {
                worst = worst.max(d(&pred.a[q], &plan.prediction.a[q]));
            }
            compared += 1;
        }
    }
    eprintln!("python vs rust APF law: {compared} plans, largest difference {worst:e}");
    assert!(worst <= 1e-12, "largest difference {worst:e}");
}
