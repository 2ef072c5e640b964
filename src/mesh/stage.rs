//! The contour -> mesh stage: smoothing spline, corners and edge seed,
//! structured mesh, and the figures that say how well the mesh follows the
//! smoothed contour.
//!
//! Area figures (what is compared). The mesh has straight edges, so its area
//! is the area of the polygon through its boundary nodes. The boundary nodes
//! lie on the spline, so the mesh area differs from the area enclosed by the
//! spline by the circular segments between each boundary edge (chord) and
//! its spline arc ("chord area", `sum (integral_arc - chord) (x dy - y dx)/2`).
//! We report (i) `area_rel_error = (A_mesh - A_spline) / A_spline`, the
//! acceptance figure (<= 0.1 % at the paper's densities), and (ii)
//! `tiling_error = A_mesh + chord_area - A_spline`, which is zero up to
//! round-off when the elements tile the region exactly (no gaps, no overlaps).

use super::structured::{boundary_loop, structured_mesh, StructuredParams};
use super::{QuadMesh, Quality, Smoother};
use crate::geometry::orient::{decide, LeadingChoice, LeadingOption};
use crate::geometry::{
    fit_smoothing_spline, seed_edges, Contour, EdgeSeed, GeometryError, SeedParams,
    SmoothingParams, SplineFit,
};

/// Parameters of the contour -> mesh stage.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MeshParams {
    pub smoothing: SmoothingParams,
    pub seed: SeedParams,
    pub structured: StructuredParams,
}

/// How the mesh boundary follows the spline.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct BoundaryFit {
    /// Largest distance of a boundary node from the spline, mm.
    pub max_node_dev_mm: f64,
    /// Area enclosed by the spline, mm^2.
    pub spline_area: f64,
    /// Mesh area (straight edges), mm^2.
    pub mesh_area: f64,
    /// Area between the spline arcs and the boundary edges, mm^2 (>= 0 where convex).
    pub chord_area: f64,
    /// `(mesh_area - spline_area) / spline_area`.
    pub area_rel_error: f64,
    /// `mesh_area + chord_area - spline_area`, mm^2.
    pub tiling_error: f64,
}

/// Result of [`mesh_contour`].
#[derive(Debug, Clone)]
pub struct ContourMesh {
    pub fit: SplineFit,
    /// Final edge seed (after the side nodes slid).
    pub seed: EdgeSeed,
    pub mesh: QuadMesh,
    pub quality: Quality,
    pub boundary: BoundaryFit,
    pub smoother_used: Smoother,
    pub iterations: usize,
}

/// Boundary figures of a structured mesh on a spline (see the module doc).
pub fn boundary_fit(
    spline: &crate::geometry::BSpline,
    seed: &EdgeSeed,
    mesh: &QuadMesh,
) -> BoundaryFit {
    let lp = boundary_loop(seed);
    let mut max_dev: f64 = 0.0;
    let mut chord = 0.0;
    for k in 0..lp.len() {
        let (ta, na) = lp[k];
        let (mut tb, nb) = lp[(k + 1) % lp.len()];
        if k + 1 == lp.len() {
            tb += 1.0;
        }
        let (_, d) = spline.project_from(mesh.nodes[na], ta);
        max_dev = max_dev.max(d);
        let (a, b) = (mesh.nodes[na], mesh.nodes[nb]);
        chord += spline.green_integral(ta, tb) - 0.5 * (a[0] * b[1] - b[0] * a[1]);
    }
    let spline_area = spline.signed_area();
    let mesh_area = mesh.area();
    BoundaryFit {
        max_node_dev_mm: max_dev,
        spline_area,
        mesh_area,
        chord_area: chord,
        area_rel_error: (mesh_area - spline_area) / spline_area,
        tiling_error: mesh_area + chord - spline_area,
    }
}

/// Contour -> smoothed spline -> edge seed -> structured quad mesh.
pub fn mesh_contour(contour: &Contour, params: &MeshParams) -> crate::Result<ContourMesh> {
    let fit = fit_smoothing_spline(contour, &params.smoothing)?;
    let seed = seed_edges(&fit.spline, &params.seed)?;
    let sm = structured_mesh(&fit.spline, &seed, &params.structured)?;
    let boundary = boundary_fit(&fit.spline, &sm.seed, &sm.mesh);
    Ok(ContourMesh {
        fit,
        seed: sm.seed,
        mesh: sm.mesh,
        quality: sm.quality,
        boundary,
        smoother_used: sm.smoother_used,
        iterations: sm.iterations,
    })
}

/// The mesh stage with its leading edge: decide the leading edge on the
/// contour ([`decide`]: the one decision of the sliding direction), mesh it
/// ([`mesh_contour`], `leading` at min x) and put the node set `leading` on
/// the chosen side, so the mesh carries the decision to the solver.
pub fn mesh_oriented(
    contour: &Contour,
    params: &MeshParams,
    leading: LeadingOption,
) -> crate::Result<(ContourMesh, LeadingChoice)> {
    let choice = decide(contour, leading)?;
    let mut r = mesh_contour(contour, params)?;
    r.mesh.orient(choice.side);
    Ok((r, choice))
}

/// The unworn block `[0, length] x [-height, 0]` as a structured `nx` x
/// `ny` mesh ([`QuadMesh::rectangle`]) with the leading edge decided on its
/// outline ([`decide`]; a rectangle is symmetric, so `auto` gives min x).
pub fn block_mesh(
    length: f64,
    height: f64,
    nx: usize,
    ny: usize,
    leading: LeadingOption,
) -> Result<(QuadMesh, LeadingChoice), GeometryError> {
    let outline = Contour::new(vec![
        [0.0, 0.0],
        [0.0, -height],
        [length, -height],
        [length, 0.0],
    ]);
    let choice = decide(&outline, leading)?;
    let mut m = QuadMesh::rectangle(length, height, nx, ny);
    m.orient(choice.side);
    Ok((m, choice))
}
