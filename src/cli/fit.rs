//! `treadwear fit yeoh|prony|wear`: parameter identification (Sections
//! 2.3.1-2.3.2 and 3.2).

use crate::config::MaterialFile;
use crate::error::{Error, Result};
use crate::identify::{ErrorMeasure, Mode, PronyFitParams, WearLawForm};
use crate::pipeline::fit::{
    fit_prony_file, fit_wear_campaign, fit_yeoh_file, form_name, measure_name, sig, MuSource,
    RECOMMENDED,
};
use std::path::PathBuf;

/// What to identify.
#[derive(Debug, clap::Subcommand)]
pub enum What {
    /// Yeoh C10, C20, C30 from homogeneous tests (Eq. 20-32).
    #[command(
        after_help = "Example:\n  treadwear fit yeoh samples/treloar-1944.csv --out out/fit\n  treadwear fit yeoh samples/treloar-1944.csv --modes uniaxial --out out/fit-uniaxial\n\nThe data (Treloar 1944, in the repository):\n  mode,stretch,nominal_stress_mpa\n  uniaxial,1.020,0.02550\n  equibiaxial,1.030,0.09316"
    )]
    Yeoh(YeohArgs),
    /// Prony series from a storage/loss master curve (Eq. 33-39).
    #[command(
        after_help = "Example:\n  treadwear fit prony samples/master_table2_noise2.csv --material samples/lab-a/material.toml --out out/fit\n  treadwear fit prony samples/master_table2_noise2.csv --c10 0.58 --branches 10 --out out/fit10\n\nThe data (Table 2 with 2 % noise, `treadwear bench material --write-master DIR`):\n  frequency_hz,storage_mpa,loss_mpa\n  1e-3,7.5168,1.8405"
    )]
    Prony(PronyArgs),
    /// Wear law k_w, a_w from a campaign's wear.csv (Eq. 59-62, Table 3).
    #[command(
        after_help = "Example:\n  treadwear fit wear samples/lab-a\n  treadwear fit wear samples/lab-a --law power --error rel --out out/wear-law"
    )]
    Wear(WearArgs),
}

/// Arguments of `treadwear fit yeoh`.
#[derive(Debug, clap::Args)]
pub struct YeohArgs {
    /// CSV with columns mode,stretch,nominal_stress_mpa.
    pub data: PathBuf,
    /// Modes to fit, comma-separated (uniaxial, equibiaxial, pure_shear).
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "uniaxial,equibiaxial,pure_shear"
    )]
    pub modes: Vec<String>,
    /// Output folder for yeoh.toml and yeoh_fit.svg.
    #[arg(long, default_value = "out/fit")]
    pub out: PathBuf,
}

/// Arguments of `treadwear fit prony`.
#[derive(Debug, clap::Args)]
pub struct PronyArgs {
    /// CSV with columns frequency_hz,storage_mpa,loss_mpa.
    pub data: PathBuf,
    /// Number of Maxwell branches n.
    #[arg(long, default_value_t = 15)]
    pub branches: usize,
    /// Long-term C10 (MPa) for the long-term factor of Eq. 39.
    #[arg(long)]
    pub c10: Option<f64>,
    /// Poisson's ratio for Eq. 39 (with --c10).
    #[arg(long, default_value_t = 0.49)]
    pub poisson: f64,
    /// material.toml to take C10 and ν from (its [maxwell] is replaced in the output).
    #[arg(long)]
    pub material: Option<PathBuf>,
    /// Storage weight w' in [0, 1] (the loss weight is 1 - w'; default 1/3).
    #[arg(long, default_value_t = 1.0 / 3.0, hide_default_value = true)]
    pub w_storage: f64,
    /// Skip the joint refinement: the paper's scheme only.
    #[arg(long)]
    pub no_refine: bool,
    /// Output folder for prony.toml and prony_fit.svg.
    #[arg(long, default_value = "out/fit")]
    pub out: PathBuf,
}

/// Form of the wear law (`--law`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum LawArg {
    /// a_w = 1: V̇ = k_w Ḋ.
    Linear,
    /// V̇ = k_w Ḋ^a_w, k_w and a_w fitted.
    Power,
}

/// Error measure minimised (`--error`, Eq. 61).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ErrorArg {
    /// Absolute: √(1/n Σ (V̇_exp − V̇)²).
    Abs,
    /// Relative: each residual divided by V̇_exp.
    Rel,
}

/// Arguments of `treadwear fit wear`.
#[derive(Debug, clap::Args)]
pub struct WearArgs {
    /// Campaign folder with campaign.toml ([block]), wear.csv and, for rows
    /// without a mu column, friction.csv.
    pub campaign: PathBuf,
    /// Only this law (with --error, default rel). Without --law and --error
    /// all four fits of Table 3 are printed.
    #[arg(long)]
    pub law: Option<LawArg>,
    /// Only this error measure (with --law, default linear).
    #[arg(long)]
    pub error: Option<ErrorArg>,
    /// Output folder for wear.toml and wear_fit.svg (nothing is written without it).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Run `treadwear fit`.
pub fn run(what: &What) -> Result<()> {
    match what {
        What::Yeoh(a) => run_yeoh(a),
        What::Prony(a) => run_prony(a),
        What::Wear(a) => run_wear(a),
    }
}

fn run_wear(a: &WearArgs) -> Result<()> {
    let only = match (a.law, a.error) {
        (None, None) => None,
        (law, error) => Some((
            match law {
                Some(LawArg::Power) => WearLawForm::Power,
                Some(LawArg::Linear) => WearLawForm::Linear,
                None => RECOMMENDED.0,
            },
            match error {
                Some(ErrorArg::Abs) => ErrorMeasure::Absolute,
                Some(ErrorArg::Rel) => ErrorMeasure::Relative,
                None => RECOMMENDED.1,
            },
        )),
    };
    let out = fit_wear_campaign(&a.campaign, only, a.out.as_deref())?;
    let d = &out.data;
    for note in d.extrapolation_notes().iter().chain(&d.notes) {
        eprintln!("note: {note}");
    }
    let measured = d
        .conditions
        .iter()
        .filter(|c| c.mu_source == MuSource::Measured)
        .count();
    let interpolated = d.conditions.len() - measured;
    println!(
        "# Wear-law fit of {} (Eq. 59-62): {} conditions, A = {} mm², rho = {} g/mm³",
        d.wear_file.display(),
        d.conditions.len(),
        d.area_mm2,
        d.density_g_per_mm3
    );
    match &d.friction_file {
        Some(f) => println!(
            "# mu: {measured} rows from the mu column, {interpolated} interpolated in {} (bilinear in p, ln v)",
            f.display()
        ),
        None => println!("# mu: all {measured} rows from the mu column of wear.csv"),
    }
    println!("# law     error  k_w [mm³/s per (N mm/s)^a_w]  a_w        R² (Eq. 62)  mean error (Eq. 61)");
    for f in &out.fits {
        let err = match f.measure {
            ErrorMeasure::Absolute => format!("{} mm³/s", sig(f.mean_error)),
            ErrorMeasure::Relative => format!("{:.3} %", 100.0 * f.mean_error),
        };
        println!(
            "# {:<7} {:<6} {:<29.5e} {:<10.5} {:<12.5} {err}",
            form_name(f.form),
            measure_name(f.measure),
            f.k_w,
            f.a_w,
            f.r2
        );
    }
    if out.fits.len() > 1 {
        println!(
            "# recommended: {} law, {} error (the fit the paper's validation uses, Table 3 column 3)",
            form_name(out.chosen.form),
            measure_name(out.chosen.measure)
        );
    }
    print!("{}", out.toml);
    for f in &out.files {
        eprintln!("wrote {}", f.display());
    }
    Ok(())
}

fn run_yeoh(a: &YeohArgs) -> Result<()> {
    let mut modes = Vec::new();
    for m in &a.modes {
        let mode = Mode::parse(m).ok_or_else(|| Error::Argument {
            name: "--modes".into(),
            value: m.clone(),
            reason: "expected uniaxial, equibiaxial or pure_shear".into(),
        })?;
        if !modes.contains(&mode) {
            modes.push(mode);
        }
    }
    let out = fit_yeoh_file(&a.data, &modes, &a.out)?;
    println!(
        "# Yeoh fit of {} (Eq. 31, least squares by QR)",
        a.data.display()
    );
    for s in &out.fit.per_mode {
        println!(
            "# {:<12} {:3} points  R^2 = {:.5}  RMS = {:.4} MPa",
            s.mode.name(),
            s.points,
            s.r2,
            s.rms
        );
    }
    println!("# all modes: RMS = {:.4} MPa", out.fit.rms);
    print!("{}", out.toml);
    for f in &out.files {
        eprintln!("wrote {}", f.display());
    }
    Ok(())
}

fn run_prony(a: &PronyArgs) -> Result<()> {
    let material = match &a.material {
        Some(p) => Some(MaterialFile::read(p)?),
        None => None,
    };
    let (c10, poisson) = match (&material, a.c10) {
        (Some(m), None) => (m.yeoh.c10, m.yeoh.poisson),
        (None, Some(c)) => (c, a.poisson),
        (Some(_), Some(c)) => {
            return Err(Error::Argument {
                name: "--c10".into(),
                value: c.to_string(),
                reason: "give either --c10 or --material, not both".into(),
            })
        }
        (None, None) => {
            return Err(Error::Argument {
                name: "--c10".into(),
                value: "(none)".into(),
                reason: "the long-term factor (Eq. 39) needs C10: give --c10 C or --material FILE"
                    .into(),
            })
        }
    };
    if !(c10.is_finite() && c10 > 0.0) {
        return Err(Error::Argument {
            name: "--c10".into(),
            value: c10.to_string(),
            reason: "must be > 0".into(),
        });
    }
    if !(a.w_storage.is_finite() && (0.0..=1.0).contains(&a.w_storage)) {
        return Err(Error::Argument {
            name: "--w-storage".into(),
            value: a.w_storage.to_string(),
            reason: "must lie in [0, 1]".into(),
        });
    }
    if !(poisson.is_finite() && poisson > -1.0 && poisson < 0.5) {
        return Err(Error::Argument {
            name: "--poisson".into(),
            value: poisson.to_string(),
            reason: "must lie in (-1, 0.5), as in material.toml (0.5 is incompressible: no bulk modulus)".into(),
        });
    }
    if a.branches == 0 {
        return Err(Error::Argument {
            name: "--branches".into(),
            value: "0".into(),
            reason: "must be at least 1".into(),
        });
    }
    let params = PronyFitParams {
        branches: a.branches,
        w_storage: a.w_storage,
        w_loss: 1.0 - a.w_storage,
        c10,
        poisson,
        refine: !a.no_refine,
        ..PronyFitParams::default()
    };
    let out = fit_prony_file(&a.data, material.as_ref(), &params, &a.out)?;
    let f = &out.fit;
    println!(
        "# Prony fit of {} (Eq. 33-39), n = {} requested",
        a.data.display(),
        a.branches
    );
    println!(
        "# Eq. 38 error: log-spaced tau (Eq. 33) {:.4}",
        f.error_initial
    );
    println!(
        "#               fit 1 (adapted tau)     {:.4}",
        f.error_adapted
    );
    println!(
        "#               after Eq. 39 loop        {:.4}  (f_inf = {:.5} -> 1 in {} iterations)",
        f.error_paper, f.f_inf_initial, f.long_term_iterations
    );
    println!(
        "#               final                    {:.4}",
        f.error_final
    );
    println!(
        "# final series: {} branches ({} zero branches removed in the paper's scheme), gamma_inf = {:.5}, E0 = {:.3} MPa, E_inf = {:.4} MPa",
        f.prony.len(),
        f.removed,
        f.prony.gamma_inf(),
        f.e0,
        f.prony.gamma_inf() * f.e0
    );
    print!("{}", out.toml);
    for p in &out.files {
        eprintln!("wrote {}", p.display());
    }
    Ok(())
}
