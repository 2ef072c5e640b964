//! Files <-> the contour -> mesh stage: read `contour.csv`, mesh, write
//! `mesh.vtu`, `mesh.inp`, `mesh.msh`, `mesh.json` through a staged folder.
//! The demo hands its contour in memory ([`contour_mesh`], [`write_mesh`]).

use crate::error::{Error, Result};
use crate::geometry::orient::{LeadingChoice, LeadingOption};
use crate::geometry::Contour;
use crate::io::{read_contour_csv, OutDir};
use crate::mesh::{
    self, block_mesh, check_hex, check_quad, extrude, mesh_oriented, MeshParams, QuadMesh, Quality,
};
use std::path::{Path, PathBuf};

/// What `treadwear mesh` does.
#[derive(Debug, Clone)]
pub struct MeshJob {
    /// Contour CSV, or `None` with `block`.
    pub contour: Option<PathBuf>,
    /// Unworn rectangular block `[length, height]` mm.
    pub block: Option<[f64; 2]>,
    pub params: MeshParams,
    /// Extrusion `(width mm, layers)`.
    pub extrude: Option<(f64, usize)>,
    pub out: PathBuf,
    /// Which end is the leading edge (`--leading`): the node set `leading`
    /// is put on that side, and the FE counter surface moves from it.
    pub leading: LeadingOption,
}

/// `mesh.json`.
#[derive(Debug, Clone, serde::Serialize)]
pub struct MeshSummary {
    /// "contour" or "block".
    pub source: String,
    pub dim: usize,
    pub element_type: String,
    pub nodes: usize,
    pub elements: usize,
    pub nx: usize,
    pub ny: usize,
    pub nz: Option<usize>,
    pub min_scaled_jacobian: f64,
    pub max_aspect_ratio: f64,
    pub min_angle_deg: f64,
    pub max_angle_deg: f64,
    /// Max / RMS distance of the contour points from the smoothing spline (0 for a block).
    pub spline_max_dev_mm: f64,
    pub spline_rms_dev_mm: f64,
    /// Smoothing budget (residual sum of squares) used, mm^2.
    pub smoothing_mm2: Option<f64>,
    pub sigma_mm: Option<f64>,
    pub spline_knots: Option<usize>,
    /// Largest distance of a boundary node from the spline, mm.
    pub boundary_max_dev_mm: f64,
    /// Area enclosed by the spline (block: l h), mm^2.
    pub region_area_mm2: f64,
    /// 2D mesh area (straight edges), mm^2.
    pub mesh_area_mm2: f64,
    /// (mesh area - region area) / region area.
    pub area_rel_error: f64,
    /// Set sizes (node counts).
    pub node_sets: std::collections::BTreeMap<String, usize>,
    /// The leading edge: side, how it was chosen, the contour measurement.
    pub leading: LeadingChoice,
}

fn quality_fields(s: &mut MeshSummary, q: &Quality) {
    s.min_scaled_jacobian = q.min_scaled_jacobian;
    s.max_aspect_ratio = q.max_aspect_ratio;
    s.min_angle_deg = q.min_angle_deg;
    s.max_angle_deg = q.max_angle_deg;
}

/// A summary with the counts and the leading edge of `m`; the figures of
/// the spline and the region are filled by the caller.
fn summary(source: &str, m: &QuadMesh, leading: LeadingChoice) -> MeshSummary {
    let grid = m.grid.expect("the mesh stage builds structured meshes");
    MeshSummary {
        source: source.into(),
        dim: 2,
        element_type: "CPE4".into(),
        nodes: m.nodes.len(),
        elements: m.elements.len(),
        nx: grid.nx,
        ny: grid.ny,
        nz: None,
        min_scaled_jacobian: 0.0,
        max_aspect_ratio: 0.0,
        min_angle_deg: 0.0,
        max_angle_deg: 0.0,
        spline_max_dev_mm: 0.0,
        spline_rms_dev_mm: 0.0,
        smoothing_mm2: None,
        sigma_mm: None,
        spline_knots: None,
        boundary_max_dev_mm: 0.0,
        region_area_mm2: 0.0,
        mesh_area_mm2: 0.0,
        area_rel_error: 0.0,
        node_sets: m.node_sets.sizes(),
        leading,
    }
}

/// The mesh stage on a contour in memory: leading edge, spline, mesh,
/// quality check, summary (no files).
pub fn contour_mesh(
    contour: &Contour,
    params: &MeshParams,
    leading: LeadingOption,
) -> Result<(QuadMesh, MeshSummary)> {
    mesh::plausible::check_contour(contour)?;
    let (r, choice) = mesh_oriented(contour, params, leading)?;
    let mut s = summary("contour", &r.mesh, choice);
    s.spline_max_dev_mm = r.fit.max_dev_mm;
    s.spline_rms_dev_mm = r.fit.rms_dev_mm;
    s.smoothing_mm2 = Some(r.fit.smoothing);
    s.sigma_mm = Some(r.fit.sigma_mm);
    s.spline_knots = Some(r.fit.knots);
    s.boundary_max_dev_mm = r.boundary.max_node_dev_mm;
    s.region_area_mm2 = r.boundary.spline_area;
    s.mesh_area_mm2 = r.boundary.mesh_area;
    s.area_rel_error = r.boundary.area_rel_error;
    let q = check_quad(&r.mesh, &params.structured.quality)?;
    mesh::plausible::check_finite_quality(q.min_scaled_jacobian, q.max_aspect_ratio)?;
    quality_fields(&mut s, &q);
    Ok((r.mesh, s))
}

/// `nx` and `ny` (from `--nx` / `--ny` or `[mesh]` of `--params`) within
/// 1..=[`MAX_MESH_SEGMENTS`](crate::config::MAX_MESH_SEGMENTS), checked
/// before any work.
pub fn check_segments(nx: usize, ny: usize) -> Result<()> {
    let max = crate::config::MAX_MESH_SEGMENTS;
    if !(1..=max).contains(&nx) || !(1..=max).contains(&ny) {
        return Err(Error::Argument {
            name: "--nx/--ny".into(),
            value: format!("{nx}/{ny}"),
            reason: format!(
                "segments per side must be in 1..={max} (elements along the contact surface / along each side)"
            ),
        });
    }
    Ok(())
}

/// Build the 2D mesh and its summary from the job's contour file or block.
pub fn build_mesh(job: &MeshJob) -> Result<(QuadMesh, MeshSummary)> {
    let (nx, ny) = (job.params.seed.nx, job.params.seed.ny);
    check_segments(nx, ny)?;
    match (&job.contour, job.block) {
        (Some(path), None) => {
            let c = read_contour_csv(path)?;
            contour_mesh(&c, &job.params, job.leading)
                .map_err(|e| Error::context(path.display().to_string(), e))
        }
        (None, Some([l, h])) => {
            for (name, v) in [("--block length", l), ("--block height", h)] {
                if !(v > 0.0 && v.is_finite()) {
                    return Err(Error::Argument {
                        name: name.into(),
                        value: v.to_string(),
                        reason: "must be a positive length in mm".into(),
                    });
                }
            }
            mesh::plausible::check_block_size(l, h)?;
            let (m, choice) = block_mesh(l, h, nx, ny, job.leading)?;
            let area = m.area();
            let mut s = summary("block", &m, choice);
            s.region_area_mm2 = l * h;
            s.mesh_area_mm2 = area;
            s.area_rel_error = (area - l * h) / (l * h);
            let q = check_quad(&m, &job.params.structured.quality)?;
            mesh::plausible::check_finite_quality(q.min_scaled_jacobian, q.max_aspect_ratio)?;
            quality_fields(&mut s, &q);
            Ok((m, s))
        }
        _ => Err(Error::Argument {
            name: "CONTOUR / --block".into(),
            value: String::new(),
            reason: "give either a contour CSV or --block LENGTHxHEIGHT (mm)".into(),
        }),
    }
}

/// Write the mesh files of `m` (extruded to `(width mm, layers)` if given)
/// and `mesh.json` into `out` through a staged folder; returns the summary
/// (of the hex mesh when extruded).
pub fn write_mesh(
    out: &Path,
    m: &QuadMesh,
    mut s: MeshSummary,
    extrusion: Option<(f64, usize)>,
    params: &MeshParams,
) -> Result<MeshSummary> {
    let out = OutDir::new(out)?;
    match extrusion {
        None => {
            out.write("mesh.vtu", mesh::write_vtu(m))?;
            out.write("mesh.inp", mesh::write_inp(m))?;
            out.write("mesh.msh", mesh::write_msh(m))?;
        }
        Some((w, nz)) => {
            let h = extrude(m, w, nz)?;
            let q = check_hex(&h, &params.structured.quality)?;
            quality_fields(&mut s, &q);
            s.dim = 3;
            s.element_type = "C3D8".into();
            s.nodes = h.nodes.len();
            s.elements = h.elements.len();
            s.nz = Some(nz);
            s.node_sets = h.node_sets.sizes();
            out.write("mesh.vtu", mesh::write_vtu_hex(&h))?;
            out.write("mesh.inp", mesh::write_inp_hex(&h))?;
            out.write("mesh.msh", mesh::write_msh_hex(&h))?;
        }
    }
    out.write_json("mesh.json", &s)?;
    out.commit()?;
    Ok(s)
}

/// Run `treadwear mesh`: build, check, export; nothing is written on error.
pub fn run_mesh(job: &MeshJob) -> Result<MeshSummary> {
    let (m, s) = build_mesh(job)?;
    write_mesh(&job.out, &m, s, job.extrude, &job.params)
}
