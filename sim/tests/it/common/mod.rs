//! Test support shared by the registry-wide tests.

use std::path::Path;

/// The smallest parameter table each registered planner builds with: empty (all defaults),
/// except `external`, which needs a program (the repository's Python APF example).
pub fn minimal_params(kind: &str) -> toml::Table {
    match kind {
        "external" => {
            let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/external/apf_planner.py");
            let command = toml::Value::Array(vec!["python3".into(), script.display().to_string().into()]);
            toml::Table::from_iter([("command".to_string(), command)])
        }
        _ => toml::Table::new(),
    }
}

/// A build context that allows external planners, rooted at this crate's folder.
pub fn context() -> planners::BuildContext {
    planners::BuildContext { base_dir: Path::new(env!("CARGO_MANIFEST_DIR")).to_path_buf(), run_dir: None, allow_external: true }
}
