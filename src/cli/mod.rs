//! Command-line interface (clap). Parses, calls the pipeline, maps errors to
//! exit codes; no numerics here.

use crate::error::Error;
use clap::{Parser, Subcommand};

mod bench;
mod contour;
mod demo;
mod fit;
mod loop_cmd;
mod mesh;
mod photos;
mod run;
mod samples;
mod simulate;
mod wear;

/// treadwear: photos and friction-tester data to a calibrated tread-block wear simulation.
#[derive(Debug, Parser)]
#[command(name = "treadwear", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

/// Subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run the whole chain on the bundled sample and write out/demo.
    #[command(
        after_help = "Example:\n  treadwear demo\n  treadwear demo --test p1.2-v100 --runs 2 --out out/quick"
    )]
    Demo(demo::Args),
    /// The main job on a campaign: photos -> mesh -> wear test -> experiment vs simulation -> report.
    #[command(
        after_help = "Example:\n  treadwear run samples/lab-a --out out/run\n  treadwear run samples/lab-a --test p0.8-v10 --runs 5 --nx 16 --ny 4 --out out/quick"
    )]
    Run(run::Args),
    /// Generate synthetic photos and lab data with known ground truth.
    #[command(
        after_help = "Example:\n  treadwear samples --out out/lab-a\n  treadwear samples --bench-cases --cases clean-40,jpeg-40 --out out/cases"
    )]
    Samples(samples::Args),
    /// Side photo of a block -> its contour in mm.
    #[command(
        after_help = "Example:\n  treadwear contour samples/lab-a/tests/p1.2-v100/before.png --length-mm 30 --out out/contour"
    )]
    Contour(contour::Args),
    /// Align a before/after photo pair (ORB + RANSAC).
    #[command(
        after_help = "Example:\n  treadwear align samples/lab-a/tests/p1.2-v100/before.png samples/lab-a/tests/p1.2-v100/after.png --out out/align"
    )]
    Align(photos::AlignArgs),
    /// A test folder's photo pair -> aligned contours, wear profile and mass loss.
    #[command(
        after_help = "Example:\n  treadwear photos samples/lab-a/tests/p1.2-v100 --out out/photos"
    )]
    Photos(photos::Args),
    /// Contour -> structured quad (or hex) mesh, exported for ParaView/Abaqus/Gmsh.
    #[command(
        after_help = "Example:\n  treadwear mesh out/contour/contour.csv --out out/mesh\n  treadwear mesh --block 30x11.245 --nx 32 --ny 8 --extrude 20 --out out/block"
    )]
    Mesh(mesh::Args),
    /// Parameter identification (Yeoh, Prony series).
    #[command(
        after_help = "Example:\n  treadwear fit wear samples/lab-a\n  treadwear fit prony samples/master_table2_noise2.csv --material samples/lab-a/material.toml --out out/fit"
    )]
    Fit(Choice<fit::What>),
    /// Finite element simulation of the five test steps.
    #[command(
        after_help = "Example:\n  treadwear mesh out/contour/contour.csv --nx 32 --ny 8 --out out/mesh\n  treadwear simulate --mesh out/mesh/mesh.inp --campaign samples/lab-a --pressure 1.2 --velocity 100 --out out/simulate\n  treadwear simulate --block 30x11.245 --mu 0.9 --pressure 0.8 --velocity 10 --steps contact,loading --out out/sim2\n\nThe unworn --block folds at its leading corner early in the sand-paper step (as the paper's model does, docs/fe.md): run its first steps, or mesh a photo contour."
    )]
    Simulate(simulate::Args),
    /// The multi-run wear test of one test folder (re-meshing or adaptive meshing).
    #[command(
        after_help = "Example:\n  treadwear contour samples/lab-a/tests/p1.2-v100/before.png --length-mm 30 --out out/contour\n  treadwear mesh out/contour/contour.csv --nx 32 --ny 8 --out out/mesh\n  treadwear wear --mesh out/mesh/mesh.inp --campaign samples/lab-a --test p1.2-v100 --runs 2 --out out/wear\n\nThe mesh is that of the test's before photo: an unworn --block mesh folds at its leading corner in the sand-paper step (docs/fe.md)."
    )]
    Wear(wear::Args),
    /// Close the loop on a campaign: residual -> effect the law lacks -> extended law, error before and after.
    #[command(
        after_help = "Example:\n  treadwear loop samples/lab-a --campaign-only --out out/loop\n  treadwear loop samples/lab-a --out out/loop-tests"
    )]
    Loop(loop_cmd::Args),
    /// Benchmarks that print accuracy, speed and memory figures.
    #[command(after_help = "Example:\n  treadwear bench mesh\n  treadwear bench loop --seeds 20")]
    Bench(Choice<bench::What>),
}

/// Arguments of a command that only chooses one of its subcommands
/// (`fit <what>`, `bench <what>`).
#[derive(Debug, clap::Args)]
pub struct Choice<W: Subcommand> {
    #[command(subcommand)]
    pub what: W,
}

/// `--params FILE.toml`, shared by the commands that run a stage.
#[derive(Debug, Clone, clap::Args)]
pub struct ParamsArg {
    /// Stage parameters file (TOML) with optional tables [photo], [mesh],
    /// [solver] and [wear], every key optional; unknown tables and keys are
    /// errors. Command-line flags override the file. samples/params.toml
    /// lists every key with its default and range.
    #[arg(long = "params", value_name = "FILE.toml")]
    pub file: Option<std::path::PathBuf>,
}

impl ParamsArg {
    /// The parameters of the file, or all defaults without one.
    pub fn read(&self) -> crate::error::Result<crate::config::StageParams> {
        match &self.file {
            Some(p) => crate::config::StageParams::read(p),
            None => Ok(Default::default()),
        }
    }
}

/// Largest block side `--block` accepts, mm: a tread block is millimetres to
/// centimetres long, so a larger value is a unit slip (m or µm for mm).
pub const BLOCK_MAX_MM: f64 = 1000.0;
/// Smallest block side `--block` accepts, mm.
pub const BLOCK_MIN_MM: f64 = 0.01;

/// The bundled campaign, relative to the repository root (the default
/// `--campaign` of `demo` and `samples experiment`).
pub const BUNDLED: &str = "samples/lab-a";

/// `campaign`, or, when it is the default [`BUNDLED`] path and not a folder
/// here, the bundled sample in the clone this program was built from: the
/// default works from any folder.
pub fn bundled_or(campaign: &std::path::Path) -> crate::error::Result<std::path::PathBuf> {
    if campaign.is_dir() || campaign != std::path::Path::new(BUNDLED) {
        return Ok(campaign.to_path_buf());
    }
    let in_clone = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(BUNDLED);
    if in_clone.is_dir() {
        Ok(in_clone)
    } else {
        Err(crate::error::Error::config(
            campaign,
            format!(
                "the bundled sample campaign is not here nor at {} (run from the repository root, or give --campaign DIR)",
                in_clone.display()
            ),
        ))
    }
}

/// Parse `--block LENGTHxHEIGHT` (mm; `x` or `X`, spaces allowed), the one
/// parser of `mesh --block` and `simulate --block`: both sides finite and in
/// [`BLOCK_MIN_MM`]..=[`BLOCK_MAX_MM`].
pub fn parse_block(s: &str) -> crate::error::Result<(f64, f64)> {
    let bad = |reason: String| Error::Argument {
        name: "--block".into(),
        value: s.into(),
        reason,
    };
    let shape = || bad("expected LENGTHxHEIGHT in mm, e.g. 30x11.245".into());
    let (a, b) = s.split_once(['x', 'X']).ok_or_else(shape)?;
    let l: f64 = a.trim().parse().map_err(|_| shape())?;
    let h: f64 = b.trim().parse().map_err(|_| shape())?;
    for (what, v) in [("length", l), ("height", h)] {
        if !(v.is_finite() && v > 0.0) {
            return Err(bad(format!(
                "the {what} {} must be a positive length in mm",
                short(v)
            )));
        }
        if !(BLOCK_MIN_MM..=BLOCK_MAX_MM).contains(&v) {
            return Err(bad(format!(
                "the {what} {} mm is outside {BLOCK_MIN_MM}..{BLOCK_MAX_MM} mm (a tread block is millimetres to centimetres long; is the unit mm?)",
                short(v)
            )));
        }
    }
    Ok((l, h))
}

/// A number for a message: as written for ordinary magnitudes, in
/// exponent form (`1e300`) for very large or small ones.
pub fn short(v: f64) -> String {
    if v != 0.0 && v.is_finite() && !(1e-3..1e6).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        v.to_string()
    }
}

/// Run the CLI; returns the process exit code.
pub fn main() -> i32 {
    // A closed stdout (`treadwear demo | head -1`) ends the program quietly
    // with the shell's code for a broken pipe (128 + SIGPIPE), as other
    // command-line tools do, instead of a panic and a backtrace.
    let default_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let msg = info
            .payload()
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| info.payload().downcast_ref::<&str>().copied())
            .unwrap_or("");
        if msg.contains("Broken pipe") {
            crate::io::remove_all_staging();
            std::process::exit(141);
        }
        default_hook(info);
    }));
    // Ctrl-C (or SIGTERM): remove the staging folders in progress, exit 130.
    let _ = ctrlc::set_handler(|| {
        crate::io::remove_all_staging();
        eprintln!("interrupted: the outputs in progress were removed (finished ones are kept)");
        std::process::exit(130);
    });
    // Negative numbers are values, not flags: `--k-w -1` reaches the
    // program, which rejects it with the real reason (k_w must be > 0).
    let cli = {
        use clap::{CommandFactory, FromArgMatches};
        fn negatives(c: clap::Command) -> clap::Command {
            c.allow_negative_numbers(true).mut_subcommands(negatives)
        }
        let matches = negatives(Cli::command())
            .try_get_matches()
            .unwrap_or_else(|e| exit_parse(e));
        Cli::from_arg_matches(&matches).unwrap_or_else(|e| e.exit())
    };
    let result = match &cli.command {
        Command::Demo(a) => demo::run(a),
        Command::Run(a) => run::run(a),
        Command::Samples(a) => samples::run(a),
        Command::Contour(a) => contour::run(a),
        Command::Align(a) => photos::run_align(a),
        Command::Photos(a) => photos::run(a),
        Command::Mesh(a) => mesh::run(a),
        Command::Fit(a) => fit::run(&a.what),
        Command::Simulate(a) => simulate::run(a),
        Command::Wear(a) => wear::run(a),
        Command::Loop(a) => loop_cmd::run(a),
        Command::Bench(a) => bench::run(&a.what),
    };
    match result {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("error: {e}");
            exit_code(&e)
        }
    }
}

/// Print a command-line parse error and exit (2, or 0 for --help and
/// --version). A count given as `-1` or `2.5` gets the real reason instead
/// of the integer parser's "invalid digit found in string".
fn exit_parse(e: clap::Error) -> ! {
    use clap::error::{ContextKind, ContextValue, ErrorKind};
    if e.kind() == ErrorKind::ValueValidation {
        let text = |k| match e.get(k) {
            Some(ContextValue::String(s)) => Some(s.clone()),
            _ => None,
        };
        let integer = std::error::Error::source(&e)
            .is_some_and(|s| s.downcast_ref::<std::num::ParseIntError>().is_some());
        if let (true, Some(arg), Some(value)) = (
            integer,
            text(ContextKind::InvalidArg),
            text(ContextKind::InvalidValue),
        ) {
            let reason = if value.trim_start().starts_with('-') {
                "a count cannot be negative: give a whole number >= 0"
            } else {
                "not a whole number: give a count such as 1, 2, 20"
            };
            eprintln!(
                "error: invalid value '{value}' for '{arg}': {reason}\n\nFor more information, try '--help'."
            );
            std::process::exit(2);
        }
    }
    e.exit()
}

/// Exit code of a failure, decided here only: 2 for every problem with the
/// input (a bad file, a bad value, a photo without a block, a diverging
/// solver, an output folder that cannot be written), 3 when an output cannot
/// be encoded (a defect of the program, not of the input).
pub fn exit_code(e: &Error) -> i32 {
    match e.root() {
        Error::Encode { .. } => 3,
        Error::Io { .. }
        | Error::Config(_)
        | Error::Image { .. }
        | Error::Argument { .. }
        | Error::Photo(_)
        | Error::Align(_)
        | Error::PhotoWear(_)
        | Error::Geometry(_)
        | Error::Mesh(_)
        | Error::Fe(_)
        | Error::Material(_)
        | Error::Friction(_)
        | Error::Identify(_)
        | Error::Discrepancy(_)
        | Error::Context { .. }
        | Error::Stage { .. } => 2,
    }
}
