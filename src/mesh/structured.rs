//! Structured quad mesh of the block region from an edge seed (Section
//! 2.5.2, Fig. 12): transfinite (Coons) interpolation of the four seeded sides,
//! then elliptic smoothing with the side nodes sliding on the spline.
//!
//! Grid: node `(i, j)`, `i = 0..=nx` along the block (leading -> trailing),
//! `j = 0..=ny` upwards (contact surface -> top), id `j (nx + 1) + i`;
//! element `(i, j)` = `[(i,j), (i+1,j), (i+1,j+1), (i,j+1)]`, counter-clockwise,
//! id `j nx + i` (the layout of [`QuadMesh::rectangle`]).
//!
//! 1. Discrete Coons patch (bilinearly blended transfinite interpolation),
//!    `xi = i/nx`, `eta = j/ny`:
//!    `x(i,j) = (1-eta) B_i + eta T_i + (1-xi) L_j + xi R_j
//!             - [(1-xi)(1-eta) B_0 + xi(1-eta) B_nx + (1-xi) eta T_0 + xi eta T_nx]`.
//! 2. Winslow smoothing of the interior ([`super::smooth`], the interior
//!    smoother re-meshing uses too, here with no node fixed).
//!    After each sweep the leading/trailing side nodes slide along the spline
//!    towards the foot point of their inner neighbour (orthogonal grid lines
//!    at the free sides), half-way blended with their seeded position (so the
//!    side grading of `geometry::seed` stays), within the middle half of their
//!    neighbours' interval. The node next to each bottom corner does not
//!    slide: with the first contact node it sets the corner element's angle,
//!    bounded by the seed (Sec. 2.5.2, Fig. 12; `SeedParams::max_corner_angle_deg`).
//!    The contact surface and the top keep their equidistant seed (the
//!    paper's d = l/25, Fig. 11b), which the FE contact uses.
//! 3. The smoothed grid is kept unless its minimum scaled Jacobian is below
//!    that of the Coons grid (then the Coons grid is used); the result must
//!    pass [`check_quad`].
//!
//! Boundary nodes are points of the spline, so they lie on the smoothed
//! contour up to round-off.

use super::quad::grid_elements;
use super::quality::{check_quad, quad_quality, Quality, QualityParams};
use super::sets::{Grid, NodeSets};
use super::smooth::{smooth_grid, SmoothParams, Smoother};
use super::{MeshError, QuadMesh};
use crate::geometry::{BSpline, EdgeSeed};

/// Parameters of the structured mesher.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StructuredParams {
    pub smoother: Smoother,
    /// Maximum Gauss-Seidel sweeps.
    pub max_iterations: usize,
    /// Stop when no node moves more than `tolerance` x the mean element size.
    pub tolerance: f64,
    /// Over-relaxation factor of the sweeps (1 = Gauss-Seidel; 1 < omega < 2 SOR).
    pub omega: f64,
    /// Let the leading/trailing side nodes slide on the spline.
    pub slide_sides: bool,
    /// Acceptance limits.
    pub quality: QualityParams,
}

impl Default for StructuredParams {
    fn default() -> Self {
        let s = SmoothParams::default();
        StructuredParams {
            smoother: s.smoother,
            max_iterations: s.max_iterations,
            tolerance: s.tolerance,
            omega: s.omega,
            slide_sides: true,
            quality: QualityParams::default(),
        }
    }
}

impl StructuredParams {
    /// The interior smoother's part.
    pub fn smooth(&self) -> SmoothParams {
        SmoothParams {
            smoother: self.smoother,
            max_iterations: self.max_iterations,
            tolerance: self.tolerance,
            omega: self.omega,
        }
    }
}

/// A structured mesh with its final seed (side parameters after sliding).
#[derive(Debug, Clone)]
pub struct StructuredMesh {
    pub mesh: QuadMesh,
    pub seed: EdgeSeed,
    pub quality: Quality,
    /// Gauss-Seidel sweeps done.
    pub iterations: usize,
    /// Which grid was kept.
    pub smoother_used: Smoother,
}

/// Coons patch of the seeded sides.
fn coons(spline: &BSpline, seed: &EdgeSeed, nx: usize, ny: usize) -> Vec<[f64; 2]> {
    let b: Vec<[f64; 2]> = seed.bottom.iter().map(|&t| spline.eval(t)).collect();
    let tp: Vec<[f64; 2]> = seed.top.iter().map(|&t| spline.eval(t)).collect();
    let l: Vec<[f64; 2]> = seed.leading.iter().map(|&t| spline.eval(t)).collect();
    let r: Vec<[f64; 2]> = seed.trailing.iter().map(|&t| spline.eval(t)).collect();
    let mut p = vec![[0.0; 2]; (nx + 1) * (ny + 1)];
    for j in 0..=ny {
        let eta = j as f64 / ny as f64;
        for i in 0..=nx {
            let xi = i as f64 / nx as f64;
            let v = if j == 0 {
                b[i]
            } else if j == ny {
                tp[i]
            } else if i == 0 {
                l[j]
            } else if i == nx {
                r[j]
            } else {
                let mut v = [0.0; 2];
                for d in 0..2 {
                    v[d] = (1.0 - eta) * b[i][d]
                        + eta * tp[i][d]
                        + (1.0 - xi) * l[j][d]
                        + xi * r[j][d]
                        - ((1.0 - xi) * (1.0 - eta) * b[0][d]
                            + xi * (1.0 - eta) * b[nx][d]
                            + (1.0 - xi) * eta * tp[0][d]
                            + xi * eta * tp[nx][d]);
                }
                v
            };
            p[j * (nx + 1) + i] = v;
        }
    }
    p
}

/// Slide the interior nodes `j = 2 .. ny-1` of one side (`params`) towards
/// the foot points of their inner neighbours `inner(j)`, blended half-way
/// with their seeded parameters `seeded[j]` (so the grading of the seed is
/// kept) and kept within the middle half of their neighbours' interval.
/// Node 1, next to the bottom corner, stays: with the first contact node it
/// sets the corner element's angle (`geometry::seed`). Returns the positions
/// of nodes `1 .. ny-1`.
fn slide(
    spline: &BSpline,
    params: &mut [f64],
    seeded: &[f64],
    inner: impl Fn(usize) -> [f64; 2],
) -> Vec<[f64; 2]> {
    let ny = params.len() - 1;
    let mut moved = Vec::with_capacity(ny.saturating_sub(1));
    for j in 1..ny {
        if j > 1 {
            let (a, c) = (params[j - 1], params[j + 1]);
            let (lo, hi) = (a.min(c), a.max(c));
            // A few Newton steps per sweep: the foot point moves little
            // between sweeps and converges with the smoothing.
            let (foot, _) = spline.project_steps(inner(j), params[j], 4);
            let target = 0.5 * foot + 0.5 * seeded[j];
            let margin = 0.25 * (hi - lo);
            params[j] = target.clamp(lo + margin, hi - margin);
        }
        moved.push(spline.eval(params[j]));
    }
    moved
}

/// Sweeps during which the side nodes slide on the spline (see
/// [`structured_mesh`]).
pub const SLIDE_SWEEPS: usize = 80;

/// Build the structured mesh (see the module doc).
pub fn structured_mesh(
    spline: &BSpline,
    seed: &EdgeSeed,
    params: &StructuredParams,
) -> Result<StructuredMesh, MeshError> {
    let nx = seed.bottom.len() - 1;
    let ny = seed.leading.len() - 1;
    if nx < 1 || ny < 1 || seed.top.len() != nx + 1 || seed.trailing.len() != ny + 1 {
        return Err(MeshError::Param {
            name: "seed",
            value: format!(
                "bottom {}, top {}, leading {}, trailing {} nodes",
                seed.bottom.len(),
                seed.top.len(),
                seed.leading.len(),
                seed.trailing.len()
            ),
            reason: "opposite sides need equal node counts (>= 2)".into(),
        });
    }
    let id = |i: usize, j: usize| j * (nx + 1) + i;
    let grid = Grid { nx, ny };
    let start = coons(spline, seed, nx, ny);
    let coons_mesh = QuadMesh {
        nodes: start.clone(),
        elements: grid_elements(grid),
        node_sets: NodeSets::structured(grid),
        grid: Some(grid),
    };
    let mut p = start;
    let mut seed_out = seed.clone();
    let h = (coons_mesh.area().abs() / (nx * ny) as f64).sqrt();
    let free = vec![false; p.len()];
    // On a noisy spline the foot-point projection of a side node can cycle
    // between neighbouring local minima, so the sweeps never meet the
    // tolerance; the sides stop sliding after `SLIDE_SWEEPS` sweeps
    // (converging grids finish well before: 45-57 sweeps on the benchmark
    // contours) and the interior then converges with them fixed.
    let slide_sides = |it: usize, p: &mut [[f64; 2]]| -> f64 {
        if !(params.slide_sides && it < SLIDE_SWEEPS) {
            return 0.0;
        }
        let l = slide(spline, &mut seed_out.leading, &seed.leading, |j| {
            p[id(1, j)]
        });
        let r = slide(spline, &mut seed_out.trailing, &seed.trailing, |j| {
            p[id(nx - 1, j)]
        });
        let mut max_move: f64 = 0.0;
        for j in 1..ny {
            let (a, b) = (p[id(0, j)], p[id(nx, j)]);
            let (pa, pb) = (l[j - 1], r[j - 1]);
            max_move = max_move
                .max((pa[0] - a[0]).hypot(pa[1] - a[1]))
                .max((pb[0] - b[0]).hypot(pb[1] - b[1]));
            p[id(0, j)] = pa;
            p[id(nx, j)] = pb;
        }
        max_move
    };
    let iterations = smooth_grid(&mut p, grid, &free, h, &params.smooth(), slide_sides);
    let smoothed = QuadMesh {
        nodes: p,
        ..coons_mesh.clone()
    };
    let qs = quad_quality(&smoothed);
    let qc = quad_quality(&coons_mesh);
    let (mesh, seed_final, used) =
        if params.smoother == Smoother::None || qc.min_scaled_jacobian > qs.min_scaled_jacobian {
            (coons_mesh, seed.clone(), Smoother::None)
        } else {
            (smoothed, seed_out, params.smoother)
        };
    let quality = check_quad(&mesh, &params.quality)?;
    Ok(StructuredMesh {
        mesh,
        seed: seed_final,
        quality,
        iterations,
        smoother_used: used,
    })
}

/// Spline parameters of the boundary nodes in counter-clockwise order
/// starting at the bottom-left corner (unwrapped, increasing, each corner once),
/// with the mesh node id of each.
pub fn boundary_loop(seed: &EdgeSeed) -> Vec<(f64, usize)> {
    let nx = seed.bottom.len() - 1;
    let ny = seed.leading.len() - 1;
    let id = |i: usize, j: usize| j * (nx + 1) + i;
    let mut v = Vec::with_capacity(2 * (nx + ny));
    for i in 0..nx {
        v.push((seed.bottom[i], id(i, 0)));
    }
    for j in 0..ny {
        v.push((seed.trailing[j], id(nx, j)));
    }
    for i in (1..=nx).rev() {
        v.push((seed.top[i], id(i, ny)));
    }
    for j in (1..=ny).rev() {
        v.push((seed.leading[j], id(0, j)));
    }
    v
}
