//! Yeoh identification (Eq. 29-32, derivative of Eq. 16) on Treloar (1944).
//!
//! Checks: (1) the fit is the exact least-squares solution of Eq. 31: the
//! QR solution equals the solution of the normal equations `AᵀA c = Aᵀb`
//! solved independently (Cramer's rule, 3x3), and the residual is
//! orthogonal to the columns of A; (2) synthetic data generated from known
//! coefficients through the finite-strain law (`Yeoh::isochoric_stress`)
//! are recovered exactly, so the fitted coefficients mean what they mean in
//! the energy the FE solver uses; (3) the printed TOML round-trips into
//! `material.toml`; (4) bad data files are errors naming file and line.

#![allow(clippy::needless_range_loop)] // index loops mirror the matrix notation

use nalgebra::{Matrix3, Vector3};
use std::path::{Path, PathBuf};
use treadwear::config::MaterialFile;
use treadwear::identify::yeoh::{nominal_stress, system};
use treadwear::identify::{fit_yeoh, Mode, TestPoint, YeohFitParams};
use treadwear::material::Yeoh;
use treadwear::pipeline::fit::{fit_yeoh_file, read_test_points};

/// Treloar (1944), Trans. Faraday Soc. 40, 59, the same data as
/// `samples/treloar-1944.csv` (kept inline so the test states its input).
const TRELOAR: &str = "\
# Treloar, L.R.G. (1944) Stress-strain data for vulcanised rubber under various types of deformation.
# Trans. Faraday Soc. 40, 59, doi:10.1039/tf9444000059. Measured data (8% sulphur natural rubber, 20 degC).
# mode: uniaxial = uniaxial tension, equibiaxial = equibiaxial tension; stretch = lambda_1;
# nominal_stress_mpa = first Piola-Kirchhoff (engineering) stress in N/mm^2 (converted from kgf/cm^2 x 0.0980665).
mode,stretch,nominal_stress_mpa
uniaxial,1.000,0.00000
uniaxial,1.020,0.02550
uniaxial,1.125,0.13435
uniaxial,1.240,0.22555
uniaxial,1.390,0.31675
uniaxial,1.585,0.40796
uniaxial,1.900,0.50014
uniaxial,2.180,0.58840
uniaxial,2.420,0.67666
uniaxial,3.020,0.86299
uniaxial,3.570,1.04931
uniaxial,4.030,1.22583
uniaxial,4.760,1.58868
uniaxial,5.360,1.95152
uniaxial,5.750,2.31437
uniaxial,6.150,2.68702
uniaxial,6.400,3.04006
uniaxial,6.600,3.41271
uniaxial,6.850,3.77556
uniaxial,7.050,4.12860
uniaxial,7.150,4.49145
uniaxial,7.250,4.86410
uniaxial,7.400,5.22694
uniaxial,7.500,5.58979
uniaxial,7.600,6.31548
equibiaxial,1.000,0.00000
equibiaxial,1.030,0.09316
equibiaxial,1.070,0.15691
equibiaxial,1.120,0.23732
equibiaxial,1.140,0.25693
equibiaxial,1.200,0.32558
equibiaxial,1.310,0.43443
equibiaxial,1.420,0.50798
equibiaxial,1.680,0.64724
equibiaxial,1.940,0.76296
equibiaxial,2.490,0.96007
equibiaxial,3.030,1.23564
equibiaxial,3.430,1.44158
equibiaxial,3.750,1.70636
equibiaxial,4.070,1.97114
equibiaxial,4.260,2.20650
equibiaxial,4.450,2.42224
";

fn temp(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("tw-identify-yeoh-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn det3(m: &Matrix3<f64>) -> f64 {
    m[(0, 0)] * (m[(1, 1)] * m[(2, 2)] - m[(1, 2)] * m[(2, 1)])
        - m[(0, 1)] * (m[(1, 0)] * m[(2, 2)] - m[(1, 2)] * m[(2, 0)])
        + m[(0, 2)] * (m[(1, 0)] * m[(2, 1)] - m[(1, 1)] * m[(2, 0)])
}

#[test]
fn treloar_fit_is_the_exact_least_squares_solution_of_eq_31() {
    let path = temp("treloar.csv", TRELOAR);
    let points = read_test_points(&path).unwrap();
    assert_eq!(points.len(), 42);
    let params = YeohFitParams::default();
    let fit = fit_yeoh(&points, &params).unwrap();
    let (a, b) = system(&points, &params);
    // Normal equations, scaled columns for conditioning, solved by Cramer's rule.
    let scale: Vec<f64> = (0..3).map(|j| a.column(j).norm()).collect();
    let mut n = Matrix3::zeros();
    let mut rhs = Vector3::zeros();
    for i in 0..3 {
        for j in 0..3 {
            n[(i, j)] = a.column(i).dot(&a.column(j)) / (scale[i] * scale[j]);
        }
        rhs[i] = a.column(i).dot(&b) / scale[i];
    }
    let d = det3(&n);
    for j in 0..3 {
        let mut nj = n;
        nj.set_column(j, &rhs);
        let cj = det3(&nj) / d / scale[j];
        assert!(
            (cj - fit.c[j]).abs() <= 1e-7 * cj.abs(),
            "C{}0: QR {} vs normal equations {cj}",
            j + 1,
            fit.c[j]
        );
    }
    let c = nalgebra::DVector::from_row_slice(&fit.c);
    let r = &b - &a * c;
    for j in 0..3 {
        assert!(a.column(j).dot(&r).abs() <= 1e-10 * a.column(j).norm() * b.norm());
    }
    // Report figures (printed with --nocapture) and sanity of the fit.
    for s in &fit.per_mode {
        eprintln!(
            "{:<12} n = {:2}  R2 = {:.5}  RMS = {:.4} MPa",
            s.mode.name(),
            s.points,
            s.r2,
            s.rms
        );
        assert!(s.r2 > 0.9);
    }
    eprintln!("C10 = {}, C20 = {}, C30 = {}", fit.c[0], fit.c[1], fit.c[2]);
    assert!(fit.c[0] > 0.0);
}

#[test]
#[allow(non_snake_case)]
fn coefficients_mean_the_same_as_in_the_fe_energy() {
    // Data from the finite-strain law itself (incompressible nominal stress
    // P1 = (σ11 - σ33)/λ1 of the isochoric stress) in all three modes.
    let truth = Yeoh::new(0.4, -0.02, 0.003, 1000.0).unwrap();
    let mut points = Vec::new();
    for mode in Mode::ALL {
        for k in 0..12 {
            let l = 0.8 + 0.2 * k as f64;
            let s = match mode {
                Mode::Uniaxial => [l, l.powf(-0.5), l.powf(-0.5)],
                Mode::Equibiaxial => [l, l, 1.0 / (l * l)],
                Mode::PureShear => [l, 1.0, 1.0 / l],
            };
            let F = Matrix3::from_diagonal(&Vector3::new(s[0], s[1], s[2]));
            let S = truth.isochoric_stress(&(F.transpose() * F));
            let sigma = F * S * F.transpose();
            points.push(TestPoint {
                mode,
                stretch: l,
                nominal_stress: (sigma[(0, 0)] - sigma[(2, 2)]) / l,
            });
        }
    }
    for modes in [
        vec![Mode::Uniaxial],
        vec![Mode::Equibiaxial],
        vec![Mode::PureShear],
        Mode::ALL.to_vec(),
    ] {
        let fit = fit_yeoh(
            &points,
            &YeohFitParams {
                modes: modes.clone(),
            },
        )
        .unwrap();
        let want = [truth.c10, truth.c20, truth.c30];
        for j in 0..3 {
            assert!(
                (fit.c[j] - want[j]).abs() < 1e-9 * want[0],
                "{modes:?}: C{}0 = {}",
                j + 1,
                fit.c[j]
            );
        }
        for s in &fit.per_mode {
            assert!(s.rms < 1e-10 && (s.r2 - 1.0).abs() < 1e-12);
        }
    }
    // Closed form of Eq. 29 with the derivative of Eq. 16 (equibiaxial:
    // P = 2 (λ - λ⁻⁵) dΨ/dI).
    let c = [truth.c10, truth.c20, truth.c30];
    let l: f64 = 1.7;
    let i = 2.0 * l * l + l.powi(-4);
    let want =
        2.0 * (l - l.powi(-5)) * (c[0] + 2.0 * c[1] * (i - 3.0) + 3.0 * c[2] * (i - 3.0).powi(2));
    assert!((nominal_stress(&c, Mode::Equibiaxial, l) - want).abs() < 1e-14 * want);
}

#[test]
fn printed_toml_round_trips_into_material_toml() {
    let path = temp("treloar-rt.csv", TRELOAR);
    let out_dir = path.with_file_name("fit-out");
    let out = fit_yeoh_file(&path, &Mode::ALL, &out_dir).unwrap();
    let m = MaterialFile::parse(&out.toml, Path::new("printed.toml")).unwrap();
    assert_eq!([m.yeoh.c10, m.yeoh.c20, m.yeoh.c30], out.fit.c);
    assert!(m.maxwell.is_none());
    let svg = std::fs::read_to_string(out_dir.join("yeoh_fit.svg")).unwrap();
    assert!(svg.contains("<polyline") && svg.contains("uniaxial"));
    let written = MaterialFile::read(&out_dir.join("yeoh.toml")).unwrap();
    assert_eq!(written.yeoh, m.yeoh);
}

#[test]
fn bad_data_files_are_errors_naming_file_and_line() {
    let cases: &[(&str, &str, &str)] = &[
        ("mode,stretch\nuniaxial,1.1\n", "missing", ":1:"),
        (
            "mode,stretch,nominal_stress_mpa\nuniaxial,1.1,0.1\nuniaxial,-1.0,0.2\n",
            "must be > 0",
            ":3:",
        ),
        (
            "mode,stretch,nominal_stress_mpa\nuniaxial,0,0.1\n",
            "must be > 0",
            ":2:",
        ),
        (
            "mode,stretch,nominal_stress_mpa\nuniaxial,1.1,NaN\n",
            "not finite",
            ":2:",
        ),
        (
            "mode,stretch,nominal_stress_mpa\nuniaxial,1.1,abc\n",
            "not a number",
            ":2:",
        ),
        (
            "mode,stretch,nominal_stress_mpa\ntorsion,1.1,0.1\n",
            "unknown mode",
            ":2:",
        ),
        (
            "mode,stretch,nominal_stress_mpa\nuniaxial,1.1,0.1\nuniaxial,1.2,0.2\n",
            "need at least 3",
            ":3:",
        ),
    ];
    for (k, (text, what, line)) in cases.iter().enumerate() {
        let path = temp(&format!("bad{k}.csv"), text);
        let out_dir = path.with_file_name(format!("bad-out{k}"));
        let e = fit_yeoh_file(&path, &Mode::ALL, &out_dir)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains(&format!("bad{k}.csv{line}")) && e.contains(what),
            "case {k}: {e}"
        );
        assert!(
            !out_dir.exists(),
            "case {k}: output written despite the error"
        );
    }
}
