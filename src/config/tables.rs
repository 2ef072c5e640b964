//! friction.csv and wear.csv (docs/formats.md): the quasi-steady friction and
//! wear characteristics, one row per test condition (a condition, the pair
//! pressure and velocity, given twice is an error naming both lines). Every error names the
//! file, the line and the column. Extra numeric columns are kept (candidate
//! covariates for the residual analysis, `src/discrepancy/`); an extra column
//! with a cell that is not a number is not a covariate: it is ignored and
//! the table says so in its `notes`. A NaN or infinite cell of an otherwise
//! numeric extra column is an error naming the file and line.

use super::error::ConfigError;
use crate::error::Result;
use crate::io::{read_csv, CsvTable};
use crate::material::{FrictionMap, Interpolated};
use std::path::{Path, PathBuf};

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
    /// What was read but not kept (an extra column that is not numeric).
    pub notes: Vec<String>,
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
    /// What was read but not kept (an extra column that is not numeric).
    pub notes: Vec<String>,
}

/// The extra (non-contract) columns: those whose every cell reads as a
/// number (NaN and inf included, which [`extras`] then rejects with the
/// line) are kept as covariates, in file order; the others are ignored with
/// a note naming the first cell that is not a number.
fn numeric_extras(t: &CsvTable, known: &[&str]) -> (Vec<usize>, Vec<String>, Vec<String>) {
    let (mut idx, mut names, mut notes) = (Vec::new(), Vec::new(), Vec::new());
    for (i, h) in t.header.iter().enumerate() {
        if known.contains(&h.as_str()) {
            continue;
        }
        match t.rows.iter().find(|(_, c)| c[i].parse::<f64>().is_err()) {
            None => {
                idx.push(i);
                names.push(h.clone());
            }
            Some((line, cells)) => notes.push(format!(
                "{}:{line}: extra column '{h}' is not numeric ('{}'): ignored (not a covariate)",
                t.file.display(),
                cells[i]
            )),
        }
    }
    (idx, names, notes)
}

/// Parse the numeric extra columns `idx` of a row (finite numbers only).
fn extras(t: &CsvTable, idx: &[usize], line: usize, cells: &[String]) -> Result<Vec<f64>> {
    idx.iter()
        .map(|&i| t.parse_f64(line, &t.header[i], &cells[i]))
        .collect()
}

fn opt(t: &CsvTable, name: &str, line: usize, cells: &[String]) -> Result<Option<f64>> {
    match t.optional_column(name) {
        Some(c) if !cells[c].is_empty() => Ok(Some(t.parse_f64(line, name, &cells[c])?)),
        _ => Ok(None),
    }
}

/// An optional value that must be ≥ 0 (a standard deviation).
fn non_negative(v: Option<f64>, t: &CsvTable, name: &str, line: usize) -> Result<Option<f64>> {
    match v {
        Some(x) if x < 0.0 => Err(t.error(
            line,
            name,
            format!("{x} must not be negative (a standard deviation)"),
        )),
        v => Ok(v),
    }
}

/// The cell of column `c` (called `name`) as a number > 0.
fn positive(t: &CsvTable, c: usize, name: &str, line: usize, cells: &[String]) -> Result<f64> {
    let v = t.parse_f64(line, name, &cells[c])?;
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
        let (extra_idx, extra_columns, notes) = numeric_extras(t, &Self::KNOWN);
        let mut rows: Vec<FrictionRow> = Vec::new();
        for (line, cells) in &t.rows {
            let p = positive(t, cp, "pressure_mpa", *line, cells)?;
            let v = positive(t, cv, "velocity_mm_s", *line, cells)?;
            let mu = positive(t, cm, "mu", *line, cells)?;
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
                extra: extras(t, &extra_idx, *line, cells)?,
            });
        }
        if rows.is_empty() {
            return Err(t.error(t.header_line, "*", "no data rows"));
        }
        Ok(FrictionTable {
            file: t.file.clone(),
            rows,
            extra_columns,
            notes,
        })
    }

    /// The μ_sp(p, v) model of these rows ([`FrictionMap`]).
    pub fn map(&self) -> FrictionMap {
        let points = self
            .rows
            .iter()
            .map(|r| [r.pressure_mpa, r.velocity_mm_s, r.mu])
            .collect();
        FrictionMap::new(points, self.file.display().to_string())
            .expect("a validated friction table has rows")
    }

    /// μ_sp(p, v) of [`FrictionTable::map`]; a grid corner the interpolation
    /// needs but the file lacks is an error naming the file.
    pub fn mu_sp(&self, p: f64, v: f64) -> Result<Interpolated> {
        self.map().mu_sp(p, v).map_err(|e| {
            ConfigError::Invalid {
                file: self.file.clone(),
                reason: e.to_string(),
            }
            .into()
        })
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
        let (extra_idx, extra_columns, notes) = numeric_extras(t, &Self::KNOWN);
        let mut rows: Vec<WearRow> = Vec::new();
        for (line, cells) in &t.rows {
            let line = *line;
            let mass = t.parse_f64(line, "mass_loss_mg", &cells[cm])?;
            if mass < 0.0 {
                return Err(t.error(line, "mass_loss_mg", format!("{mass} must not be negative")));
            }
            let p = positive(t, cp, "pressure_mpa", line, cells)?;
            let v = positive(t, cv, "velocity_mm_s", line, cells)?;
            // One row per condition (docs/formats.md): a condition measured
            // again is averaged into its row (mass_loss_mg the mean,
            // mass_loss_std_mg and repetitions), not given a second row,
            // which would count it twice in the fit.
            if let Some(prev) = rows
                .iter()
                .find(|r| r.pressure_mpa == p && r.velocity_mm_s == v)
            {
                return Err(t.error(
                    line,
                    "pressure_mpa",
                    format!(
                        "condition (p = {p}, v = {v}) repeats line {}: give one row per condition, \
                         with the mean over the repetitions in mass_loss_mg (and mass_loss_std_mg, repetitions)",
                        prev.line
                    ),
                ));
            }
            rows.push(WearRow {
                line,
                pressure_mpa: p,
                velocity_mm_s: v,
                sliding_distance_mm: positive(t, cd, "sliding_distance_mm", line, cells)?,
                mass_loss_mg: mass,
                mass_loss_std_mg: non_negative(
                    opt(t, "mass_loss_std_mg", line, cells)?,
                    t,
                    "mass_loss_std_mg",
                    line,
                )?,
                repetitions: match opt(t, "repetitions", line, cells)? {
                    Some(r) if !(r >= 1.0 && r.fract() == 0.0) => {
                        return Err(t.error(
                            line,
                            "repetitions",
                            format!("{r} must be a whole number of repetitions >= 1"),
                        ))
                    }
                    r => r,
                },
                mu: opt(t, "mu", line, cells)?,
                extra: extras(t, &extra_idx, line, cells)?,
            });
        }
        if rows.is_empty() {
            return Err(t.error(t.header_line, "*", "no data rows"));
        }
        Ok(WearTable {
            file: t.file.clone(),
            rows,
            extra_columns,
            notes,
        })
    }
}
