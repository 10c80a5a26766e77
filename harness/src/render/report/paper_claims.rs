//! The "Paper claims" table that opens REPORT: each checkable claim of the paper once, with
//! its verdict on the paper's own layout (the single-flight experiment) beside its verdict
//! on every family experiment that re-evaluates it ("holds on k of n", with an interval or
//! the census share), each linked to its section. And the link the other way: a
//! single-flight claim carries its family verdicts, so "yes" on one layout never stands
//! without "41 of 48" across them.

use super::claims::{FamilyClaim, Verdict};
use super::data::NO_DATA;
use super::family::statement;
use super::timing_claims::NOT_RESOLVED;

/// The single-flight experiments whose claims are the paper's, in the paper's order.
pub const PAPER: &[&str] = &[
    "paper_3uav",
    "sweep_m",
    "sweep_beta2",
    "disturbance",
    "moving_obstacle",
    "hybrid_astar_planar",
    "comm_delay",
    "five_uav_line",
    "table2",
    "flight_sim",
];

/// The markdown link to an experiment's section (its `## name` heading).
pub fn link(name: &str) -> String {
    format!("[{name}](#{name})")
}

/// The family verdicts on claim `index` of experiment `base`: (family experiment, verdict).
fn verdicts_of<'a>(base: &str, index: usize, family: &'a [(String, FamilyClaim)]) -> Vec<(&'a str, &'a str)> {
    family.iter().filter(|(_, f)| f.base == base && f.index == index).map(|(e, f)| (e.as_str(), f.verdict.as_str())).collect()
}

/// A single-flight claim's line with its family verdicts and links appended.
pub fn with_family_link(base: &str, index: usize, text: &str, family: &[(String, FamilyClaim)]) -> String {
    let v = verdicts_of(base, index, family);
    if v.is_empty() {
        return text.to_string();
    }
    let across: Vec<String> = v.iter().map(|(e, verdict)| format!("{verdict} ({})", link(e))).collect();
    format!("{text} Across the family: {}.", across.join("; "))
}

/// The verdict word of a single-flight claim: "yes", "no", "not resolved" (a timing
/// comparison whose interval straddles its threshold) or "no data".
fn word(text: &str, holds: Option<bool>) -> &'static str {
    match holds {
        Some(true) => "yes",
        Some(false) => "no",
        None if text.contains(&format!(": {NOT_RESOLVED}")) => NOT_RESOLVED,
        None => NO_DATA,
    }
}

/// Whether a claim line is a checkable claim (it has a verdict, or "no data" or "not
/// resolved" where one belongs), not a note of numbers.
fn checkable(text: &str, holds: Option<bool>) -> bool {
    holds.is_some() || text.contains(&format!(": {NO_DATA}")) || text.contains(&format!(": {NOT_RESOLVED}"))
}

/// The "Paper claims" section: one row per checkable claim of the [`PAPER`] experiments.
/// `sections` are (experiment, its verdict if the report computed one: `None` for missing or
/// partial results and for a section kept from the previous report).
pub fn table(sections: &[(&str, Option<&Verdict>)], family: &[(String, FamilyClaim)]) -> String {
    let mut out = format!(
        "## Paper claims\n\nEach checkable claim of the paper once: its verdict on the paper's own layout (the single flight) and across \
         the family experiments that fly it on many layouts (\"holds on k of n\"; a census of all layouts gives the exact share, a sample \
         its Wilson 95 % interval; a comparison of two planners reads first the layouts where both arrived). Links go to the sections.\n\n\
         The provenance column says whose words a row is: the paper's claim (its figure or table), or our reading of it where the \
         paper gives no threshold or we add one (\"ours\" in the claim).\n\n{}\n\n\
         | claim | whose words | on the paper's layout | across the family |\n|---|---|---|---|\n",
        super::words::PAIRED_READING
    );
    for name in PAPER {
        let v = match sections.iter().find(|(n, _)| n == name) {
            Some((_, Some(v))) => v,
            Some((_, None)) => {
                out += &format!("| {}: no verdict computed (see its section) | – | – | – |\n", link(name));
                continue;
            }
            None => continue,
        };
        for (j, c) in v.claims.iter().enumerate() {
            let fam = verdicts_of(name, j, family);
            if !checkable(&c.text, c.holds) && fam.is_empty() {
                continue;
            }
            let across = if fam.is_empty() {
                "– (no family experiment)".to_string()
            } else {
                fam.iter().map(|(e, verdict)| format!("{}: {verdict}", link(e))).collect::<Vec<_>>().join("; ")
            };
            out += &format!(
                "| {} | {} | {} ({}) | {} |\n",
                escape(statement(&c.text)),
                escape(&provenance(&v.paper, &c.text)),
                word(&c.text, c.holds),
                link(name),
                escape(&across)
            );
        }
    }
    out + "\n"
}

/// Whose words a claim is: "the paper's (Fig. 8)", or "ours, reading Fig. 8" for a claim that
/// says it is ours; the source is what the section's paper text names before its first colon.
fn provenance(paper: &str, claim: &str) -> String {
    let source = paper.split(':').next().filter(|s| s.len() <= 24 && !s.is_empty()).unwrap_or("the paper's text");
    if paper.starts_with("Beyond the paper") || paper.starts_with("(beyond the paper") {
        "ours (beyond the paper)".into()
    } else if claim.contains("(ours") {
        format!("ours, reading {source}")
    } else {
        format!("the paper's ({source})")
    }
}

/// A table cell's text with its pipes escaped.
fn escape(s: &str) -> String {
    s.replace('|', "\\|")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::report::claims::{holds, note};

    #[test]
    fn each_claim_once_with_both_verdicts_and_links() {
        let v = Verdict {
            paper: "Fig. 8: the claims.".into(),
            claims: vec![
                holds(true, |y| format!("Inter-UAV separation ≥ ξ_pr: {y} (min 0.5447 m).")),
                note("RMS formation errors: 0.2.".into()),
                holds(false, |y| format!("Cost within 10 %: {y}.")),
                holds(true, |y| format!("Within 2× (ours, a looser reading): {y}.")),
            ],
            ..Verdict::default()
        };
        let family = vec![(
            "family_paper_layouts".to_string(),
            FamilyClaim { base: "paper_3uav", index: 0, verdict: "holds on 41 of 48 layouts (85.42 %, census)".into() },
        )];
        let t = table(&[("paper_3uav", Some(&v)), ("table2", None)], &family);
        assert!(t.contains("| [table2](#table2): no verdict computed (see its section) | – | – | – |"), "{t}");
        assert!(t.contains(
            "| Inter-UAV separation ≥ ξ_pr | the paper's (Fig. 8) | yes ([paper_3uav](#paper_3uav)) | [family_paper_layouts](#family_paper_layouts): holds on 41 of 48 layouts (85.42 %, census) |"
        ), "{t}");
        assert!(
            t.contains("| Cost within 10 % | the paper's (Fig. 8) | no ([paper_3uav](#paper_3uav)) | – (no family experiment) |"),
            "{t}"
        );
        assert!(t.contains("| Within 2× (ours, a looser reading) | ours, reading Fig. 8 | yes"), "{t}");
        assert!(!t.contains("RMS formation"), "a note is not a claim: {t}");
        assert_eq!(t.matches("Inter-UAV separation").count(), 1, "each claim once");
        let line = with_family_link("paper_3uav", 0, &v.claims[0].text, &family);
        assert!(
            line.ends_with(
                "Across the family: holds on 41 of 48 layouts (85.42 %, census) ([family_paper_layouts](#family_paper_layouts))."
            ),
            "{line}"
        );
        assert_eq!(with_family_link("paper_3uav", 2, "x", &family), "x");
    }
}
