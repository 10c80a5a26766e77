//! Checks on the names and paths a run writes to, made before any run starts (exit 2 on bad
//! input): planner labels become file and folder names (`--dump-instances` folders, figure
//! prefixes), so one such as `../../x` must not reach the file system; `--out` must be a
//! directory or absent.

use crate::error::{Error, Result};
use crate::experiment::Experiment;
use planners::{FieldError, InputError};
use std::path::Path;

/// The longest label accepted (file names are limited to 255 bytes).
pub const MAX_LABEL_BYTES: usize = 100;

/// Why `label` cannot be part of a file name, if it cannot.
pub fn label_problem(label: &str) -> Option<String> {
    if label.trim().is_empty() {
        return Some("expected a non-empty label".into());
    }
    if label.len() > MAX_LABEL_BYTES {
        return Some(format!("expected at most {MAX_LABEL_BYTES} bytes, got {}", label.len()));
    }
    if label.starts_with('.') || label.chars().any(|c| c == '/' || c == '\\' || c.is_control()) {
        return Some(format!(
            "`{}` would not be a safe file name: expected no `/`, `\\`, control characters or leading `.`",
            label.escape_default()
        ));
    }
    None
}

/// Every planner label of `exp` is a safe file name.
pub fn check_labels(exp: &Experiment) -> Result<()> {
    for (k, p) in exp.planners.iter().enumerate() {
        if let Some(reason) = label_problem(p.label()) {
            let field = if p.label.is_some() { format!("planner[{k}].label") } else { format!("planner[{k}].kind") };
            return Err(Error::Input(InputError::field(&exp.file, FieldError::new(field, reason))));
        }
    }
    Ok(())
}

/// `--out` (named `option` in the error) is a directory or absent.
pub fn check_out_dir(option: &str, out: &Path) -> Result<()> {
    match std::fs::metadata(out) {
        Ok(m) if !m.is_dir() => Err(Error::Input(InputError::field(
            Path::new("swarmbench"),
            FieldError::new(
                option,
                format!("{} exists and is not a directory; expected a directory or a path that does not exist", out.display()),
            ),
        ))),
        _ => Ok(()),
    }
}

/// A single-file `--out` (e.g. `gen --out FILE`) is a regular file or absent, never a
/// symlink, FIFO or device (which an atomic rename would replace).
pub fn check_out_file(option: &str, out: &Path) -> Result<()> {
    match std::fs::symlink_metadata(out) {
        Ok(m) if !m.file_type().is_file() => Err(Error::Input(InputError::field(
            Path::new("swarmbench"),
            FieldError::new(
                option,
                format!("{} exists and is not a regular file; expected a regular file or a path that does not exist", out.display()),
            ),
        ))),
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unsafe_labels_are_named() {
        for bad in ["../../../x", "a/b", ".hidden", "", "tab\there", &"x".repeat(101)] {
            assert!(label_problem(bad).is_some(), "{bad:?}");
        }
        for good in ["dnmpc", "dnmpc M=2", "luis_qp (Clarabel)", "ω-sweep"] {
            assert_eq!(label_problem(good), None, "{good}");
        }
    }
}
