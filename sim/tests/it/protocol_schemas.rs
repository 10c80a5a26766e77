//! The JSON Schemas in sim/protocol/ describe the messages actually exchanged: the harness's
//! requests (serialized from real scenarios and observations) and the Python examples'
//! replies validate, and deliberately broken messages do not (so the check is not vacuous).
//!
//! The validator below implements the subset of JSON Schema 2020-12 the protocol's schemas
//! use (type, const, enum, properties, required, additionalProperties: false, items,
//! min/maxItems, minimum, oneOf, dependentRequired, $ref within and across the files); it
//! fails on any other keyword, so a schema cannot silently use one it ignores.

use planners::obstacle::{snapshots, Obstacle};
use planners::planner::{NeighbourInfo, Observation, UavState};
use planners::trajectory::Trajectory;
use planners::Scenario;
use serde_json::{json, Value};
use sim::external::messages::{Bye, ByeReason, Hello, NeighbourMsg, Request, ScenarioConstants, Software, StepRequest, PROTOCOL_VERSION};
use std::collections::HashMap;
use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

struct Schemas(HashMap<String, Value>);

impl Schemas {
    fn load() -> Self {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("protocol");
        let mut m = HashMap::new();
        for e in std::fs::read_dir(&dir).unwrap() {
            let p = e.unwrap().path();
            let v: Value = serde_json::from_str(&std::fs::read_to_string(&p).unwrap()).unwrap();
            m.insert(p.file_name().unwrap().to_string_lossy().into_owned(), v);
        }
        Self(m)
    }

    fn check(&self, file: &str, msg: &Value) -> Result<(), String> {
        self.validate(file, &self.0[file], msg, "")
    }

    fn resolve(&self, file: &str, r: &str) -> (String, &Value) {
        let (f, ptr) = r.split_once('#').unwrap();
        let f = if f.is_empty() { file.to_string() } else { f.to_string() };
        let doc = self.0.get(&f).unwrap_or_else(|| panic!("no schema {f}"));
        (f.clone(), doc.pointer(ptr).unwrap_or_else(|| panic!("no {ptr} in {f}")))
    }

    fn validate(&self, file: &str, s: &Value, v: &Value, at: &str) -> Result<(), String> {
        let s = s.as_object().unwrap();
        for (k, kw) in s {
            match k.as_str() {
                "$schema" | "$id" | "title" | "description" | "default" | "$defs" => {}
                "$ref" => {
                    let (f, sub) = self.resolve(file, kw.as_str().unwrap());
                    self.validate(&f, sub, v, at)?;
                }
                "type" => {
                    let types: Vec<&str> = match kw {
                        Value::String(t) => vec![t.as_str()],
                        Value::Array(ts) => ts.iter().map(|t| t.as_str().unwrap()).collect(),
                        _ => panic!("type"),
                    };
                    let ok = types.iter().any(|t| match *t {
                        "object" => v.is_object(),
                        "array" => v.is_array(),
                        "string" => v.is_string(),
                        "number" => v.is_number(),
                        "integer" => v.is_u64() || v.is_i64(),
                        "null" => v.is_null(),
                        "boolean" => v.is_boolean(),
                        t => panic!("type {t}"),
                    });
                    if !ok {
                        return Err(format!("{at}: expected {types:?}, got {v}"));
                    }
                }
                "const" if v != kw => return Err(format!("{at}: expected {kw}, got {v}")),
                "const" => {}
                "enum" if !kw.as_array().unwrap().contains(v) => {
                    return Err(format!("{at}: {v} not in {kw}"));
                }
                "enum" => {}
                "minimum" if v.as_f64().is_some_and(|x| x < kw.as_f64().unwrap()) => {
                    return Err(format!("{at}: {v} < {kw}"));
                }
                "minimum" => {}
                "required" => {
                    for r in kw.as_array().unwrap() {
                        if v.as_object().is_some_and(|o| !o.contains_key(r.as_str().unwrap())) {
                            return Err(format!("{at}: missing {r}"));
                        }
                    }
                }
                "dependentRequired" => {
                    if let Some(o) = v.as_object() {
                        for (key, needs) in kw.as_object().unwrap() {
                            for n in needs.as_array().unwrap() {
                                if o.contains_key(key) && !o.contains_key(n.as_str().unwrap()) {
                                    return Err(format!("{at}: {key} needs {n}"));
                                }
                            }
                        }
                    }
                }
                "properties" => {
                    if let Some(o) = v.as_object() {
                        for (key, sub) in kw.as_object().unwrap() {
                            if let Some(x) = o.get(key) {
                                self.validate(file, sub, x, &format!("{at}.{key}"))?;
                            }
                        }
                    }
                }
                "additionalProperties" => {
                    assert_eq!(kw, &Value::Bool(false));
                    let known = s["properties"].as_object().unwrap();
                    if let Some(extra) = v.as_object().and_then(|o| o.keys().find(|k| !known.contains_key(*k))) {
                        return Err(format!("{at}: unknown field {extra}"));
                    }
                }
                "items" => {
                    if let Some(a) = v.as_array() {
                        for (i, x) in a.iter().enumerate() {
                            self.validate(file, kw, x, &format!("{at}[{i}]"))?;
                        }
                    }
                }
                "minItems" if v.as_array().is_some_and(|a| (a.len() as u64) < kw.as_u64().unwrap()) => {
                    return Err(format!("{at}: too short"));
                }
                "maxItems" if v.as_array().is_some_and(|a| (a.len() as u64) > kw.as_u64().unwrap()) => {
                    return Err(format!("{at}: too long"));
                }
                "minItems" | "maxItems" => {}
                "oneOf" => {
                    let n = kw.as_array().unwrap().iter().filter(|sub| self.validate(file, sub, v, at).is_ok()).count();
                    if n != 1 {
                        return Err(format!("{at}: matches {n} of oneOf"));
                    }
                }
                other => panic!("schema keyword {other} not supported by this validator"),
            }
        }
        Ok(())
    }
}

fn hello(s: &Scenario) -> Value {
    let h = Hello {
        protocol: PROTOCOL_VERSION,
        harness: Software { name: "swarmbench".into(), version: "test".into() },
        label: "x".into(),
        scenario: ScenarioConstants::from_scenario(s),
        params: json!({}),
    };
    serde_json::to_value(Request::Hello(Box::new(h))).unwrap()
}

/// A step request at t = 0 with hover broadcasts, one of them aged.
fn step(s: &Scenario, k: usize) -> Value {
    let states: Vec<UavState> = s.uavs.iter().map(|u| UavState { p: u.position, v: u.velocity }).collect();
    let obstacles: Vec<Obstacle> = s.obstacles.iter().map(Obstacle::from_spec).collect();
    let snaps = snapshots(&obstacles, 1.0);
    let nbs: Vec<Vec<NeighbourInfo>> = (0..states.len())
        .map(|i| {
            (0..states.len())
                .filter(|&j| j != i)
                .map(|j| NeighbourInfo {
                    id: j,
                    trajectory: Trajectory::hover(states[j].p, states[j].v, s.horizon.stages, s.stage_step_s()).into(),
                    age_s: 0.01 * j as f64,
                })
                .collect()
        })
        .collect();
    let obs = Observation { step: k, time_s: k as f64 * 0.04, states: &states, obstacles: &snaps, neighbours: &nbs };
    let req = Request::Step(StepRequest {
        step: obs.step,
        time_s: obs.time_s,
        uavs: obs.states,
        obstacles: obs.obstacles,
        neighbours: nbs
            .iter()
            .map(|n| {
                n.iter()
                    .map(|nb| NeighbourMsg { id: nb.id, age_s: nb.age_s, p: &nb.trajectory.p, v: &nb.trajectory.v, a: &nb.trajectory.a })
                    .collect()
            })
            .collect(),
    });
    serde_json::to_value(req).unwrap()
}

fn scenario(name: &str) -> Scenario {
    Scenario::load(&root().join("experiments/scenarios").join(name)).unwrap()
}

#[test]
fn requests_match_their_schemas() {
    let sc = Schemas::load();
    for name in ["paper_3uav.toml", "paper_3uav_moving.toml", "scaling_n10.toml"] {
        let s = scenario(name);
        sc.check("hello.schema.json", &hello(&s)).unwrap_or_else(|e| panic!("{name}: {e}"));
        sc.check("step.schema.json", &step(&s, 3)).unwrap_or_else(|e| panic!("{name}: {e}"));
    }
    let moving = hello(&scenario("paper_3uav_moving.toml"));
    assert!(moving["scenario"]["obstacles"].as_array().unwrap().iter().any(|o| o["motion"]["kind"] == "back_and_forth"));
    assert_eq!(moving["scenario"]["horizon"]["stage_s"], json!(0.04));
    for reason in [ByeReason::Finished, ByeReason::Aborted] {
        sc.check("bye.schema.json", &serde_json::to_value(Request::Bye(Bye { reason })).unwrap()).unwrap();
    }
}

/// Sends `lines` to a Python example and returns its replies, one per line sent.
fn talk(script: &str, lines: &[Value]) -> Vec<Value> {
    let mut child = Command::new("python3")
        .arg(root().join("examples/external").join(script))
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let mut out = BufReader::new(child.stdout.take().unwrap());
    let mut replies = Vec::new();
    for l in lines {
        writeln!(stdin, "{l}").unwrap();
        stdin.flush().unwrap();
        let mut r = String::new();
        if out.read_line(&mut r).unwrap() == 0 {
            break;
        }
        replies.push(serde_json::from_str(&r).unwrap());
    }
    drop(stdin);
    child.wait().unwrap();
    replies
}

#[test]
fn the_examples_replies_match_their_schemas() {
    let sc = Schemas::load();
    let s = scenario("paper_3uav_moving.toml");
    for script in ["apf_planner.py", "template_planner.py"] {
        let r = talk(script, &[hello(&s), step(&s, 0), step(&s, 1)]);
        assert_eq!(r.len(), 3, "{script}");
        sc.check("hello_reply.schema.json", &r[0]).unwrap_or_else(|e| panic!("{script}: {e}"));
        sc.check("plan.schema.json", &r[1]).unwrap_or_else(|e| panic!("{script}: {e}"));
        sc.check("plan.schema.json", &r[2]).unwrap_or_else(|e| panic!("{script}: {e}"));
    }
    // An unknown parameter: the example answers with an error message.
    let mut h = hello(&s);
    h["params"] = json!({"no_such_gain": 1});
    let r = talk("apf_planner.py", &[h]);
    sc.check("error.schema.json", &r[0]).unwrap();
    assert!(r[0]["message"].as_str().unwrap().contains("no_such_gain"), "{}", r[0]);
}

#[test]
fn broken_messages_fail_the_schemas() {
    let sc = Schemas::load();
    let s = scenario("paper_3uav.toml");
    let r = talk("template_planner.py", &[hello(&s), step(&s, 0)]);
    let plan = &r[1];
    assert!(sc.check("plan.schema.json", plan).is_ok());
    let broken = |f: &dyn Fn(&mut Value)| {
        let mut p = plan.clone();
        f(&mut p);
        sc.check("plan.schema.json", &p)
    };
    assert!(broken(&|p| p["uavs"][0]["extra"] = json!(1)).unwrap_err().contains("unknown field extra"));
    assert!(broken(&|p| p["uavs"][0].as_object_mut().unwrap().remove("status").map(|_| ()).unwrap()).unwrap_err().contains("missing"));
    assert!(broken(&|p| p["uavs"][0]["input"] = json!([0.0, 1.0])).unwrap_err().contains("too short"));
    assert!(broken(&|p| p["uavs"][0]["status"] = json!("fine")).unwrap_err().contains("not in"));
    assert!(broken(&|p| p["uavs"][0]["prediction"]["p"] = json!([])).unwrap_err().contains("needs"));
    assert!(broken(&|p| p["type"] = json!("plans")).is_err());
    let mut h = hello(&s);
    h["scenario"]["horizon"]["stages"] = json!(2.5);
    assert!(sc.check("hello.schema.json", &h).is_err());
}

#[test]
fn the_status_enum_is_every_status_the_harness_accepts() {
    use planners::planner::SolveStatus::{self, *};
    // Every variant, guarded by an exhaustive match: a new status does not compile here until
    // it is listed, and then this test demands it in the schema.
    let all = [Converged, MaxIterations, Stalled, Stagnated, Failed, NoPath, Aborted];
    let _exhaustive = |s: SolveStatus| match s {
        Converged | MaxIterations | Stalled | Stagnated | Failed | NoPath | Aborted => (),
    };
    let sc = Schemas::load();
    let mut schema: Vec<&str> =
        sc.0["common.schema.json"]["$defs"]["status"]["enum"].as_array().unwrap().iter().map(|v| v.as_str().unwrap()).collect();
    let mut accepted: Vec<&str> = all.iter().map(|s| s.as_str()).collect();
    schema.sort_unstable();
    accepted.sort_unstable();
    assert_eq!(schema, accepted, "sim/protocol/common.schema.json's status enum differs from what the harness accepts");
    // The harness parses each of them from a reply, and a plan carrying it validates.
    let s = scenario("paper_3uav.toml");
    let plan = &talk("template_planner.py", &[hello(&s), step(&s, 0)])[1];
    for status in all {
        let parsed: SolveStatus = serde_json::from_value(json!(status.as_str())).unwrap();
        assert_eq!(parsed, status);
        let mut p = plan.clone();
        p["uavs"][0]["status"] = json!(status.as_str());
        sc.check("plan.schema.json", &p).unwrap_or_else(|e| panic!("{}: {e}", status.as_str()));
    }
}
