//! The program as a pipeline member and under interruption: a closed
//! stdout ends it without a panic, Ctrl-C removes the outputs in progress,
//! and staging folders left by a killed run are removed by the next one.

use std::path::PathBuf;
use std::process::{Command, Stdio};

fn exe() -> &'static str {
    env!("CARGO_BIN_EXE_treadwear")
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("treadwear-signals-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn partials(dir: &std::path::Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .map(|rd| {
            rd.flatten()
                .filter_map(|e| e.file_name().to_str().map(String::from))
                .filter(|n| n.contains(".partial-"))
                .collect()
        })
        .unwrap_or_default()
}

#[test]
fn closed_stdout_is_not_a_panic() {
    let d = scratch("pipe");
    let mut child = Command::new(exe())
        .args(["fit", "wear", "samples/lab-a"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Close the read end before the program writes.
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("panicked"), "{err}");
    assert!(
        matches!(out.status.code(), Some(0) | Some(141)),
        "exit {:?}: {err}",
        out.status.code()
    );
    let _ = d;
}

#[test]
fn interrupt_removes_the_outputs_in_progress_and_stale_ones_go_next_time() {
    let d = scratch("int");
    let out = d.join("run");
    std::fs::create_dir_all(&out).unwrap();
    // A staging folder of a process that no longer runs.
    let stale = out.join(".p1.2-v100.partial-4000000000");
    std::fs::create_dir_all(stale.join("photos")).unwrap();
    let child = Command::new(exe())
        .args([
            "run",
            "samples/lab-a",
            "--test",
            "p1.2-v100",
            "--quiet",
            "--out",
        ])
        .arg(&out)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(2500));
    let st = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(st.success());
    let o = child.wait_with_output().unwrap();
    assert_eq!(
        o.status.code(),
        Some(130),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(!stale.exists(), "the stale staging folder is still there");
    assert!(
        partials(&out).is_empty(),
        "left behind: {:?}",
        partials(&out)
    );
    assert!(!out.join("p1.2-v100").exists());
}
