//! Driver for profiling one UAV's NLP under callgrind (instruction counts are stable on a
//! loaded machine, wall times are not).
//!
//! ```sh
//! cargo build --release -p planners --example eval_profile
//! valgrind --tool=callgrind target/release/examples/eval_profile gradient 1000
//! ```
//!
//! Modes: `value N`, `gradient N`, `hessian N` — N evaluations of the objective with that
//! `Need` on the paper instance step00200_uav1 (among the obstacles) at its warm start;
//! `solve N` — N native solves of each of the 36 paper instances; `stats` — per-solve
//! iterations and evaluations of the native backend on the 36 instances (split into
//! curvature evaluations and value-only line-search evaluations). Instructions per
//! evaluation = (Ir(N) − Ir(0)) / N.

use planners::cost::Need;
use planners::nlp::objective::{evaluate, Workspace};
use planners::nlp::solve::{cold_start, UavNlp};
use planners::nlp::Instance;
use planners::solver::{Backend, Native, Settings};
use std::hint::black_box;
use std::path::Path;

fn instances() -> Vec<(String, Instance)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/paper_3uav_instances");
    let mut files: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).collect();
    files.sort();
    files.into_iter().map(|f| (f.file_name().unwrap().to_string_lossy().into_owned(), Instance::load(&f).unwrap())).collect()
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let mode = args.get(1).map(String::as_str).unwrap_or("stats");
    let n: usize = args.get(2).map(|s| s.parse().expect("count")).unwrap_or(1);
    let all = instances();
    match mode {
        "value" | "gradient" | "hessian" => {
            let need = match mode {
                "value" => Need::Value,
                "gradient" => Need::Gradient,
                _ => Need::Hessian,
            };
            let inst = &all.iter().find(|(f, _)| f == "step00200_uav1.json").unwrap().1;
            let mut ws = Workspace::for_instance(inst);
            let x = inst.warm_start.clone().unwrap_or_else(|| cold_start(inst));
            let mut s = 0.0;
            for _ in 0..n {
                s += evaluate(inst, black_box(&x), need, &mut ws);
            }
            println!("{mode} × {n}: {s:e}");
        }
        "solve" => {
            let mut setups: Vec<_> = all
                .iter()
                .map(|(_, inst)| (inst, Workspace::for_instance(inst), Native::new(inst.params.dim(), Settings::default())))
                .collect();
            let mut evals = 0u64;
            for _ in 0..n {
                for (inst, ws, backend) in &mut setups {
                    let mut x = inst.warm_start.clone().unwrap_or_else(|| cold_start(inst));
                    evals += backend.solve(&mut UavNlp { inst, ws }, &mut x).evaluations as u64;
                }
            }
            println!("solve × {n} × 36: {evals} evaluations");
        }
        _ => {
            let (mut tot_e, mut tot_i, mut tot_h) = (0u64, 0u64, 0u64);
            let mut evals = Vec::new();
            println!("instance                iterations  evaluations  curvature  value-only  objective");
            for (name, inst) in &all {
                let mut ws = Workspace::for_instance(inst);
                let mut backend = Native::new(inst.params.dim(), Settings::default());
                let mut x = inst.warm_start.clone().unwrap_or_else(|| cold_start(inst));
                let before = ws.evaluations;
                let r = backend.solve(&mut UavNlp { inst, ws: &mut ws }, &mut x);
                assert_eq!(ws.evaluations - before, r.evaluations as u64);
                // One curvature evaluation at the start and one per accepted step.
                let curv = r.iterations + 1;
                let f = evaluate(inst, &x, Need::Value, &mut ws);
                println!("{name:22} {:10} {:12} {:10} {:11} {f:.12e}", r.iterations, r.evaluations, curv, r.evaluations - curv);
                tot_e += r.evaluations as u64;
                tot_i += r.iterations as u64;
                tot_h += curv as u64;
                evals.push(r.evaluations);
            }
            evals.sort();
            let k = all.len() as f64;
            println!(
                "mean: {:.2} iterations, {:.2} evaluations ({:.2} curvature, {:.2} value-only); median evaluations {}, max {}",
                tot_i as f64 / k,
                tot_e as f64 / k,
                tot_h as f64 / k,
                (tot_e - tot_h) as f64 / k,
                evals[evals.len() / 2],
                evals.last().unwrap()
            );
        }
    }
}
