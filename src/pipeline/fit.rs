//! `treadwear fit`: data files -> identification stages -> TOML and SVG.

use crate::config::{prony_toml, MaterialFile, YeohParams};
use crate::error::{Error, Result};
use crate::identify::{
    fit_prony, fit_yeoh, MasterPoint, Mode, PronyFit, PronyFitParams, TestPoint, YeohFit,
    YeohFitParams,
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
fn sig(v: f64) -> String {
    if v == 0.0 || (1e-2..1e4).contains(&v.abs()) {
        let d = (4 - v.abs().log10().floor() as i32).clamp(0, 8) as usize;
        format!("{v:.d$}")
    } else {
        format!("{v:.4e}")
    }
}
