//! Property test: randomly mutated scenario files give an error or a valid run, never a panic.

use planners::Scenario;
use proptest::prelude::*;
use sim::runner::{run, Quiet, RunOptions};
use std::path::Path;

const PAPER: &str = include_str!("../experiments/scenarios/paper_3uav.toml");

#[derive(Debug, Clone)]
enum Mutation {
    DeleteLine(usize),
    /// Replace the k-th number with a replacement token.
    Number(usize, &'static str),
}

fn mutate(text: &str, muts: &[Mutation]) -> String {
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    for m in muts {
        match m {
            Mutation::DeleteLine(k) => {
                if !lines.is_empty() {
                    let k = k % lines.len();
                    lines.remove(k);
                }
            }
            Mutation::Number(k, rep) => {
                let joined = lines.join("\n");
                let spans: Vec<(usize, usize)> = number_spans(&joined);
                if spans.is_empty() {
                    continue;
                }
                let (a, b) = spans[k % spans.len()];
                let s = format!("{}{}{}", &joined[..a], rep, &joined[b..]);
                lines = s.lines().map(String::from).collect();
            }
        }
    }
    lines.join("\n")
}

/// Byte spans of numeric literals outside comments.
fn number_spans(s: &str) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut offset = 0;
    for line in s.split('\n') {
        let code = line.split('#').next().unwrap_or("");
        let bytes = code.as_bytes();
        let mut i = 0;
        while i < bytes.len() {
            let c = bytes[i];
            let starts = c.is_ascii_digit() || (c == b'-' && i + 1 < bytes.len() && bytes[i + 1].is_ascii_digit());
            let prev_ok = i == 0 || !(bytes[i - 1].is_ascii_alphanumeric() || bytes[i - 1] == b'_');
            if starts && prev_ok {
                let j = i + 1 + bytes[i + 1..].iter().take_while(|b| b.is_ascii_digit() || matches!(b, b'.' | b'e' | b'-' | b'+')).count();
                out.push((offset + i, offset + j));
                i = j;
            } else {
                i += 1;
            }
        }
        offset += line.len() + 1;
    }
    out
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (0usize..200).prop_map(Mutation::DeleteLine),
        (
            0usize..400,
            prop::sample::select(vec!["nan", "inf", "-inf", "1e300", "-1e300", "-5", "0", "3", "\"x\"", "[1, 2]", "true", "1e-300"])
        )
            .prop_map(|(k, r)| Mutation::Number(k, r)),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, failure_persistence: None, .. ProptestConfig::default() })]

    #[test]
    fn mutated_scenarios_error_or_run(muts in prop::collection::vec(mutation(), 1..4)) {
        let text = mutate(PAPER, &muts);
        match Scenario::from_toml_str(Path::new("mutated.toml"), &text) {
            Err(e) => {
                let msg = e.to_string();
                prop_assert!(msg.starts_with("mutated.toml"), "error without the file name: {msg}");
            }
            Ok(mut s) => {
                // A valid scenario must fly; cap it short to keep the test quick.
                s.termination.time_cap_s = s.termination.time_cap_s.min(20.0 * s.horizon.control_period_s);
                let mut p = sim::registry::planner("dnmpc", &s, &toml::Table::new()).unwrap();
                let rec = run(&s, p.as_mut(), "dnmpc", &RunOptions::default(), &mut Quiet).unwrap();
                prop_assert!(rec.records.iter().all(|r| r.input.iter().all(|x| x.is_finite())));
            }
        }
    }
}

#[test]
fn the_mutator_finds_the_numbers() {
    assert!(number_spans("a = 1.5\nb = [-0.4, 2e8] # 7\nbeta1 = 3").len() == 4);
    assert_eq!(mutate("x = 1\ny = 2", &[Mutation::Number(1, "nan")]), "x = 1\ny = nan");
}
