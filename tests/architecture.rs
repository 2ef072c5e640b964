//! The architecture rules of docs/architecture.md, checked on the source tree.
//!
//! Goal: keep the one-way data flow visible and true. Set-up: every `.rs` file
//! of each stage folder under `src/` is read as text; test modules (from the
//! first `#[cfg(test)]` on) are left out, since a unit test may build its
//! input with `synth`. Expected: (1) a stage names only itself, the
//! foundation modules and the stages upstream of it (`crate::X` paths and
//! `use` lines); (2) a stage never touches files, the clock or the
//! environment: no `std::fs`, `std::env`, `Instant`, `SystemTime`, and none
//! of the wiring modules (`io`, `config`, `pipeline`, `cli`, `bench`, `report`).

use std::path::{Path, PathBuf};

/// The foundation: used by every stage. `error` is the crate error type
/// (`crate::Error`, `crate::Result`), which a stage function returns where
/// it chains several stages' errors (docs/architecture.md, rule 5).
const FOUNDATION: &[&str] = &["polygon", "rng", "error", "Error", "Result"];

/// Each stage and the stages upstream of it (docs/architecture.md).
const STAGES: &[(&str, &[&str])] = &[
    ("photo", &[]),
    ("geometry", &["photo"]),
    ("mesh", &["photo", "geometry"]),
    ("material", &[]),
    ("identify", &["material"]),
    ("fe", &["photo", "geometry", "mesh", "material"]),
    (
        "wear",
        &["photo", "geometry", "mesh", "material", "identify", "fe"],
    ),
    (
        "compare",
        &[
            "photo", "geometry", "mesh", "material", "identify", "fe", "wear",
        ],
    ),
    (
        "discrepancy",
        &[
            "photo", "geometry", "mesh", "material", "identify", "fe", "wear", "compare",
        ],
    ),
];

/// Text that means a file, clock or environment access.
const FORBIDDEN: &[&str] = &[
    "std::fs",
    "std::env",
    "Instant",
    "SystemTime",
    "File::open",
    "File::create",
];

fn rs_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        if p.is_dir() {
            rs_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The file's text without its inline test module and without comments
/// (a file `tests.rs` is a test module as a whole).
fn code_of(path: &Path) -> String {
    if path.file_name().is_some_and(|n| n == "tests.rs") {
        return String::new();
    }
    let text = std::fs::read_to_string(path).unwrap();
    let inline_tests = text.match_indices("#[cfg(test)]").find(|(i, _)| {
        let rest = text[*i + 12..].trim_start();
        rest.starts_with("mod ")
            && rest
                .lines()
                .next()
                .is_some_and(|l| l.trim_end().ends_with('{'))
    });
    let text = match inline_tests {
        Some((i, _)) => &text[..i],
        None => &text[..],
    };
    text.lines()
        .map(|l| match l.find("//") {
            Some(i) => &l[..i],
            None => l,
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Top-level module names after `crate::` in `code`.
fn crate_paths(code: &str) -> Vec<String> {
    code.match_indices("crate::")
        .map(|(i, _)| {
            code[i + 7..]
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                .collect()
        })
        .collect()
}

#[test]
fn stages_import_only_upstream_and_touch_no_files_clock_or_environment() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut violations = Vec::new();
    for (stage, upstream) in STAGES {
        let mut files = Vec::new();
        rs_files(&src.join(stage), &mut files);
        let single = src.join(format!("{stage}.rs"));
        if single.exists() {
            files.push(single);
        }
        for f in files {
            let code = code_of(&f);
            let name = f.strip_prefix(&src).unwrap().display().to_string();
            for m in crate_paths(&code) {
                let ok = m == *stage
                    || m.is_empty()
                    || FOUNDATION.contains(&m.as_str())
                    || upstream.contains(&m.as_str());
                if !ok {
                    violations.push(format!("{name}: uses crate::{m} (not upstream of {stage})"));
                }
            }
            for bad in FORBIDDEN {
                if code.contains(bad) {
                    violations.push(format!(
                        "{name}: contains `{bad}` (a stage touches no file, clock or environment)"
                    ));
                }
            }
        }
    }
    assert!(
        violations.is_empty(),
        "architecture rules broken ({}):\n{}",
        violations.len(),
        violations.join("\n")
    );
}

#[test]
fn the_rule_checker_finds_a_downstream_import() {
    // The checker itself: a downstream import and a clock read are found.
    let code = "use crate::fe::Solver;\nlet t = std::time::Instant::now();";
    assert_eq!(crate_paths(code), vec!["fe".to_string()]);
    assert!(FORBIDDEN.iter().any(|b| code.contains(b)));
}
