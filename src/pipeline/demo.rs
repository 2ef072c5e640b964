//! `treadwear demo`: the whole chain on one test folder of a campaign.
//!
//! photo pair -> aligned contours, wear profile and photo-derived mass loss
//! (`photos`) -> smoothed contour and structured mesh of the pre-conditioned
//! block (`mesh`) -> the five test steps of Table 4 on that mesh (`simulate`).
//! Every stage writes into its own sub-folder of a staged output folder, so a
//! failed demo leaves the target folder as it was. An `index.html` shows the
//! stage images and figures.

use crate::error::{Error, Result};
use crate::fe::RunStatus;
use crate::geometry::orient::LeadingOption;
use crate::io::OutDir;
use crate::mesh::MeshParams;
use crate::pipeline::mesh::{run_mesh, MeshJob, MeshSummary};
use crate::pipeline::photos::{photos_command, read_test_folder, CommandParams, PhotosJson};
use crate::pipeline::simulate::{read_mesh, simulate, SimulateRequest, SimulateResult};
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// What the demo runs on.
#[derive(Debug, Clone)]
pub struct DemoJob {
    /// Campaign folder (FORMATS.md).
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
            "test folder not found (expected <campaign>/tests/<name>/ as in FORMATS.md)",
        ));
    }
    let inputs = read_test_folder(&test_dir)?;
    let dir = OutDir::new(&job.out)?;
    let mut walls = Vec::new();

    let t = Instant::now();
    let photos_dir = dir.path("photos")?;
    let (photos, _) = photos_command(&test_dir, &photos_dir, &CommandParams::default())?;
    walls.push(("photos".to_string(), t.elapsed().as_secs_f64()));

    let t = Instant::now();
    let mesh_dir = dir.path("mesh")?;
    let mut params = MeshParams::default();
    params.seed.nx = job.nx;
    params.seed.ny = job.ny;
    let mesh = run_mesh(&MeshJob {
        contour: Some(photos_dir.join("before_contour.csv")),
        block: None,
        params,
        extrude: None,
        out: mesh_dir.clone(),
        leading: job.leading,
    })?;
    walls.push(("mesh".to_string(), t.elapsed().as_secs_f64()));

    let t = Instant::now();
    let (quad, source) = read_mesh(&mesh_dir.join("mesh.inp"))?;
    let simulation = simulate(&SimulateRequest {
        mesh: quad,
        mesh_source: source,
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
    dir.write("index.html", index_html(&summary, &dir.path("photos")?))?;
    dir.commit()?;
    Ok(summary)
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// A static page with the stage images and the figures.
fn index_html(s: &DemoSummary, photos_dir: &Path) -> String {
    let mut h = String::new();
    h.push_str("<!doctype html><html><head><meta charset=\"utf-8\"><title>treadwear demo</title>");
    h.push_str("<style>body{font-family:sans-serif;max-width:1100px;margin:auto}img{max-width:100%;border:1px solid #ccc}td,th{padding:2px 8px;text-align:left}</style></head><body>");
    h.push_str(&format!(
        "<h1>treadwear demo: {} / {}</h1>",
        esc(&s.campaign),
        esc(&s.test)
    ));
    let p = &s.photos;
    h.push_str("<h2>Photos: alignment and wear</h2><table>");
    let mut row =
        |k: &str, v: String| h.push_str(&format!("<tr><th>{k}</th><td>{}</td></tr>", esc(&v)));
    row(
        "condition",
        format!(
            "p = {} MPa, v = {} mm/s, {} runs",
            p.pressure_mpa, p.velocity_mm_s, p.runs
        ),
    );
    row("scale", format!("{:.3} px/mm", p.px_per_mm));
    row(
        "alignment",
        format!(
            "scale {:.5}, rotation {:.3} deg, shift ({:.2}, {:.2}) px, {} inliers, residual {:.3} px",
            p.alignment.scale, p.alignment.rotation_deg, p.alignment.tx_px, p.alignment.ty_px, p.alignment.inliers, p.alignment.residual_px
        ),
    );
    row("worn area", format!("{:.4} mm^2", p.area_mm2));
    row(
        "photo-derived mass loss",
        format!("{:.2} mg", p.mass_loss_mg),
    );
    if let Some(w) = p.weighed_mass_loss_mg {
        row("weighed mass loss", format!("{w:.2} mg"));
    }
    let m = &s.mesh;
    row(
        "mesh",
        format!(
            "{} nodes, {} elements, min scaled Jacobian {:.3}, spline RMS deviation {:.4} mm",
            m.nodes, m.elements, m.min_scaled_jacobian, m.spline_rms_dev_mm
        ),
    );
    row("leading edge", m.leading.reason.clone());
    row(
        "counter surface",
        format!("moves in {}", s.simulation.sliding_direction),
    );
    for st in &s.simulation.steps {
        row(
            &format!("step {}", st.name),
            format!(
                "t = {:.4} s, {} increments, {} Newton, F_N = {:.3} N/mm, F_T = {:.3} N/mm, compression {:.4} mm",
                st.end_time_s, st.increments, st.newton_iterations, st.normal_force_n, st.tangential_force_n, st.compression_mm
            ),
        );
    }
    for (k, v) in &s.stage_wall_s {
        row(&format!("wall {k}"), format!("{v:.3} s"));
    }
    h.push_str("</table><h2>Images</h2>");
    let mut imgs: Vec<String> = std::fs::read_dir(photos_dir)
        .map(|rd| {
            rd.filter_map(|e| e.ok())
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .filter(|n| n.ends_with(".png"))
                .collect()
        })
        .unwrap_or_default();
    imgs.sort();
    for n in imgs {
        h.push_str(&format!("<h3>{0}</h3><img src=\"photos/{0}\">", esc(&n)));
    }
    h.push_str("<p>Mesh: <code>mesh/mesh.vtu</code>; simulation frames: <code>simulate/</code> (open the .pvd in ParaView).</p></body></html>\n");
    h
}
