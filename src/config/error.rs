//! Errors of the input files: every one names the file, and where it can the
//! line, the column or key, and the value that failed.

use std::path::PathBuf;

/// A campaign, test, parameter, material or data file that cannot be used.
/// Lines are 1-based; keys are written as dotted paths (`block.length_mm`).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ConfigError {
    /// A CSV table has a problem at a line and column. A problem of the
    /// whole line or file (a row of the wrong length, no header, no rows)
    /// has the column `*` and names no column in its message.
    #[error("{}:{line}: {}{reason}", file.display(), column_part(column))]
    Csv {
        file: PathBuf,
        line: usize,
        column: String,
        reason: String,
    },
    /// A TOML file is not valid TOML, or a value has the wrong type.
    #[error("{}:{line}: {reason}", file.display())]
    Syntax {
        file: PathBuf,
        line: usize,
        reason: String,
    },
    /// A key that the format does not define (a misspelt key would otherwise
    /// silently fall back to its default).
    #[error("{}:{line}: unknown key `{key}` (expected one of: {expected})", file.display())]
    UnknownKey {
        file: PathBuf,
        line: usize,
        key: String,
        expected: String,
    },
    /// A required key is missing.
    #[error("{}: required key `{key}` is missing", file.display())]
    MissingKey { file: PathBuf, key: String },
    /// A key has a value out of its range.
    #[error("{}:{line}: key `{key}` = {value}: {reason}", file.display())]
    Value {
        file: PathBuf,
        line: usize,
        key: String,
        value: String,
        reason: String,
    },
    /// A file-level problem: a missing file of a folder, an incomplete table,
    /// contradicting keys.
    #[error("{}: {reason}", file.display())]
    Invalid { file: PathBuf, reason: String },
}

/// `column 'NAME': ` for a cell's problem, nothing for a line's (`*`).
fn column_part(column: &str) -> String {
    if column.is_empty() || column == "*" {
        String::new()
    } else {
        format!("column '{column}': ")
    }
}
