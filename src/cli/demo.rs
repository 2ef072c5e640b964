//! `treadwear demo`: the main job on the bundled sample.

use crate::error::Result;
use crate::geometry::orient::LeadingOption;
use crate::pipeline::demo::{run_demo, DemoJob};
use std::path::PathBuf;

/// Arguments of `treadwear demo`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Campaign folder (docs/formats.md).
    #[arg(long, default_value = "samples/lab-a")]
    pub campaign: PathBuf,
    /// Test folder under `<campaign>/tests/`.
    #[arg(long, default_value = "p1.2-v100")]
    pub test: String,
    /// Elements along the contact surface.
    #[arg(long, default_value_t = 32)]
    pub nx: usize,
    /// Elements through the height.
    #[arg(long, default_value_t = 8)]
    pub ny: usize,
    /// Leading edge of the pre-conditioned block: auto = the more worn end
    /// of its contour (min-x when not clearly asymmetric), or min-x / max-x.
    #[arg(long, default_value = "auto", value_parser = super::mesh::parse_leading)]
    pub leading: LeadingOption,
    /// Output folder.
    #[arg(long, default_value = "out/demo")]
    pub out: PathBuf,
}

/// Run `treadwear demo`.
pub fn run(args: &Args) -> Result<()> {
    let s = run_demo(&DemoJob {
        campaign: args.campaign.clone(),
        test: args.test.clone(),
        nx: args.nx,
        ny: args.ny,
        out: args.out.clone(),
        leading: args.leading,
    })?;
    let p = &s.photos;
    println!("treadwear demo on {}/tests/{}", s.campaign, s.test);
    println!(
        "photos:   {:.3} px/mm; alignment {} inliers, residual {:.3} px; worn area {:.4} mm^2 -> photo-derived mass loss {:.2} mg{}",
        p.px_per_mm,
        p.alignment.inliers,
        p.alignment.residual_px,
        p.area_mm2,
        p.mass_loss_mg,
        p.weighed_mass_loss_mg
            .map(|w| format!(" (weighed {w:.2} mg)"))
            .unwrap_or_default()
    );
    let m = &s.mesh;
    println!(
        "mesh:     {} nodes, {} elements, min scaled Jacobian {:.3}, spline RMS deviation {:.4} mm",
        m.nodes, m.elements, m.min_scaled_jacobian, m.spline_rms_dev_mm
    );
    println!(
        "leading:  {}; the counter surface moves in {}",
        m.leading.reason, s.simulation.sliding_direction
    );
    for st in &s.simulation.steps {
        println!(
            "simulate: {:<22} t = {:>8.4} s, {:>4} increments, F_N = {:>7.3} N/mm, F_T = {:>7.3} N/mm, compression {:.4} mm",
            st.name, st.end_time_s, st.increments, st.normal_force_n, st.tangential_force_n, st.compression_mm
        );
    }
    for (k, v) in &s.stage_wall_s {
        println!("wall {k}: {v:.3} s");
    }
    println!("wrote {} (open index.html)", args.out.display());
    Ok(())
}
