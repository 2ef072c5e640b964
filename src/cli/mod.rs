//! Command-line interface (clap). Parses, calls the pipeline, maps errors to
//! exit codes; no numerics here.

use clap::{Parser, Subcommand};

mod bench;
mod contour;
mod demo;
mod fit;
mod mesh;
mod photos;
mod samples;
mod simulate;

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
    Fit(fit::Args),
    /// Finite element simulation of the five test steps.
    Simulate(simulate::Args),
    /// Benchmarks that print accuracy, speed and memory figures.
    Bench(bench::Args),
}

/// Run the CLI; returns the process exit code.
pub fn main() -> i32 {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Demo(a) => demo::run(a),
        Command::Samples(a) => samples::run(a),
        Command::Contour(a) => contour::run(a),
        Command::Align(a) => photos::run_align(a),
        Command::Photos(a) => photos::run(a),
        Command::Mesh(a) => mesh::run(a),
        Command::Fit(a) => fit::run(a),
        Command::Simulate(a) => simulate::run(a),
        Command::Bench(a) => bench::run(a),
    };
    match result {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("error: {e}");
            e.exit_code()
        }
    }
}
