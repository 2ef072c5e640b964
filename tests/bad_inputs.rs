//! The bad-input catalogue (issue 14): every `tests/bad_inputs/*.toml` file
//! lists cases of one command line each, run on the built binary in a fresh
//! temporary folder, with the exit code and the message fragments expected.
//! The format is described in `tests/bad_inputs/README.md`.
//!
//! Every case is checked for: the exit code, the stderr and stdout
//! fragments (case-insensitive), no panic (exit 101 or "panicked" in
//! stderr), no `.partial-` staging folder left anywhere under its folder,
//! and the `absent` paths absent. All cases run, in parallel, and every
//! failure is reported at the end in one assertion.
//!
//! `TREADWEAR_CATALOGUE_ALL=1` also runs the cases marked `slow = true`;
//! `TREADWEAR_CATALOGUE_ONLY=TEXT` runs only the cases whose name contains
//! TEXT.

use serde::Deserialize;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// Default time limit of one case (`timeout_s` overrides it).
const DEFAULT_TIMEOUT_S: f64 = 60.0;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    #[serde(default)]
    case: Vec<Case>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct Case {
    name: String,
    what: String,
    #[serde(default)]
    setup: Vec<Op>,
    args: Vec<String>,
    exit: i32,
    #[serde(default)]
    stderr: Vec<String>,
    #[serde(default)]
    stdout: Vec<String>,
    #[serde(default)]
    absent: Vec<String>,
    #[serde(default)]
    present: Vec<String>,
    #[serde(default)]
    not_stderr: Vec<String>,
    #[serde(default)]
    slow: bool,
    /// `"opencv"`: only in a build with the `opencv` feature; `"!opencv"`:
    /// only in one without it (a case about the feature's absence).
    #[serde(default)]
    feature: Option<String>,
    #[serde(default)]
    timeout_s: Option<f64>,
    #[serde(default)]
    stdin: Option<String>,
    /// A known defect: the case states the right outcome, the program does
    /// not give it yet. It is reported, not failed; passing fails (remove
    /// the key then).
    #[serde(default)]
    defect: Option<String>,
    /// Set by the runner: the catalogue file the case came from.
    #[serde(skip)]
    source: String,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "op", rename_all = "lowercase", deny_unknown_fields)]
enum Op {
    Copy {
        from: String,
        to: String,
    },
    Write {
        file: String,
        #[serde(default)]
        text: Option<String>,
        #[serde(default)]
        hex: Option<String>,
    },
    Truncate {
        file: String,
        keep: f64,
    },
    Replace {
        file: String,
        find: String,
        with: String,
    },
    Delete {
        file: String,
    },
    Mkdir {
        dir: String,
    },
    Image {
        file: String,
        transform: String,
        #[serde(default)]
        to: Option<String>,
    },
}

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn subst(s: &str, tmp: &Path) -> String {
    s.replace("{tmp}", &tmp.display().to_string())
        .replace("{repo}", &repo().display().to_string())
}

fn copy_recursive(from: &Path, to: &Path) -> Result<(), String> {
    if from.is_dir() {
        std::fs::create_dir_all(to).map_err(|e| format!("mkdir {}: {e}", to.display()))?;
        let mut entries: Vec<_> = std::fs::read_dir(from)
            .map_err(|e| format!("read {}: {e}", from.display()))?
            .filter_map(|e| e.ok())
            .collect();
        entries.sort_by_key(|e| e.file_name());
        for e in entries {
            copy_recursive(&e.path(), &to.join(e.file_name()))?;
        }
        Ok(())
    } else {
        if let Some(p) = to.parent() {
            std::fs::create_dir_all(p).map_err(|e| format!("mkdir {}: {e}", p.display()))?;
        }
        std::fs::copy(from, to)
            .map(|_| ())
            .map_err(|e| format!("copy {} -> {}: {e}", from.display(), to.display()))
    }
}

fn parse_hex(hex: &str) -> Result<Vec<u8>, String> {
    let digits: Vec<char> = hex.chars().filter(|c| !c.is_whitespace()).collect();
    if !digits.len().is_multiple_of(2) {
        return Err(format!("hex `{hex}` has an odd number of digits"));
    }
    digits
        .chunks(2)
        .map(|d| {
            let s: String = d.iter().collect();
            u8::from_str_radix(&s, 16).map_err(|_| format!("hex `{s}` is not a byte"))
        })
        .collect()
}

fn transform_image(path: &Path, transform: &str, to: &Path) -> Result<(), String> {
    let img = image::open(path).map_err(|e| format!("open image {}: {e}", path.display()))?;
    let out = match transform {
        "rot90" => img.rotate90(),
        "rot180" => img.rotate180(),
        "rot270" => img.rotate270(),
        "flipv" => img.flipv(),
        "fliph" => img.fliph(),
        "none" => img,
        t => {
            if let Some(wh) = t.strip_prefix("resize:") {
                let (w, h) = wh
                    .split_once(['x', 'X'])
                    .ok_or_else(|| format!("transform `{t}`: expected resize:WxH"))?;
                let w: u32 = w
                    .parse()
                    .map_err(|_| format!("transform `{t}`: bad width"))?;
                let h: u32 = h
                    .parse()
                    .map_err(|_| format!("transform `{t}`: bad height"))?;
                img.resize_exact(w, h, image::imageops::FilterType::Triangle)
            } else if let Some(f) = t.strip_prefix("scale:") {
                let f: f64 = f
                    .parse()
                    .map_err(|_| format!("transform `{t}`: bad factor"))?;
                let w = ((img.width() as f64 * f).round() as u32).max(1);
                let h = ((img.height() as f64 * f).round() as u32).max(1);
                img.resize_exact(w, h, image::imageops::FilterType::Triangle)
            } else if let Some(r) = t.strip_prefix("crop:") {
                let v: Vec<u32> = r
                    .split(',')
                    .map(|x| x.trim().parse::<u32>())
                    .collect::<Result<_, _>>()
                    .map_err(|_| format!("transform `{t}`: expected crop:X,Y,W,H in px"))?;
                let [x, y, w, h] = v[..] else {
                    return Err(format!("transform `{t}`: expected crop:X,Y,W,H in px"));
                };
                if x + w > img.width() || y + h > img.height() || w == 0 || h == 0 {
                    return Err(format!(
                        "transform `{t}`: outside the {}x{} image",
                        img.width(),
                        img.height()
                    ));
                }
                img.crop_imm(x, y, w, h)
            } else {
                return Err(format!(
                    "unknown transform `{t}` (none, rot90, rot180, rot270, flipv, fliph, resize:WxH, scale:F, crop:X,Y,W,H)"
                ));
            }
        }
    };
    out.save(to)
        .map_err(|e| format!("save image {}: {e}", to.display()))
}

fn apply(op: &Op, tmp: &Path) -> Result<(), String> {
    let at = |rel: &str| tmp.join(subst(rel, tmp));
    match op {
        Op::Copy { from, to } => {
            let src = repo().join(subst(from, tmp));
            if !src.exists() {
                return Err(format!("copy: {} does not exist", src.display()));
            }
            copy_recursive(&src, &at(to))
        }
        Op::Write { file, text, hex } => {
            let bytes = match (text, hex) {
                (Some(t), None) => subst(t, tmp).into_bytes(),
                (None, Some(h)) => parse_hex(h)?,
                _ => return Err(format!("write {file}: give exactly one of text, hex")),
            };
            let p = at(file);
            if let Some(d) = p.parent() {
                std::fs::create_dir_all(d).map_err(|e| format!("mkdir {}: {e}", d.display()))?;
            }
            std::fs::write(&p, bytes).map_err(|e| format!("write {}: {e}", p.display()))
        }
        Op::Truncate { file, keep } => {
            if !(0.0..=1.0).contains(keep) {
                return Err(format!("truncate {file}: keep = {keep} is not in [0, 1]"));
            }
            let p = at(file);
            let b = std::fs::read(&p).map_err(|e| format!("read {}: {e}", p.display()))?;
            let n = (b.len() as f64 * keep).round() as usize;
            std::fs::write(&p, &b[..n]).map_err(|e| format!("write {}: {e}", p.display()))
        }
        Op::Replace { file, find, with } => {
            let p = at(file);
            let s =
                std::fs::read_to_string(&p).map_err(|e| format!("read {}: {e}", p.display()))?;
            let find = subst(find, tmp);
            if !s.contains(&find) {
                return Err(format!("replace: `{find}` is not in {}", p.display()));
            }
            std::fs::write(&p, s.replace(&find, &subst(with, tmp)))
                .map_err(|e| format!("write {}: {e}", p.display()))
        }
        Op::Delete { file } => {
            let p = at(file);
            if p.is_dir() {
                std::fs::remove_dir_all(&p)
            } else {
                std::fs::remove_file(&p)
            }
            .map_err(|e| format!("delete {}: {e}", p.display()))
        }
        Op::Mkdir { dir } => {
            let p = at(dir);
            std::fs::create_dir_all(&p).map_err(|e| format!("mkdir {}: {e}", p.display()))
        }
        Op::Image {
            file,
            transform,
            to,
        } => {
            let to = at(to.as_deref().unwrap_or(file));
            transform_image(&at(file), transform, &to)
        }
    }
}

/// Paths under `dir` whose name contains `.partial-`.
fn staging_left(dir: &Path) -> Vec<PathBuf> {
    let mut found = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(rd) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in rd.flatten() {
            let p = e.path();
            if e.file_name().to_string_lossy().contains(".partial-") {
                found.push(p.clone());
            }
            if e.file_type().map(|t| t.is_dir()).unwrap_or(false) {
                stack.push(p);
            }
        }
    }
    found
}

struct Outcome {
    code: Option<i32>,
    stdout: String,
    stderr: String,
    timed_out: bool,
    seconds: f64,
}

fn execute(args: &[String], cwd: &Path, stdin: Option<&str>, timeout: Duration) -> Outcome {
    let start = Instant::now();
    let mut child = Command::new(env!("CARGO_BIN_EXE_treadwear"))
        .args(args)
        .current_dir(cwd)
        .env_remove("RUST_BACKTRACE")
        .stdin(if stdin.is_some() {
            Stdio::piped()
        } else {
            Stdio::null()
        })
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the treadwear binary starts");
    if let (Some(text), Some(mut pipe)) = (stdin, child.stdin.take()) {
        let text = text.to_string();
        std::thread::spawn(move || {
            use std::io::Write;
            let _ = pipe.write_all(text.as_bytes());
        });
    }
    let mut out_pipe = child.stdout.take().unwrap();
    let mut err_pipe = child.stderr.take().unwrap();
    let out_t = std::thread::spawn(move || {
        let mut b = Vec::new();
        let _ = out_pipe.read_to_end(&mut b);
        b
    });
    let err_t = std::thread::spawn(move || {
        let mut b = Vec::new();
        let _ = err_pipe.read_to_end(&mut b);
        b
    });
    let mut timed_out = false;
    let status = loop {
        match child.try_wait() {
            Ok(Some(s)) => break Some(s),
            Ok(None) if start.elapsed() > timeout => {
                timed_out = true;
                let _ = child.kill();
                break child.wait().ok();
            }
            Ok(None) => std::thread::sleep(Duration::from_millis(10)),
            Err(_) => break None,
        }
    };
    let stdout = String::from_utf8_lossy(&out_t.join().unwrap_or_default()).into_owned();
    let stderr = String::from_utf8_lossy(&err_t.join().unwrap_or_default()).into_owned();
    Outcome {
        code: status.and_then(|s| s.code()),
        stdout,
        stderr,
        timed_out,
        seconds: start.elapsed().as_secs_f64(),
    }
}

fn head(s: &str, lines: usize) -> String {
    let mut h: Vec<&str> = s.lines().take(lines).collect();
    if s.lines().count() > lines {
        h.push("...");
    }
    h.iter()
        .map(|l| format!("      | {l}"))
        .collect::<Vec<_>>()
        .join("\n")
}

/// Run one case; `Err` holds the failure report.
fn run_case(case: &Case, root: &Path) -> Result<f64, String> {
    let tmp = root.join(&case.name);
    let _ = std::fs::remove_dir_all(&tmp);
    std::fs::create_dir_all(&tmp).map_err(|e| format!("cannot create {}: {e}", tmp.display()))?;
    for op in &case.setup {
        apply(op, &tmp).map_err(|e| format!("setup failed: {e}"))?;
    }
    let args: Vec<String> = case.args.iter().map(|a| subst(a, &tmp)).collect();
    let timeout = Duration::from_secs_f64(case.timeout_s.unwrap_or(DEFAULT_TIMEOUT_S));
    let o = execute(&args, &tmp, case.stdin.as_deref(), timeout);
    let mut problems = Vec::new();
    if o.timed_out {
        problems.push(format!("did not finish within {} s", timeout.as_secs_f64()));
    }
    if o.code == Some(101) || o.stderr.contains("panicked") {
        problems.push("panicked".to_string());
    }
    if o.code != Some(case.exit) {
        problems.push(format!("exit: expected {}, got {:?}", case.exit, o.code));
    }
    let low_err = o.stderr.to_lowercase();
    let low_out = o.stdout.to_lowercase();
    for f in &case.stderr {
        let f = subst(f, &tmp);
        if !low_err.contains(&f.to_lowercase()) {
            problems.push(format!("stderr lacks \"{f}\""));
        }
    }
    for f in &case.not_stderr {
        let f = subst(f, &tmp);
        if low_err.contains(&f.to_lowercase()) {
            problems.push(format!("stderr contains \"{f}\""));
        }
    }
    for f in &case.stdout {
        let f = subst(f, &tmp);
        if !low_out.contains(&f.to_lowercase()) {
            problems.push(format!("stdout lacks \"{f}\""));
        }
    }
    for p in &case.absent {
        let p = PathBuf::from(subst(p, &tmp));
        if p.exists() {
            problems.push(format!("{} exists", p.display()));
        }
    }
    for p in &case.present {
        let p = PathBuf::from(subst(p, &tmp));
        if !p.exists() {
            problems.push(format!("{} does not exist", p.display()));
        }
    }
    for p in staging_left(&tmp) {
        problems.push(format!("staging folder left: {}", p.display()));
    }
    if problems.is_empty() {
        let _ = std::fs::remove_dir_all(&tmp);
        Ok(o.seconds)
    } else {
        Err(format!(
            "{} ({}): {}\n    command: treadwear {}\n    {}\n    stderr:\n{}\n    stdout:\n{}",
            case.name,
            case.source,
            case.what,
            args.iter()
                .map(|a| if a.contains(' ') || a.is_empty() {
                    format!("'{a}'")
                } else {
                    a.clone()
                })
                .collect::<Vec<_>>()
                .join(" "),
            problems.join("\n    "),
            head(&o.stderr, 8),
            head(&o.stdout, 4),
        ))
    }
}

/// Read every catalogue file, sorted by name; checks the cases are well formed.
fn load() -> (Vec<Case>, usize) {
    let dir = repo().join("tests/bad_inputs");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("tests/bad_inputs exists")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    let mut cases: Vec<Case> = Vec::new();
    let mut errors = Vec::new();
    for f in &files {
        let name = f.file_name().unwrap().to_string_lossy().into_owned();
        let text = std::fs::read_to_string(f).unwrap();
        match toml::from_str::<File>(&text) {
            Ok(parsed) => {
                for mut c in parsed.case {
                    c.source = name.clone();
                    cases.push(c);
                }
            }
            Err(e) => errors.push(format!("{name}: {e}")),
        }
    }
    let mut seen = std::collections::HashMap::new();
    for c in &cases {
        if let Some(prev) = seen.insert(c.name.clone(), c.source.clone()) {
            errors.push(format!(
                "case name `{}` appears in {} and {}",
                c.name, prev, c.source
            ));
        }
        if c.name.is_empty()
            || !c
                .name
                .chars()
                .all(|ch| ch.is_ascii_alphanumeric() || ch == '-' || ch == '_' || ch == '.')
        {
            errors.push(format!(
                "{}: case name `{}` must be letters, digits, '-', '_' or '.'",
                c.source, c.name
            ));
        }
        if c.stderr.is_empty() && c.stdout.is_empty() {
            errors.push(format!(
                "{}: case `{}` asserts no message fragment (stderr or stdout)",
                c.source, c.name
            ));
        }
        if c.what.trim().is_empty() || c.what.contains('\n') {
            errors.push(format!(
                "{}: case `{}`: `what` must be one line",
                c.source, c.name
            ));
        }
    }
    assert!(
        errors.is_empty(),
        "malformed bad-input catalogue:\n{}",
        errors.join("\n")
    );
    (cases, files.len())
}

#[test]
fn bad_input_catalogue() {
    let start = Instant::now();
    let (cases, files) = load();
    let built = |c: &Case| match c.feature.as_deref() {
        None => true,
        Some("opencv") => cfg!(feature = "opencv"),
        Some("!opencv") => !cfg!(feature = "opencv"),
        Some(f) => panic!(
            "case {} ({}): feature = \"{f}\" is not \"opencv\" or \"!opencv\"",
            c.name, c.source
        ),
    };
    let cases: Vec<Case> = cases.into_iter().filter(|c| built(c)).collect();
    let all = std::env::var("TREADWEAR_CATALOGUE_ALL").is_ok_and(|v| v == "1");
    let only = std::env::var("TREADWEAR_CATALOGUE_ONLY").ok();
    let total = cases.len();
    let run: Vec<Case> = cases
        .into_iter()
        .filter(|c| all || !c.slow)
        .filter(|c| only.as_ref().is_none_or(|o| c.name.contains(o.as_str())))
        .collect();
    let skipped = total - run.len();
    let root = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("bad-inputs-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    std::fs::create_dir_all(&root).unwrap();
    let threads = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(2)
        .min(run.len().max(1));
    let next = AtomicUsize::new(0);
    let failures: Mutex<Vec<(usize, String)>> = Mutex::new(Vec::new());
    let defects: Mutex<Vec<(usize, String)>> = Mutex::new(Vec::new());
    let slowest: Mutex<Vec<(f64, String)>> = Mutex::new(Vec::new());
    std::thread::scope(|s| {
        for _ in 0..threads {
            s.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::SeqCst);
                let Some(case) = run.get(i) else { break };
                match (run_case(case, &root), &case.defect) {
                    (Ok(secs), None) => slowest.lock().unwrap().push((secs, case.name.clone())),
                    (Err(report), None) => failures.lock().unwrap().push((i, report)),
                    (Err(_), Some(d)) => defects
                        .lock()
                        .unwrap()
                        .push((i, format!("{} ({}): {d}", case.name, case.source))),
                    (Ok(_), Some(d)) => failures.lock().unwrap().push((
                        i,
                        format!(
                            "{} ({}): marked as a known defect (\"{d}\") but passes: remove its `defect` key",
                            case.name, case.source
                        ),
                    )),
                }
            });
        }
    });
    let mut failures = failures.into_inner().unwrap();
    failures.sort_by_key(|f| f.0);
    let mut defects = defects.into_inner().unwrap();
    defects.sort_by_key(|f| f.0);
    let mut slowest = slowest.into_inner().unwrap();
    slowest.sort_by(|a, b| b.0.total_cmp(&a.0));
    if failures.is_empty() {
        let _ = std::fs::remove_dir_all(&root);
    }
    let slow_note = if skipped > 0 {
        format!(
            ", {skipped} not run ({})",
            if only.is_some() {
                "TREADWEAR_CATALOGUE_ONLY or slow"
            } else {
                "slow; TREADWEAR_CATALOGUE_ALL=1 runs them"
            }
        )
    } else {
        String::new()
    };
    // Written to the stderr handle, not through `println!`, so that the
    // line shows in `cargo test` output without `--nocapture`.
    use std::io::Write;
    let mut err = std::io::stderr();
    let _ = writeln!(
        err,
        "bad-input catalogue: {} cases, {} files, {} failed, {} known defects{} ({:.1} s on {} threads)",
        run.len(),
        files,
        failures.len(),
        defects.len(),
        slow_note,
        start.elapsed().as_secs_f64(),
        threads
    );
    for (_, d) in &defects {
        let _ = writeln!(err, "  known defect: {d}");
    }
    for (secs, name) in slowest.iter().take(5) {
        let _ = writeln!(err, "  slowest: {name} {secs:.2} s");
    }
    assert!(
        failures.is_empty(),
        "bad-input catalogue: {} of {} cases failed:\n\n{}",
        failures.len(),
        run.len(),
        failures
            .iter()
            .map(|f| f.1.as_str())
            .collect::<Vec<_>>()
            .join("\n\n")
    );
}
