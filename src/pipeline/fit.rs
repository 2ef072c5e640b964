//! `treadwear fit`: data files -> identification stages -> TOML and SVG.

use crate::config::{
    prony_toml, CampaignFile, ConfigError, FrictionTable, MaterialFile, WearBasis, WearLawTable,
    WearTable, YeohParams,
};
use crate::error::{Error, Result};
use crate::identify::{
    fit_prony, fit_wear_law, fit_yeoh, ErrorMeasure, MasterPoint, Mode, PronyFit, PronyFitParams,
    TestPoint, WearFit, WearLawForm, WearPoint, YeohFit, YeohFitParams,
};
use crate::io::{read_csv, OutDir};
use crate::report::{panels, Plot, Scale, Series, Style, PALETTE};
use std::path::{Path, PathBuf};

/// Read homogeneous test data: columns `mode,stretch,nominal_stress_mpa`
/// (`mode` one of `uniaxial`, `equibiaxial`, `pure_shear`; stretch > 0;
/// stress in MPa). Errors name the file, line and column.
pub fn read_test_points(path: &Path) -> Result<Vec<TestPoint>> {
    let t = read_csv(path)?;
    let cm = t.column("mode")?;
    let cs = t.column("stretch")?;
    let cp = t.column("nominal_stress_mpa")?;
    let mut out = Vec::with_capacity(t.rows.len());
    for (line, cells) in &t.rows {
        let mode = Mode::parse(&cells[cm]).ok_or_else(|| {
            t.error(
                *line,
                "mode",
                format!(
                    "unknown mode '{}' (expected uniaxial, equibiaxial or pure_shear)",
                    cells[cm]
                ),
            )
        })?;
        let stretch = t.parse_f64(*line, "stretch", &cells[cs])?;
        if stretch <= 0.0 {
            return Err(t.error(*line, "stretch", format!("stretch {stretch} must be > 0")));
        }
        let nominal_stress = t.parse_f64(*line, "nominal_stress_mpa", &cells[cp])?;
        out.push(TestPoint {
            mode,
            stretch,
            nominal_stress,
        });
    }
    Ok(out)
}

/// Read a master curve: columns `frequency_hz,storage_mpa,loss_mpa`, all > 0.
pub fn read_master_curve(path: &Path) -> Result<Vec<MasterPoint>> {
    let t = read_csv(path)?;
    let cols = [
        t.column("frequency_hz")?,
        t.column("storage_mpa")?,
        t.column("loss_mpa")?,
    ];
    let names = ["frequency_hz", "storage_mpa", "loss_mpa"];
    let mut out = Vec::with_capacity(t.rows.len());
    for (line, cells) in &t.rows {
        let mut v = [0.0; 3];
        for k in 0..3 {
            v[k] = t.parse_f64(*line, names[k], &cells[cols[k]])?;
            if v[k] <= 0.0 {
                return Err(t.error(*line, names[k], format!("value {} must be > 0", v[k])));
            }
        }
        out.push(MasterPoint {
            frequency_hz: v[0],
            storage: v[1],
            loss: v[2],
        });
    }
    Ok(out)
}

/// Outcome of [`fit_yeoh_file`].
#[derive(Debug, Clone)]
pub struct YeohFitOutput {
    /// The fit.
    pub fit: YeohFit,
    /// `material.toml` text with the fitted `[yeoh]`.
    pub toml: String,
    /// Files written.
    pub files: Vec<PathBuf>,
}

/// Fit Yeoh to a data file, write `yeoh.toml` and `yeoh_fit.svg` to `out`.
pub fn fit_yeoh_file(data: &Path, modes: &[Mode], out: &Path) -> Result<YeohFitOutput> {
    let points = read_test_points(data)?;
    let params = YeohFitParams {
        modes: modes.to_vec(),
    };
    let used = points.iter().filter(|p| modes.contains(&p.mode)).count();
    if used < 3 {
        let t = read_csv(data)?;
        let last = t.rows.last().map(|r| r.0).unwrap_or(1);
        return Err(Error::csv(
            data,
            last,
            "mode",
            format!(
                "{used} data points in the selected modes ({}), need at least 3 for C10, C20, C30",
                modes.iter().map(|m| m.name()).collect::<Vec<_>>().join(",")
            ),
        ));
    }
    let fit =
        fit_yeoh(&points, &params).map_err(|e| Error::context(data.display().to_string(), e))?;
    let material = MaterialFile::new(
        YeohParams {
            c10: fit.c[0],
            c20: fit.c[1],
            c30: fit.c[2],
            poisson: crate::material::PAPER_NU,
        },
        None,
        None,
    )
    .map_err(|e| {
        Error::context(
            format!(
                "{}: fitted parameters are not a valid material",
                data.display()
            ),
            e,
        )
    })?;
    let toml = material.to_toml();
    let dir = OutDir::new(out)?;
    dir.write("yeoh.toml", &toml)?;
    dir.write("yeoh_fit.svg", yeoh_plot(&points, &fit, data))?;
    let target = dir.commit()?;
    Ok(YeohFitOutput {
        fit,
        toml,
        files: vec![target.join("yeoh.toml"), target.join("yeoh_fit.svg")],
    })
}

/// One panel per mode (Fig. 5 (a)-(c)): measured points and the fitted
/// nominal stress.
fn yeoh_plot(points: &[TestPoint], fit: &YeohFit, data: &Path) -> String {
    let file = data
        .file_name()
        .map(|f| f.to_string_lossy().into_owned())
        .unwrap_or_default();
    let mut plots = Vec::new();
    for (i, st) in fit.per_mode.iter().enumerate() {
        let color = PALETTE[i % PALETTE.len()].to_string();
        let pts: Vec<(f64, f64)> = points
            .iter()
            .filter(|p| p.mode == st.mode)
            .map(|p| (p.stretch, p.nominal_stress))
            .collect();
        let lo = pts.iter().map(|p| p.0).fold(1.0, f64::min);
        let hi = pts.iter().map(|p| p.0).fold(1.0, f64::max);
        let curve = (0..=120)
            .map(|k| {
                let l = lo + (hi - lo) * k as f64 / 120.0;
                (l, crate::identify::yeoh::nominal_stress(&fit.c, st.mode, l))
            })
            .collect();
        plots.push(Plot {
            title: format!(
                "({}) {} of {file}",
                (b'a' + i as u8) as char,
                st.mode.name()
            ),
            x_label: "stretch λ1 [-]".into(),
            y_label: "nominal stress [MPa]".into(),
            x_scale: Scale::Linear,
            y_scale: Scale::Linear,
            series: vec![
                Series {
                    label: "exp. (long-term)".into(),
                    points: pts,
                    style: Style::Markers,
                    color: color.clone(),
                },
                Series {
                    label: format!(
                        "Yeoh: C10 = {}, C20 = {}, C30 = {} MPa",
                        sig(fit.c[0]),
                        sig(fit.c[1]),
                        sig(fit.c[2])
                    ),
                    points: curve,
                    style: Style::Line,
                    color: "#000000".into(),
                },
                Series {
                    label: format!("R² = {:.4}, RMS = {:.4} MPa", st.r2, st.rms),
                    points: vec![],
                    style: Style::Markers,
                    color: "#ffffff".into(),
                },
            ],
        });
    }
    panels(&plots, 520.0, 420.0)
}

/// Outcome of [`fit_prony_file`].
#[derive(Debug, Clone)]
pub struct PronyFitOutput {
    /// The fit.
    pub fit: PronyFit,
    /// TOML text: a whole `material.toml` when a material file was given,
    /// otherwise the `[maxwell]` table.
    pub toml: String,
    /// Files written.
    pub files: Vec<PathBuf>,
}

/// Fit a Prony series to a master-curve file; `material` supplies C10 and ν
/// (and is copied, with the new `[maxwell]`, into the output TOML).
pub fn fit_prony_file(
    data: &Path,
    material: Option<&MaterialFile>,
    params: &PronyFitParams,
    out: &Path,
) -> Result<PronyFitOutput> {
    // The output must be a material file the reader accepts: C10 and ν are
    // checked here by the reader's own rule (a TOML with ν = 0.7 was written
    // and then refused by `material.toml` itself).
    let yeoh = crate::config::YeohParams {
        c10: params.c10,
        c20: 0.0,
        c30: 0.0,
        poisson: params.poisson,
    };
    crate::material::Yeoh::from_poisson(params.c10, 0.0, 0.0, params.poisson, 1.0).map_err(
        |e| {
            let flag = if e.key.ends_with("poisson") {
                "--poisson"
            } else {
                "--c10"
            };
            Error::Argument {
                name: flag.into(),
                value: e.value.clone(),
                reason: format!(
                    "{} {} (the rule of material.toml [yeoh], which would refuse the written file)",
                    e.key, e.reason
                ),
            }
        },
    )?;
    let points = read_master_curve(data)?;
    if points.len() < params.branches + 1 {
        let t = read_csv(data)?;
        let last = t.rows.last().map(|r| r.0).unwrap_or(1);
        return Err(Error::csv(
            data,
            last,
            "frequency_hz",
            format!(
                "{} master-curve points, need at least n + 1 = {} for {} branches",
                points.len(),
                params.branches + 1,
                params.branches
            ),
        ));
    }
    let fit =
        fit_prony(&points, params).map_err(|e| Error::context(data.display().to_string(), e))?;
    let toml = match material {
        Some(m) => {
            let mut m = m.clone();
            m.maxwell = Some(fit.prony.clone());
            m.to_toml()
        }
        None => format!(
            "# [maxwell] for a material.toml whose [yeoh] has c10 = {:?}, poisson = {:?}\n{}",
            params.c10,
            params.poisson,
            prony_toml(&fit.prony)
        ),
    };
    // The written file is read back by the material reader (with the
    // `[yeoh]` it is meant for when only `[maxwell]` is written).
    let check = match material {
        Some(_) => toml.clone(),
        None => format!("{}\n{toml}", crate::config::yeoh_toml(&yeoh)),
    };
    MaterialFile::parse(&check, &out.join("prony.toml")).map_err(|e| {
        Error::stage(
            "fit prony",
            format!(
                "the fitted parameters do not form a valid material file, nothing written: {e}"
            ),
        )
    })?;
    let dir = OutDir::new(out)?;
    dir.write("prony.toml", &toml)?;
    dir.write(
        "prony_fit.svg",
        prony_plot(&points, &fit, data).to_svg(760.0, 500.0),
    )?;
    let target = dir.commit()?;
    Ok(PronyFitOutput {
        fit,
        toml,
        files: vec![target.join("prony.toml"), target.join("prony_fit.svg")],
    })
}

fn prony_plot(points: &[MasterPoint], fit: &PronyFit, data: &Path) -> Plot {
    let fmin = points
        .iter()
        .map(|p| p.frequency_hz)
        .fold(f64::INFINITY, f64::min);
    let fmax = points.iter().map(|p| p.frequency_hz).fold(0.0, f64::max);
    let freqs: Vec<f64> = (0..=200)
        .map(|k| 10f64.powf(fmin.log10() + (fmax.log10() - fmin.log10()) * k as f64 / 200.0))
        .collect();
    let curve = |p: &crate::material::Prony, e0: f64, storage: bool| -> Vec<(f64, f64)> {
        freqs
            .iter()
            .map(|&f| {
                let (s, l) = p.moduli(e0, 2.0 * std::f64::consts::PI * f);
                (f, if storage { s } else { l })
            })
            .collect()
    };
    let series = vec![
        Series {
            label: "E' (exp.)".into(),
            points: points.iter().map(|p| (p.frequency_hz, p.storage)).collect(),
            style: Style::Markers,
            color: PALETTE[0].into(),
        },
        Series {
            label: "E'' (exp.)".into(),
            points: points.iter().map(|p| (p.frequency_hz, p.loss)).collect(),
            style: Style::Markers,
            color: PALETTE[1].into(),
        },
        Series {
            label: "E' fit 1 (before Eq. 39)".into(),
            points: curve(&fit.prony_fit1, fit.e0_fit1, true),
            style: Style::Dashed,
            color: PALETTE[2].into(),
        },
        Series {
            label: "E'' fit 1 (before Eq. 39)".into(),
            points: curve(&fit.prony_fit1, fit.e0_fit1, false),
            style: Style::Dashed,
            color: PALETTE[3].into(),
        },
        Series {
            label: format!("E' fit (Eq. 38 error {:.2} %)", 100.0 * fit.error_final),
            points: curve(&fit.prony, fit.e0, true),
            style: Style::Line,
            color: PALETTE[0].into(),
        },
        Series {
            label: "E'' fit".into(),
            points: curve(&fit.prony, fit.e0, false),
            style: Style::Line,
            color: PALETTE[1].into(),
        },
    ];
    Plot {
        title: format!(
            "Prony fit of {} ({} branches)",
            data.file_name()
                .map(|f| f.to_string_lossy().into_owned())
                .unwrap_or_default(),
            fit.prony.len()
        ),
        x_label: "frequency [Hz]".into(),
        y_label: "modulus [MPa]".into(),
        x_scale: Scale::Log,
        y_scale: Scale::Log,
        series,
    }
}

/// Five significant digits, plain or in exponent form.
pub fn sig(v: f64) -> String {
    if v == 0.0 || (1e-2..1e4).contains(&v.abs()) {
        let d = (4 - v.abs().log10().floor() as i32).clamp(0, 8) as usize;
        format!("{v:.d$}")
    } else {
        format!("{v:.4e}")
    }
}

/// Where the friction coefficient μ of a wear condition came from.
#[derive(Debug, Clone, PartialEq)]
pub enum MuSource {
    /// wear.csv's `mu` column (friction measured in the same runs).
    Measured,
    /// Interpolated in friction.csv at the condition's (p, v), bilinear in p
    /// and ln v ([`crate::material::FrictionMap`]); `note` says when (p, v)
    /// lies outside the measured grid and μ was taken at its edge.
    Friction { note: Option<String> },
}

/// One row of wear.csv as a condition of Eq. 59-60.
#[derive(Debug, Clone, PartialEq)]
pub struct WearCondition {
    /// 1-based line in wear.csv.
    pub line: usize,
    /// Pressure p (MPa).
    pub pressure_mpa: f64,
    /// Velocity v (mm/s).
    pub velocity_mm_s: f64,
    /// Friction coefficient μ used in Eq. 59.
    pub mu: f64,
    /// Where μ came from.
    pub mu_source: MuSource,
    /// Ḋ_s,exp (Eq. 59) and V̇_w,exp (Eq. 60) of the whole block.
    pub point: WearPoint,
    /// Mean mass loss Δm (mg).
    pub mass_loss_mg: f64,
    /// Standard deviation of the mass loss over the repetitions (mg), if given.
    pub mass_loss_std_mg: Option<f64>,
    /// Repetitions behind the mean, if given.
    pub repetitions: Option<f64>,
    /// Abrasive (sliding) distance L of the weighing (mm).
    pub sliding_distance_mm: f64,
    /// The extra numeric columns of wear.csv (candidate covariates), in the
    /// order of [`WearData::covariate_names`].
    pub covariates: Vec<f64>,
}

/// A campaign's wear characteristic, ready for the fit.
#[derive(Debug, Clone, PartialEq)]
pub struct WearData {
    /// The wear.csv read.
    pub wear_file: PathBuf,
    /// The friction.csv read, if μ was taken from it for any row.
    pub friction_file: Option<PathBuf>,
    /// Block top area A = length x width (mm²).
    pub area_mm2: f64,
    /// Rubber density ρ (g/mm³).
    pub density_g_per_mm3: f64,
    /// The conditions, in file order.
    pub conditions: Vec<WearCondition>,
    /// Header names of wear.csv's extra numeric columns (kept as candidate
    /// covariates, docs/formats.md).
    pub covariate_names: Vec<String>,
    /// What the reader did not keep (an extra column that is not numeric).
    pub notes: Vec<String>,
}

impl WearData {
    /// The points of Eq. 59-60.
    pub fn points(&self) -> Vec<WearPoint> {
        self.conditions.iter().map(|c| c.point).collect()
    }

    /// The notes of conditions whose (p, v) lies outside friction.csv's grid.
    pub fn extrapolation_notes(&self) -> Vec<String> {
        self.conditions
            .iter()
            .filter_map(|c| match &c.mu_source {
                MuSource::Friction { note: Some(n) } => Some(format!(
                    "{}:{}: μ from friction.csv: {n}",
                    self.wear_file.display(),
                    c.line
                )),
                _ => None,
            })
            .collect()
    }
}

/// Read what the wear-law fit needs from a campaign folder: `[block]` of
/// `campaign.toml` (A = length_mm x width_mm, ρ = density_g_per_mm3),
/// `wear.csv`, and `friction.csv` for the rows without a measured μ.
///
/// Only `[block]` of campaign.toml is needed here; `[rig]` is checked as
/// every command checks it, the material is not read. Each row gives, with Δt = L / v,
/// Ḋ_s,exp = μ p A v (Eq. 59) and V̇_w,exp = Δm / (ρ Δt) (Eq. 60). Errors
/// name the file and line: a mass loss ≤ 0 or not a number, a sliding
/// distance ≤ 0, a μ ≤ 0 or not a number, and a row without μ when the
/// campaign has no friction.csv.
pub fn read_wear_data(campaign: &Path) -> Result<WearData> {
    let toml_file = campaign.join("campaign.toml");
    let block = CampaignFile::read_block(campaign)?.ok_or_else(|| ConfigError::MissingKey {
        file: toml_file.clone(),
        key: "[block]".into(),
    })?;
    let need = |key: &str, v: Option<f64>| {
        v.ok_or_else(|| ConfigError::MissingKey {
            file: toml_file.clone(),
            key: key.into(),
        })
    };
    let length = need("block.length_mm", block.length_mm)?;
    let width = need("block.width_mm", block.width_mm)?;
    let rho = need("block.density_g_per_mm3", block.density_g_per_mm3)?;
    // The rig is not used by the fit, but a campaign that `run` or
    // `simulate` would refuse is refused here too.
    CampaignFile::read_rig(campaign)?;
    let area = length * width;
    let wear = WearTable::read(&campaign.join("wear.csv"))?;
    let friction_path = campaign.join("friction.csv");
    let mut friction: Option<FrictionTable> = None;
    let mut conditions = Vec::with_capacity(wear.rows.len());
    for r in &wear.rows {
        let at = |column: &str, reason: String| Error::csv(&wear.file, r.line, column, reason);
        if !(r.mass_loss_mg.is_finite() && r.mass_loss_mg > 0.0) {
            return Err(at(
                "mass_loss_mg",
                format!(
                    "mass loss {} mg: the wear law (Eq. 42) needs a positive mass loss",
                    r.mass_loss_mg
                ),
            ));
        }
        if !(r.sliding_distance_mm.is_finite() && r.sliding_distance_mm > 0.0) {
            return Err(at(
                "sliding_distance_mm",
                format!("{} mm must be positive", r.sliding_distance_mm),
            ));
        }
        let (mu, mu_source) = match r.mu {
            Some(mu) => (mu, MuSource::Measured),
            None => {
                if friction.is_none() {
                    if !friction_path.is_file() {
                        return Err(at(
                            "mu",
                            format!(
                                "no friction coefficient: this row has no mu and there is no {} to interpolate it from",
                                friction_path.display()
                            ),
                        ));
                    }
                    friction = Some(FrictionTable::read(&friction_path)?);
                }
                let table = friction.as_ref().expect("read above");
                let m = table.mu_sp(r.pressure_mpa, r.velocity_mm_s).map_err(|e| {
                    Error::context(format!("{}:{}", wear.file.display(), r.line), e)
                })?;
                (m.mu, MuSource::Friction { note: m.note })
            }
        };
        if !(mu.is_finite() && mu > 0.0) {
            return Err(at(
                "mu",
                format!("friction coefficient {mu} must be positive"),
            ));
        }
        conditions.push(WearCondition {
            line: r.line,
            pressure_mpa: r.pressure_mpa,
            velocity_mm_s: r.velocity_mm_s,
            mu,
            mu_source,
            point: WearPoint::from_test(
                mu,
                r.pressure_mpa,
                area,
                r.velocity_mm_s,
                r.sliding_distance_mm,
                r.mass_loss_mg,
                rho,
            ),
            mass_loss_mg: r.mass_loss_mg,
            mass_loss_std_mg: r.mass_loss_std_mg,
            repetitions: r.repetitions,
            sliding_distance_mm: r.sliding_distance_mm,
            covariates: r.extra.clone(),
        });
    }
    Ok(WearData {
        wear_file: wear.file.clone(),
        friction_file: friction.map(|f| f.file),
        area_mm2: area,
        density_g_per_mm3: rho,
        conditions,
        covariate_names: wear.extra_columns.clone(),
        notes: wear.notes.clone(),
    })
}

/// The four fits of Table 3, in its column order.
pub const TABLE_3: [(WearLawForm, ErrorMeasure); 4] = [
    (WearLawForm::Linear, ErrorMeasure::Absolute),
    (WearLawForm::Linear, ErrorMeasure::Relative),
    (WearLawForm::Power, ErrorMeasure::Absolute),
    (WearLawForm::Power, ErrorMeasure::Relative),
];

/// The fit recommended for the wear simulation: the linear law with the
/// relative error, which the paper's validation uses (Table 3, column 3;
/// Section 3.3).
pub const RECOMMENDED: (WearLawForm, ErrorMeasure) = (WearLawForm::Linear, ErrorMeasure::Relative);

/// Outcome of [`fit_wear_campaign`].
#[derive(Debug, Clone)]
pub struct WearFitOutput {
    /// The data fitted.
    pub data: WearData,
    /// The fits made, in [`TABLE_3`] order.
    pub fits: Vec<WearFit>,
    /// The fit written as `[wear]`: the one asked for, else [`RECOMMENDED`].
    pub chosen: WearFit,
    /// The `[wear]` table (with comments naming the fit), as printed and
    /// written to `wear.toml`.
    pub toml: String,
    /// Files written (none without an output folder).
    pub files: Vec<PathBuf>,
}

/// Identify the wear law (Eq. 42) of a campaign folder (Section 3.2,
/// Eq. 59-62): all four fits of Table 3 when `only` is `None`, else that
/// one. With `out`, writes `wear.toml` (the `[wear]` table, readable by
/// [`crate::config::read_wear_law`]) and `wear_fit.svg` (measured and
/// fitted abrasion rate over frictional power, as the paper's Fig. 15),
/// both staged and moved into `out` only when everything succeeded.
pub fn fit_wear_campaign(
    campaign: &Path,
    only: Option<(WearLawForm, ErrorMeasure)>,
    out: Option<&Path>,
) -> Result<WearFitOutput> {
    let data = read_wear_data(campaign)?;
    let points = data.points();
    let wanted: Vec<(WearLawForm, ErrorMeasure)> = match only {
        Some(c) => vec![c],
        None => TABLE_3.to_vec(),
    };
    let mut fits = Vec::with_capacity(wanted.len());
    for (form, measure) in wanted {
        let f = fit_wear_law(&points, form, measure)
            .map_err(|e| Error::context(data.wear_file.display().to_string(), e))?;
        fits.push(f);
    }
    let pick = only.unwrap_or(RECOMMENDED);
    let chosen = *fits
        .iter()
        .find(|f| (f.form, f.measure) == pick)
        .expect("the chosen fit is among those made");
    let table = WearLawTable {
        k_w: chosen.k_w,
        a_w: chosen.a_w,
        basis: WearBasis::Block,
        extension: Vec::new(),
    };
    let toml = format!(
        "# {} law, {} error (Eq. 61) fitted to {}: R² = {:.4} (Eq. 62)\n\
         # k_w in mm³/s per (N mm/s)^a_w (mm²/N for a_w = 1); Ḋ = μ p A v of the whole block, A = {} mm²\n{}",
        form_name(chosen.form),
        measure_name(chosen.measure),
        data.wear_file.display(),
        chosen.r2,
        data.area_mm2,
        table.to_toml()
    );
    let mut files = Vec::new();
    if let Some(out) = out {
        let dir = OutDir::new(out)?;
        dir.write("wear.toml", &toml)?;
        dir.write(
            "wear_fit.svg",
            wear_plot(&points, &fits, &data.wear_file).to_svg(760.0, 500.0),
        )?;
        let target = dir.commit()?;
        files = vec![target.join("wear.toml"), target.join("wear_fit.svg")];
    }
    Ok(WearFitOutput {
        data,
        fits,
        chosen,
        toml,
        files,
    })
}

/// `linear` or `power`.
pub fn form_name(f: WearLawForm) -> &'static str {
    match f {
        WearLawForm::Linear => "linear",
        WearLawForm::Power => "power",
    }
}

/// `abs` or `rel`.
pub fn measure_name(m: ErrorMeasure) -> &'static str {
    match m {
        ErrorMeasure::Absolute => "abs",
        ErrorMeasure::Relative => "rel",
    }
}

/// Fig. 15: measured abrasion rate over frictional power (log-log) and the
/// fitted laws.
fn wear_plot(points: &[WearPoint], fits: &[WearFit], data: &Path) -> Plot {
    let dmin = points
        .iter()
        .map(|p| p.frictional_power_n_mm_s)
        .fold(f64::INFINITY, f64::min);
    let dmax = points
        .iter()
        .map(|p| p.frictional_power_n_mm_s)
        .fold(0.0, f64::max);
    let ds: Vec<f64> = (0..=100)
        .map(|k| 10f64.powf(dmin.log10() + (dmax.log10() - dmin.log10()) * k as f64 / 100.0))
        .collect();
    let mut series = vec![Series {
        label: "exp. (Eq. 59-60)".into(),
        points: points
            .iter()
            .map(|p| (p.frictional_power_n_mm_s, p.wear_rate_mm3_s))
            .collect(),
        style: Style::Markers,
        color: "#000000".into(),
    }];
    for (i, f) in fits.iter().enumerate() {
        series.push(Series {
            label: format!(
                "{}, {} error: k_w = {}, a_w = {}, R² = {:.3}",
                form_name(f.form),
                measure_name(f.measure),
                sig(f.k_w),
                sig(f.a_w),
                f.r2
            ),
            points: ds.iter().map(|&d| (d, f.rate(d))).collect(),
            style: match f.form {
                WearLawForm::Linear => Style::Line,
                WearLawForm::Power => Style::Dashed,
            },
            color: PALETTE[i % PALETTE.len()].into(),
        });
    }
    Plot {
        title: format!(
            "Wear-law fit of {} (Eq. 42, 59-62)",
            data.file_name()
                .map(|f| f.to_string_lossy().into_owned())
                .unwrap_or_default()
        ),
        x_label: "frictional energy rate Ḋ = μ p A v [N mm/s]".into(),
        y_label: "abrasion rate V̇ [mm³/s]".into(),
        x_scale: Scale::Log,
        y_scale: Scale::Log,
        series,
    }
}
