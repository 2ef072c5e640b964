//! `treadwear bench <what>`: benchmarks that print figures.

use crate::error::Result;

/// Which benchmark.
#[derive(Debug, clap::Subcommand)]
pub enum What {
    /// Photo -> contour accuracy and speed on generated cases.
    Contour(crate::bench::contour::Args),
    /// Photo-pair alignment and photo-derived wear.
    Photos(crate::bench::photos::Args),
    /// Meshing speed and quality.
    Mesh(crate::bench::mesh::Args),
    /// Gauss-point material update speed.
    Material(crate::bench::material::Args),
    /// FE solver runs and CalculiX comparison.
    Fe(crate::bench::fe::Args),
    /// The multi-run wear test (PP and AM) on the campaign's validation tests.
    Wear(crate::bench::wear::Args),
    /// Mesh independence and wear-profile convergence of the wear test.
    WearMesh(crate::bench::wear_mesh::Args),
    /// Run-in of an unworn block with rounded edges (beyond the paper).
    Runin(crate::bench::runin::Args),
    /// False-positive rate and wall time of the discrepancy loop on null campaigns;
    /// with --confusion, its selection against the truth on hidden-effect campaigns.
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
