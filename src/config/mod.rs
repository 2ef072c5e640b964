//! Input files -> validated typed values: the one reader of a campaign
//! folder (docs/formats.md), its tests, the material and the stage parameter
//! files.
//!
//! * [`Campaign`]: `campaign.toml` (block, rig, material inline or by path),
//!   `friction.csv`, `wear.csv` and the names of `tests/<name>/`.
//! * [`TestCase`]: `tests/<name>/test.toml`, `mass.csv` and the photos.
//! * [`MaterialFile`]: `material.toml` (or `[material]` inline).
//! * [`StageParams`]: `--params FILE.toml` with `[photo]`, `[mesh]`,
//!   `[solver]` and `[wear]`.
//! * [`defaults`]: the paper's values used when a key is left out, once.
//!
//! TOML files are read with serde and unknown keys are rejected. Every error
//! is a [`ConfigError`] naming the file and, where it can, the line and the
//! key (TOML) or column (CSV).

mod campaign;
pub mod defaults;
mod error;
mod material;
mod params;
mod tables;
mod test_case;
mod toml_doc;

pub use campaign::{Block, BlockKeys, Campaign, CampaignFile, Rig};
pub use error::ConfigError;
pub use material::{prony_toml, yeoh_toml, MaterialFile, YeohParams};
pub use params::{
    parse_friction, read_wear_law, ExtensionTable, MeshTable, MethodName, PhotoTable, SolverTable,
    StageParams, WearBasis, WearLawTable, MAX_MESH_SEGMENTS,
};
pub use tables::{FrictionRow, FrictionTable, WearRow, WearTable};
pub use test_case::{MassRow, MassSeries, PhotoHints, TestCase};
pub use toml_doc::{key_line, parse_table, parse_toml};
