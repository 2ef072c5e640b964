//! `treadwear bench <what>`: benchmarks that print figures.

use crate::error::Result;

/// Which benchmark.
#[derive(Debug, clap::Subcommand)]
pub enum What {
    /// Photo -> contour accuracy and speed on generated cases.
    #[command(after_help = "Example:\n  treadwear bench contour --set holdout")]
    Contour(crate::bench::contour::Args),
    /// Photo-pair alignment and photo-derived wear.
    #[command(after_help = "Example:\n  treadwear bench photos --case clean")]
    Photos(crate::bench::photos::Args),
    /// Meshing speed and quality.
    #[command(after_help = "Example:\n  treadwear bench mesh")]
    Mesh(crate::bench::mesh::Args),
    /// Gauss-point material update speed.
    #[command(after_help = "Example:\n  treadwear bench material")]
    Material(crate::bench::material::Args),
    /// FE solver runs and CalculiX comparison.
    #[command(after_help = "Example:\n  treadwear bench fe --quick --no-ccx")]
    Fe(crate::bench::fe::Args),
    /// The multi-run wear test (PP and AM) on the campaign's validation tests.
    #[command(after_help = "Example:\n  treadwear bench wear --runs 2")]
    Wear(crate::bench::wear::Args),
    /// Mesh independence and wear-profile convergence of the wear test.
    #[command(after_help = "Example:\n  treadwear bench wear-mesh")]
    WearMesh(crate::bench::wear_mesh::Args),
    /// Run-in of an unworn block with rounded edges (beyond the paper).
    #[command(after_help = "Example:\n  treadwear bench runin")]
    Runin(crate::bench::runin::Args),
    /// False-positive rate and wall time of the discrepancy loop on null campaigns;
    /// with --confusion, its selection against the truth on hidden-effect campaigns.
    #[command(
        after_help = "Example:\n  treadwear bench loop --seeds 20\n  treadwear bench loop --confusion --confusion-seeds 3 --null-seeds 30"
    )]
    Loop(crate::bench::discrepancy::Args),
}

/// Run `treadwear bench`.
pub fn run(what: &What) -> Result<()> {
    match what {
        What::Contour(a) => crate::bench::contour::run(a),
        What::Photos(a) => crate::bench::photos::run(a),
        What::Mesh(a) => crate::bench::mesh::run(a),
        What::Material(a) => crate::bench::material::run(a),
        What::Fe(a) => crate::bench::fe::run(a),
        What::Wear(a) => crate::bench::wear::run(a),
        What::WearMesh(a) => crate::bench::wear_mesh::run(a),
        What::Runin(a) => crate::bench::runin::run(a),
        What::Loop(a) => crate::bench::discrepancy::run(a),
    }
}
