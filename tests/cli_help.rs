//! `--help` of every subcommand (found by walking the `Commands:` lists of
//! the help texts, so a new subcommand is checked too): an example, no
//! internal Rust paths (`synth::bench_cases`), no unrounded float defaults
//! (`0.3333333333333333`), and `--block` spelt the same way everywhere.

use std::process::Command;

fn help(path: &[String]) -> String {
    let o = Command::new(env!("CARGO_BIN_EXE_treadwear"))
        .args(path)
        .arg("--help")
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "treadwear {} --help: exit {:?}",
        path.join(" "),
        o.status.code()
    );
    String::from_utf8(o.stdout).unwrap()
}

/// Subcommand names listed under `Commands:` (without `help`).
fn subcommands(text: &str) -> Vec<String> {
    let mut names = Vec::new();
    let mut inside = false;
    for line in text.lines() {
        if line.starts_with("Commands:") {
            inside = true;
            continue;
        }
        if inside {
            if !line.starts_with("  ") {
                break;
            }
            // A name is indented by two spaces; a wrapped description more.
            if line.starts_with("   ") {
                continue;
            }
            if let Some(name) = line.split_whitespace().next() {
                if name != "help" {
                    names.push(name.to_string());
                }
            }
        }
    }
    names
}

/// Every subcommand path, depth first (`["fit", "yeoh"]`, ...).
fn all_paths() -> Vec<Vec<String>> {
    let mut out = Vec::new();
    let mut stack: Vec<Vec<String>> = vec![vec![]];
    while let Some(path) = stack.pop() {
        let text = help(&path);
        for name in subcommands(&text) {
            let mut p = path.clone();
            p.push(name);
            stack.push(p);
        }
        if !path.is_empty() {
            out.push(path);
        }
    }
    out.sort();
    out
}

/// `a::b` outside a URL.
fn rust_path(text: &str) -> Option<String> {
    text.split_whitespace()
        .find(|w| w.contains("::") && !w.contains("://"))
        .map(str::to_string)
}

/// A number with 10 or more digits after the decimal point.
fn long_float(text: &str) -> Option<String> {
    let b = text.as_bytes();
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'.' && i > 0 && b[i - 1].is_ascii_digit() {
            let mut j = i + 1;
            while j < b.len() && b[j].is_ascii_digit() {
                j += 1;
            }
            if j - i > 10 {
                let start = text[..i]
                    .rfind(|c: char| !c.is_ascii_digit())
                    .map_or(0, |k| k + 1);
                return Some(text[start..j].to_string());
            }
            i = j;
        } else {
            i += 1;
        }
    }
    None
}

#[test]
fn every_subcommand_help_has_an_example_and_no_internal_names() {
    let paths = all_paths();
    assert!(
        paths.len() >= 20,
        "found only {} subcommands: {paths:?}",
        paths.len()
    );
    let mut problems = Vec::new();
    for p in &paths {
        let text = help(p);
        let name = format!("treadwear {}", p.join(" "));
        if !text.contains("Example") {
            problems.push(format!("{name} --help: no Example"));
        } else {
            // The example runs the command it documents.
            let after = &text[text.find("Example").unwrap()..];
            if !after.contains(&name) {
                problems.push(format!("{name} --help: the example does not show `{name}`"));
            }
        }
        if let Some(w) = rust_path(&text) {
            problems.push(format!("{name} --help: internal path `{w}`"));
        }
        if let Some(f) = long_float(&text) {
            problems.push(format!("{name} --help: unrounded number {f}"));
        }
        if text.contains("--block <") && !text.contains("--block <LxH>") {
            problems.push(format!("{name} --help: --block not written as <LxH>"));
        }
    }
    assert!(
        problems.is_empty(),
        "{} of {} subcommands:\n{}",
        problems.len(),
        paths.len(),
        problems.join("\n")
    );
}

#[test]
fn simulate_help_lists_the_step_names() {
    let text = help(&["simulate".to_string()]);
    for step in [
        "contact",
        "loading",
        "ramping",
        "sliding-on-aluminum",
        "sliding-on-sandpaper",
    ] {
        assert!(text.contains(step), "--steps help lacks {step}:\n{text}");
    }
}

#[test]
fn the_checks_catch_what_they_look_for() {
    assert_eq!(
        rust_path("as in `synth::bench_cases()` here").as_deref(),
        Some("`synth::bench_cases()`")
    );
    assert_eq!(rust_path("see https://example.org/a::b"), None);
    assert_eq!(
        long_float("[default: 0.3333333333333333]").as_deref(),
        Some("0.3333333333333333")
    );
    assert_eq!(long_float("[default: 0.05] 11.245 mm"), None);
    assert_eq!(
        subcommands("Commands:\n  yeoh   Yeoh\n  prony  Prony\n  help   Print\n\nOptions:\n"),
        vec!["yeoh", "prony"]
    );
}
