//! `swarmbench report`: regenerates results/REPORT.md from the results folders — for each
//! experiment its figures, its table, the paper's corresponding figure or numbers, and whether
//! the paper's claim holds here, computed from the data ([`claims`]). Experiments that compare
//! with a paper table also get it beside their results (`table2.md`, `comparison.md`).
//!
//! REPORT opens with the "Paper claims" table ([`paper_claims`]): each checkable claim of the
//! paper once, its verdict on the paper's own layout beside its verdict across the family
//! experiments that re-evaluate it, each linked to its section; every single-flight claim
//! that a family re-evaluates carries the family's verdict and a link to it, so the two never
//! stand apart. docs/reading-the-report.md explains how to read it.
//!
//! The Parquet tables of a results folder are not committed (`.gitignore`): a fresh clone has
//! the CSVs, figures and manifests only. Verdicts are computed from those: a section that needs
//! more than summary.csv reads a small committed table written from the Parquet tables when
//! they are there (Table 3's `per_uav_times.csv`, [`flight::prepare`]). A section that finds
//! its table absent ([`flight::tables_read`]) keeps its text from the previous REPORT.md,
//! marked as kept, rather than lose its verdict.

pub mod claims;
pub mod data;
pub mod family;
pub mod field;
pub mod flight;
pub mod flight_sensitivity;
pub mod paper_claims;
pub mod safety_table;
pub mod timing_claims;
pub mod words;

use crate::error::{Error, Result};
use crate::experiment::Experiment;
use crate::results::output::write_atomic;
use data::SummaryTable;
use std::path::Path;

/// The sections that follow the paper's own ([`paper_claims::PAPER`]) in this order, before the
/// other experiments, which follow alphabetically.
const AFTER_THE_PAPER: &[&str] = &["model_mismatch", "flight_sim_sensitivity", "packet_loss"];

/// Whether a file a manifest lists may be absent without making the folder partial: the
/// Parquet tables, which are not committed (the CSVs beside them are).
fn uncommitted(path: &str) -> bool {
    path.ends_with(".parquet")
}

/// The first line of a section kept from the previous REPORT.md (after its heading).
const KEPT: &str = "*Kept from the previous REPORT.md:";

/// The sections of a REPORT.md text by experiment name, each from its `## ` heading up to the
/// next.
fn sections(report: &str) -> std::collections::BTreeMap<String, String> {
    let starts: Vec<usize> = report.match_indices("\n## ").map(|(k, _)| k + 1).collect();
    starts
        .iter()
        .enumerate()
        .filter_map(|(k, &a)| {
            let text = &report[a..starts.get(k + 1).copied().unwrap_or(report.len())];
            let name = text.lines().next()?.strip_prefix("## ")?.trim();
            Some((name.to_string(), text.to_string()))
        })
        .collect()
}

/// A previous section, its old kept-note replaced by one saying why it is kept.
fn kept_section(previous: &str, why: &str) -> String {
    let (heading, body) = previous.split_once('\n').unwrap_or((previous, ""));
    let mut body = body.trim_start_matches('\n');
    if body.starts_with(KEPT) {
        body = body.split_once("\n\n").map_or("", |(_, b)| b);
    }
    format!("{heading}\n\n{KEPT} {why}.*\n\n{body}")
}

/// One experiment's section: its verdict, or the text that stands for it (no results,
/// partial results, kept from the previous report).
pub struct Section {
    pub name: String,
    dir: std::path::PathBuf,
    text: Option<String>,
    pub verdict: Option<claims::Verdict>,
}

impl Section {
    fn text(name: &str, text: String) -> Self {
        Self { name: name.to_string(), dir: std::path::PathBuf::new(), text: Some(text), verdict: None }
    }
}

/// What [`write_report`] wrote.
pub struct Written {
    /// The REPORT.md text.
    pub text: String,
    /// (experiment, why) of every section kept from the previous REPORT.md.
    pub kept: Vec<(String, String)>,
}

/// What a results folder holds.
enum Completeness {
    Missing,
    /// Why the folder cannot be trusted.
    Partial(String),
    Complete(SummaryTable),
}

/// Whether `dir` holds complete results: a manifest whose file list verifies, and (when the
/// experiment is known) one summary row per run of the experiment.
fn completeness(dir: &Path, expected_runs: Option<usize>) -> Completeness {
    if !dir.join("summary.csv").exists() && !dir.join("manifest.json").exists() {
        return Completeness::Missing;
    }
    if let Err(e) = crate::results::manifest::verify_results_allowing_absent(dir, uncommitted) {
        return Completeness::Partial(format!("the folder does not match its manifest ({e})"));
    }
    let t = match SummaryTable::read(&dir.join("summary.csv")) {
        Ok(t) => t,
        Err(e) => return Completeness::Partial(e.to_string()),
    };
    match expected_runs {
        Some(n) if t.height() != n => Completeness::Partial(format!("{} of the experiment's {n} runs", t.height())),
        _ => Completeness::Complete(t),
    }
}

/// The `size` a results folder's manifest records (`reproduce` where it records none).
fn results_size(dir: &Path) -> crate::experiment::Size {
    let full = std::fs::read_to_string(dir.join("manifest.json"))
        .ok()
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
        .is_some_and(|m| m.get("size").and_then(|s| s.as_str()) == Some("full"));
    if full {
        crate::experiment::Size::Full
    } else {
        crate::experiment::Size::Reproduce
    }
}

/// Writes `results/REPORT.md` (and the per-experiment comparison files); returns its text and
/// the sections kept from the previous one.
pub fn write_report(experiments_dir: &Path, results_dir: &Path) -> Result<Written> {
    let previous = sections(&std::fs::read_to_string(results_dir.join("REPORT.md")).unwrap_or_default());
    let mut kept = Vec::new();
    let mut exps: Vec<Experiment> = std::fs::read_dir(experiments_dir)
        .map_err(Error::io(format!("reading {}", experiments_dir.display())))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .map(|p| {
            // The set the results were flown at (`--full` or not) decides how many runs make them complete.
            let e = Experiment::load(&p)?;
            match results_size(&results_dir.join(&e.name)) {
                crate::experiment::Size::Full => Experiment::load_sized(&p, crate::experiment::Size::Full),
                crate::experiment::Size::Reproduce => Ok(e),
            }
            .map_err(Error::from)
        })
        .collect::<Result<_>>()?;
    let order = || paper_claims::PAPER.iter().chain(AFTER_THE_PAPER);
    let rank = |n: &str| order().position(|o| *o == n).unwrap_or(order().count());
    exps.sort_by(|a, b| (rank(&a.name), &a.name).cmp(&(rank(&b.name), &b.name)));
    // Only complete results count, for an experiment's own section and for every claim that
    // reads another experiment's table: a folder whose manifest does not verify, or that
    // holds fewer runs than its experiment has, is reported as partial and gets no verdict.
    let expected: std::collections::BTreeMap<String, usize> = exps.iter().map(|e| (e.name.clone(), e.runs.len())).collect();
    let status = |name: &str| completeness(&results_dir.join(name), expected.get(name).copied());
    let read = |name: &str| match status(name) {
        Completeness::Complete(t) => Some(t),
        _ => None,
    };
    let mut out = String::from(
        "# swarmbench report\n\nGenerated by `swarmbench report` from the folders in `results/` (each has its `manifest.json`: \
         code revision, machine, date). Every verdict below is computed from the data. Paper: Cui, Zeng & Li, Drones 2026, 10, 647; \
         readings of its formulas and scenario per `../shared/paper/ERRATA.md`. How to read it: `docs/reading-the-report.md`.\n\n",
    );
    // Every section first, so that the "Paper claims" table and the single-flight sections
    // can cite the family verdicts.
    let mut sections: Vec<Section> = Vec::new();
    for e in &exps {
        let dir = results_dir.join(&e.name);
        let t = match status(&e.name) {
            Completeness::Complete(t) => t,
            Completeness::Missing => {
                sections.push(Section::text(
                    &e.name,
                    format!("## {}\n\n{}\n\n*No results yet: run `swarmbench run {}`.*\n\n", e.name, e.description, e.file.display()),
                ));
                continue;
            }
            Completeness::Partial(why) => {
                sections.push(Section::text(
                    &e.name,
                    format!(
                        "## {}\n\n{}\n\n**Partial results, no verdict:** {why}. Rerun `swarmbench run {}`.\n\n",
                        e.name,
                        e.description,
                        e.file.display()
                    ),
                ));
                continue;
            }
        };
        flight::prepare(&e.name, &dir)?;
        let absent: Vec<&str> = flight::tables_read(&e.name).iter().copied().filter(|f| !dir.join(f).is_file()).collect();
        if !absent.is_empty() {
            let why = format!(
                "this section reads {} of `{}`, which this results folder lacks; \
                 `swarmbench run {}` writes it",
                absent.join(", "),
                e.name,
                e.file.display()
            );
            match previous.get(&e.name) {
                Some(text) => {
                    sections.push(Section::text(&e.name, kept_section(text, &why)));
                    kept.push((e.name.clone(), why));
                }
                None => sections.push(Section::text(&e.name, format!("## {}\n\n{}\n\n*No verdict: {why}.*\n\n", e.name, e.description))),
            }
            continue;
        }
        let sweep_column = e.sweep.as_ref().map(|s| s.column().to_string());
        let design = family::Design { population: e.family.as_ref().and_then(|f| f.family(&e.scenario).ok()).and_then(|f| f.size()) };
        let v = family::verdict(&e.name, &t, &design, sweep_column.as_deref())
            .or_else(|| flight::verdict(&e.name, &t, &dir))
            .or_else(|| flight_sensitivity::verdict(&e.name, &t))
            .unwrap_or_else(|| claims::verdict(&e.name, &t, &read));
        sections.push(Section { name: e.name.clone(), dir, text: None, verdict: Some(v) });
    }
    let family_claims: Vec<(String, claims::FamilyClaim)> = sections
        .iter()
        .filter_map(|s| s.verdict.as_ref().map(|v| (s, v)))
        .flat_map(|(s, v)| v.family.iter().map(move |f| (s.name.clone(), f.clone())))
        .collect();
    out += &paper_claims::table(&sections.iter().map(|s| (s.name.as_str(), s.verdict.as_ref())).collect::<Vec<_>>(), &family_claims);
    for sec in &sections {
        let Some(v) = &sec.verdict else {
            out += sec.text.as_deref().unwrap_or_default();
            continue;
        };
        let Some(e) = exps.iter().find(|e| e.name == sec.name) else { continue };
        let dir = &sec.dir;
        out += &format!("## {}\n\n{}\n\n**Paper.** {}\n\n", e.name, e.description, v.paper);
        let mut figures: Vec<String> = std::fs::read_dir(dir)
            .map(|rd| {
                rd.filter_map(|f| f.ok()).map(|f| f.file_name().to_string_lossy().into_owned()).filter(|f| f.ends_with(".png")).collect()
            })
            .unwrap_or_default();
        figures.sort();
        for f in &figures {
            out += &format!("![{f}]({}/{f})\n", e.name);
        }
        if !figures.is_empty() {
            out += "\n";
        }
        let lines: Vec<String> =
            v.claims.iter().enumerate().map(|(j, c)| paper_claims::with_family_link(&e.name, j, &c.text, &family_claims)).collect();
        if !v.comparison.is_empty() {
            out += &format!("{}\n", v.comparison);
            let file = if e.name == "table2" { "table2.md" } else { "comparison.md" };
            write_atomic(
                &dir.join(file),
                format!(
                    "# {} beside the paper\n\n{}\n\n{}\n\n{}\n",
                    e.name,
                    v.paper,
                    v.comparison,
                    lines.iter().map(|c| format!("- {c}")).collect::<Vec<_>>().join("\n")
                )
                .as_bytes(),
            )?;
        }
        if let Ok(md) = std::fs::read_to_string(dir.join("summary.md"))
            && let Some(table) = md.find("| planner")
        {
            out += &format!("<details><summary>summary table</summary>\n\n{}\n</details>\n\n", &md[table..]);
        }
        for c in &lines {
            out += &format!("- {c}\n");
        }
        out += "\n";
    }
    out += &field::section(&exps, &read);
    write_atomic(&results_dir.join("REPORT.md"), out.as_bytes())?;
    Ok(Written { text: out, kept })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_kept_section_says_why_once_however_often_it_is_kept() {
        let report = "# r\n\nintro\n\n## a\n\nA.\n\n- claim a\n\n## b\n\nB.\n\n- claim b\n\n";
        let s = sections(report);
        assert_eq!(s.keys().collect::<Vec<_>>(), ["a", "b"]);
        assert_eq!(s["a"], "## a\n\nA.\n\n- claim a\n\n");
        let once = kept_section(&s["a"], "why 1");
        assert_eq!(once, format!("## a\n\n{KEPT} why 1.*\n\nA.\n\n- claim a\n\n"));
        let twice = kept_section(&once, "why 2");
        assert_eq!(twice, format!("## a\n\n{KEPT} why 2.*\n\nA.\n\n- claim a\n\n"));
    }
}
