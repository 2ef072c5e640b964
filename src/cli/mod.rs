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
    Demo(demo::Args),
    /// The main job on a campaign: photos -> mesh -> wear test -> experiment vs simulation -> report.
    Run(run::Args),
    /// Generate synthetic photos and lab data with known ground truth.
    Samples(samples::Args),
    /// Side photo of a block -> its contour in mm.
    Contour(contour::Args),
    /// Align a before/after photo pair (ORB + RANSAC).
    Align(photos::AlignArgs),
    /// A test folder's photo pair -> aligned contours, wear profile and mass loss.
    Photos(photos::Args),
    /// Contour -> structured quad (or hex) mesh, exported for ParaView/Abaqus/Gmsh.
    Mesh(mesh::Args),
    /// Parameter identification (Yeoh, Prony series).
    Fit(Choice<fit::What>),
    /// Finite element simulation of the five test steps.
    Simulate(simulate::Args),
    /// The multi-run wear test of one test folder (re-meshing or adaptive meshing).
    Wear(wear::Args),
    /// Close the loop on a campaign: residual -> effect the law lacks -> extended law, error before and after.
    Loop(loop_cmd::Args),
    /// Benchmarks that print accuracy, speed and memory figures.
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
    /// errors. Command-line flags override the file. The keys are listed in
    /// the documentation of `treadwear::config::StageParams`.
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
        let matches = negatives(Cli::command()).get_matches();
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
