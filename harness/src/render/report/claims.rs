//! For each experiment: what the paper reports, and whether our data support it — every
//! sentence is computed from the experiment's summary table, none is written by hand. The
//! limits a claim is judged against come from the same summary: ξ_pr (min separation − its
//! margin), the obstacle clearance and the safety tolerance the runs were classified with
//! (`safety_tolerance_m`), so a claim and the run's outcome cannot use different lines.

use super::data::{fmt_num, list, mm, non_decreasing, non_increasing, yes, SummaryTable, NO_DATA};
use super::timing_claims::{at_least, at_most, basis, cost_clock, margin, wall_clock, Interval, Reading, NOT_RESOLVED};
use crate::columns::summary as S;
use crate::results::stats::paired::Better;

/// What the report says about one experiment.
#[derive(Debug, Default)]
pub struct Verdict {
    /// The paper's figure or numbers, in words.
    pub paper: String,
    /// Markdown tables comparing our numbers with the paper's.
    pub comparison: String,
    /// One sentence per claim, ending in the measured numbers.
    pub claims: Vec<Claim>,
    /// For a family experiment: its verdict on each claim of the single flights it
    /// re-evaluates (what the report's "Paper claims" table and the single-flight sections
    /// link to).
    pub family: Vec<FamilyClaim>,
}

/// A family's verdict on one claim of a single flight (the report's "Paper claims" table and
/// the single-flight sections link to it).
#[derive(Debug, Clone, PartialEq)]
pub struct FamilyClaim {
    /// The single-flight experiment and the claim's index in its verdict.
    pub base: &'static str,
    pub index: usize,
    /// The verdict in a few words: "holds on 41 of 48 layouts (85.42 %, census)".
    pub verdict: String,
}

/// One sentence of a verdict and, for a checkable claim, whether it holds. The flag is what a
/// scenario-family verdict counts: the same claim evaluated on every instance of the family
/// ("holds on k of n layouts", [`super::family`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Claim {
    pub text: String,
    pub holds: Option<bool>,
    /// The number the claim's verdict rests on (a ratio, a distance), so that a family
    /// verdict can give its median over the instances with an interval.
    pub measure: Option<Measure>,
}

/// The quantity behind a claim: what it is and its value on this flight.
#[derive(Debug, Clone, PartialEq)]
pub struct Measure {
    pub name: &'static str,
    pub value: f64,
    /// Set when the quantity is the ratio of two planners' values of one metric: a family
    /// verdict then reads it as a paired comparison (both arrived first, then all runs)
    /// rather than as a count of instances.
    pub pair: Option<Pair>,
}

/// Planner `a`'s value of `column` over planner `b`'s (b the reference: listed earlier in
/// the experiment, so that the ratio has the orientation of `paired.csv`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Pair {
    pub a: &'static str,
    pub b: &'static str,
    pub column: &'static str,
    /// Which direction of the metric is better.
    pub better: Better,
    /// The claim says A is at least as good as B (else B at least as good as A).
    pub a_claimed: bool,
}

impl Pair {
    /// Whether the claim holds on one pair of values: the claimed planner is not strictly
    /// beaten (a tie keeps a "≤" claim).
    pub fn holds_on(&self, a: f64, b: f64) -> bool {
        if self.a_claimed {
            !self.better.beats(b, a)
        } else {
            !self.better.beats(a, b)
        }
    }

    /// The claimed planner.
    pub fn claimed(&self) -> &'static str {
        if self.a_claimed {
            self.a
        } else {
            self.b
        }
    }
}

impl Claim {
    /// The claim with the number its verdict rests on.
    pub fn measured(self, name: &'static str, value: f64) -> Self {
        let c = Self { measure: Some(Measure { name, value, pair: None }), ..self };
        if value.is_finite() {
            c
        } else {
            c.no_data()
        }
    }

    /// The claim with the ratio of two planners it rests on.
    pub fn paired(self, name: &'static str, value: f64, pair: Pair) -> Self {
        let c = self.measured(name, value);
        let measure = c.measure.clone().map(|m| Measure { pair: Some(pair), ..m });
        Self { measure, ..c }
    }

    /// The claim without a verdict: its "yes" or "no" becomes "no data".
    fn no_data(self) -> Self {
        let text = match [": yes", ": no"].iter().filter_map(|w| self.text.find(w).map(|k| (k, w.len()))).min() {
            Some((k, len)) if !self.text[k..].starts_with(&format!(": {NO_DATA}")) => {
                format!("{}: {NO_DATA}{}", &self.text[..k], &self.text[k + len..])
            }
            _ => self.text,
        };
        Self { text, holds: None, ..self }
    }
}

impl std::fmt::Display for Claim {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.text)
    }
}

/// A checkable claim: `text` gets "yes" or "no" for `cond`.
/// A sentence that quotes a missing or non-finite number ("no data", `NaN`, `inf`) gets no
/// verdict: a comparison with it is no evidence either way.
pub fn holds(cond: bool, text: impl FnOnce(&str) -> String) -> Claim {
    let c = Claim { text: text(yes(cond)), holds: Some(cond), measure: None };
    let quotes_no_number = c.text.contains(NO_DATA) || c.text.split(|ch: char| !ch.is_alphanumeric()).any(|w| matches!(w, "inf" | "NaN"));
    if quotes_no_number {
        c.no_data()
    } else {
        c
    }
}

/// `c`, but with no verdict unless every value it rests on was measured (a planner absent from
/// the experiment gives NaN, and a comparison with NaN is no evidence either way).
pub fn known(values: &[f64], c: Claim) -> Claim {
    if values.iter().all(|v| v.is_finite()) {
        c
    } else {
        c.no_data()
    }
}

/// A claim with a three-way verdict: "yes" and "no" are checkable as usual; "not resolved"
/// carries no verdict (a family counts it as neither).
pub fn timing_claim(reading: Reading, values: &[f64], text: impl FnOnce(&str) -> String) -> Claim {
    if values.iter().any(|v| !v.is_finite()) {
        return known(values, holds(false, text));
    }
    match reading {
        Reading::Holds => holds(true, text),
        Reading::Fails => holds(false, text),
        Reading::NotResolved => note(text(NOT_RESOLVED)),
    }
}

/// A sentence that reports numbers without a verdict.
pub fn note(text: String) -> Claim {
    Claim { text, holds: None, measure: None }
}

/// "ξ_pr = 0.35 m" from the summary, or "ξ_pr" where it does not say.
pub fn xi_pr_text(t: &SummaryTable) -> String {
    let xi = t.xi_pr();
    if xi.is_finite() {
        format!("ξ_pr = {} m", fmt_num(xi))
    } else {
        "ξ_pr".into()
    }
}

/// The tolerance in words: "the 1 mm safety tolerance".
pub fn tolerance_text(tol: f64) -> String {
    format!("the {} safety tolerance", if tol.is_finite() { format!("{} mm", fmt_num(1e3 * tol)) } else { NO_DATA.into() })
}

/// `lead` ≥ ξ_pr on every run of `t`, within the runs' safety tolerance (the line their
/// outcome is drawn at), with the worst margin in mm.
pub fn separation_claim(t: &SummaryTable, lead: &str) -> Claim {
    let (m, tol) = (t.min_of(S::MIN_SEPARATION_MARGIN_M.name), t.tolerance());
    if !m.is_finite() || !tol.is_finite() {
        return note(format!("{lead} ≥ ξ_pr: {NO_DATA} (the summary lacks the separation margin or the safety tolerance)."))
            .measured("min separation − ξ_pr (mm)", f64::NAN);
    }
    let who = who_fails(t, S::SEPARATION_VIOLATION_DEPTH_M.name, S::SEPARATION_VIOLATION_DURATION_S.name, tol);
    holds(m >= -tol, |y| {
        format!(
            "{lead} ≥ {} (within {}): {y} (min {} m, {} from ξ_pr{who}).",
            xi_pr_text(t),
            tolerance_text(tol),
            fmt_num(t.min_of(S::MIN_INTER_UAV_DISTANCE.name)),
            mm(m)
        )
    })
    .measured("min separation − ξ_pr (mm)", 1e3 * m)
}

/// Every obstacle's safety radius kept on every run of `t`, within the safety tolerance;
/// `aside` (if not empty) follows the measured numbers.
pub fn obstacle_claim(t: &SummaryTable, lead: &str, aside: &str) -> Claim {
    let (c, tol) = (t.min_of(S::MIN_OBSTACLE_CLEARANCE.name), t.tolerance());
    if c == f64::INFINITY {
        return note(format!("{lead}: {NO_DATA} (no obstacles)."));
    }
    if !c.is_finite() || !tol.is_finite() {
        return note(format!("{lead}: {NO_DATA} (the summary lacks the obstacle clearance or the safety tolerance)."))
            .measured("min obstacle clearance (mm)", f64::NAN);
    }
    let aside = if aside.is_empty() { String::new() } else { format!("; {aside}") };
    let who = who_fails(t, S::OBSTACLE_VIOLATION_DEPTH_M.name, S::OBSTACLE_VIOLATION_DURATION_S.name, tol);
    holds(c >= -tol, |y| format!("{lead} (within {}): {y} (min distance − safety radius {}{who}{aside}).", tolerance_text(tol), mm(c)))
        .measured("min obstacle clearance (mm)", 1e3 * c)
}

/// "; not kept by dnmpc (an intrusion of 23.0 mm for 7.6 s)": who fails a claim over the runs
/// of `t`, from their deepest violation (`depth` column) and its duration, deeper than the
/// tolerance; empty when no run fails or the summary lacks the columns.
fn who_fails(t: &SummaryTable, depth: &str, duration: &str, tol: f64) -> String {
    let rows: Vec<(String, f64, f64)> =
        t.strs(S::PLANNER.name).into_iter().zip(t.f64s(depth)).zip(t.f64s(duration)).map(|((p, d), s)| (p, d, s)).collect();
    let who = super::words::failing(&rows, tol);
    if who.is_empty() {
        String::new()
    } else {
        format!("; not kept by {}", who.join(", "))
    }
}

/// The verdict for experiment `name`; `others` gives access to other experiments' summaries.
pub fn verdict(name: &str, t: &SummaryTable, others: &dyn Fn(&str) -> Option<SummaryTable>) -> Verdict {
    match name {
        "paper_3uav" => paper_3uav(t),
        "sweep_m" => sweep_m(t),
        "sweep_beta2" => sweep_beta2(t),
        "disturbance" => disturbance(t),
        "moving_obstacle" => moving_obstacle(t),
        "comm_delay" => comm_delay(t),
        "five_uav_line" => five_uav_line(t, others("paper_3uav").as_ref()),
        "packet_loss" => packet_loss(t),
        "table2" => table2(t),
        "hybrid_astar_planar" => hybrid_astar(t),
        "scaling" => scaling(t),
        "external_apf" => external_apf(t),
        _ => Verdict { paper: "(beyond the paper)".into(), ..Verdict::default() },
    }
}

/// `a`'s value of a lower-is-better cost `column` over DNMPC's (the reference of Table 2).
fn pair(a: &'static str, column: &'static str) -> Pair {
    Pair { a, b: "dnmpc", column, better: Better::Lower, a_claimed: true }
}

fn row_table(rows: &[(&str, String, String)]) -> String {
    let mut s = String::from("| metric | swarmbench | paper |\n|---|---|---|\n");
    for (m, ours, paper) in rows {
        s += &format!("| {m} | {ours} | {paper} |\n");
    }
    s
}

/// The last value of a sweep over the first (NaN for fewer than two).
fn last_over_first(v: &[f64]) -> f64 {
    match v {
        [a, .., b] => b / a,
        _ => f64::NAN,
    }
}

fn first(t: &SummaryTable, col: &str) -> f64 {
    t.f64s(col).first().copied().unwrap_or(f64::NAN)
}

/// The labels of the paper's Table 2 planners: DNMPC, CNMPC and the NMPC of [22] (Luis &
/// Schoellig's stagewise NLP). Its other rows (another DNMPC backend, the QP variants) are ours.
const TABLE2_PAPER_SET: [&str; 3] = ["dnmpc", "cnmpc", "luis_nlp"];

/// The (planner, reached) rows of `t` whose planner `keep` accepts.
fn reached_rows(t: &SummaryTable, keep: impl Fn(&str) -> bool) -> Vec<(String, bool)> {
    t.strs(S::PLANNER.name).into_iter().zip(t.strs(S::REACHED.name)).filter(|(p, _)| keep(p)).map(|(p, r)| (p, r == "true")).collect()
}

/// Which of `rows` reached and which did not: "all of dnmpc, cnmpc", "dnmpc did; luis_qp did not".
fn reached_words(rows: &[(String, bool)]) -> String {
    let (yes, no): (Vec<_>, Vec<_>) = rows.iter().partition(|(_, r)| *r);
    let names = |v: Vec<&(String, bool)>| v.into_iter().map(|(p, _)| p.as_str()).collect::<Vec<_>>().join(", ");
    match (yes.is_empty(), no.is_empty()) {
        (_, true) => format!("all of {}", names(yes)),
        (true, false) => format!("none of {}", names(no)),
        (false, false) => format!("{} did; {} did not", names(yes), names(no)),
    }
}

/// "`statement`: yes (all of dnmpc, cnmpc)." over `rows`, measured as the share reaching; no
/// verdict without a row.
fn reached_claim(rows: &[(String, bool)], statement: &str, measure: &'static str) -> Claim {
    let share = rows.iter().filter(|r| r.1).count() as f64 / rows.len() as f64;
    known(&[share], holds(rows.iter().all(|r| r.1), |y| format!("{statement}: {y} ({}).", reached_words(rows)))).measured(measure, share)
}

fn all_reached(t: &SummaryTable) -> bool {
    t.strs(S::REACHED.name).iter().all(|r| r == "true")
}

fn paper_3uav(t: &SummaryTable) -> Verdict {
    let g = |c| first(t, c);
    let comparison = row_table(&[
        (S::REACHED.name, t.strs(S::REACHED.name).first().cloned().unwrap_or_default(), "true".into()),
        ("avg trajectory cost", fmt_num(g(S::AVG_TRAJECTORY_COST.name)), "1.5411".into()),
        ("min obstacle distance", fmt_num(g(S::MIN_OBSTACLE_DISTANCE.name)), "0.5".into()),
        ("min inter-UAV distance", fmt_num(g(S::MIN_INTER_UAV_DISTANCE.name)), "0.51".into()),
        ("RMS formation error", fmt_num(g(S::RMS_FORMATION_ERROR.name)), "0.2292".into()),
        ("control effort", fmt_num(g(S::CONTROL_EFFORT.name)), "1.27".into()),
        (
            "per-UAV CPU time per replan, mean (s)",
            Interval::at(t, 0, cost_clock(t)).text(),
            "0.0441 (MATLAB, per step; DNMPC replans every step)".into(),
        ),
        ("per-UAV wall time per replan, mean (s)", Interval::at(t, 0, wall_clock()).text(), "–".into()),
    ]);
    Verdict {
        paper: "Figs. 3–7: the swarm avoids all obstacles, keeps ξ_pr, reaches the targets in formation; min obstacle 0.5, min inter-UAV 0.51, RMS formation error 0.2292, control effort 1.27, average trajectory cost 1.5411.".into(),
        comparison,
        claims: vec![
            holds(all_reached(t), |y| format!("All UAVs reach their targets: {} (t = {} s).", y, fmt_num(g(S::T_FINAL_S.name))))
                .measured("time to goal (s)", g(S::T_FINAL_S.name)),
            separation_claim(t, "Inter-UAV separation throughout"),
            obstacle_claim(t, "Every obstacle's safety radius kept", "the soft penalty lets UAVs inside it, ERRATA expects 1–3 cm"),
            holds((g(S::AVG_TRAJECTORY_COST.name) / 1.5411 - 1.0).abs() <= 0.1, |y| format!(
                "Average trajectory cost within 10 % of the paper's 1.5411 (ours: the 10 % band): {} ({}, {:+.1} %).",
                y,
                fmt_num(g(S::AVG_TRAJECTORY_COST.name)),
                100.0 * (g(S::AVG_TRAJECTORY_COST.name) / 1.5411 - 1.0)
            ))
            .measured("cost ÷ 1.5411", g(S::AVG_TRAJECTORY_COST.name) / 1.5411),
        ],
        ..Verdict::default()
    }
}

fn sweep_m(t: &SummaryTable) -> Verdict {
    let m = t.f64s("segments");
    let avg = t.f64s(S::AVG_TRAJECTORY_COST.name);
    let acc = t.f64s(S::ACCUMULATED_TRAJECTORY_COST.name);
    let clock = cost_clock(t);
    let time = Interval::column(t, clock);
    let points: Vec<f64> = time.iter().map(|i| i.point).collect();
    // "Increases": each M's time at least 95 % of the previous M's, read on the intervals.
    let rising = Reading::all(time.windows(2).map(|w| at_least(w[1].over(w[0]), 0.95)));
    let wall: Vec<f64> = t.f64s(wall_clock().column);
    let iterations = t.f64s(S::ITERATIONS_PER_REPLAN.name);
    let evaluations = t.f64s(S::EVALUATIONS_PER_REPLAN.name);
    // Saturation: the improvement from M = 4 on is under a third of the improvement before it.
    let (saturates, improvement_after) = if acc.len() >= 4 {
        let k = m.iter().position(|x| *x >= 4.0).unwrap_or(2);
        let before = acc[0] - acc[k];
        let after = acc[k] - acc[acc.len() - 1];
        (before > 0.0 && after < before / 3.0, after / before)
    } else {
        (false, f64::NAN)
    };
    Verdict {
        paper: "Fig. 8: increasing M reduces the average trajectory cost, with the improvement saturating; the average computation time increases with M.".into(),
        comparison: String::new(),
        claims: vec![
            timing_claim(rising, &points, |y| format!(
                "Average computation time per replan increases with M (ours: each M's at least 95 % of the previous M's): {} ({}; M = {} → {} s; wall clock, the same medians: {} s).",
                y,
                basis(t, clock),
                list(&m),
                time.iter().map(Interval::text).collect::<Vec<_>>().join(", "),
                list(&wall)
            ))
            .measured("compute per replan at the last M ÷ at the first", last_over_first(&points)),
            known(&evaluations, holds(non_decreasing(&evaluations, 0.0), |y| format!(
                "… and on work (ours: evaluations per replan, which no load changes, never fall as M grows): {} (evaluations {}; iterations {}; the unknowns per solve, 3M + 1, grow with M).",
                y,
                list(&evaluations),
                list(&iterations)
            )))
            .measured("evaluations per replan at the last M ÷ at the first", last_over_first(&evaluations)),
            holds(non_increasing(&avg, 0.01), |y| format!(
                "Average (per-step) trajectory cost falls with M (the paper's Fig. 8 claim): {} ({}) — as the ERRATA predict, finer M flies faster, so fewer cheap steps near the targets are averaged.",
                y,
                list(&avg)
            ))
            .measured("mean cost at the last M ÷ at the first", last_over_first(&avg)),
            holds(non_increasing(&acc, 0.01), |y| format!("Accumulated trajectory cost Σ_k J·Δ falls with M (ours, a substitute for the paper's average that no faster arrival can flatter): {} ({}).", y, list(&acc)))
                .measured("accumulated cost at the last M ÷ at the first", last_over_first(&acc)),
            holds(saturates, |y| format!("… and saturates after M ≈ 4: {}.", y)).measured("improvement after M = 4 ÷ before", improvement_after),
        ],
        ..Verdict::default()
    }
}

fn sweep_beta2(t: &SummaryTable) -> Verdict {
    let b = t.f64s("beta2");
    let jf = t.f64s(S::J_FORM.name);
    let jt = t.f64s(S::J_TGT.name);
    Verdict {
        paper: "Fig. 9: with β1 = 0.3, β3 = 0.01, raising β2 lowers the formation cost J_form and raises the target-reaching cost J_tgt."
            .into(),
        comparison: String::new(),
        claims: vec![
            holds(non_increasing(&jf, 0.0), |y| format!("J_form falls monotonically with β2: {} (β2 = {} → {}).", y, list(&b), list(&jf)))
                .measured("J_form at the last β2 ÷ at the first", last_over_first(&jf)),
            holds(non_decreasing(&jt, 0.0), |y| format!("J_tgt rises with β2: {} ({}).", y, list(&jt)))
                .measured("J_tgt at the last β2 ÷ at the first", last_over_first(&jt)),
        ],
        ..Verdict::default()
    }
}

fn by_sweep(t: &SummaryTable, col: &str) -> Vec<(String, f64)> {
    let keys = t.strs(col);
    let v = t.f64s(S::AVG_TRAJECTORY_COST.name);
    keys.into_iter().zip(v).collect()
}

fn disturbance(t: &SummaryTable) -> Verdict {
    let runs = by_sweep(t, "disturbance");
    let base = runs.iter().find(|(k, _)| k == "none").map(|(_, v)| *v).unwrap_or(f64::NAN);
    let rms = t.f64s(S::RMS_FORMATION_ERROR.name);
    let worst = runs.iter().map(|(_, v)| ((v / base) - 1.0).abs()).fold(0.0, f64::max);
    Verdict {
        paper: "Fig. 10: under sinusoidal (amplitude 1e-2) and Gaussian (variance 1e-6, ±3e-5) disturbances the trajectory costs still decrease and the formation errors converge close to zero.".into(),
        comparison: String::new(),
        claims: vec![
            holds(all_reached(t), |y| format!("Every disturbed run reaches the targets: {}.", y))
                .measured("min inter-UAV distance (m)", t.f64s(S::MIN_INTER_UAV_DISTANCE.name).into_iter().fold(f64::INFINITY, f64::min)),
            holds(worst <= 0.05, |y| format!(
                "Average trajectory cost within 5 % of the undisturbed run: {} (largest change {:.2} %; {}).",
                y,
                100.0 * worst,
                runs.iter().map(|(k, v)| format!("{k} {}", fmt_num(*v))).collect::<Vec<_>>().join(", ")
            ))
            .measured("largest cost change (%)", 100.0 * worst),
            note(format!("RMS formation errors: {}.", list(&rms))),
        ],
        ..Verdict::default()
    }
}

fn moving_obstacle(t: &SummaryTable) -> Verdict {
    Verdict {
        paper: "Fig. 11: with a 0.15 m obstacle moving back and forth along x at 0.5 m/s, the swarm still avoids every obstacle and reaches the targets.".into(),
        comparison: String::new(),
        claims: vec![
            holds(all_reached(t), |y| format!("All UAVs reach their targets: {}.", y)),
            obstacle_claim(t, "Every obstacle's safety radius kept, the moving one included", ""),
            separation_claim(t, "Inter-UAV separation"),
        ],
        ..Verdict::default()
    }
}

fn comm_delay(t: &SummaryTable) -> Verdict {
    let d = t.f64s("delay_s");
    let c = t.f64s(S::AVG_TRAJECTORY_COST.name);
    let tf = t.f64s(S::T_FINAL_S.name);
    let i10 = d.iter().position(|x| (x - 0.010).abs() < 1e-9);
    let longer = i10.map(|i| tf[i] > tf[0]).unwrap_or(false);
    Verdict {
        paper: "Figs. 13–14: with delays the UAVs still keep the constraints and reach the targets; the manoeuvre takes longer (10 ms delay) and the average trajectory cost grows with d_c.".into(),
        comparison: String::new(),
        claims: vec![
            holds(all_reached(t), |y| format!("All delayed runs reach the targets: {}.", y)),
            separation_claim(t, "Inter-UAV separation over all delays"),
            holds(longer, |y| format!("The 10 ms run takes longer than the delay-free one: {} ({} s vs {} s).", y, i10.map(|i| fmt_num(tf[i])).unwrap_or_default(), fmt_num(tf[0])))
                .measured("time to goal at 10 ms ÷ delay-free", i10.map_or(f64::NAN, |i| tf[i] / tf[0])),
            holds(non_decreasing(&c, 0.0), |y| format!("Average trajectory cost grows with d_c: {} (d_c = {} s → {}).", y, list(&d), list(&c)))
                .measured("cost at the largest d_c ÷ delay-free", last_over_first(&c)),
        ],
        ..Verdict::default()
    }
}

fn five_uav_line(t: &SummaryTable, paper_3uav: Option<&SummaryTable>) -> Verdict {
    // The three-UAV flight of this experiment (flown interleaved with the five), else
    // paper_3uav's; both on one clock: CPU only if both summaries have it.
    let n = t.f64s(S::N_UAVS.name);
    let five_row = n.iter().position(|x| *x == 5.0).unwrap_or(0);
    let (three, three_row, apart) = match n.iter().position(|x| *x == 3.0) {
        Some(r) => (Some(t), r, false),
        None => (paper_3uav, 0, true),
    };
    let clock = match three {
        Some(s) if cost_clock(s) == cost_clock(t) => cost_clock(t),
        _ => wall_clock(),
    };
    let five_i = Interval::at(t, five_row, clock);
    let three_i = three.map_or(Interval::point(f64::NAN), |s| Interval::at(s, three_row, clock));
    let flown = if apart { "the two flights are two experiments, flown apart" } else { "both flown in this experiment, interleaved" };
    let five_at = |c: &str| t.f64s(c).get(five_row).copied().unwrap_or(f64::NAN);
    let (five, three_t) = (five_i.point, three_i.point);
    let ratio = five_i.over(three_i);
    Verdict {
        paper: "Fig. 15: five UAVs reach a line formation; the average single-step time per UAV is 0.0385 s, not above the three-UAV case (0.0441 s).".into(),
        comparison: row_table(&[
            (&format!("per-UAV {} time per replan, 5 UAVs (s)", clock.name), five_i.text(), "0.0385 (per step)".into()),
            (&format!("per-UAV {} time per replan, 3 UAVs (s)", clock.name), three_i.text(), "0.0441 (per step)".into()),
        ]),
        claims: vec![
            holds(t.strs(S::REACHED.name).get(five_row).is_some_and(|r| r == "true"), |y| format!("All five UAVs reach the line formation: {} (t = {} s, min separation {} m).", y, fmt_num(five_at(S::T_FINAL_S.name)), fmt_num(five_at(S::MIN_INTER_UAV_DISTANCE.name)))),
            timing_claim(at_most(ratio, 1.0), &[five, three_t], |y| format!(
                "Per-UAV compute per replan for five UAVs not above three UAVs' (the paper's words): {} (ratio {}, {}; {}; the paper's is 0.87; {flown}).",
                y,
                ratio.text(),
                margin(ratio, 1.0),
                basis(t, clock)
            ))
            .measured("five ÷ three UAVs' compute per replan", five / three_t),
            timing_claim(at_most(ratio, 2.0), &[five, three_t], |y| format!(
                "… within 2× of three UAVs' (ours, a looser reading: per-UAV cost need not grow with the swarm): {} ({}).",
                y,
                margin(ratio, 2.0)
            )),
        ],
        ..Verdict::default()
    }
}

fn packet_loss(t: &SummaryTable) -> Verdict {
    let p = t.f64s("loss_probability");
    let c = t.f64s(S::AVG_TRAJECTORY_COST.name);
    Verdict {
        paper: "Beyond the paper (its stated future work): broadcasts lost with probability p.".into(),
        comparison: String::new(),
        claims: vec![
            holds(all_reached(t), |y| format!("Every run (all seeds) reaches the targets: {}.", y)),
            separation_claim(t, "Inter-UAV separation over all runs"),
            note(format!("Average trajectory cost per run (p = {}): {}.", list(&p), list(&c))),
        ],
        ..Verdict::default()
    }
}

fn table2(t: &SummaryTable) -> Verdict {
    let paper = [
        ("dnmpc", 1.5411, 0.0441, "(4M + (N_obs + 3))^3"),
        ("cnmpc", 1.4926, 0.3761, "(12M + 3(N_obs + 3))^3"),
        ("luis_nlp", 1.2198, 0.4470, "(15N + 4N_nbr)^3"),
    ];
    let dn_cost = t.value("dnmpc", S::AVG_TRAJECTORY_COST.name).unwrap_or(f64::NAN);
    let clock = cost_clock(t);
    let dn = Interval::of(t, "dnmpc", clock);
    let dn_time = dn.point;
    let mut s = format!(
        "| planner | avg trajectory cost | ratio to DNMPC | paper | {} time per replan, mean (s) | ratio to DNMPC | wall time per replan, mean (s) | paper (s, per step) | complexity | paper's expression |\n|---|---|---|---|---|---|---|---|---|---|\n",
        clock.name
    );
    for label in t.strs(S::PLANNER.name) {
        let cost = t.value(&label, S::AVG_TRAJECTORY_COST.name).unwrap_or(f64::NAN);
        let time = t.value(&label, clock.column).unwrap_or(f64::NAN);
        let wall = t.value(&label, wall_clock().column).unwrap_or(f64::NAN);
        let cx = t.value(&label, S::COMPLEXITY.name).unwrap_or(f64::NAN);
        let p = paper.iter().find(|p| p.0 == label);
        s += &format!(
            "| {label} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
            fmt_num(cost),
            fmt_num(cost / dn_cost),
            p.map(|p| p.1.to_string()).unwrap_or_else(|| "–".into()),
            Interval::of(t, &label, clock).text(),
            fmt_num(time / dn_time),
            fmt_num(wall),
            p.map(|p| p.2.to_string()).unwrap_or_else(|| "–".into()),
            fmt_num(cx),
            p.map(|p| p.3).unwrap_or("–"),
        );
    }
    let speedup_i = |l: &str| Interval::of(t, l, clock).over(dn);
    let speedup = |l: &str| speedup_i(l).point;
    let faster = |l: &'static str| {
        timing_claim(at_least(speedup_i(l), 5.0), &[speedup(l)], |y| {
            format!(
                "DNMPC (native) at least 5× faster per replan than {l} (ours: the paper reports 8.5× over CNMPC and 10.1× over NMPC [22], no threshold): {} ({}×, {}; {}).",
                y,
                speedup_i(l).text(),
                margin(speedup_i(l), 5.0),
                basis(t, clock)
            )
        })
        .measured(if l == "cnmpc" { "CNMPC ÷ DNMPC compute per replan" } else { "luis_nlp ÷ DNMPC compute per replan" }, speedup(l))
    };
    let cn_cost = t.value("cnmpc", S::AVG_TRAJECTORY_COST.name).unwrap_or(f64::NAN);
    let luis_cost = t.value("luis_nlp", S::AVG_TRAJECTORY_COST.name).unwrap_or(f64::NAN);
    let (cn_joint, dn_joint) = (
        t.value("cnmpc", S::AVG_JOINT_PLAN_COST.name).unwrap_or(f64::NAN),
        t.value("dnmpc", S::AVG_JOINT_PLAN_COST.name).unwrap_or(f64::NAN),
    );
    Verdict {
        paper: "Table 2: DNMPC 1.5411 / 0.0441 s, CNMPC 1.4926 / 0.3761 s, NMPC [22] 1.2198 / 0.4470 s (average trajectory cost / average computation time).".into(),
        comparison: s,
        claims: vec![
            known(&[cn_cost, dn_cost], holds(cn_cost <= dn_cost, |y| format!(
                "CNMPC's average trajectory cost ≤ DNMPC's (over the broadcasts each UAV saw): {} ({} vs {}).",
                y,
                fmt_num(cn_cost),
                fmt_num(dn_cost)
            )))
            .paired("CNMPC ÷ DNMPC cost", cn_cost / dn_cost, pair("cnmpc", S::AVG_TRAJECTORY_COST.name)),
            known(&[cn_joint, dn_joint], holds(cn_joint <= dn_joint, |y| format!(
                "CNMPC's average trajectory cost ≤ DNMPC's on the committed joint plan (what CNMPC optimizes): {} ({} vs {}).",
                y,
                fmt_num(cn_joint),
                fmt_num(dn_joint)
            )))
            .paired("CNMPC ÷ DNMPC joint-plan cost", cn_joint / dn_joint, pair("cnmpc", S::AVG_JOINT_PLAN_COST.name)),
            faster("cnmpc"),
            faster("luis_nlp"),
            known(&[luis_cost, cn_cost, dn_cost], holds(luis_cost <= cn_cost.min(dn_cost), |y| format!(
                "luis_nlp has the lowest cost of the three NMPC methods (paper: 1.2198): {} ({}).",
                y,
                fmt_num(luis_cost)
            )))
            .measured("luis_nlp cost ÷ the lower of CNMPC, DNMPC", luis_cost / cn_cost.min(dn_cost)),
            reached_claim(
                &reached_rows(t, |p| TABLE2_PAPER_SET.contains(&p)),
                "The paper's Table 2 planners reach the targets (DNMPC, CNMPC and NMPC [22] = luis_nlp, those flown)",
                "share of the paper's planners reaching",
            ),
            reached_claim(
                &reached_rows(t, |_| true),
                "… and so does every planner flown (ours: the other rows are not in Table 2)",
                "share of planners reaching",
            ),
        ],
        ..Verdict::default()
    }
}

fn hybrid_astar(t: &SummaryTable) -> Verdict {
    let g = |l: &str, c: &str| t.value(l, c).unwrap_or(f64::NAN);
    let clock = cost_clock(t);
    let time = clock.column;
    let ratio = Interval::of(t, "hybrid_astar", clock).over(Interval::of(t, "dnmpc", clock));
    let comparison = format!(
        "| planner | {} time per replan, mean (s) | paper, per step (s) | planar trajectory cost | paper |\n|---|---|---|---|---|\n| hybrid_astar | {} | 0.02077 | {} | 2.7984 |\n| dnmpc | {} | 0.04556 | {} | 1.5385 |\n",
        clock.name,
        Interval::of(t, "hybrid_astar", clock).text(),
        fmt_num(g("hybrid_astar", S::AVG_PLANAR_TRAJECTORY_COST.name)),
        Interval::of(t, "dnmpc", clock).text(),
        fmt_num(g("dnmpc", S::AVG_PLANAR_TRAJECTORY_COST.name)),
    );
    Verdict {
        paper: "Fig. 12: in the horizontal plane Hybrid A* is faster per step (0.02077 s vs 0.04556 s) but DNMPC's trajectory is cheaper (planar cost 1.5385 vs 2.7984); both are collision-free.".into(),
        comparison,
        claims: vec![
            timing_claim(at_most(ratio, 1.0), &[g("hybrid_astar", time), g("dnmpc", time)], |y| format!(
                "Hybrid A* faster per replan than DNMPC: {} (ratio {}, {}; {}).",
                y,
                ratio.text(),
                margin(ratio, 1.0),
                basis(t, clock)
            ))
            .measured("Hybrid A* ÷ DNMPC compute per replan", g("hybrid_astar", time) / g("dnmpc", time)),
            holds(g("dnmpc", S::AVG_PLANAR_TRAJECTORY_COST.name) < g("hybrid_astar", S::AVG_PLANAR_TRAJECTORY_COST.name), |y| format!(
                "DNMPC's planar trajectory cost lower: {} ({} vs {}).",
                y,
                fmt_num(g("dnmpc", S::AVG_PLANAR_TRAJECTORY_COST.name)),
                fmt_num(g("hybrid_astar", S::AVG_PLANAR_TRAJECTORY_COST.name))
            ))
            .paired(
                "Hybrid A* ÷ DNMPC planar cost",
                g("hybrid_astar", S::AVG_PLANAR_TRAJECTORY_COST.name) / g("dnmpc", S::AVG_PLANAR_TRAJECTORY_COST.name),
                Pair { a: "hybrid_astar", b: "dnmpc", column: S::AVG_PLANAR_TRAJECTORY_COST.name, better: Better::Lower, a_claimed: false },
            ),
            obstacle_claim(t, "Both planners keep every obstacle's safety radius", ""),
            separation_claim(t, "Both planners keep the inter-UAV separation"),
        ],
        ..Verdict::default()
    }
}

fn scaling(t: &SummaryTable) -> Verdict {
    let n = t.f64s(S::N_UAVS.name);
    let at = |col: &str, k: f64| n.iter().position(|x| *x == k).map(|i| t.f64s(col)[i]).unwrap_or(f64::NAN);
    let spread = |col: &str| {
        let v: Vec<f64> = t.f64s(col).into_iter().filter(|x| x.is_finite()).collect();
        v.iter().copied().fold(f64::NEG_INFINITY, f64::max) / v.iter().copied().fold(f64::INFINITY, f64::min)
    };
    let flat = |r: f64| if r.is_finite() { yes(r <= 2.0) } else { NO_DATA };
    let s100 = at(S::AVG_STEP_WALL_TIME_S.name, 100.0);
    let s1000 = at(S::AVG_STEP_WALL_TIME_S.name, 1000.0);
    Verdict {
        paper: "Beyond the paper, which argues that DNMPC's per-UAV cost does not grow with the swarm (0.0385 s for five UAVs vs 0.0441 s for three). Targets on this 2-core machine: whole-swarm step ≤ 20 ms for 100 UAVs and ≤ 200 ms for 1000, per-UAV time flat within 2× from 3 to 1000.".into(),
        comparison: String::new(),
        claims: vec![
            holds(s100 <= 0.020, |y| format!("Whole-swarm step ≤ 20 ms for 100 UAVs: {} (mean {} s).", y, fmt_num(s100))),
            holds(s1000 <= 0.200, |y| format!("Whole-swarm step ≤ 200 ms for 1000 UAVs: {} (mean {} s).", y, fmt_num(s1000))),
            note(format!(
                "Per-UAV compute per replan flat within 2× from n = 3 to 1000: mean {} (max/min {}), p99 {} (max/min {}).",
                flat(spread(S::COMPUTE_PER_REPLAN_MEAN_S.name)),
                fmt_num(spread(S::COMPUTE_PER_REPLAN_MEAN_S.name)),
                flat(spread(S::COMPUTE_PER_REPLAN_P99_S.name)),
                fmt_num(spread(S::COMPUTE_PER_REPLAN_P99_S.name))
            )),
            separation_claim(t, "Inter-UAV separation in every run"),
            note(format!(
                "Runs reaching their goals within the time cap: {} of {}.",
                t.strs(S::REACHED.name).iter().filter(|r| *r == "true").count(),
                t.height()
            )),
            note(format!("Peak RSS (process high-water mark, MiB) per n = {}: {}.", list(&n), list(&t.f64s(S::PEAK_RSS_MIB.name)))),
        ],
        ..Verdict::default()
    }
}

/// The external-planner experiment: the Python APF must fly the Rust APF's flight.
fn external_apf(t: &SummaryTable) -> Verdict {
    const SAME: &[&str] = &[
        S::T_FINAL_S.name,
        S::AVG_TRAJECTORY_COST.name,
        S::MIN_OBSTACLE_DISTANCE.name,
        S::MIN_INTER_UAV_DISTANCE.name,
        S::RMS_FORMATION_ERROR.name,
        S::CONTROL_EFFORT.name,
        S::J_TGT.name,
        S::J_FORM.name,
        S::J_CTRL.name,
    ];
    let diff =
        SAME.iter().map(|c| (t.value("apf", c).unwrap_or(f64::NAN) - t.value("apf_py", c).unwrap_or(f64::NAN)).abs()).fold(0.0, f64::max);
    let us = |p: &str, c: &str| t.value(p, c).unwrap_or(f64::NAN) * 1e6;
    let failures = t.strs(S::FAILURE.name).iter().filter(|f| !f.is_empty()).count();
    Verdict {
        paper: "(beyond the paper) Planners in other languages through the external-planner protocol (README, \"Adding a planner in Python\").".into(),
        comparison: String::new(),
        claims: vec![
            holds(diff <= 1e-9, |y| format!(
                "The Python APF (apf_py) flies the Rust apf flight: {} (largest difference over {} summary columns {:e}).",
                y,
                SAME.len(),
                diff
            )),
            holds(all_reached(t) && failures == 0, |y| format!(
                "Every run reached its targets without failure: {} ({} failed).",
                y,
                failures
            )),
            note(format!(
                "Round trip per step (median): apf_py {:.0} µs with {:.0} µs of its own time per UAV, template_py {:.0} µs with {:.1} µs; Rust apf {:.1} µs per UAV.",
                us("apf_py", S::MEDIAN_STEP_TIME_S.name),
                us("apf_py", S::MEDIAN_SOLVER_TIME_S.name),
                us("template_py", S::MEDIAN_STEP_TIME_S.name),
                us("template_py", S::MEDIAN_SOLVER_TIME_S.name),
                us("apf", S::MEDIAN_STEP_TIME_S.name)
            )),
        ],
        ..Verdict::default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_unresolved_claim_says_so_and_carries_no_verdict() {
        let c = timing_claim(Reading::NotResolved, &[1.0], |y| format!("Faster: {y}."));
        assert_eq!((c.text.as_str(), c.holds), ("Faster: not resolved.", None));
        let c = timing_claim(Reading::Holds, &[1.0], |y| format!("Faster: {y}."));
        assert_eq!(c.holds, Some(true));
        let c = timing_claim(Reading::Holds, &[f64::NAN], |y| format!("Faster: {y}."));
        assert_eq!(c.holds, None);
    }

    fn table(csv: &str) -> SummaryTable {
        let d = tempfile::tempdir().unwrap();
        std::fs::write(d.path().join("summary.csv"), csv).unwrap();
        SummaryTable::read(&d.path().join("summary.csv")).unwrap()
    }

    #[test]
    fn a_non_finite_number_gives_no_data_never_a_verdict() {
        let c = holds(true, |y| format!("Obstacles kept: {y} (min {}).", fmt_num(f64::INFINITY)));
        assert_eq!((c.text.as_str(), c.holds), ("Obstacles kept: no data (min no data).", None));
        let c = holds(false, |y| format!("Cost lower: {y} ({} vs 1).", fmt_num(f64::NAN)));
        assert_eq!(c.holds, None);
        assert!(c.text.starts_with("Cost lower: no data"), "{}", c.text);
        // A scenario without obstacles: nothing to keep, no verdict.
        let t = table("planner,min_obstacle_clearance,safety_tolerance_m\ndnmpc,inf,0.001\n");
        let c = obstacle_claim(&t, "Every obstacle's safety radius kept", "");
        assert_eq!((c.text.as_str(), c.holds), ("Every obstacle's safety radius kept: no data (no obstacles).", None));
    }

    /// ξ_pr and the tolerance come from the summary, and the claim draws its line where the
    /// outcome does: a 2.1 mm graze keeps a 3 mm tolerance and breaks a 1 mm one.
    #[test]
    fn the_separation_claim_reads_xi_pr_and_the_tolerance_from_the_summary() {
        let csv = |tol: f64| {
            format!(
                "planner,min_inter_uav_distance,min_separation_margin_m,safety_tolerance_m\ndnmpc,0.3479,-0.0021,{tol}\ncnmpc,0.6,0.25,{tol}\n"
            )
        };
        let strict = separation_claim(&table(&csv(0.001)), "Inter-UAV separation");
        assert_eq!(strict.holds, Some(false));
        assert_eq!(
            strict.text,
            "Inter-UAV separation ≥ ξ_pr = 0.3500 m (within the 1 mm safety tolerance): no (min 0.3479 m, -2.1 mm from ξ_pr)."
        );
        assert_eq!(separation_claim(&table(&csv(0.003)), "Inter-UAV separation").holds, Some(true));
        // A summary without the margin: no verdict, said plainly.
        let old = separation_claim(&table("planner,min_inter_uav_distance\ndnmpc,0.5\n"), "Inter-UAV separation");
        assert_eq!(old.holds, None);
        assert!(old.text.contains("no data"), "{}", old.text);
    }
}
