//! Finding the files a command names: the experiments folder, an experiment given by the name
//! `swarmbench list` prints, and the scenario files an experiment could name.

use planners::error::read_file;
use planners::InputError;
use std::path::{Path, PathBuf};

/// The experiments folder of a command given none: `experiments/` in the current folder, else
/// the one of the source tree this binary was built from (a clone's `target/release/swarmbench`
/// run from elsewhere), else none.
pub fn experiments_dir() -> Option<PathBuf> {
    let here = PathBuf::from("experiments");
    if here.is_dir() {
        return Some(here);
    }
    let built_from = Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join("experiments");
    built_from.is_dir().then_some(built_from)
}

/// The environment variable naming the results folder `run` writes and `report` reads when
/// no `--out` / `--results` is given.
pub const OUT_ENV: &str = "SWARMBENCH_OUT";

/// The folder a command writes results to or reads them from: `given`, else `$SWARMBENCH_OUT`,
/// else `results` (the repository's committed results, which a run replaces experiment by
/// experiment).
pub fn results_dir(given: Option<PathBuf>) -> PathBuf {
    given.or_else(|| std::env::var_os(OUT_ENV).filter(|v| !v.is_empty()).map(PathBuf::from)).unwrap_or_else(|| PathBuf::from("results"))
}

/// The line `run` ends with: where the results went, and whether they replaced others.
pub fn wrote_results(dir: &Path, replaced: bool) -> String {
    if replaced {
        format!("wrote {} (replacing the results that were there; --out DIR or {OUT_ENV}=DIR writes elsewhere)", dir.display())
    } else {
        format!("wrote {}", dir.display())
    }
}

/// The `name` field of an experiment file, if it has one (nothing else is checked).
fn name_of(file: &Path) -> Option<String> {
    let table: toml::Table = toml::from_str(&std::fs::read_to_string(file).ok()?).ok()?;
    table.get("name")?.as_str().map(String::from)
}

/// The `*.toml` files directly in `dir`, sorted.
pub fn toml_files(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|rd| rd.filter_map(|e| e.ok().map(|e| e.path())).filter(|p| p.extension().is_some_and(|x| x == "toml")).collect())
        .unwrap_or_default();
    files.sort();
    files
}

/// The experiment file `arg` names: the file itself when it exists, else the experiment of that
/// `name` (as `swarmbench list` prints it) in `dir` (default [`experiments_dir`]). A name that
/// matches nothing is bad input naming the folder searched and the names it holds.
pub fn experiment_file(arg: &Path, dir: Option<&Path>) -> Result<PathBuf, InputError> {
    if arg.exists() {
        return Ok(arg.to_path_buf());
    }
    let bare = arg.to_str().filter(|s| !s.is_empty() && !s.contains(['/', '\\']) && !s.ends_with(".toml"));
    let dir = dir.map(Path::to_path_buf).or_else(experiments_dir);
    let not_found =
        |why: String| InputError::Io { file: arg.to_path_buf(), source: std::io::Error::new(std::io::ErrorKind::NotFound, why) };
    let (Some(name), Some(dir)) = (bare, dir) else {
        return Err(not_found("no such file".into()));
    };
    let files = toml_files(&dir);
    // The usual layout first (`NAME.toml` holding `name = "NAME"`), then every file's `name`.
    let direct = dir.join(format!("{name}.toml"));
    if name_of(&direct).as_deref() == Some(name) {
        return Ok(direct);
    }
    let named: Vec<(PathBuf, String)> = files.into_iter().filter_map(|f| name_of(&f).map(|n| (f, n))).collect();
    if let Some((f, _)) = named.iter().find(|(_, n)| n == name) {
        return Ok(f.clone());
    }
    let known: Vec<&str> = named.iter().map(|(_, n)| n.as_str()).collect();
    Err(not_found(format!(
        "no such file, and no experiment named `{name}` in {} (its experiments: {})",
        dir.display(),
        if known.is_empty() { "none".to_string() } else { known.join(", ") }
    )))
}

/// Whether a TOML table reads as a scenario rather than an experiment: scenario sections and
/// no `[[planner]]`.
pub fn looks_like_scenario(table: &toml::Table) -> bool {
    !table.contains_key("planner") && ["bounds", "uav", "horizon"].iter().any(|k| table.contains_key(*k))
}

/// The scenario files directly in `dir` (TOML files that read as scenarios), sorted.
pub fn scenario_files(dir: &Path) -> Vec<PathBuf> {
    toml_files(dir)
        .into_iter()
        .filter(|f| {
            std::fs::read_to_string(f).ok().and_then(|t| toml::from_str::<toml::Table>(&t).ok()).is_some_and(|t| looks_like_scenario(&t))
        })
        .collect()
}

/// Reads the scenario file `rel` that field `field` of `experiment` names. When it cannot be
/// read, the error names the experiment file, the field, the folder paths resolve against
/// (the experiment file's) and the scenario files there and in its `scenarios/` subfolder.
pub fn read_scenario(experiment: &Path, field: &str, rel: &Path) -> Result<(PathBuf, String), InputError> {
    let base = experiment.parent().unwrap_or(Path::new("."));
    let path = base.join(rel);
    match read_file(&path) {
        Ok(text) => Ok((path, text)),
        Err(InputError::Io { source, .. }) => {
            let shown = if base.as_os_str().is_empty() { Path::new(".") } else { base };
            let mut found: Vec<String> = Vec::new();
            // Where the path points, then the usual places.
            let mut dirs = vec![path.parent().unwrap_or(base).to_path_buf(), base.to_path_buf(), base.join("scenarios")];
            dirs.dedup();
            for d in dirs {
                for f in scenario_files(&d) {
                    let rel = f.strip_prefix(base).map(Path::to_path_buf).unwrap_or_else(|_| f.clone());
                    let rel = rel.display().to_string();
                    if !found.contains(&rel) {
                        found.push(rel);
                    }
                }
            }
            Err(InputError::field(
                experiment,
                planners::FieldError::new(
                    field,
                    format!(
                        "`{}` resolves to {} ({source}): paths are relative to the experiment file's folder, {}; scenario files there: {}",
                        rel.display(),
                        path.display(),
                        shown.display(),
                        if found.is_empty() { "none".to_string() } else { found.join(", ") }
                    ),
                ),
            ))
        }
        Err(e) => Err(e),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_name_resolves_to_the_file_that_holds_it() {
        let d = tempfile::tempdir().unwrap();
        std::fs::write(d.path().join("a.toml"), "name = \"alpha\"\n").unwrap();
        std::fs::write(d.path().join("b.toml"), "name = \"b\"\n").unwrap();
        assert_eq!(experiment_file(Path::new("alpha"), Some(d.path())).unwrap(), d.path().join("a.toml"));
        assert_eq!(experiment_file(Path::new("b"), Some(d.path())).unwrap(), d.path().join("b.toml"));
        let e = experiment_file(Path::new("gamma"), Some(d.path())).unwrap_err().to_string();
        assert!(e.contains("no experiment named `gamma`") && e.contains("alpha, b"), "{e}");
        // A path is never taken for a name.
        let e = experiment_file(Path::new("x/alpha"), Some(d.path())).unwrap_err().to_string();
        assert!(e.contains("no such file") && !e.contains("alpha, b"), "{e}");
    }
}
