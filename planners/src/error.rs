//! Input errors: every rejected file names the file, the field and what was expected.

use std::path::PathBuf;

/// A problem with one field of an input, before the file name is known.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("field `{field}`: {reason}")]
pub struct FieldError {
    /// Dotted path of the field, e.g. `uav[1].position` (0-based indices).
    pub field: String,
    /// What was expected, in words.
    pub reason: String,
}

impl FieldError {
    pub fn new(field: impl Into<String>, reason: impl Into<String>) -> Self {
        Self { field: field.into(), reason: reason.into() }
    }
}

/// A rejected input file (scenario, experiment or instance).
#[derive(Debug, thiserror::Error)]
pub enum InputError {
    #[error("{file}: cannot read the file: {source}")]
    Io { file: PathBuf, source: std::io::Error },
    #[error("{file}: {error}")]
    Field { file: PathBuf, error: FieldError },
    #[error("{file}: not valid {format}: {reason}")]
    Syntax { file: PathBuf, format: &'static str, reason: String },
}

impl InputError {
    pub fn field(file: impl Into<PathBuf>, error: FieldError) -> Self {
        Self::Field { file: file.into(), error }
    }
}

/// Deserialize TOML text, naming the offending field's path on error.
pub fn from_toml<T: serde::de::DeserializeOwned>(file: &std::path::Path, text: &str) -> Result<T, InputError> {
    let de = toml::Deserializer::parse(text).map_err(|e| InputError::Syntax {
        file: file.to_path_buf(),
        format: "TOML",
        reason: e.to_string(),
    })?;
    serde_path_to_error::deserialize(de).map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner();
        let reason = inner.message().to_string();
        let reason = match inner.span() {
            Some(span) => format!("{reason} (at line {})", line_of(text, span.start)),
            None => reason,
        };
        if path == "." || path.is_empty() {
            InputError::Syntax { file: file.to_path_buf(), format: "TOML", reason }
        } else {
            InputError::field(file, FieldError::new(path, reason))
        }
    })
}

/// Deserialize JSON text, naming the offending field's path on error.
pub fn from_json<T: serde::de::DeserializeOwned>(file: &std::path::Path, text: &str) -> Result<T, InputError> {
    let mut de = serde_json::Deserializer::from_str(text);
    serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let path = e.path().to_string();
        let reason = e.into_inner().to_string();
        if path == "." || path.is_empty() {
            InputError::Syntax { file: file.to_path_buf(), format: "JSON", reason }
        } else {
            InputError::field(file, FieldError::new(path, reason))
        }
    })
}

fn line_of(text: &str, byte: usize) -> usize {
    text.as_bytes()[..byte.min(text.len())].iter().filter(|&&b| b == b'\n').count() + 1
}

/// The largest input file read (scenario, experiment, instance): far above any real one, and
/// a bound on what a device like /dev/zero or a wrong path can make the harness read.
pub const MAX_INPUT_BYTES: u64 = 256 << 20;

/// Reads a text file of at most [`MAX_INPUT_BYTES`], mapping I/O errors to [`InputError::Io`].
pub fn read_file(file: &std::path::Path) -> Result<String, InputError> {
    use std::io::Read;
    let io = |source| InputError::Io { file: file.to_path_buf(), source };
    let mut bytes = Vec::new();
    std::fs::File::open(file).and_then(|f| f.take(MAX_INPUT_BYTES + 1).read_to_end(&mut bytes)).map_err(io)?;
    if bytes.len() as u64 > MAX_INPUT_BYTES {
        return Err(io(std::io::Error::other(format!("larger than {} MiB, not an input file", MAX_INPUT_BYTES >> 20))));
    }
    String::from_utf8(bytes).map_err(|e| io(std::io::Error::new(std::io::ErrorKind::InvalidData, format!("not UTF-8 text ({e})"))))
}
