//! `treadwear fit wear`: wear-law identification (Hartung et al. 2021,
//! Section 3.2, Eq. 59-62, Table 3) on the bundled campaign `samples/lab-a`.
//!
//! **What "truth" means.** `samples/lab-a/wear.csv` is written by
//! `src/synth/campaign.rs`: V̇ = k_w (1 + β ΔT) Ḋ with Ḋ = μ p A v (Eq. 59),
//! k_w = `K_W_MM2_PER_N`, β = `BETA_PER_C`, and ΔT = `temperature_law`
//! rising with the frictional power. That law is not in either family the
//! fit offers (Eq. 42 has no temperature), so neither fit can return k_w
//! itself: the linear fit returns k_w times a mean of the temperature factor
//! (1 + β ΔT_i) over the grid (for the relative error
//! k_w Σ f_i⁻¹ / Σ f_i⁻²), and the power fit absorbs the growth of that
//! factor with Ḋ into a_w > 1. The truth of each fit is therefore the same
//! fit of the generator's noiseless law on the same (p, v) grid, built from
//! the generator's own functions (`mu_law`, `temperature_law`,
//! `wear_rate_law`); "within its noise" is 4 standard deviations of the fit
//! over 200 regenerations of the campaign with other seeds (the generator's
//! own noise model).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use treadwear::config::{read_wear_law, WearBasis, WearTable};
use treadwear::identify::{fit_wear_law, ErrorMeasure, WearFit, WearLawForm, WearPoint};
use treadwear::pipeline::fit::{read_wear_data, MuSource, TABLE_3};
use treadwear::synth::campaign::{
    friction_table, lab_a, mu_law, temperature_law, wear_csv, wear_rate_law, wear_table,
    BETA_PER_C, CHARACTERISTIC_DISTANCE_MM, K_W_MM2_PER_N, LAB_A_PX_PER_MM, LAB_A_SEED,
    PRESSURES_MPA, VELOCITIES_MM_S,
};

fn lab() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("samples/lab-a")
}

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_treadwear"))
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("tw-fit-wear-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The points of a generated campaign (Eq. 59-60 from its wear rows).
fn generated_points(seed: u64) -> Vec<WearPoint> {
    let spec = lab_a(seed, LAB_A_PX_PER_MM);
    let b = spec.block;
    let area = b.length_mm * b.width_mm;
    wear_table(&spec, &friction_table(&spec))
        .iter()
        .map(|r| {
            WearPoint::from_test(
                r.mu,
                r.pressure_mpa,
                area,
                r.velocity_mm_s,
                r.sliding_distance_mm,
                r.mass_loss_mg,
                b.density_g_per_mm3,
            )
        })
        .collect()
}

/// The generator's law without noise on the campaign's (p, v) grid, and
/// the temperature factors f_i = 1 + β ΔT_i.
fn noiseless_points() -> (Vec<WearPoint>, Vec<f64>) {
    let spec = lab_a(LAB_A_SEED, LAB_A_PX_PER_MM);
    let b = spec.block;
    let area = b.length_mm * b.width_mm;
    let (mut pts, mut f) = (Vec::new(), Vec::new());
    for &p in &PRESSURES_MPA {
        for &v in &VELOCITIES_MM_S {
            let mu = mu_law(p, v);
            let dt = temperature_law(p, v, mu);
            let mg_per_mm = wear_rate_law(p, mu, dt, &b);
            let l = CHARACTERISTIC_DISTANCE_MM;
            pts.push(WearPoint::from_test(
                mu,
                p,
                area,
                v,
                l,
                mg_per_mm * l,
                b.density_g_per_mm3,
            ));
            f.push(1.0 + BETA_PER_C * dt);
        }
    }
    (pts, f)
}

fn std_dev(x: &[f64]) -> f64 {
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
}

/// The objective of Eq. 61, written out here independently of the library.
fn objective(pts: &[WearPoint], k: f64, a: f64, measure: ErrorMeasure) -> f64 {
    let s: f64 = pts
        .iter()
        .map(|p| {
            let r = p.wear_rate_mm3_s - k * p.frictional_power_n_mm_s.powf(a);
            match measure {
                ErrorMeasure::Absolute => r * r,
                ErrorMeasure::Relative => (r / p.wear_rate_mm3_s).powi(2),
            }
        })
        .sum();
    (s / pts.len() as f64).sqrt()
}

fn lab_points() -> Vec<WearPoint> {
    read_wear_data(&lab()).unwrap().points()
}

/// (a) The linear and power fits of samples/lab-a recover the generator's
/// law within its noise (see the module doc for what the truth is).
#[test]
fn lab_a_fits_recover_the_generating_law_within_its_noise() {
    // The file is the generator's output for the bundled seed.
    let spec = lab_a(LAB_A_SEED, LAB_A_PX_PER_MM);
    let regenerated = wear_csv(&wear_table(&spec, &friction_table(&spec)));
    let committed = std::fs::read_to_string(lab().join("wear.csv")).unwrap();
    assert_eq!(
        committed, regenerated,
        "samples/lab-a/wear.csv is not the generator's"
    );

    let data = read_wear_data(&lab()).unwrap();
    assert!(data
        .conditions
        .iter()
        .all(|c| c.mu_source == MuSource::Measured));
    let pts = data.points();
    let (clean, f) = noiseless_points();
    let seeds: Vec<u64> = (1000..1200).collect();
    let regen: Vec<Vec<WearPoint>> = seeds.iter().map(|&s| generated_points(s)).collect();
    for (form, measure) in TABLE_3 {
        let fit = fit_wear_law(&pts, form, measure).unwrap();
        let truth = fit_wear_law(&clean, form, measure).unwrap();
        let spread: Vec<WearFit> = regen
            .iter()
            .map(|p| fit_wear_law(p, form, measure).unwrap())
            .collect();
        let sd_k = std_dev(&spread.iter().map(|f| f.k_w.ln()).collect::<Vec<_>>());
        let sd_a = std_dev(&spread.iter().map(|f| f.a_w).collect::<Vec<_>>());
        println!(
            "{form:?}/{measure:?}: fit k_w = {:.5e}, a_w = {:.5}; truth k_w = {:.5e}, a_w = {:.5}; \
             noise sd(ln k_w) = {sd_k:.2e}, sd(a_w) = {sd_a:.2e}",
            fit.k_w, fit.a_w, truth.k_w, truth.a_w
        );
        assert!(
            (fit.k_w / truth.k_w).ln().abs() <= 4.0 * sd_k,
            "{form:?}/{measure:?}: k_w {} vs truth {} (sd of ln k_w {sd_k})",
            fit.k_w,
            truth.k_w
        );
        // k_w and a_w of the power law are strongly correlated: the rate
        // the law predicts at the grid's geometric-mean power is the
        // well-determined combination.
        let d_ref = (clean
            .iter()
            .map(|p| p.frictional_power_n_mm_s.ln())
            .sum::<f64>()
            / clean.len() as f64)
            .exp();
        let sd_r = std_dev(
            &spread
                .iter()
                .map(|f| f.rate(d_ref).ln())
                .collect::<Vec<_>>(),
        );
        assert!(
            (fit.rate(d_ref) / truth.rate(d_ref)).ln().abs() <= 4.0 * sd_r,
            "{form:?}/{measure:?}: rate at {d_ref} N mm/s {} vs truth {} (sd of ln {sd_r})",
            fit.rate(d_ref),
            truth.rate(d_ref)
        );
        if form == WearLawForm::Power {
            assert!(
                (fit.a_w - truth.a_w).abs() <= 4.0 * sd_a,
                "{measure:?}: a_w {} vs truth {} (sd {sd_a})",
                fit.a_w,
                truth.a_w
            );
            // The temperature factor grows with Ḋ: the power law takes it as a_w > 1.
            assert!(truth.a_w > 1.0 && fit.a_w > 1.0);
        } else {
            assert_eq!(fit.a_w, 1.0);
            // The linear fit is k_w times a mean temperature factor, which
            // lies between the grid's smallest and largest factor.
            let (fmin, fmax) = f
                .iter()
                .fold((f64::INFINITY, 0.0f64), |(a, b), &x| (a.min(x), b.max(x)));
            let ratio = truth.k_w / K_W_MM2_PER_N;
            assert!(
                ratio > fmin && ratio < fmax,
                "{ratio} not in [{fmin}, {fmax}]"
            );
            if measure == ErrorMeasure::Relative {
                let s1: f64 = f.iter().map(|x| 1.0 / x).sum();
                let s2: f64 = f.iter().map(|x| 1.0 / (x * x)).sum();
                assert!((ratio / (s1 / s2) - 1.0).abs() < 1e-12);
            }
        }
    }
}

/// (b) Each fit is a least-squares optimum of Eq. 61: the linear fits equal
/// the closed-form normal equation, and no ±1e-4 relative perturbation of
/// (k_w, a_w) lowers the objective of the power fits.
#[test]
fn the_fits_are_least_squares_optima() {
    let pts = lab_points();
    // Linear, absolute: d/dk Σ (V - k D)² = 0 -> k = Σ V D / Σ D².
    let (vd, dd) = pts.iter().fold((0.0, 0.0), |(a, b), p| {
        (
            a + p.wear_rate_mm3_s * p.frictional_power_n_mm_s,
            b + p.frictional_power_n_mm_s.powi(2),
        )
    });
    let f = fit_wear_law(&pts, WearLawForm::Linear, ErrorMeasure::Absolute).unwrap();
    assert!(
        (f.k_w / (vd / dd) - 1.0).abs() < 1e-12,
        "{} vs {}",
        f.k_w,
        vd / dd
    );
    // Linear, relative: Σ (1 - k D/V)² -> k = Σ (D/V) / Σ (D/V)².
    let (s1, s2) = pts.iter().fold((0.0, 0.0), |(a, b), p| {
        let x = p.frictional_power_n_mm_s / p.wear_rate_mm3_s;
        (a + x, b + x * x)
    });
    let f = fit_wear_law(&pts, WearLawForm::Linear, ErrorMeasure::Relative).unwrap();
    assert!((f.k_w / (s1 / s2) - 1.0).abs() < 1e-12);
    for measure in [ErrorMeasure::Absolute, ErrorMeasure::Relative] {
        let f = fit_wear_law(&pts, WearLawForm::Power, measure).unwrap();
        let best = objective(&pts, f.k_w, f.a_w, measure);
        assert!((best / f.mean_error - 1.0).abs() < 1e-12);
        for dk in [-1e-4, 0.0, 1e-4] {
            for da in [-1e-4, 0.0, 1e-4] {
                if dk == 0.0 && da == 0.0 {
                    continue;
                }
                let e = objective(&pts, f.k_w * (1.0 + dk), f.a_w * (1.0 + da), measure);
                assert!(
                    e >= best,
                    "{measure:?}: perturbation ({dk}, {da}) lowers Eq. 61 from {best} to {e}"
                );
            }
        }
    }
}

fn run(args: &[&str], campaign: &Path, out: Option<&Path>) -> Output {
    let mut c = bin();
    c.args(["fit", "wear"]).arg(campaign).args(args);
    if let Some(o) = out {
        c.arg("--out").arg(o);
    }
    c.output().unwrap()
}

/// The `k_w` and `a_w` of the `[wear]` table in a command's stdout.
fn printed_law(stdout: &str) -> (f64, f64) {
    let p = treadwear::config::StageParams::parse(stdout, Path::new("stdout")).unwrap();
    let w = p.wear.expect("[wear] printed");
    assert_eq!(w.basis, WearBasis::Block);
    (w.k_w, w.a_w)
}

/// (c) The binary on samples/lab-a: all four fits of Table 3, the linear
/// relative fit as `[wear]`; with options only the fit asked for.
#[test]
fn cli_prints_table_3_and_the_recommended_law() {
    let o = run(&[], &lab(), None);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8(o.stdout).unwrap();
    print!("{stdout}");
    for (form, measure) in [
        ("linear", "abs"),
        ("linear", "rel"),
        ("power", "abs"),
        ("power", "rel"),
    ] {
        assert!(
            stdout
                .lines()
                .any(|l| l.starts_with(&format!("# {form:<7} {measure:<6} "))),
            "{form}/{measure} missing:\n{stdout}"
        );
    }
    assert!(stdout.contains("recommended: linear law, rel error"));
    assert!(stdout.contains("R²") && stdout.contains("Eq. 61"));
    let pts = lab_points();
    let lin_rel = fit_wear_law(&pts, WearLawForm::Linear, ErrorMeasure::Relative).unwrap();
    assert_eq!(printed_law(&stdout), (lin_rel.k_w, 1.0));

    let o = run(&["--law", "power", "--error", "abs"], &lab(), None);
    assert!(o.status.success());
    let stdout = String::from_utf8(o.stdout).unwrap();
    let pow_abs = fit_wear_law(&pts, WearLawForm::Power, ErrorMeasure::Absolute).unwrap();
    assert_eq!(printed_law(&stdout), (pow_abs.k_w, pow_abs.a_w));
    assert!(!stdout.contains("# linear") && !stdout.contains("recommended"));
}

/// A writable copy of samples/lab-a (campaign.toml and the two tables).
fn copy_campaign(name: &str) -> PathBuf {
    let d = tmp(name);
    for f in ["campaign.toml", "material.toml", "wear.csv", "friction.csv"] {
        std::fs::copy(lab().join(f), d.join(f)).unwrap();
    }
    d
}

/// The 1-based line of wear.csv whose row starts with `prefix`.
fn line_of(text: &str, prefix: &str) -> usize {
    text.lines().position(|l| l.starts_with(prefix)).unwrap() + 1
}

/// Replace the cell `column` of the data row starting with `prefix`.
fn edit_cell(d: &Path, prefix: &str, column: &str, value: &str) -> usize {
    let path = d.join("wear.csv");
    let text = std::fs::read_to_string(&path).unwrap();
    let line = line_of(&text, prefix);
    let header = text
        .lines()
        .find(|l| l.starts_with("pressure_mpa"))
        .unwrap();
    let c = header.split(',').position(|h| h == column).unwrap();
    let out: Vec<String> = text
        .lines()
        .enumerate()
        .map(|(i, l)| {
            if i + 1 == line {
                let mut cells: Vec<&str> = l.split(',').collect();
                cells[c] = value;
                cells.join(",")
            } else {
                l.to_string()
            }
        })
        .collect();
    std::fs::write(&path, out.join("\n") + "\n").unwrap();
    line
}

/// Drop the `mu` column of wear.csv.
fn drop_mu(d: &Path) {
    let path = d.join("wear.csv");
    let text = std::fs::read_to_string(&path).unwrap();
    let header = text
        .lines()
        .find(|l| l.starts_with("pressure_mpa"))
        .unwrap();
    let c = header.split(',').position(|h| h == "mu").unwrap();
    let out: Vec<String> = text
        .lines()
        .map(|l| {
            if l.starts_with('#') {
                l.to_string()
            } else {
                let mut cells: Vec<&str> = l.split(',').collect();
                cells.remove(c);
                cells.join(",")
            }
        })
        .collect();
    std::fs::write(&path, out.join("\n") + "\n").unwrap();
}

fn assert_bad(d: &Path, line: usize, column: &str) {
    let out = d.join("out");
    let o = run(&[], d, Some(&out));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    let at = format!("wear.csv:{line}: column '{column}'");
    assert!(err.contains(&at), "expected '{at}' in: {err}");
    assert!(o.stdout.is_empty(), "printed on failure");
    assert!(!out.exists(), "output written on failure");
}

/// (c) Bad rows: exit 2, the message names wear.csv, the line and the
/// column, nothing is written.
#[test]
fn cli_bad_rows_exit_2_naming_file_and_line() {
    let d = copy_campaign("negative");
    let line = edit_cell(&d, "0.8,100,", "mass_loss_mg", "-3.5");
    assert_bad(&d, line, "mass_loss_mg");

    let d = copy_campaign("zero");
    let line = edit_cell(&d, "1.2,50,", "mass_loss_mg", "0");
    assert_bad(&d, line, "mass_loss_mg");

    let d = copy_campaign("nan");
    let line = edit_cell(&d, "1.6,1000,", "mu", "NaN");
    assert_bad(&d, line, "mu");

    let d = copy_campaign("nan-mass");
    let line = edit_cell(&d, "0.4,10,", "mass_loss_mg", "nan");
    assert_bad(&d, line, "mass_loss_mg");

    let d = copy_campaign("distance");
    let line = edit_cell(&d, "0.4,3000,", "sliding_distance_mm", "0");
    assert_bad(&d, line, "sliding_distance_mm");

    let d = copy_campaign("no-mu");
    drop_mu(&d);
    std::fs::remove_file(d.join("friction.csv")).unwrap();
    let text = std::fs::read_to_string(d.join("wear.csv")).unwrap();
    assert_bad(&d, line_of(&text, "0.4,10,"), "mu");
}

/// Without a mu column μ comes from friction.csv (bilinear in p and ln v),
/// and a condition outside its grid is reported.
#[test]
fn cli_takes_mu_from_friction_csv_and_says_when_extrapolating() {
    let d = copy_campaign("friction");
    drop_mu(&d);
    let o = run(&[], &d, None);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8(o.stdout).unwrap();
    assert!(stdout.contains("20 interpolated"), "{stdout}");
    assert!(!String::from_utf8_lossy(&o.stderr).contains("outside"));
    // On the grid the interpolation returns friction.csv's μ exactly.
    let data = read_wear_data(&d).unwrap();
    let friction = treadwear::config::FrictionTable::read(&d.join("friction.csv")).unwrap();
    for c in &data.conditions {
        let row = friction
            .rows
            .iter()
            .find(|r| r.pressure_mpa == c.pressure_mpa && r.velocity_mm_s == c.velocity_mm_s)
            .unwrap();
        assert_eq!(c.mu, row.mu);
    }
    let line = edit_cell(&d, "1.6,3000,", "velocity_mm_s", "5000");
    let o = run(&[], &d, None);
    assert!(o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains(&format!("wear.csv:{line}")) && err.contains("outside"),
        "{err}"
    );
}

/// (d) `fit wear --out D` writes D/wear.toml, which the parameter-file
/// reader gives back with the same k_w and a_w, and the figure.
#[test]
fn wear_toml_round_trips_through_the_params_reader() {
    let pts = lab_points();
    for (args, form, measure) in [
        (vec![], WearLawForm::Linear, ErrorMeasure::Relative),
        (
            vec!["--law", "power", "--error", "rel"],
            WearLawForm::Power,
            ErrorMeasure::Relative,
        ),
    ] {
        let d = tmp(&format!("out-{form:?}"));
        let out = d.join("fit");
        let o = run(&args, &lab(), Some(&out));
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let stdout = String::from_utf8(o.stdout).unwrap();
        let law = read_wear_law(&out.join("wear.toml")).unwrap();
        assert_eq!(law.basis, WearBasis::Block);
        assert_eq!((law.k_w, law.a_w), printed_law(&stdout));
        let f = fit_wear_law(&pts, form, measure).unwrap();
        assert_eq!((law.k_w, law.a_w), (f.k_w, f.a_w));
        let svg = std::fs::read_to_string(out.join("wear_fit.svg")).unwrap();
        assert!(svg.contains("</svg>"));
        // No staging folder is left next to the output.
        let left: Vec<_> = std::fs::read_dir(&d)
            .unwrap()
            .flatten()
            .filter(|e| e.file_name().to_string_lossy().contains("partial"))
            .collect();
        assert!(left.is_empty());
    }
    // A parameter file without [wear] is a clear error.
    let d = tmp("no-wear");
    let p = d.join("p.toml");
    std::fs::write(&p, "[mesh]\nnx = 10\n").unwrap();
    let e = read_wear_law(&p).unwrap_err().to_string();
    assert!(e.contains("p.toml") && e.contains("[wear]"), "{e}");
    // The wear table reader accepts what the fit read (sanity of the copy).
    assert!(WearTable::read(&lab().join("wear.csv")).is_ok());
}
