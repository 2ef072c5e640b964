//! The one reader of the input files (`treadwear::config`, docs/formats.md):
//! unknown keys in campaign.toml, test.toml and a parameter file are errors
//! naming the file, the line and the key; a bad CSV value names the file,
//! line and column; a parameter file sets the stage parameters; stage errors
//! stay typed through `treadwear::Error`.

use std::path::{Path, PathBuf};
use treadwear::config::{Campaign, ConfigError, StageParams, TestCase, WearBasis};
use treadwear::fe::{FeError, FrictionLaw, Model, Params};
use treadwear::material::Yeoh;
use treadwear::mesh::QuadMesh;
use treadwear::Error;

fn write(dir: &Path, name: &str, text: &str) {
    std::fs::create_dir_all(dir.join(name).parent().unwrap()).unwrap();
    std::fs::write(dir.join(name), text).unwrap();
}

const CAMPAIGN: &str = "[block]\nlength_mm = 30.0\nwidth_mm = 20.0\nheight_mm = 11.245\ndensity_g_per_mm3 = 1.12e-3\n\n[rig]\nabrasive_track_mm = 200.0\nacceleration_mm_s2 = 49050.0\nmu_aluminium = 0.35\n\n[material.yeoh]\nc10 = 0.57935\n";

fn campaign_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("tw-config-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    write(&d, "campaign.toml", CAMPAIGN);
    write(
        &d,
        "friction.csv",
        "pressure_mpa,velocity_mm_s,mu\n0.4,10,1.2\n1.2,100,0.8\n",
    );
    write(
        &d,
        "wear.csv",
        "pressure_mpa,velocity_mm_s,sliding_distance_mm,mass_loss_mg,humidity\n0.4,10,200,2.0,40\n",
    );
    write(
        &d,
        "tests/t1/test.toml",
        "pressure_mpa = 1.2\nvelocity_mm_s = 100.0\nruns = 20\n\n[photo]\nblock_length_mm = 30.0\n",
    );
    write(
        &d,
        "tests/t1/mass.csv",
        "# weighed\nrun,sliding_distance_mm,mass_loss_mg\n10,2000,20.5\n20,4000,41.0\n",
    );
    d
}

/// A misspelt key in campaign.toml (`mu_aluminum`) is an error at its line
/// (11) that names the file, the dotted key and the keys that exist.
#[test]
fn unknown_key_in_campaign_toml_names_file_line_and_key() {
    let d = campaign_dir("campaign-key");
    assert!(Campaign::read(&d).is_ok());
    write(
        &d,
        "campaign.toml",
        &CAMPAIGN.replace(
            "mu_aluminium = 0.35\n",
            "mu_aluminium = 0.35\nmu_aluminum = 0.3\n",
        ),
    );
    let e = Campaign::read(&d).unwrap_err();
    match &e {
        Error::Config(ConfigError::UnknownKey {
            file,
            line,
            key,
            expected,
        }) => {
            assert!(file.ends_with("campaign.toml"));
            assert_eq!((*line, key.as_str()), (11, "rig.mu_aluminum"));
            assert!(expected.contains("mu_aluminium"), "{expected}");
        }
        other => panic!("{other:?}"),
    }
    let msg = e.to_string();
    assert!(
        msg.contains("campaign.toml:11") && msg.contains("rig.mu_aluminum"),
        "{msg}"
    );
    let _ = std::fs::remove_dir_all(&d);
}

/// test.toml: a test reads with its mass series; an unknown key under
/// `[photo]` names the file, the line and `photo.<key>`; `runs = 0` is a bad
/// value naming the key.
#[test]
fn test_toml_reads_and_unknown_key_names_file_line_and_key() {
    let d = campaign_dir("test-key");
    let c = Campaign::read(&d).unwrap();
    let t = c.test("t1").unwrap();
    assert_eq!((t.pressure_mpa, t.velocity_mm_s, t.runs), (1.2, 100.0, 20));
    assert_eq!(t.photo.block_length_mm, Some(30.0));
    let mass = t.mass.as_ref().unwrap();
    assert_eq!(mass.rows.len(), 2);
    assert_eq!((mass.rows[1].line, mass.rows[1].run), (4, 20));
    assert_eq!(mass.final_mass_loss_mg(), Some(41.0));
    assert!(t.before.is_none() && t.require_photo("before").is_err());
    write(
        &d,
        "tests/t1/test.toml",
        "pressure_mpa = 1.2\nvelocity_mm_s = 100.0\nruns = 20\n\n[photo]\nseed = [10, 20]\n",
    );
    let e = TestCase::read(&d.join("tests/t1")).unwrap_err().to_string();
    assert!(
        e.contains("test.toml:6") && e.contains("`photo.seed`") && e.contains("seed_px"),
        "{e}"
    );
    write(
        &d,
        "tests/t1/test.toml",
        "pressure_mpa = 1.2\nvelocity_mm_s = 100.0\nruns = 0\n",
    );
    let e = TestCase::read(&d.join("tests/t1")).unwrap_err().to_string();
    assert!(e.contains("test.toml:3") && e.contains("`runs` = 0"), "{e}");
    let _ = std::fs::remove_dir_all(&d);
}

/// A bad cell of mass.csv / wear.csv names the file, the 1-based line (with
/// comment lines counted) and the column; extra numeric wear.csv columns are
/// kept as covariates, a non-numeric one is ignored with a note.
#[test]
fn bad_csv_value_names_file_line_and_column() {
    let d = campaign_dir("csv");
    let c = Campaign::read(&d).unwrap();
    assert_eq!(c.wear.extra_columns, vec!["humidity"]);
    assert_eq!(c.wear.rows[0].extra, vec![40.0]);
    write(
        &d,
        "tests/t1/mass.csv",
        "# weighed\nrun,sliding_distance_mm,mass_loss_mg\n10,2000,20.5\n20,4000,lots\n",
    );
    let e = c.test("t1").unwrap_err();
    match &e {
        Error::Config(ConfigError::Csv {
            file, line, column, ..
        }) => {
            assert!(file.ends_with("mass.csv"));
            assert_eq!((*line, column.as_str()), (4, "mass_loss_mg"));
        }
        other => panic!("{other:?}"),
    }
    assert!(e.to_string().contains("mass.csv:4: column 'mass_loss_mg'"));
    write(
        &d,
        "wear.csv",
        "pressure_mpa,velocity_mm_s,sliding_distance_mm,mass_loss_mg,batch\n0.4,10,200,2.0,A7\n",
    );
    // A non-numeric extra column is not a covariate: ignored, with a note
    // naming the file, the line and the column (issue 13).
    let c = Campaign::read(&d).unwrap();
    assert!(c.wear.extra_columns.is_empty());
    let note = c.wear.notes.join("\n");
    assert!(
        note.contains("wear.csv:2") && note.contains("'batch' is not numeric"),
        "{note}"
    );
    let _ = std::fs::remove_dir_all(&d);
}

const PARAMS: &str = "[photo]\nmethod = \"paper\"\ngaussian_sigma = 1.2\n\n[mesh]\nnx = 30\nny = 10\n\n[solver]\nfriction = \"tanh:0.5\"\nmax_newton = 25\n\n[wear]\nk_w = 3.857e-4\na_w = 1.0\nbasis = \"block\"\n";

/// A parameter file sets the parameters of each stage; keys left out keep
/// the stage's defaults.
#[test]
fn params_file_sets_stage_params() {
    let p = StageParams::parse(PARAMS, Path::new("p.toml")).unwrap();
    let mut solver = Params::default();
    p.solver.apply(&mut solver);
    assert_eq!(solver.friction, FrictionLaw::Tanh { eps_mm_s: 0.5 });
    assert_eq!(solver.max_newton, 25);
    assert_eq!(
        solver.max_augmentations,
        Params::default().max_augmentations
    );
    let mut mesh = treadwear::mesh::MeshParams::default();
    p.mesh.apply(&mut mesh);
    assert_eq!((mesh.seed.nx, mesh.seed.ny), (30, 10));
    let mut photo = treadwear::photo::ContourParams::default();
    p.photo.apply(&mut photo);
    assert_eq!(photo.method, treadwear::photo::Method::Paper);
    assert_eq!(photo.gaussian_sigma, 1.2);
    assert_eq!(photo.blue_min, 0.85);
    let w = p.wear.unwrap();
    assert_eq!((w.k_w, w.a_w, w.basis), (3.857e-4, 1.0, WearBasis::Block));
    assert_eq!(
        StageParams::parse("", Path::new("e.toml")).unwrap(),
        StageParams::default()
    );
    // The commented sample file holds the defaults.
    let sample = StageParams::read(Path::new("samples/params.toml")).unwrap();
    let mut from_sample = Params::default();
    sample.solver.apply(&mut from_sample);
    assert_eq!(from_sample, Params::default());
    let mut photo = treadwear::photo::ContourParams::default();
    sample.photo.apply(&mut photo);
    assert_eq!(photo, treadwear::photo::ContourParams::default());
}

/// Unknown tables and keys of a parameter file, and bad values, name the
/// file, the line and the key.
#[test]
fn params_file_unknown_key_or_bad_value_names_file_line_and_key() {
    let cases: &[(&str, &str)] = &[
        (
            "[solver]\nmax_newton = 5\nmax_newtons = 6\n",
            "p.toml:3: unknown key `solver.max_newtons`",
        ),
        ("[photos]\nmethod = \"paper\"\n", "unknown key `photos`"),
        ("[mesh]\nnx = 0\n", "p.toml:2: key `mesh.nx` = 0"),
        (
            "[solver]\nfriction = \"coulomb:1\"\n",
            "p.toml:2: key `solver.friction`",
        ),
        (
            "[photo]\nmethod = \"fast\"\n",
            "p.toml:2: key `photo.method`",
        ),
        (
            "[wear]\nk_w = -1.0\na_w = 1.0\nbasis = \"block\"\n",
            "p.toml:2: key `wear.k_w` = -1",
        ),
        ("[wear]\nk_w = 1.0\n", "required key `wear.a_w`"),
    ];
    for (text, want) in cases {
        let e = StageParams::parse(text, Path::new("p.toml"))
            .unwrap_err()
            .to_string();
        assert!(e.contains(want), "{text:?}: {e}");
    }
}

/// A stage error reaches the caller as its own enum: the FE model of a mesh
/// without the `free` node set is `Error::Fe(FeError::NoContactSet)`, and a
/// `Diverged` wrapped with where it happened is still matched by `root()`.
#[test]
fn typed_fe_error_is_matched_through_crate_error() {
    fn build(mesh: &QuadMesh) -> treadwear::Result<usize> {
        let law = Yeoh::paper();
        Ok(Model::block(mesh, &law)?.top_length() as usize)
    }
    let mut mesh = QuadMesh::rectangle(30.0, 11.245, 5, 2);
    assert!(build(&mesh).is_ok());
    mesh.node_sets.remove("free");
    match build(&mesh) {
        Err(Error::Fe(FeError::NoContactSet { set })) => assert_eq!(set, "free"),
        other => panic!("{other:?}"),
    }
    let diverged = FeError::Diverged {
        step: "sliding-on-sandpaper".into(),
        time_s: 0.5,
        dt_s: 1e-7,
        residual: 3.0,
        iterations: 16,
    };
    let e = Error::context("simulate", diverged.clone());
    assert!(matches!(
        e.root(),
        Error::Fe(FeError::Diverged { iterations: 16, .. })
    ));
    assert!(!matches!(
        e.root(),
        Error::Fe(FeError::InvertedElement { .. })
    ));
    assert_eq!(e.exit_code(), 2);
    assert!(e
        .to_string()
        .starts_with("simulate: fe: step 'sliding-on-sandpaper'"));
}
