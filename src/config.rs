//! Campaign folders (FORMATS.md) -> validated typed values.
//!
//! `Campaign::read(dir)` reads `campaign.toml` (block, rig, material inline or
//! by path), `friction.csv`, `wear.csv` and the names of `tests/<name>/`.
//! Every error names the file, the line (CSV) or the key (TOML) and what is
//! wrong. Extra numeric columns of the CSV tables are kept (as covariates);
//! extra non-numeric columns are rejected, since FORMATS.md allows only
//! numeric extras.

use crate::error::{Error, Result};
use crate::io::{read_csv, read_text, CsvTable};
use crate::material::MaterialFile;
use std::path::{Path, PathBuf};

/// `[block]` of campaign.toml.
#[derive(Debug, Clone, PartialEq)]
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
#[derive(Debug, Clone, PartialEq)]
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

/// One row of friction.csv.
#[derive(Debug, Clone, PartialEq)]
pub struct FrictionRow {
    /// 1-based line in the file.
    pub line: usize,
    /// Pressure (MPa).
    pub pressure_mpa: f64,
    /// Velocity (mm/s).
    pub velocity_mm_s: f64,
    /// Mean steady-state friction coefficient.
    pub mu: f64,
    /// Standard deviation, if given.
    pub mu_std: Option<f64>,
    /// Repetitions, if given.
    pub repetitions: Option<f64>,
    /// Extra numeric columns, in the order of [`FrictionTable::extra_columns`].
    pub extra: Vec<f64>,
}

/// friction.csv: the quasi-steady friction characteristic μ_sp(p, v).
#[derive(Debug, Clone, PartialEq)]
pub struct FrictionTable {
    /// File read.
    pub file: PathBuf,
    /// Rows in file order.
    pub rows: Vec<FrictionRow>,
    /// Names of the extra numeric columns.
    pub extra_columns: Vec<String>,
}

/// One row of wear.csv.
#[derive(Debug, Clone, PartialEq)]
pub struct WearRow {
    /// 1-based line in the file.
    pub line: usize,
    /// Pressure (MPa).
    pub pressure_mpa: f64,
    /// Velocity (mm/s).
    pub velocity_mm_s: f64,
    /// Abrasive sliding distance of the weighing (mm).
    pub sliding_distance_mm: f64,
    /// Mean mass loss (mg).
    pub mass_loss_mg: f64,
    /// Standard deviation (mg), if given.
    pub mass_loss_std_mg: Option<f64>,
    /// Repetitions, if given.
    pub repetitions: Option<f64>,
    /// Friction measured in the same runs, if given.
    pub mu: Option<f64>,
    /// Extra numeric columns (covariates), in the order of [`WearTable::extra_columns`].
    pub extra: Vec<f64>,
}

/// wear.csv: the quasi-steady wear characteristic.
#[derive(Debug, Clone, PartialEq)]
pub struct WearTable {
    /// File read.
    pub file: PathBuf,
    /// Rows in file order.
    pub rows: Vec<WearRow>,
    /// Names of the extra numeric columns (candidate covariates).
    pub extra_columns: Vec<String>,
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

/// Result of μ_sp(p, v): the value and a note when (p, v) lies outside the
/// measured grid and was clamped to it.
#[derive(Debug, Clone, PartialEq)]
pub struct Interpolated {
    /// μ_sp.
    pub mu: f64,
    /// Clamping note, if any.
    pub note: Option<String>,
}

fn cfg_err(file: &Path, reason: impl Into<String>) -> Error {
    Error::Config {
        file: file.to_path_buf(),
        reason: reason.into(),
    }
}

fn get_f64(t: &toml::Table, section: &str, key: &str, file: &Path) -> Result<Option<f64>> {
    match t.get(key) {
        None => Ok(None),
        Some(toml::Value::Float(v)) => Ok(Some(*v)),
        Some(toml::Value::Integer(v)) => Ok(Some(*v as f64)),
        Some(v) => Err(cfg_err(
            file,
            format!("key `{section}.{key}` must be a number, found {v}"),
        )),
    }
}

fn req_positive(t: &toml::Table, section: &str, key: &str, file: &Path) -> Result<f64> {
    let v = get_f64(t, section, key, file)?
        .ok_or_else(|| cfg_err(file, format!("required key `{section}.{key}` is missing")))?;
    positive_key(v, section, key, file)
}

fn positive_key(v: f64, section: &str, key: &str, file: &Path) -> Result<f64> {
    if !(v.is_finite() && v > 0.0) {
        return Err(cfg_err(
            file,
            format!("key `{section}.{key}` = {v} must be a positive number"),
        ));
    }
    Ok(v)
}

fn section<'a>(root: &'a toml::Table, name: &str, file: &Path) -> Result<&'a toml::Table> {
    match root.get(name) {
        Some(toml::Value::Table(t)) => Ok(t),
        Some(_) => Err(cfg_err(
            file,
            format!("`{name}` must be a table `[{name}]`"),
        )),
        None => Err(cfg_err(
            file,
            format!("required table `[{name}]` is missing"),
        )),
    }
}

fn check_keys(t: &toml::Table, section: &str, allowed: &[&str], file: &Path) -> Result<()> {
    for k in t.keys() {
        if !allowed.contains(&k.as_str()) {
            return Err(cfg_err(
                file,
                format!(
                    "unknown key `{section}.{k}` (expected one of: {})",
                    allowed.join(", ")
                ),
            ));
        }
    }
    Ok(())
}

impl Campaign {
    /// Read and validate a campaign folder.
    pub fn read(dir: &Path) -> Result<Campaign> {
        let file = dir.join("campaign.toml");
        let text = read_text(&file)?;
        let root: toml::Table = text
            .parse()
            .map_err(|e: toml::de::Error| cfg_err(&file, e.to_string()))?;
        for k in root.keys() {
            if !["block", "rig", "material"].contains(&k.as_str()) {
                return Err(cfg_err(
                    &file,
                    format!("unknown table `{k}` (expected block, rig, material)"),
                ));
            }
        }
        let b = section(&root, "block", &file)?;
        check_keys(
            b,
            "block",
            &["length_mm", "width_mm", "height_mm", "density_g_per_mm3"],
            &file,
        )?;
        let block = Block {
            length_mm: req_positive(b, "block", "length_mm", &file)?,
            width_mm: req_positive(b, "block", "width_mm", &file)?,
            height_mm: req_positive(b, "block", "height_mm", &file)?,
            density_g_per_mm3: req_positive(b, "block", "density_g_per_mm3", &file)?,
        };
        let r = section(&root, "rig", &file)?;
        check_keys(
            r,
            "rig",
            &[
                "abrasive_track_mm",
                "acceleration_mm_s2",
                "mu_aluminium",
                "aluminium_track_mm",
            ],
            &file,
        )?;
        let rig = Rig {
            abrasive_track_mm: req_positive(r, "rig", "abrasive_track_mm", &file)?,
            acceleration_mm_s2: req_positive(r, "rig", "acceleration_mm_s2", &file)?,
            mu_aluminium: req_positive(r, "rig", "mu_aluminium", &file)?,
            aluminium_track_mm: match get_f64(r, "rig", "aluminium_track_mm", &file)? {
                Some(v) => positive_key(v, "rig", "aluminium_track_mm", &file)?,
                None => 100.0,
            },
        };
        let m = section(&root, "material", &file)?;
        let material = match m.get("file") {
            Some(toml::Value::String(rel)) => {
                if m.len() > 1 {
                    return Err(cfg_err(
                        &file,
                        "`[material]` has `file` and inline keys: use one or the other",
                    ));
                }
                MaterialFile::read(&dir.join(rel))?
            }
            Some(v) => {
                return Err(cfg_err(
                    &file,
                    format!("key `material.file` must be a string path, found {v}"),
                ))
            }
            None => {
                let mut wrapper = toml::Table::new();
                wrapper.insert("material".into(), toml::Value::Table(m.clone()));
                MaterialFile::parse(&toml::to_string(&wrapper).unwrap_or_default(), &file)?
            }
        };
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
}

/// Parse the extra (non-contract) columns of a row as numbers.
fn extras(t: &CsvTable, known: &[&str], line: usize, cells: &[String]) -> Result<Vec<f64>> {
    t.header
        .iter()
        .enumerate()
        .filter(|(_, h)| !known.contains(&h.as_str()))
        .map(|(i, h)| {
            t.parse_f64(line, h, &cells[i]).map_err(|_| {
                t.error(
                    line,
                    h,
                    format!(
                        "extra column '{h}' must be numeric (found '{}'); FORMATS.md keeps only numeric extra columns",
                        cells[i]
                    ),
                )
            })
        })
        .collect()
}

fn opt(t: &CsvTable, name: &str, line: usize, cells: &[String]) -> Result<Option<f64>> {
    match t.optional_column(name) {
        Some(c) if !cells[c].is_empty() => Ok(Some(t.parse_f64(line, name, &cells[c])?)),
        _ => Ok(None),
    }
}

fn pos(t: &CsvTable, name: &str, line: usize, v: f64) -> Result<f64> {
    if v > 0.0 {
        Ok(v)
    } else {
        Err(t.error(line, name, format!("{v} must be positive")))
    }
}

impl FrictionTable {
    const KNOWN: [&'static str; 5] = [
        "pressure_mpa",
        "velocity_mm_s",
        "mu",
        "mu_std",
        "repetitions",
    ];

    /// Read and validate friction.csv.
    pub fn read(path: &Path) -> Result<Self> {
        Self::from_table(&read_csv(path)?)
    }

    /// Validate a parsed table.
    pub fn from_table(t: &CsvTable) -> Result<Self> {
        let (cp, cv, cm) = (
            t.column("pressure_mpa")?,
            t.column("velocity_mm_s")?,
            t.column("mu")?,
        );
        let mut rows: Vec<FrictionRow> = Vec::new();
        for (line, cells) in &t.rows {
            let p = pos(
                t,
                "pressure_mpa",
                *line,
                t.parse_f64(*line, "pressure_mpa", &cells[cp])?,
            )?;
            let v = pos(
                t,
                "velocity_mm_s",
                *line,
                t.parse_f64(*line, "velocity_mm_s", &cells[cv])?,
            )?;
            let mu = pos(t, "mu", *line, t.parse_f64(*line, "mu", &cells[cm])?)?;
            if let Some(prev) = rows
                .iter()
                .find(|r| r.pressure_mpa == p && r.velocity_mm_s == v)
            {
                return Err(t.error(
                    *line,
                    "pressure_mpa",
                    format!("condition (p = {p}, v = {v}) repeats line {}", prev.line),
                ));
            }
            rows.push(FrictionRow {
                line: *line,
                pressure_mpa: p,
                velocity_mm_s: v,
                mu,
                mu_std: opt(t, "mu_std", *line, cells)?,
                repetitions: opt(t, "repetitions", *line, cells)?,
                extra: extras(t, &Self::KNOWN, *line, cells)?,
            });
        }
        if rows.is_empty() {
            return Err(t.error(1, "*", "no data rows"));
        }
        Ok(FrictionTable {
            file: t.file.clone(),
            rows,
            extra_columns: t
                .header
                .iter()
                .filter(|h| !Self::KNOWN.contains(&h.as_str()))
                .cloned()
                .collect(),
        })
    }

    /// μ_sp(p, v): bilinear in p and ln v over the measured grid; (p, v)
    /// outside the grid is clamped to it (with a note). If the grid is
    /// incomplete around (p, v), the error names the missing condition.
    pub fn mu_sp(&self, p: f64, v: f64) -> Result<Interpolated> {
        let mut ps: Vec<f64> = self.rows.iter().map(|r| r.pressure_mpa).collect();
        let mut vs: Vec<f64> = self.rows.iter().map(|r| r.velocity_mm_s).collect();
        ps.sort_by(|a, b| a.partial_cmp(b).unwrap());
        ps.dedup();
        vs.sort_by(|a, b| a.partial_cmp(b).unwrap());
        vs.dedup();
        let mut note = None;
        let pc = p.clamp(ps[0], *ps.last().unwrap());
        let vc = v.clamp(vs[0], *vs.last().unwrap());
        if pc != p || vc != v {
            note = Some(format!(
                "(p = {p}, v = {v}) lies outside the measured grid of {}: clamped to (p = {pc}, v = {vc})",
                self.file.display()
            ));
        }
        let bracket = |g: &[f64], x: f64| -> (usize, usize) {
            if g.len() == 1 {
                return (0, 0);
            }
            let i = g
                .iter()
                .rposition(|&a| a <= x)
                .unwrap_or(0)
                .min(g.len() - 2);
            (i, i + 1)
        };
        let (i0, i1) = bracket(&ps, pc);
        let (j0, j1) = bracket(&vs, vc);
        let at = |pi: f64, vj: f64| -> Result<f64> {
            self.rows
                .iter()
                .find(|r| r.pressure_mpa == pi && r.velocity_mm_s == vj)
                .map(|r| r.mu)
                .ok_or_else(|| {
                    cfg_err(
                        &self.file,
                        format!("interpolating μ at (p = {p}, v = {v}) needs the condition (p = {pi}, v = {vj}), which is missing: add that row or a full (p, v) grid"),
                    )
                })
        };
        let tp = if i1 == i0 {
            0.0
        } else {
            (pc - ps[i0]) / (ps[i1] - ps[i0])
        };
        let tv = if j1 == j0 {
            0.0
        } else {
            (vc.ln() - vs[j0].ln()) / (vs[j1].ln() - vs[j0].ln())
        };
        let m00 = at(ps[i0], vs[j0])?;
        let m10 = at(ps[i1], vs[j0])?;
        let m01 = at(ps[i0], vs[j1])?;
        let m11 = at(ps[i1], vs[j1])?;
        let mu = (1.0 - tp) * (1.0 - tv) * m00
            + tp * (1.0 - tv) * m10
            + (1.0 - tp) * tv * m01
            + tp * tv * m11;
        Ok(Interpolated { mu, note })
    }
}

impl WearTable {
    const KNOWN: [&'static str; 7] = [
        "pressure_mpa",
        "velocity_mm_s",
        "sliding_distance_mm",
        "mass_loss_mg",
        "mass_loss_std_mg",
        "repetitions",
        "mu",
    ];

    /// Read and validate wear.csv.
    pub fn read(path: &Path) -> Result<Self> {
        Self::from_table(&read_csv(path)?)
    }

    /// Validate a parsed table.
    pub fn from_table(t: &CsvTable) -> Result<Self> {
        let cp = t.column("pressure_mpa")?;
        let cv = t.column("velocity_mm_s")?;
        let cd = t.column("sliding_distance_mm")?;
        let cm = t.column("mass_loss_mg")?;
        let mut rows = Vec::new();
        for (line, cells) in &t.rows {
            let line = *line;
            let mass = t.parse_f64(line, "mass_loss_mg", &cells[cm])?;
            if mass < 0.0 {
                return Err(t.error(line, "mass_loss_mg", format!("{mass} must not be negative")));
            }
            rows.push(WearRow {
                line,
                pressure_mpa: pos(
                    t,
                    "pressure_mpa",
                    line,
                    t.parse_f64(line, "pressure_mpa", &cells[cp])?,
                )?,
                velocity_mm_s: pos(
                    t,
                    "velocity_mm_s",
                    line,
                    t.parse_f64(line, "velocity_mm_s", &cells[cv])?,
                )?,
                sliding_distance_mm: pos(
                    t,
                    "sliding_distance_mm",
                    line,
                    t.parse_f64(line, "sliding_distance_mm", &cells[cd])?,
                )?,
                mass_loss_mg: mass,
                mass_loss_std_mg: opt(t, "mass_loss_std_mg", line, cells)?,
                repetitions: opt(t, "repetitions", line, cells)?,
                mu: opt(t, "mu", line, cells)?,
                extra: extras(t, &Self::KNOWN, line, cells)?,
            });
        }
        if rows.is_empty() {
            return Err(t.error(1, "*", "no data rows"));
        }
        Ok(WearTable {
            file: t.file.clone(),
            rows,
            extra_columns: t
                .header
                .iter()
                .filter(|h| !Self::KNOWN.contains(&h.as_str()))
                .cloned()
                .collect(),
        })
    }
}
