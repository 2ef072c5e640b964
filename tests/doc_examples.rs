//! Every documented example runs, and every repository file the
//! documentation names exists.
//!
//! The examples are the command lines in the fenced code blocks of
//! `README.md` and `docs/*.md` (a line that starts with `treadwear `,
//! `$ treadwear ` or `cargo run --release -- `; a line ending in `\` is
//! joined with the next; a `# comment` is dropped) and the
//! `Example:` lines of every clap `after_help` string in `src/cli/*.rs`
//! (read from the source text). The rules:
//!
//! - **Output, not a command**: a line that contains `: ` or a `(` that
//!   does not open an option group (`(--c10 C | ...)`) is what a command
//!   prints (`treadwear run on samples/lab-a: 2 tests, ...`) and is skipped.
//!   After `$ ` a remark in parentheses after two spaces is dropped first.
//! - **Every command**: its subcommand exists (`treadwear SUB --help` exits
//!   0), every `--flag` it writes is listed by that `--help`, and every
//!   argument that names a repository file (`samples/...`, `docs/...`,
//!   `tests/...`, `src/...`) exists.
//! - **Synopses are checked, not run**: a line with `[`, `|`, `(`, an
//!   upper-case placeholder (`DIR`, `MESH.inp`, `NAME`, `N`) or a bare file
//!   name without a folder (`before.png`: the reader's own file).
//! - **Slow commands are checked, not run** ([`slow`]): benchmarks, `demo`
//!   and `run` without `--runs`, `samples experiment` without `--runs`,
//!   `loop` with `--out` but without `--campaign-only` (it reruns every test
//!   of the campaign), `samples --out` (it renders photos, 15-45 s under
//!   load; `tests/synth_cli.rs` runs `samples --bench-cases` on a small
//!   case). The others have a
//!   documented quick variant that does run (`demo --test p1.2-v100 --runs
//!   2`, `run ... --runs 5`, `samples experiment ... --runs 2`, `loop ...
//!   --campaign-only --out ...`).
//! - **The others run** with the release binary, in document order in one
//!   shared working folder (so `mesh out/contour/contour.csv` reads what
//!   `contour ... --out out/contour` wrote; a command whose `out/...` input
//!   is not written yet waits for the command that writes it), with the
//!   repository paths made absolute; each must exit 0. Commands with
//!   different `--out` targets run at the same time (one per core, at most
//!   4); a command without `--out` and without `out/...` inputs runs in a
//!   folder of its own.
//!
//! Besides the commands, every `samples/`, `docs/`, `tests/` or `src/` path
//! written in `README.md` and `docs/*.md` must exist (a path with `<`, `*`
//! or `{` is a pattern and is skipped), except the entries of [`PENDING`].
//! An absolute `/tmp/...` path of an example is moved into the working
//! folder.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_treadwear"))
}

/// One documented command line and where it is written.
#[derive(Debug, Clone)]
struct Example {
    source: String,
    line: String,
    args: Vec<String>,
}

/// The markdown files: README.md and docs/*.md, sorted.
fn markdown_files() -> Vec<PathBuf> {
    let mut files = vec![repo().join("README.md")];
    let mut docs: Vec<PathBuf> = std::fs::read_dir(repo().join("docs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "md"))
        .collect();
    docs.sort();
    files.extend(docs);
    files
}

fn rel(p: &Path) -> String {
    p.strip_prefix(repo()).unwrap_or(p).display().to_string()
}

/// The command lines of the fenced blocks of one markdown text.
fn markdown_examples(name: &str, text: &str) -> Vec<Example> {
    let mut out = Vec::new();
    let mut in_block = false;
    let mut pending = String::new();
    let mut start = 0;
    for (i, raw) in text.lines().enumerate() {
        if raw.trim_start().starts_with("```") {
            in_block = !in_block;
            pending.clear();
            continue;
        }
        if !in_block {
            continue;
        }
        let line = raw.trim();
        if pending.is_empty() {
            start = i + 1;
        }
        if let Some(head) = line.strip_suffix('\\') {
            pending.push_str(head);
            pending.push(' ');
            continue;
        }
        pending.push_str(line);
        let full = std::mem::take(&mut pending);
        if let Some(e) = command_line(&format!("{name}:{start}"), &full) {
            out.push(e);
        }
    }
    out
}

/// The `Example:` lines of the `after_help` strings of one source file.
fn source_examples(name: &str, text: &str) -> Vec<Example> {
    let mut out = Vec::new();
    for (i, l) in text.lines().enumerate() {
        let Some(pos) = l.find("after_help = \"") else {
            continue;
        };
        let lit = &l[pos + "after_help = \"".len()..];
        let lit = &lit[..lit.rfind('"').expect("after_help on one line")];
        let unescaped = lit.replace("\\n", "\n").replace("\\\"", "\"");
        let Some(body) = unescaped.strip_prefix("Example:\n") else {
            panic!("{name}:{}: after_help does not start with Example:", i + 1);
        };
        for cmd in body.lines().take_while(|c| !c.trim().is_empty()) {
            if let Some(e) = command_line(&format!("{name}:{}", i + 1), cmd.trim()) {
                out.push(e);
            }
        }
    }
    out
}

/// A command line (see the module doc), or `None` for output or prose.
fn command_line(source: &str, line: &str) -> Option<Example> {
    let mut line = line.to_string();
    if let Some(rest) = line.strip_prefix("$ ") {
        line = match rest.find("  (") {
            Some(p) => rest[..p].to_string(),
            None => rest.to_string(),
        };
    }
    if let Some(p) = line.find(" #") {
        line.truncate(p);
    }
    let line = line.trim().to_string();
    let args_text = if let Some(rest) = line.strip_prefix("treadwear ") {
        rest
    } else {
        line.strip_prefix("cargo run --release -- ")?
    };
    let is_output = line.contains(": ")
        || line
            .match_indices('(')
            .any(|(p, _)| !line[p + 1..].starts_with('-'));
    if is_output {
        return None;
    }
    Some(Example {
        source: source.to_string(),
        line: line.clone(),
        args: args_text.split_whitespace().map(String::from).collect(),
    })
}

fn all_examples() -> Vec<Example> {
    let mut out = Vec::new();
    for f in markdown_files() {
        out.extend(markdown_examples(
            &rel(&f),
            &std::fs::read_to_string(&f).unwrap(),
        ));
    }
    let mut srcs: Vec<PathBuf> = std::fs::read_dir(repo().join("src/cli"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "rs"))
        .collect();
    srcs.sort();
    for f in srcs {
        out.extend(source_examples(
            &rel(&f),
            &std::fs::read_to_string(&f).unwrap(),
        ));
    }
    out
}

/// `treadwear PATH --help`, cached; `None` if it does not exit 0.
fn help(cache: &mut BTreeMap<Vec<String>, Option<String>>, path: &[String]) -> Option<String> {
    cache
        .entry(path.to_vec())
        .or_insert_with(|| {
            let o = bin().args(path).arg("--help").output().unwrap();
            o.status
                .success()
                .then(|| String::from_utf8_lossy(&o.stdout).into_owned())
        })
        .clone()
}

/// Subcommand names under `Commands:` of a help text.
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
            if line.starts_with("   ") {
                continue;
            }
            if let Some(n) = line.split_whitespace().next() {
                names.push(n.to_string());
            }
        }
    }
    names
}

/// A token without the synopsis brackets around it.
fn bare(t: &str) -> &str {
    t.trim_matches(|c| matches!(c, '[' | ']' | '(' | ')'))
}

/// Wrong paths in pages this test cannot fix (another stage's page): each
/// is printed, and the test fails once the path exists or is no longer
/// named, so that the entry is removed. (page, path as written)
const PENDING: &[(&str, &str)] = &[];

const REPO_DIRS: [&str; 4] = ["samples/", "docs/", "tests/", "src/"];

fn is_repo_path(t: &str) -> bool {
    REPO_DIRS.iter().any(|d| t.starts_with(d))
}

/// An upper-case placeholder (`DIR`, `N`, `MESH.inp`, `CAMPAIGN_DIR`) or a
/// bare file name without a folder (`before.png`).
fn is_placeholder(t: &str) -> bool {
    let stem = t.split('.').next().unwrap_or(t);
    let upper = !stem.is_empty()
        && stem
            .chars()
            .all(|c| c.is_ascii_uppercase() || c.is_ascii_digit() || c == '_')
        && stem.chars().next().is_some_and(|c| c.is_ascii_uppercase());
    let bare_file = !t.contains('/')
        && !t.starts_with('-')
        && [".png", ".jpg", ".csv", ".inp", ".toml"]
            .iter()
            .any(|e| t.ends_with(e));
    upper || bare_file
}

fn is_synopsis(e: &Example) -> bool {
    e.line.contains('[')
        || e.line.contains('|')
        || e.line.contains('(')
        || e.args.iter().any(|a| is_placeholder(a))
}

/// Why a command is checked but not run, if it is slow.
fn slow(e: &Example) -> Option<&'static str> {
    let has = |f: &str| e.args.iter().any(|a| a == f);
    match e.args.first().map(String::as_str) {
        Some("bench") => Some("a benchmark"),
        Some("demo") if !has("--runs") => Some("the full demo (about a minute)"),
        Some("run") if !has("--runs") => Some("a 20-run wear test per test"),
        Some("samples") if e.args.get(1).is_some_and(|s| s.starts_with('-')) => {
            Some("renders the photos of a campaign or of the benchmark cases (15-45 s under load)")
        }
        Some("loop") if has("--out") && !has("--campaign-only") => {
            Some("the test-level rerun: two 20-run wear tests per test of the campaign")
        }
        Some("samples") if e.args.get(1).is_some_and(|s| s == "experiment") && !has("--runs") => {
            Some("a 20-run wear test")
        }
        _ => None,
    }
}

/// The subcommand path of the arguments (`fit wear`, `bench mesh`, `run`).
fn sub_path(cache: &mut BTreeMap<Vec<String>, Option<String>>, args: &[String]) -> Vec<String> {
    let mut path = vec![args[0].clone()];
    if let (Some(text), Some(next)) = (help(cache, &path), args.get(1)) {
        if subcommands(&text).contains(next) {
            path.push(next.clone());
        }
    }
    path
}

/// Problems of one example that need no run: the subcommand, its flags
/// and the repository paths.
fn static_problems(cache: &mut BTreeMap<Vec<String>, Option<String>>, e: &Example) -> Vec<String> {
    let mut problems = Vec::new();
    let path = sub_path(cache, &e.args);
    let Some(text) = help(cache, &path) else {
        return vec![format!("`treadwear {} --help` fails", path.join(" "))];
    };
    for a in &e.args {
        for part in a.split('|') {
            let t = bare(part);
            if let Some(flag) = t.strip_prefix("--") {
                let flag = flag.split('=').next().unwrap_or(flag);
                let listed = text
                    .split(|c: char| c.is_whitespace() || c == ',')
                    .any(|w| {
                        w.strip_prefix("--")
                            .is_some_and(|w| w.split(['=', '[', '<']).next() == Some(flag))
                    });
                if !listed {
                    problems.push(format!(
                        "--{flag} is not an option of `treadwear {}`",
                        path.join(" ")
                    ));
                }
            } else if is_repo_path(t) && !t.contains(['<', '*', '{']) && !repo().join(t).exists() {
                problems.push(format!("{t} is not in the repository"));
            }
        }
    }
    problems
}

/// The `out/...` inputs of a command (arguments that are not the value of
/// `--out`).
fn out_inputs(e: &Example) -> Vec<String> {
    let mut v = Vec::new();
    let mut prev = "";
    for a in &e.args {
        if a.starts_with("out/") && prev != "--out" {
            v.push(a.clone());
        }
        prev = a;
    }
    v
}

/// The value of `--out`, if given.
fn out_target(e: &Example) -> Option<String> {
    let i = e.args.iter().position(|a| a == "--out")?;
    e.args.get(i + 1).cloned()
}

/// Run one example in `dir` (repository paths made absolute, `/tmp/...`
/// moved under `work`): its wall time, or why it failed.
fn run_example(e: &Example, dir: &Path, work: &Path) -> Result<f64, String> {
    let args: Vec<String> = e
        .args
        .iter()
        .map(|a| {
            if is_repo_path(a) {
                repo().join(a).display().to_string()
            } else if let Some(t) = a.strip_prefix("/tmp/") {
                work.join("tmp").join(t).display().to_string()
            } else {
                a.clone()
            }
        })
        .collect();
    let t = Instant::now();
    let o = bin().args(&args).current_dir(dir).output().unwrap();
    if o.status.success() {
        Ok(t.elapsed().as_secs_f64())
    } else {
        let err = String::from_utf8_lossy(&o.stderr);
        Err(format!(
            "exit {:?}: {}",
            o.status.code(),
            err.lines().take(3).collect::<Vec<_>>().join(" | ")
        ))
    }
}

#[test]
fn every_documented_example_runs_and_names_existing_files() {
    let t0 = Instant::now();
    let examples = all_examples();
    assert!(
        examples.len() >= 30,
        "only {} examples found",
        examples.len()
    );
    let mut cache = BTreeMap::new();
    let mut failures = Vec::new();
    let mut to_run = Vec::new();
    let (mut synopses, mut slow_n) = (0, 0);
    for e in &examples {
        for p in static_problems(&mut cache, e) {
            failures.push(format!("{}: `{}`: {p}", e.source, e.line));
        }
        if is_synopsis(e) {
            synopses += 1;
        } else if let Some(why) = slow(e) {
            slow_n += 1;
            println!("checked, not run ({why}): {}: {}", e.source, e.line);
        } else {
            to_run.push(e.clone());
        }
    }
    // Run the others in one working folder, a command after the commands
    // that write its out/... inputs.
    let work = repo()
        .join("target/tmp")
        .join(format!("doc-examples-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&work);
    std::fs::create_dir_all(&work).unwrap();
    let mut pending = to_run;
    let mut ran: Vec<(f64, String)> = Vec::new();
    let mut private = 0;
    while !pending.is_empty() {
        // ready: the out/... inputs exist and no other command of this
        // round writes them
        let writes: Vec<String> = pending.iter().filter_map(out_target).collect();
        let (ready, waiting): (Vec<Example>, Vec<Example>) = pending.into_iter().partition(|e| {
            out_inputs(e).iter().all(|p| {
                work.join(p).exists()
                    && !writes
                        .iter()
                        .any(|w| Some(w) != out_target(e).as_ref() && p.starts_with(w.as_str()))
            })
        });
        if ready.is_empty() {
            for e in &waiting {
                failures.push(format!(
                    "{}: `{}`: no documented command writes {}",
                    e.source,
                    e.line,
                    out_inputs(e).join(", ")
                ));
            }
            break;
        }
        // Groups that may run at the same time: one per --out target; a
        // command without --out and without out/... inputs runs alone in a
        // folder of its own (its default output cannot meet another's).
        let mut groups: BTreeMap<String, Vec<(Example, PathBuf)>> = BTreeMap::new();
        for e in ready {
            let (key, dir) = match out_target(&e) {
                Some(t) => (t, work.clone()),
                None if out_inputs(&e).is_empty() => {
                    private += 1;
                    let d = work.join(format!("private-{private}"));
                    std::fs::create_dir_all(&d).unwrap();
                    (format!("private-{private}"), d)
                }
                None => ("shared, no --out".to_string(), work.clone()),
            };
            groups.entry(key).or_default().push((e, dir));
        }
        let queue = std::sync::Mutex::new(groups.into_values().collect::<Vec<_>>());
        let results = std::sync::Mutex::new(Vec::new());
        let threads = std::thread::available_parallelism().map_or(2, |n| n.get().min(4));
        std::thread::scope(|sc| {
            for _ in 0..threads {
                sc.spawn(|| loop {
                    let Some(group) = queue.lock().unwrap().pop() else {
                        break;
                    };
                    for (e, dir) in group {
                        let r = run_example(&e, &dir, &work);
                        results.lock().unwrap().push((e, r));
                    }
                });
            }
        });
        for (e, r) in results.into_inner().unwrap() {
            match r {
                Ok(s) => ran.push((s, format!("{}: {}", e.source, e.line))),
                Err(why) => failures.push(format!("{}: `{}`: {why}", e.source, e.line)),
            }
        }
        pending = waiting;
    }
    // Repository paths written in the prose.
    let mut paths_checked = 0;
    let mut pending_seen: Vec<String> = Vec::new();
    for f in markdown_files() {
        let text = std::fs::read_to_string(&f).unwrap();
        for (i, l) in text.lines().enumerate() {
            for w in l.split(|c: char| {
                c.is_whitespace() || matches!(c, '`' | '(' | ')' | '[' | ']' | ',' | ';' | '"')
            }) {
                let w = w.trim_end_matches(['.', ':']);
                if !is_repo_path(w) || w.contains(['<', '*', '{', '$']) {
                    continue;
                }
                let w = w.split('#').next().unwrap_or(w);
                paths_checked += 1;
                let pending = PENDING
                    .iter()
                    .any(|(file, path)| *file == rel(&f) && *path == w);
                match (repo().join(w).exists(), pending) {
                    (false, false) => failures.push(format!(
                        "{}:{}: {w} is not in the repository",
                        rel(&f),
                        i + 1
                    )),
                    (false, true) => {
                        pending_seen.push(w.to_string());
                        println!(
                            "pending (owned elsewhere): {}:{}: {w} is not in the repository",
                            rel(&f),
                            i + 1
                        );
                    }
                    (true, true) => failures.push(format!(
                        "{}:{}: {w} exists now: remove it from PENDING",
                        rel(&f),
                        i + 1
                    )),
                    (true, false) => {}
                }
            }
        }
    }
    for (file, path) in PENDING {
        if !pending_seen.iter().any(|p| p == path) {
            failures.push(format!(
                "{file}: {path} is no longer named: remove it from PENDING"
            ));
        }
    }
    let _ = std::fs::remove_dir_all(&work);
    ran.sort_by(|a, b| b.0.total_cmp(&a.0));
    println!(
        "doc examples: {} found, {} run, {} synopses and {} slow ones checked only, {} repository paths in the prose checked, {} failed ({:.1} s)",
        examples.len(),
        ran.len(),
        synopses,
        slow_n,
        paths_checked,
        failures.len(),
        t0.elapsed().as_secs_f64()
    );
    for (s, what) in ran.iter().take(5) {
        println!("  {s:6.2} s  {what}");
    }
    assert!(
        failures.is_empty(),
        "{} documented examples or paths fail:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// The scanner itself: output lines are not commands, continuation lines
/// are joined, synopses are told from runnable commands.
#[test]
fn the_scanner_tells_commands_from_output() {
    let md = "text `treadwear x`\n```sh\ntreadwear mesh --block 30x11 \\\n  --out out/m   # a mesh\n$ treadwear fit yeoh samples/treloar-1944.csv\n# uniaxial 25 points\ntreadwear run on samples/lab-a: 2 tests, 0 failed (2 at once, 32.12 s)\ntreadwear bench runin (samples/lab-a p1.2-v100: p = 1.2 MPa)\ntreadwear fit prony M.csv (--c10 C | --material m.toml)\n```\n";
    let ex = markdown_examples("t.md", md);
    let lines: Vec<&str> = ex.iter().map(|e| e.line.as_str()).collect();
    assert_eq!(
        lines,
        vec![
            "treadwear mesh --block 30x11  --out out/m",
            "treadwear fit yeoh samples/treloar-1944.csv",
            "treadwear fit prony M.csv (--c10 C | --material m.toml)",
        ]
    );
    assert_eq!(ex[0].source, "t.md:3");
    assert_eq!(
        ex[0].args,
        vec!["mesh", "--block", "30x11", "--out", "out/m"]
    );
    assert!(!is_synopsis(&ex[0]) && !is_synopsis(&ex[1]) && is_synopsis(&ex[2]));
    let src = "        after_help = \"Example:\\n  treadwear demo\\n  treadwear run samples/lab-a --runs 2\\n\\nmore text\"\n";
    let ex = source_examples("s.rs", src);
    assert_eq!(ex.len(), 2);
    assert!(slow(&ex[0]).is_some() && slow(&ex[1]).is_none());
    assert!(is_placeholder("MESH.inp") && is_placeholder("N") && is_placeholder("before.png"));
    assert!(!is_placeholder("30x11.245") && !is_placeholder("out/mesh/mesh.inp"));
}
