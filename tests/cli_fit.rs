//! `treadwear fit yeoh|prony` end to end: stdout TOML accepted by
//! `material.toml`, figures written, bad input exits with code 2.

use std::path::{Path, PathBuf};
use std::process::Command;
use treadwear::config::MaterialFile;
use treadwear::identify::master_curve;
use treadwear::material::{Prony, PAPER_C10, PAPER_NU};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_treadwear"))
}

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("tw-cli-fit-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

const DATA: &str = "mode,stretch,nominal_stress_mpa\n\
uniaxial,1.0,0.0\nuniaxial,1.5,0.40\nuniaxial,2.0,0.55\nuniaxial,3.0,0.85\nuniaxial,4.0,1.22\n\
equibiaxial,1.2,0.33\nequibiaxial,1.5,0.58\nequibiaxial,2.0,0.80\n\
pure_shear,1.3,0.35\npure_shear,2.0,0.70\n";

#[test]
fn fit_yeoh_prints_material_toml_and_writes_the_figure() {
    let d = dir("yeoh");
    let data = d.join("data.csv");
    std::fs::write(&data, DATA).unwrap();
    let out = d.join("out");
    let o = bin()
        .args(["fit", "yeoh"])
        .arg(&data)
        .args(["--modes", "uniaxial,pure_shear", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8(o.stdout).unwrap();
    assert!(
        stdout.contains("R^2") && stdout.contains("pure_shear") && !stdout.contains("equibiaxial ")
    );
    let m = MaterialFile::parse(&stdout, Path::new("stdout")).unwrap();
    assert!(m.yeoh.c10 > 0.0);
    assert!(std::fs::read_to_string(out.join("yeoh_fit.svg"))
        .unwrap()
        .contains("</svg>"));
}

#[test]
fn fit_yeoh_bad_input_exits_2_naming_file_and_line() {
    let d = dir("yeoh-bad");
    let data = d.join("bad.csv");
    std::fs::write(
        &data,
        "mode,stretch,nominal_stress_mpa\nuniaxial,1.5,0.4\nuniaxial,nan,0.5\n",
    )
    .unwrap();
    let out = d.join("out");
    let o = bin()
        .args(["fit", "yeoh"])
        .arg(&data)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("bad.csv:3") && err.contains("stretch"),
        "{err}"
    );
    assert!(!out.exists());
    let o = bin()
        .args(["fit", "yeoh"])
        .arg(&data)
        .args(["--modes", "torsion"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("torsion"));
}

#[test]
fn fit_prony_prints_maxwell_table_that_material_toml_accepts() {
    let d = dir("prony");
    let truth = Prony::paper();
    let e0 = 4.0 * PAPER_C10 * (1.0 + PAPER_NU) / truth.gamma_inf();
    let freqs: Vec<f64> = (0..=45)
        .map(|i| 10f64.powf(-3.0 + i as f64 / 5.0))
        .collect();
    let mut csv = String::from("frequency_hz,storage_mpa,loss_mpa\n");
    for p in master_curve(&truth, e0, &freqs) {
        csv += &format!("{},{},{}\n", p.frequency_hz, p.storage, p.loss);
    }
    let data = d.join("master.csv");
    std::fs::write(&data, csv).unwrap();
    let mat = d.join("material.toml");
    std::fs::write(
        &mat,
        "[yeoh]\nc10 = 0.57935\nc20 = -0.04953\nc30 = 0.02483\n",
    )
    .unwrap();
    let out = d.join("out");
    let o = bin()
        .args(["fit", "prony"])
        .arg(&data)
        .args(["--branches", "15", "--material"])
        .arg(&mat)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8(o.stdout).unwrap();
    let m = MaterialFile::parse(&stdout, Path::new("stdout")).unwrap();
    let p = m.maxwell.expect("[maxwell] printed");
    assert!((p.gamma_inf() * e0 / (4.0 * PAPER_C10 * (1.0 + PAPER_NU)) - 1.0).abs() < 0.05);
    assert!(stdout.contains("Eq. 38"));
    assert!(std::fs::read_to_string(out.join("prony_fit.svg"))
        .unwrap()
        .contains("</svg>"));
    // With --c10 only: the [maxwell] table, appendable to a [yeoh] table.
    let o = bin()
        .args(["fit", "prony"])
        .arg(&data)
        .args(["--c10", "0.57935", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success());
    let text = format!(
        "[yeoh]\nc10 = 0.57935\n{}",
        String::from_utf8(o.stdout).unwrap()
    );
    assert!(MaterialFile::parse(&text, Path::new("stdout"))
        .unwrap()
        .maxwell
        .is_some());
    // Neither --c10 nor --material: exit 2.
    let o = bin().args(["fit", "prony"]).arg(&data).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    // A bad line: exit 2 with file:line.
    std::fs::write(
        &data,
        "frequency_hz,storage_mpa,loss_mpa\n1.0,2.0,0.5\n-1.0,2.0,0.5\n",
    )
    .unwrap();
    let o = bin()
        .args(["fit", "prony"])
        .arg(&data)
        .args(["--c10", "0.5"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("master.csv:3"));
}
