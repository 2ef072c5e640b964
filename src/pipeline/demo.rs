//! `treadwear demo`: the whole chain on one test folder of a campaign.
//!
//! photo pair -> aligned contours, wear profile and photo-derived mass loss
//! (`photos`) -> smoothed contour and structured mesh of the pre-conditioned
//! block (`mesh`) -> the five test steps of Table 4 on that mesh (`simulate`).
//! The stages hand their results to each other in memory (the before
//! contour in mm at full precision with its `px_per_mm`, the mesh with its
//! node sets and leading edge); the demo reads only its inputs. Every stage
//! writes its files into its own sub-folder of a staged output folder, so a
//! failed demo leaves the target folder as it was. An `index.html`
//! ([`crate::report::demo_index_html`]) shows the stage images and figures.

use crate::error::{Error, Result};
use crate::fe::RunStatus;
use crate::geometry::orient::LeadingOption;
use crate::io::OutDir;
use crate::mesh::MeshParams;
use crate::pipeline::mesh::{contour_mesh, write_mesh, MeshSummary};
use crate::pipeline::photos::{photos_command, read_test_folder, CommandParams, PhotosJson};
use crate::pipeline::simulate::{simulate, SimulateRequest, SimulateResult};
use crate::report::demo_index_html;
use serde::Serialize;
use std::path::PathBuf;
use std::time::Instant;

/// The images [`photos_command`] writes into its folder, shown by the report.
const PHOTO_IMAGES: [&str; 3] = ["after_warped.png", "matches.png", "overlay.png"];

/// What the demo runs on.
#[derive(Debug, Clone)]
pub struct DemoJob {
    /// Campaign folder (docs/formats.md).
    pub campaign: PathBuf,
    /// Test folder name under `<campaign>/tests/`.
    pub test: String,
    /// Mesh density along the contact surface and through the height.
    pub nx: usize,
    pub ny: usize,
    /// Output folder.
    pub out: PathBuf,
    /// Leading edge of the pre-conditioned contour (`--leading`).
    pub leading: LeadingOption,
}

/// `summary.json` of the demo.
#[derive(Debug, Clone, Serialize)]
pub struct DemoSummary {
    pub campaign: String,
    pub test: String,
    pub photos: PhotosJson,
    pub mesh: MeshSummary,
    pub simulation: SimulateResult,
    pub stage_wall_s: Vec<(String, f64)>,
}

/// Run the demo; returns the summary (files are committed to `job.out`).
pub fn run_demo(job: &DemoJob) -> Result<DemoSummary> {
    let test_dir = job.campaign.join("tests").join(&job.test);
    if !test_dir.is_dir() {
        return Err(Error::config(
            test_dir,
            "test folder not found (expected <campaign>/tests/<name>/ as in docs/formats.md)",
        ));
    }
    let inputs = read_test_folder(&test_dir)?;
    let dir = OutDir::new(&job.out)?;
    let mut walls = Vec::new();

    let t = Instant::now();
    let photos_dir = dir.path("photos")?;
    let (photos, pair) = photos_command(&test_dir, &photos_dir, &CommandParams::default())?;
    walls.push(("photos".to_string(), t.elapsed().as_secs_f64()));

    let t = Instant::now();
    let mut params = MeshParams::default();
    params.seed.nx = job.nx;
    params.seed.ny = job.ny;
    let (quad, summary) = contour_mesh(&pair.before_mm, &params, job.leading)?;
    let mesh = write_mesh(&dir.path("mesh")?, &quad, summary, None, &params)?;
    walls.push(("mesh".to_string(), t.elapsed().as_secs_f64()));

    let t = Instant::now();
    let simulation = simulate(&SimulateRequest {
        mesh: quad,
        mesh_source: format!(
            "mesh of the before contour of {} (written to mesh/mesh.inp)",
            test_dir.display()
        ),
        campaign: Some(job.campaign.clone()),
        material: None,
        pressure_mpa: inputs.pressure_mpa,
        velocity_mm_s: inputs.velocity_mm_s,
        mu: None,
        steps: None,
        out: dir.path("simulate")?,
        frames: true,
        solver: Default::default(),
        // the mesh's node sets carry the leading edge chosen above
        leading: LeadingOption::Auto,
    })?;
    walls.push(("simulate".to_string(), t.elapsed().as_secs_f64()));
    if simulation.status != RunStatus::Completed {
        return Err(Error::stage(
            "demo: simulate",
            simulation.error.clone().unwrap_or_else(|| "failed".into()),
        ));
    }

    let summary = DemoSummary {
        campaign: job.campaign.display().to_string(),
        test: job.test.clone(),
        photos,
        mesh,
        simulation,
        stage_wall_s: walls,
    };
    dir.write_json("summary.json", &summary)?;
    dir.write("index.html", demo_index_html(&summary, &PHOTO_IMAGES))?;
    dir.commit()?;
    Ok(summary)
}
