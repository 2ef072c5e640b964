//! CLI test of `--params FILE.toml`: the file sets a stage's parameters, a
//! command-line flag overrides it, and a bad file is an error (exit 2)
//! naming the file, the line and the key.

use std::path::PathBuf;
use std::process::Command;
use treadwear::photo::testscene::Scene;

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("tw-cli-params-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn method_of(out: &std::path::Path) -> String {
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("contour.json")).unwrap()).unwrap();
    j["method"].as_str().unwrap().to_string()
}

/// `[photo] method = "paper"` selects the paper chain for `treadwear
/// contour` (which either writes a paper contour or fails saying so);
/// `--method robust` on the command line wins over the file.
#[test]
fn params_file_sets_the_photo_stage_and_the_command_line_overrides_it() {
    let d = tmp("photo");
    let photo = d.join("before.png");
    Scene::default().render().save(&photo).unwrap();
    let params = d.join("params.toml");
    std::fs::write(&params, "# stage settings\n[photo]\nmethod = \"paper\"\n").unwrap();
    let run = |extra: &[&str], out: &str| {
        Command::new(env!("CARGO_BIN_EXE_treadwear"))
            .arg("contour")
            .arg(&photo)
            .args(["--length-mm", "12", "--top-y", "42.5", "--params"])
            .arg(&params)
            .args(extra)
            .arg("--out")
            .arg(d.join(out))
            .output()
            .unwrap()
    };
    let o = run(&[], "from-file");
    let err = String::from_utf8_lossy(&o.stderr);
    if o.status.success() {
        assert_eq!(method_of(&d.join("from-file")), "paper");
    } else {
        assert!(err.contains("paper chain"), "{err}");
    }
    let o = run(&["--method", "robust"], "overridden");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(method_of(&d.join("overridden")), "robust");
    std::fs::write(&params, "[photo]\nmethod = \"paper\"\nsigma = 2.0\n").unwrap();
    let o = run(&[], "bad");
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("params.toml:3") && err.contains("`photo.sigma`"),
        "{err}"
    );
    assert!(!d.join("bad").exists());
    std::fs::remove_dir_all(&d).unwrap();
}
