//! `material.toml` reading and validation.

use nalgebra::Matrix3;
use std::path::Path;
use treadwear::config::{MaterialFile, YeohParams};
use treadwear::material::{Material, Prony, Viscoelastic, Yeoh};

fn parse(text: &str) -> Result<MaterialFile, String> {
    MaterialFile::parse(text, Path::new("m.toml")).map_err(|e| e.to_string())
}

const FLAT: &str = "density_g_per_mm3 = 1.12e-3\n[yeoh]\nc10 = 0.57935\nc20 = -0.04953\nc30 = 0.02483\npoisson = 0.49\n";

#[test]
fn sample_material_file_reads_as_the_paper_material() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("samples/lab-a/material.toml");
    let m = MaterialFile::read(&path).unwrap();
    assert_eq!(m.yeoh, YeohParams::default());
    assert_eq!(m.maxwell, Some(Prony::paper()));
    assert_eq!(m.density_g_per_mm3, Some(1.12e-3));
    assert_eq!(m.build().history_len(), 96);
}

#[test]
fn paper_parameters_nesting_reads_as_the_paper_material() {
    // The [material.*] block of the brief's parameters.toml, verbatim, with
    // unrelated tables around it.
    let text = "[material.yeoh]            # Table 1\nc10 = 0.57935\nc20 = -0.04953\nc30 = 0.02483\npoisson = 0.49\n\n[material.maxwell]\ngamma = [0.02301, 0.01429, 0.01326, 0.01520, 0.01613, 0.01923, 0.02194, 0.02132,\n         0.02575, 0.03220, 0.03083, 0.04522, 0.08282, 0.06142, 0.55373]\ntau_s = [8.01352e2, 9.67013e1, 1.97988e1, 4.05365e0, 7.76879e-1, 1.59060e-1,\n         2.67096e-2, 5.84217e-3, 1.04805e-3, 2.00858e-4, 3.15716e-5, 9.60953e-6,\n         1.23883e-6, 3.77065e-7, 3.73187e-8]\nfit_frequency_hz = [1.0e-3, 1.0e6]\nfit_weights = { storage = 0.333333, loss = 0.666667 }\n\n[material]\ndensity_g_per_mm3 = 1.12e-3\n\n[wear_law]\nlinear_abs = { k_w = 5.951e-4, a_w = 1.0, r2 = 0.978 }\n";
    let m = parse(text).unwrap();
    assert_eq!(
        m,
        MaterialFile {
            path: "m.toml".into(),
            ..MaterialFile::paper()
        }
    );
}

#[test]
#[allow(non_snake_case)]
fn flat_and_nested_layouts_build_the_same_laws() {
    let gam = "gamma = [0.3, 0.2]\ntau_s = [1.0, 0.01]\n";
    let flat = parse(&format!("{FLAT}[maxwell]\n{gam}")).unwrap();
    let nested = parse(&format!(
        "[material]\ndensity_g_per_mm3 = 1.12e-3\n[material.yeoh]\nc10 = 0.57935\nc20 = -0.04953\nc30 = 0.02483\n[material.maxwell]\n{gam}fit_weights = {{ storage = 0.3, loss = 0.7 }}\n[other]\nx = 1\n"
    ))
    .unwrap();
    assert_eq!(flat.yeoh, nested.yeoh);
    assert_eq!(flat.maxwell, nested.maxwell);
    let C = Matrix3::new(1.2, 0.1, 0.0, 0.1, 0.9, 0.0, 0.0, 0.0, 1.0);
    let law = flat.build();
    assert_eq!(law.history_len(), 18);
    let want = Viscoelastic::new(
        0.57935,
        -0.04953,
        0.02483,
        0.49,
        Prony::new(vec![0.3, 0.2], vec![1.0, 0.01]).unwrap(),
    )
    .unwrap();
    assert_eq!(law.energy(&C), want.energy(&C));
    // Without [maxwell]: hyperelastic, κ0 of Eq. 19 with γ∞ = 1.
    let hyper = parse(FLAT).unwrap().build();
    assert_eq!(hyper.history_len(), 0);
    let y = Yeoh::from_poisson(0.57935, -0.04953, 0.02483, 0.49, 1.0).unwrap();
    assert_eq!(hyper.energy(&C), y.energy(&C));
    assert!((y.vol.kappa0 - 4.0 * 0.57935 * 1.49 / (3.0 * 0.02)).abs() < 1e-9);
}

#[test]
fn to_toml_round_trips() {
    let m = MaterialFile::paper();
    let back = parse(&m.to_toml()).unwrap();
    assert_eq!(back.yeoh, m.yeoh);
    assert_eq!(back.maxwell, m.maxwell);
    assert_eq!(back.density_g_per_mm3, m.density_g_per_mm3);
}

#[test]
fn invalid_values_are_errors_naming_the_key() {
    let cases: &[(&str, &str)] = &[
        ("[yeoh]\nc10 = -0.5\n", "yeoh.c10"),
        ("[yeoh]\nc10 = nan\n", "yeoh.c10"),
        ("[yeoh]\nc10 = 0.5\nc20 = inf\n", "yeoh.c20"),
        ("[yeoh]\nc10 = 0.5\npoisson = 0.5\n", "yeoh.poisson"),
        ("[yeoh]\nc20 = 0.5\n", "yeoh.c10"),
        ("[yeoh]\nc10 = 0.5\nc40 = 1.0\n", "yeoh.c40"),
        ("[yeo]\nc10 = 0.5\n", "yeo"),
        (
            "[yeoh]\nc10 = 0.5\n[maxwell]\ngamma = [0.6, 0.5]\ntau_s = [1.0, 0.1]\n",
            "maxwell.gamma",
        ),
        (
            "[yeoh]\nc10 = 0.5\n[maxwell]\ngamma = [0.6, -0.1]\ntau_s = [1.0, 0.1]\n",
            "maxwell.gamma[1]",
        ),
        (
            "[yeoh]\nc10 = 0.5\n[maxwell]\ngamma = [0.2, 0.1]\ntau_s = [0.1, 1.0]\n",
            "maxwell.tau_s[1]",
        ),
        (
            "[yeoh]\nc10 = 0.5\n[maxwell]\ngamma = [0.2, 0.1]\ntau_s = [1.0, 0.0]\n",
            "maxwell.tau_s[1]",
        ),
        (
            "[yeoh]\nc10 = 0.5\n[maxwell]\ngamma = [0.2, 0.1]\ntau_s = [1.0]\n",
            "maxwell.tau_s",
        ),
        (
            "[yeoh]\nc10 = 0.5\n[maxwell]\ngamma = [0.2]\n",
            "maxwell.tau_s",
        ),
        (
            "density_g_per_mm3 = -1.0\n[yeoh]\nc10 = 0.5\n",
            "density_g_per_mm3",
        ),
        ("[material.yeoh]\nc10 = -1.0\n", "material.yeoh.c10"),
        ("[yeoh]\nc10 = 'a'\n", "yeoh.c10"),
        ("[yeoh\n", "m.toml"),
    ];
    for (text, key) in cases {
        let e = parse(text).expect_err(text);
        assert!(
            e.contains(key) && e.contains("m.toml"),
            "{text:?}: error {e:?} does not name {key}"
        );
    }
}
