//! `campaign.toml` and its folder (docs/formats.md): block, rig, material, the two
//! characteristics and the names of the validation tests.

use super::error::ConfigError;
use super::material::MaterialFile;
use super::tables::{FrictionTable, WearTable};
use super::toml_doc::{key_line, parse_toml};
use super::{defaults, TestCase};
use crate::error::{Error, Result};
use crate::io::read_text;
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// `[block]` of campaign.toml.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Block {
    /// Block length (mm, along sliding).
    pub length_mm: f64,
    /// Block width (mm, across sliding; 2D results are per mm of it).
    pub width_mm: f64,
    /// Block height (mm).
    pub height_mm: f64,
    /// Rubber density (g/mm³).
    pub density_g_per_mm3: f64,
}

/// `[rig]` of campaign.toml.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rig {
    /// Abrasive (sand paper) track per run L_sp (mm).
    pub abrasive_track_mm: f64,
    /// Acceleration of the ramp a (mm/s²).
    pub acceleration_mm_s2: f64,
    /// Mean friction on the aluminium run-up sheet.
    pub mu_aluminium: f64,
    /// Run-up length on aluminium L_alu (mm; default 100).
    pub aluminium_track_mm: f64,
}

/// A campaign folder.
#[derive(Debug, Clone)]
pub struct Campaign {
    /// The folder.
    pub dir: PathBuf,
    /// `[block]`.
    pub block: Block,
    /// `[rig]`.
    pub rig: Rig,
    /// The material (inline or from the referenced file).
    pub material: MaterialFile,
    /// friction.csv.
    pub friction: FrictionTable,
    /// wear.csv.
    pub wear: WearTable,
    /// Names of the test folders under `tests/` (sorted).
    pub tests: Vec<String>,
}

/// campaign.toml as written: every key optional here, so that the checks
/// below can name the first missing or bad key in the order of docs/formats.md.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct CampaignToml {
    block: Option<BlockToml>,
    rig: Option<RigToml>,
    material: Option<toml::Table>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct BlockToml {
    length_mm: Option<f64>,
    width_mm: Option<f64>,
    height_mm: Option<f64>,
    density_g_per_mm3: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RigToml {
    abrasive_track_mm: Option<f64>,
    acceleration_mm_s2: Option<f64>,
    mu_aluminium: Option<f64>,
    aluminium_track_mm: Option<f64>,
}

/// The text of one TOML file, for errors that name a key's line.
pub(crate) struct Doc<'a> {
    pub(crate) file: &'a Path,
    pub(crate) text: &'a str,
}

impl Doc<'_> {
    /// `v` of key `key`, required to be finite and > 0.
    pub(crate) fn positive(&self, key: &str, v: f64) -> std::result::Result<f64, ConfigError> {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(self.value(key, v, "must be a positive number"))
        }
    }

    /// A required positive key.
    pub(crate) fn required(
        &self,
        key: &str,
        v: Option<f64>,
    ) -> std::result::Result<f64, ConfigError> {
        let v = v.ok_or_else(|| ConfigError::MissingKey {
            file: self.file.to_path_buf(),
            key: key.into(),
        })?;
        self.positive(key, v)
    }

    /// An optional positive key.
    pub(crate) fn optional(
        &self,
        key: &str,
        v: Option<f64>,
    ) -> std::result::Result<Option<f64>, ConfigError> {
        v.map(|v| self.positive(key, v)).transpose()
    }

    /// A [`ConfigError::Value`] at the line of `key`.
    pub(crate) fn value(
        &self,
        key: &str,
        v: impl std::fmt::Display,
        reason: impl Into<String>,
    ) -> ConfigError {
        ConfigError::Value {
            file: self.file.to_path_buf(),
            line: key_line(self.text, key),
            key: key.into(),
            value: v.to_string(),
            reason: reason.into(),
        }
    }

    /// A required table.
    fn table<T>(&self, name: &str, t: Option<T>) -> std::result::Result<T, ConfigError> {
        t.ok_or_else(|| ConfigError::MissingKey {
            file: self.file.to_path_buf(),
            key: format!("[{name}]"),
        })
    }
}

impl Block {
    fn from_toml(doc: &Doc, b: &BlockToml) -> std::result::Result<Block, ConfigError> {
        Ok(Block {
            length_mm: doc.required("block.length_mm", b.length_mm)?,
            width_mm: doc.required("block.width_mm", b.width_mm)?,
            height_mm: doc.required("block.height_mm", b.height_mm)?,
            density_g_per_mm3: doc.required("block.density_g_per_mm3", b.density_g_per_mm3)?,
        })
    }
}

impl Rig {
    fn from_toml(doc: &Doc, r: &RigToml) -> std::result::Result<Rig, ConfigError> {
        Ok(Rig {
            abrasive_track_mm: doc.required("rig.abrasive_track_mm", r.abrasive_track_mm)?,
            acceleration_mm_s2: doc.required("rig.acceleration_mm_s2", r.acceleration_mm_s2)?,
            mu_aluminium: doc.required("rig.mu_aluminium", r.mu_aluminium)?,
            aluminium_track_mm: doc
                .optional("rig.aluminium_track_mm", r.aluminium_track_mm)?
                .unwrap_or(defaults::RIG.aluminium_track_mm),
        })
    }
}

/// What campaign.toml holds: block, rig and material.
#[derive(Debug, Clone)]
pub struct CampaignFile {
    /// `[block]`.
    pub block: Block,
    /// `[rig]`.
    pub rig: Rig,
    /// `[material]`, inline or by path.
    pub material: MaterialFile,
}

/// The `[block]` keys of a campaign.toml that may hold only them (as the
/// photo chain reads it: the rig and the material are not needed there).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct BlockKeys {
    /// `block.length_mm`, if given.
    pub length_mm: Option<f64>,
    /// `block.width_mm`, if given.
    pub width_mm: Option<f64>,
    /// `block.density_g_per_mm3`, if given.
    pub density_g_per_mm3: Option<f64>,
}

/// campaign.toml's path and text, read once.
struct Source {
    file: PathBuf,
    text: String,
}

impl Source {
    fn read(dir: &Path) -> Result<(Source, CampaignToml)> {
        let file = dir.join("campaign.toml");
        let text = read_text(&file)?;
        let raw = parse_toml(&text, &file)?;
        Ok((Source { file, text }, raw))
    }

    fn doc(&self) -> Doc<'_> {
        Doc {
            file: &self.file,
            text: &self.text,
        }
    }
}

impl CampaignFile {
    /// Read the `[block]` keys of `<dir>/campaign.toml`, each validated if
    /// given; `None` if the file has no `[block]`. Unknown keys are errors.
    pub fn read_block(dir: &Path) -> Result<Option<BlockKeys>> {
        let (src, raw) = Source::read(dir)?;
        let doc = src.doc();
        let Some(b) = raw.block else {
            return Ok(None);
        };
        Ok(Some(BlockKeys {
            length_mm: doc.optional("block.length_mm", b.length_mm)?,
            width_mm: doc.optional("block.width_mm", b.width_mm)?,
            density_g_per_mm3: doc.optional("block.density_g_per_mm3", b.density_g_per_mm3)?,
        }))
    }

    /// Read and validate the `[rig]` of `<dir>/campaign.toml` by the rules
    /// of [`CampaignFile::read`] (required, every key checked), without the
    /// material: for the commands that do not simulate (`fit wear`, `loop`)
    /// but must not accept a campaign the others refuse.
    pub fn read_rig(dir: &Path) -> Result<Rig> {
        let (src, raw) = Source::read(dir)?;
        let doc = src.doc();
        Ok(Rig::from_toml(&doc, &doc.table("rig", raw.rig)?)?)
    }

    /// Read and validate `<dir>/campaign.toml` (the material by path is read
    /// relative to `dir`).
    pub fn read(dir: &Path) -> Result<CampaignFile> {
        let (src, raw) = Source::read(dir)?;
        let doc = src.doc();
        let block = Block::from_toml(&doc, &doc.table("block", raw.block)?)?;
        let rig = Rig::from_toml(&doc, &doc.table("rig", raw.rig)?)?;
        let m = doc.table("material", raw.material)?;
        let material = match m.get("file") {
            Some(toml::Value::String(rel)) if m.len() == 1 => MaterialFile::read(&dir.join(rel))?,
            Some(toml::Value::String(_)) => {
                return Err(ConfigError::Invalid {
                    file: src.file.clone(),
                    reason: "`[material]` has `file` and inline keys: use one or the other".into(),
                }
                .into())
            }
            Some(v) => {
                return Err(doc
                    .value("material.file", v, "must be a string path")
                    .into())
            }
            None => MaterialFile::parse(&src.text, &src.file)?,
        };
        Ok(CampaignFile {
            block,
            rig,
            material,
        })
    }
}

impl Campaign {
    /// Read and validate a campaign folder.
    pub fn read(dir: &Path) -> Result<Campaign> {
        let CampaignFile {
            block,
            rig,
            material,
        } = CampaignFile::read(dir)?;
        let friction = FrictionTable::read(&dir.join("friction.csv"))?;
        let wear = WearTable::read(&dir.join("wear.csv"))?;
        let mut tests = Vec::new();
        let tdir = dir.join("tests");
        if tdir.is_dir() {
            for e in std::fs::read_dir(&tdir).map_err(|e| Error::io(&tdir, e))? {
                let e = e.map_err(|e| Error::io(&tdir, e))?;
                if e.path().is_dir() {
                    tests.push(e.file_name().to_string_lossy().into_owned());
                }
            }
        }
        tests.sort();
        Ok(Campaign {
            dir: dir.to_path_buf(),
            block,
            rig,
            material,
            friction,
            wear,
            tests,
        })
    }

    /// Read the test `tests/<name>/` of this campaign.
    pub fn test(&self, name: &str) -> Result<TestCase> {
        TestCase::read(&self.dir.join("tests").join(name))
    }
}
