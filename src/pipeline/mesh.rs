//! Files <-> the contour -> mesh stage: read `contour.csv`, mesh, write
//! `mesh.vtu`, `mesh.inp`, `mesh.msh`, `mesh.json` through a staged folder.

use crate::error::{Error, Result};
use crate::geometry::orient::{self, LeadingChoice, LeadingOption, OrientParams, Side};
use crate::geometry::{segments_cross, Contour, MIN_CONTOUR_POINTS};
use crate::io::{CsvTable, OutDir};
use crate::mesh::{
    self, check_hex, check_quad, extrude, mesh_contour, MeshParams, QuadMesh, Quality,
};
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// Parse contour CSV text (header `x_mm,y_mm`, one closed polyline in mm).
/// Consecutive duplicate points are dropped; the result is counter-clockwise.
/// Errors name the file and line: missing columns, non-numbers, NaN, too few
/// points, crossing segments.
pub fn parse_contour_csv(text: &str, file: &Path) -> Result<Contour> {
    let t = CsvTable::parse(text, file)?;
    let (cx, cy) = (t.column("x_mm")?, t.column("y_mm")?);
    let mut pts: Vec<[f64; 2]> = Vec::with_capacity(t.rows.len());
    let mut lines: Vec<usize> = Vec::with_capacity(t.rows.len());
    for (line, cells) in &t.rows {
        let p = [
            t.parse_f64(*line, "x_mm", &cells[cx])?,
            t.parse_f64(*line, "y_mm", &cells[cy])?,
        ];
        if pts.last() != Some(&p) {
            pts.push(p);
            lines.push(*line);
        }
    }
    while pts.len() > 1 && pts.first() == pts.last() {
        pts.pop();
        lines.pop();
    }
    if pts.len() < MIN_CONTOUR_POINTS {
        return Err(Error::csv(
            file,
            t.rows.last().map_or(1, |r| r.0),
            "*",
            format!(
                "the contour has {} distinct points, at least {MIN_CONTOUR_POINTS} are needed",
                pts.len()
            ),
        ));
    }
    if let Some((i, j, at)) = segments_cross(&pts) {
        let m = pts.len();
        return Err(Error::csv(
            file,
            lines[i],
            "*",
            format!(
                "the contour crosses itself at ({:.4}, {:.4}) mm: the segment from line {} to line {} crosses the segment from line {} to line {}",
                at[0],
                at[1],
                lines[i],
                lines[(i + 1) % m],
                lines[j],
                lines[(j + 1) % m]
            ),
        ));
    }
    Ok(Contour::new(pts))
}

/// Read `contour.csv` (see [`parse_contour_csv`]).
pub fn read_contour_csv(path: &Path) -> Result<Contour> {
    let text = crate::io::read_text(path)?;
    parse_contour_csv(&text, path)
}

/// Contour CSV text (`x_mm,y_mm`, full round-trip precision).
pub fn write_contour_csv(c: &Contour) -> String {
    let mut s = String::from("x_mm,y_mm\n");
    for p in &c.points {
        let _ = writeln!(s, "{},{}", p[0], p[1]);
    }
    s
}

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

/// Resolve `--leading` for `contour` (detection for `auto`; for an explicit
/// side the measurement is kept only to note a disagreement).
pub fn leading_choice(contour: &Contour, option: LeadingOption) -> Result<LeadingChoice> {
    let d = orient::detect(contour, &OrientParams::default());
    let d = match option {
        LeadingOption::Auto => Some(d?),
        _ => d.ok(),
    };
    Ok(orient::choose(option, d.as_ref()))
}

fn quality_fields(s: &mut MeshSummary, q: &Quality) {
    s.min_scaled_jacobian = q.min_scaled_jacobian;
    s.max_aspect_ratio = q.max_aspect_ratio;
    s.min_angle_deg = q.min_angle_deg;
    s.max_angle_deg = q.max_angle_deg;
}

/// Build the 2D mesh and its summary (no files).
pub fn build_mesh(job: &MeshJob) -> Result<(QuadMesh, MeshSummary)> {
    let (nx, ny) = (job.params.seed.nx, job.params.seed.ny);
    let (mut m, mut s) = match (&job.contour, job.block) {
        (Some(path), None) => {
            let c = read_contour_csv(path)?;
            let leading = leading_choice(&c, job.leading)?;
            let r = mesh_contour(&c, &job.params)
                .map_err(|e| Error::context(path.display().to_string(), e))?;
            let s = MeshSummary {
                source: "contour".into(),
                dim: 2,
                element_type: "CPE4".into(),
                nodes: r.mesh.nodes.len(),
                elements: r.mesh.elements.len(),
                nx,
                ny,
                nz: None,
                min_scaled_jacobian: 0.0,
                max_aspect_ratio: 0.0,
                min_angle_deg: 0.0,
                max_angle_deg: 0.0,
                spline_max_dev_mm: r.fit.max_dev_mm,
                spline_rms_dev_mm: r.fit.rms_dev_mm,
                smoothing_mm2: Some(r.fit.smoothing),
                sigma_mm: Some(r.fit.sigma_mm),
                spline_knots: Some(r.fit.knots),
                boundary_max_dev_mm: r.boundary.max_node_dev_mm,
                region_area_mm2: r.boundary.spline_area,
                mesh_area_mm2: r.boundary.mesh_area,
                area_rel_error: r.boundary.area_rel_error,
                node_sets: Default::default(),
                leading,
            };
            (r.mesh, s)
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
            if !(1..=2000).contains(&nx) || !(1..=2000).contains(&ny) {
                return Err(Error::Argument {
                    name: "--nx/--ny".into(),
                    value: format!("{nx}/{ny}"),
                    reason: "segments per side must be in 1..=2000".into(),
                });
            }
            let m = QuadMesh::rectangle(l, h, nx, ny);
            let area = m.area();
            let outline = Contour::new(vec![[0.0, 0.0], [0.0, -h], [l, -h], [l, 0.0]]);
            let leading = leading_choice(&outline, job.leading)?;
            let s = MeshSummary {
                source: "block".into(),
                dim: 2,
                element_type: "CPE4".into(),
                nodes: m.nodes.len(),
                elements: m.elements.len(),
                nx,
                ny,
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
                region_area_mm2: l * h,
                mesh_area_mm2: area,
                area_rel_error: (area - l * h) / (l * h),
                node_sets: Default::default(),
                leading,
            };
            (m, s)
        }
        _ => {
            return Err(Error::Argument {
                name: "CONTOUR / --block".into(),
                value: String::new(),
                reason: "give either a contour CSV or --block LENGTHxHEIGHT (mm)".into(),
            })
        }
    };
    // The mesh is built with `leading` at min x; name the sets by the choice.
    if s.leading.side == Side::MaxX {
        m.swap_leading_trailing();
    }
    let q = check_quad(&m, &job.params.structured.quality)?;
    quality_fields(&mut s, &q);
    s.node_sets = m
        .node_sets
        .iter()
        .map(|(k, v)| (k.clone(), v.len()))
        .collect();
    Ok((m, s))
}

/// Run `treadwear mesh`: build, check, export; nothing is written on error.
pub fn run_mesh(job: &MeshJob) -> Result<MeshSummary> {
    let (m, mut s) = build_mesh(job)?;
    let out = OutDir::new(&job.out)?;
    match job.extrude {
        None => {
            out.write("mesh.vtu", mesh::write_vtu(&m))?;
            out.write("mesh.inp", mesh::write_inp(&m))?;
            out.write("mesh.msh", mesh::write_msh(&m))?;
        }
        Some((w, nz)) => {
            let h = extrude(&m, w, nz)?;
            let q = check_hex(&h, &job.params.structured.quality)?;
            quality_fields(&mut s, &q);
            s.dim = 3;
            s.element_type = "C3D8".into();
            s.nodes = h.nodes.len();
            s.elements = h.elements.len();
            s.nz = Some(nz);
            s.node_sets = h
                .node_sets
                .iter()
                .map(|(k, v)| (k.clone(), v.len()))
                .collect();
            out.write("mesh.vtu", mesh::write_vtu_hex(&h))?;
            out.write("mesh.inp", mesh::write_inp_hex(&h))?;
            out.write("mesh.msh", mesh::write_msh_hex(&h))?;
        }
    }
    out.write_json("mesh.json", &s)?;
    out.commit()?;
    Ok(s)
}
