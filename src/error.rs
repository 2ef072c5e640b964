//! Typed errors that carry the values that failed.
//!
//! Every stage owns its own error enum (next to its code); this crate-level
//! [`Error`] wraps each of them unchanged (`#[from]`), so that a caller can
//! match the stage's variant (`Error::Fe(FeError::Diverged { .. })`, a bad
//! file `Error::Config(..)` against a bad value) and the CLI can map any
//! failure to a message and an exit code ([`crate::cli::exit_code`]).
//! [`Error::Context`] adds where a stage error happened (a file, a photo)
//! without hiding it: [`Error::root`] gives the wrapped error back.

use crate::compare::PhotoWearError;
use crate::config::ConfigError;
use crate::discrepancy::DiscrepancyError;
use crate::fe::FeError;
use crate::geometry::GeometryError;
use crate::identify::IdentifyError;
use crate::material::{FrictionError, ParamError};
use crate::mesh::MeshError;
use crate::photo::align::AlignError;
use crate::photo::ContourError;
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
    /// An input file (campaign, test, material, parameters, CSV table) is
    /// malformed or holds a bad value.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// An image could not be decoded.
    #[error("{file}: cannot read image: {reason}")]
    Image { file: PathBuf, reason: String },
    /// An output could not be encoded (PNG, JSON).
    #[error("{what}: cannot encode: {reason}")]
    Encode { what: String, reason: String },
    /// A command-line value is out of range.
    #[error("invalid argument {name} = {value}: {reason}")]
    Argument {
        name: String,
        value: String,
        reason: String,
    },
    /// The photo -> contour stage failed.
    #[error("photo contour: {0}")]
    Photo(#[from] ContourError),
    /// The photo-pair alignment failed.
    #[error("align: {0}")]
    Align(#[from] AlignError),
    /// Photo-derived wear could not be computed.
    #[error("photo wear: {0}")]
    PhotoWear(#[from] PhotoWearError),
    /// The contour geometry (checks, spline, seeding) failed.
    #[error("contour geometry: {0}")]
    Geometry(#[from] GeometryError),
    /// The mesh stage failed or a mesh file is bad (a file error names the
    /// file and line first).
    #[error("{}", mesh_message(.0))]
    Mesh(#[from] MeshError),
    /// The FE solver failed.
    #[error("fe: {0}")]
    Fe(#[from] FeError),
    /// A material parameter is invalid.
    #[error("material: {0}")]
    Material(#[from] ParamError),
    /// The friction characteristic cannot give μ_sp.
    #[error("friction: {0}")]
    Friction(#[from] FrictionError),
    /// Parameter identification failed.
    #[error("{0}")]
    Identify(#[from] IdentifyError),
    /// The discrepancy loop cannot run on this campaign.
    #[error("{0}")]
    Discrepancy(#[from] DiscrepancyError),
    /// A stage error with where it happened (a file, a photo, a command).
    #[error("{context}: {source}")]
    Context {
        context: String,
        #[source]
        source: Box<Error>,
    },
    /// A stage failed on valid-looking input; the message names the value.
    /// (Kept for the call sites whose stage has no error enum yet.)
    #[error("{context}: {reason}")]
    Stage { context: String, reason: String },
}

impl Error {
    /// Exit code for the CLI (see [`crate::cli::exit_code`]).
    pub fn exit_code(&self) -> i32 {
        crate::cli::exit_code(self)
    }

    /// Build an [`Error::Io`] for `path`.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            source,
        }
    }

    /// Build an [`Error::Config`] for a file-level problem.
    pub fn config(file: impl Into<PathBuf>, reason: impl Into<String>) -> Self {
        Error::Config(ConfigError::Invalid {
            file: file.into(),
            reason: reason.into(),
        })
    }

    /// Build an [`Error::Config`] for a CSV cell or line.
    pub fn csv(
        file: impl Into<PathBuf>,
        line: usize,
        column: impl Into<String>,
        reason: impl Into<String>,
    ) -> Self {
        Error::Config(ConfigError::Csv {
            file: file.into(),
            line,
            column: column.into(),
            reason: reason.into(),
        })
    }

    /// Wrap `e` with where it happened.
    pub fn context(context: impl Into<String>, e: impl Into<Error>) -> Self {
        Error::Context {
            context: context.into(),
            source: Box::new(e.into()),
        }
    }

    /// The error without its [`Error::Context`] wrappers.
    pub fn root(&self) -> &Error {
        match self {
            Error::Context { source, .. } => source.root(),
            other => other,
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

fn mesh_message(e: &MeshError) -> String {
    match e {
        MeshError::Parse { .. } => e.to_string(),
        other => format!("mesh: {other}"),
    }
}

/// Crate result alias.
pub type Result<T> = std::result::Result<T, Error>;
