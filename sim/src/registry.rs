//! The one place that names every planner. Adding a planner = implementing
//! `planners::PlannerKind` and one line in [`PLANNERS`].
//!
//! Building always goes through the entry's `build`, which parses the parameter table
//! (unknown fields rejected), calls the parameters' `validate`, and returns the resolved
//! parameters (defaults filled in) for the manifest.

use planners::{BuildContext, Built, FieldError, PlannerEntry, Scenario};

/// Every planner this build of swarmbench knows.
pub const PLANNERS: &[PlannerEntry] = &[
    PlannerEntry::of::<planners::dnmpc::DnmpcKind>(),
    #[cfg(feature = "ipopt")]
    PlannerEntry::of::<planners::luis_nlp::LuisNlpKind>(),
    PlannerEntry::of::<planners::apf::ApfKind>(),
    PlannerEntry::of::<planners::cnmpc::CnmpcKind>(),
    PlannerEntry::of::<planners::luis_qp::LuisQpKind>(),
    PlannerEntry::of::<planners::hybrid_astar::HybridAstarKind>(),
    PlannerEntry::of::<planners::orca::OrcaKind>(),
    PlannerEntry::of::<planners::bvc::BvcKind>(),
    PlannerEntry::of::<planners::cbf::CbfKind>(),
    PlannerEntry::of::<crate::external::ExternalKind>(),
    PlannerEntry::of::<planners::template::TemplateKind>(),
];

/// Planners that exist but are not in this build, with the reason (named in the error).
const UNAVAILABLE: &[(&str, &str)] = &[
    #[cfg(not(feature = "ipopt"))]
    ("luis_nlp", "it needs Ipopt, and this swarmbench was built without the `ipopt` cargo feature"),
];

/// The entry named `name`.
pub fn find(name: &str) -> Option<&'static PlannerEntry> {
    PLANNERS.iter().find(|p| p.name == name)
}

/// Why `kind` cannot be built: not in this build, or unknown (with the known names).
pub fn unknown_kind(kind: &str) -> FieldError {
    if let Some((_, why)) = UNAVAILABLE.iter().find(|(n, _)| *n == kind) {
        return FieldError::new("kind", format!("planner `{kind}` is not available: {why}"));
    }
    let known: Vec<_> = PLANNERS.iter().map(|e| e.name).collect();
    FieldError::new("kind", format!("unknown planner `{kind}`; known: {}", known.join(", ")))
}

/// Builds planner `kind` for `scenario` from its parameter table; errors name the field.
pub fn build(kind: &str, scenario: &Scenario, params: &toml::Table, ctx: &BuildContext) -> Result<Built, FieldError> {
    let entry = find(kind).ok_or_else(|| unknown_kind(kind))?;
    (entry.build)(scenario, params, ctx)
}

/// The planner alone, built with a default [`BuildContext`] (tests, benches, examples).
pub fn planner(kind: &str, scenario: &Scenario, params: &toml::Table) -> Result<Box<dyn planners::Planner>, FieldError> {
    Ok(build(kind, scenario, params, &BuildContext::default())?.planner)
}
