//! Typed errors that carry the values that failed.
//!
//! Every stage owns its own error enum (next to its code); this crate-level
//! [`Error`] wraps them so that the CLI can map any failure to a clear message
//! and an exit code. Input problems (bad file, bad value, a block that is not
//! in the photo, a diverging solver) exit with code 2.

use std::path::PathBuf;

/// Crate-level error.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// A CSV file has a problem at a given line (1-based) and column.
    #[error("{file}:{line}: column '{column}': {reason}")]
    Csv {
        file: PathBuf,
        line: usize,
        column: String,
        reason: String,
    },
    /// A TOML/JSON input file is malformed or has an invalid key.
    #[error("{file}: {reason}")]
    Config { file: PathBuf, reason: String },
    /// An image could not be decoded.
    #[error("{file}: cannot read image: {reason}")]
    Image { file: PathBuf, reason: String },
    /// A command-line value is out of range.
    #[error("invalid argument {name} = {value}: {reason}")]
    Argument {
        name: String,
        value: String,
        reason: String,
    },
    /// A stage failed on valid-looking input; the message names the value.
    #[error("{context}: {reason}")]
    Stage { context: String, reason: String },
}

impl Error {
    /// Exit code for the CLI: 2 for every input or numerical problem.
    pub fn exit_code(&self) -> i32 {
        2
    }

    /// Build an [`Error::Io`] for `path`.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            source,
        }
    }

    /// Build an [`Error::Stage`] with a context (e.g. a file name) and a reason.
    pub fn stage(context: impl Into<String>, reason: impl std::fmt::Display) -> Self {
        Error::Stage {
            context: context.into(),
            reason: reason.to_string(),
        }
    }
}

/// Crate result alias.
pub type Result<T> = std::result::Result<T, Error>;
