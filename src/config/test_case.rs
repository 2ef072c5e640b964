//! A validation wear test `tests/<name>/` (docs/formats.md): `test.toml`, the
//! weighed mass series `mass.csv` and the photos, each optional except
//! `test.toml` (labs weigh more often than they photograph).

use super::campaign::Doc;
use super::error::ConfigError;
use super::toml_doc::parse_toml;
use crate::error::Result;
use crate::io::{read_csv, read_text};
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// `[photo]` of test.toml: optional hints (the program should not need them).
#[derive(Debug, Clone, Copy, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PhotoHints {
    /// Measured block length used to scale pixels to mm.
    pub block_length_mm: Option<f64>,
    /// Top surface row in before / after (px; glue hides it).
    pub top_y_px: Option<[f64; 2]>,
    /// A point inside the block for the flood fill, `(column, row)` px.
    pub seed_px: Option<[f64; 2]>,
}

/// How much a cumulative mass loss may fall from one weighing to the next
/// before `mass.csv` is refused (mg): twice a 0.1 mg balance resolution.
pub const MASS_DECREASE_TOLERANCE_MG: f64 = 0.2;

/// One row of mass.csv.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassRow {
    /// 1-based line in the file.
    pub line: usize,
    /// Run after which the block was weighed (1-based).
    pub run: u32,
    /// Cumulative abrasive distance (mm).
    pub sliding_distance_mm: f64,
    /// Cumulative weighed mass loss since before.png (mg).
    pub mass_loss_mg: f64,
}

/// mass.csv: the weighed cumulative mass loss.
#[derive(Debug, Clone, PartialEq)]
pub struct MassSeries {
    /// File read.
    pub file: PathBuf,
    /// Rows in file order.
    pub rows: Vec<MassRow>,
}

/// A test folder.
#[derive(Debug, Clone, PartialEq)]
pub struct TestCase {
    /// The folder.
    pub dir: PathBuf,
    /// Mean contact pressure (MPa).
    pub pressure_mpa: f64,
    /// Sliding velocity (mm/s).
    pub velocity_mm_s: f64,
    /// Abrasive passes in the test.
    pub runs: u32,
    /// `[photo]` hints.
    pub photo: PhotoHints,
    /// mass.csv, if present.
    pub mass: Option<MassSeries>,
    /// before.png (or .jpg), if present.
    pub before: Option<PathBuf>,
    /// after.png (or .jpg), if present.
    pub after: Option<PathBuf>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct TestToml {
    pressure_mpa: Option<f64>,
    velocity_mm_s: Option<f64>,
    runs: Option<u32>,
    #[serde(default)]
    photo: PhotoHints,
}

impl TestCase {
    /// Read and validate a test folder.
    pub fn read(dir: &Path) -> Result<TestCase> {
        let file = dir.join("test.toml");
        let text = read_text(&file)?;
        let doc = Doc {
            file: &file,
            text: &text,
        };
        let raw: TestToml = parse_toml(&text, &file)?;
        let pressure_mpa = doc.required("pressure_mpa", raw.pressure_mpa)?;
        let velocity_mm_s = doc.required("velocity_mm_s", raw.velocity_mm_s)?;
        let runs = raw.runs.ok_or_else(|| ConfigError::MissingKey {
            file: file.clone(),
            key: "runs".into(),
        })?;
        if runs == 0 {
            return Err(doc.value("runs", runs, "must be at least 1").into());
        }
        doc.optional("photo.block_length_mm", raw.photo.block_length_mm)?;
        for (key, v) in [
            ("photo.top_y_px", raw.photo.top_y_px),
            ("photo.seed_px", raw.photo.seed_px),
        ] {
            if let Some(x) = v.iter().flatten().find(|x| !(x.is_finite() && **x >= 0.0)) {
                let v = v.map_or(String::new(), |v| format!("[{}, {}]", v[0], v[1]));
                let reason = format!("{x} is not a pixel position (a finite number >= 0)");
                return Err(doc.value(key, v, reason).into());
            }
        }
        let mass = dir.join("mass.csv");
        Ok(TestCase {
            dir: dir.to_path_buf(),
            pressure_mpa,
            velocity_mm_s,
            runs,
            photo: raw.photo,
            mass: mass
                .is_file()
                .then(|| MassSeries::read(&mass))
                .transpose()?,
            before: photo_file(dir, "before"),
            after: photo_file(dir, "after"),
        })
    }

    /// The photo `stem` (before / after), or an error saying it is missing.
    pub fn require_photo(&self, stem: &str) -> Result<PathBuf> {
        let p = if stem == "before" {
            &self.before
        } else {
            &self.after
        };
        p.clone().ok_or_else(|| {
            ConfigError::Invalid {
                file: self.dir.join(format!("{stem}.png")),
                reason: format!("missing: a test folder needs {stem}.png (or .jpg)"),
            }
            .into()
        })
    }
}

/// `<dir>/<stem>.png` (or .jpg / .jpeg, any case), if it exists.
fn photo_file(dir: &Path, stem: &str) -> Option<PathBuf> {
    ["png", "jpg", "jpeg", "PNG", "JPG", "JPEG"]
        .iter()
        .map(|ext| dir.join(format!("{stem}.{ext}")))
        .find(|p| p.is_file())
}

impl MassSeries {
    /// Read and validate mass.csv: at least one row, runs ≥ 1 and
    /// increasing, distances > 0, mass ≥ 0 and not decreasing (by more than [`MASS_DECREASE_TOLERANCE_MG`]).
    pub fn read(path: &Path) -> Result<MassSeries> {
        let t = read_csv(path)?;
        let (cr, cd, cm) = (
            t.column("run")?,
            t.column("sliding_distance_mm")?,
            t.column("mass_loss_mg")?,
        );
        let mut rows = Vec::with_capacity(t.rows.len());
        for (line, cells) in &t.rows {
            let line = *line;
            let run = t.parse_f64(line, "run", &cells[cr])?;
            if !(run >= 1.0 && run.fract() == 0.0 && run <= u32::MAX as f64) {
                return Err(t.error(line, "run", format!("{run} must be a run number >= 1")));
            }
            let d = t.parse_f64(line, "sliding_distance_mm", &cells[cd])?;
            if d <= 0.0 {
                return Err(t.error(line, "sliding_distance_mm", format!("{d} must be positive")));
            }
            let m = t.parse_f64(line, "mass_loss_mg", &cells[cm])?;
            if m < 0.0 {
                return Err(t.error(line, "mass_loss_mg", format!("{m} must not be negative")));
            }
            if let Some(prev) = rows.last() {
                let prev: &MassRow = prev;
                if run as u32 <= prev.run {
                    return Err(t.error(
                        line,
                        "run",
                        format!(
                            "run {} does not follow run {} of line {}: rows must be in increasing run order",
                            run, prev.run, prev.line
                        ),
                    ));
                }
                if d <= prev.sliding_distance_mm {
                    return Err(t.error(
                        line,
                        "sliding_distance_mm",
                        format!(
                            "{d} mm does not exceed the {} mm of line {}: the sliding distance is cumulative and grows with the run",
                            prev.sliding_distance_mm, prev.line
                        ),
                    ));
                }
                if m < prev.mass_loss_mg - MASS_DECREASE_TOLERANCE_MG {
                    return Err(t.error(
                        line,
                        "mass_loss_mg",
                        format!(
                            "{m} mg is less than the {} mg of line {}: the mass loss is cumulative and cannot decrease by more than {MASS_DECREASE_TOLERANCE_MG} mg (twice a 0.1 mg balance resolution); check the weighings or the column",
                            prev.mass_loss_mg, prev.line
                        ),
                    ));
                }
            }
            rows.push(MassRow {
                line,
                run: run as u32,
                sliding_distance_mm: d,
                mass_loss_mg: m,
            });
        }
        if rows.is_empty() {
            return Err(t.error(
                t.header_line,
                "*",
                "no data rows: a weighed series needs at least one row \
                 (run,sliding_distance_mm,mass_loss_mg); add the weighings or delete mass.csv \
                 (a test may have no mass series, docs/formats.md)",
            ));
        }
        Ok(MassSeries {
            file: path.to_path_buf(),
            rows,
        })
    }

    /// The last weighed cumulative mass loss (mg), if any row.
    pub fn final_mass_loss_mg(&self) -> Option<f64> {
        self.rows.last().map(|r| r.mass_loss_mg)
    }
}
