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
//! 2. Winslow smoothing (default; Laplace is the option with `beta = 0`,
//!    `alpha = gamma = 1`): successive over-relaxation sweeps (omega = 1.8;
//!    plain Gauss-Seidel needs ~5x more sweeps on a 54 x 19 grid) of
//!    `alpha x_{xi xi} - 2 beta x_{xi eta} + gamma x_{eta eta} = 0`,
//!    `alpha = |x_eta|^2, beta = x_xi . x_eta, gamma = |x_xi|^2`, which keeps
//!    grid lines from folding on concave boundaries (a Laplace smoother can).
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

use super::quality::{check_quad, quad_quality, Quality, QualityParams};
use super::{MeshError, QuadMesh};
use crate::geometry::{BSpline, EdgeSeed};
use std::collections::BTreeMap;

/// Interior smoother.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Smoother {
    /// Coons interpolation only.
    None,
    /// Laplace (equipotential on the computational grid).
    Laplace,
    /// Winslow (inverse Laplace, default).
    Winslow,
}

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
        StructuredParams {
            smoother: Smoother::Winslow,
            max_iterations: 400,
            tolerance: 1e-4,
            omega: 1.8,
            slide_sides: true,
            quality: QualityParams::default(),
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

/// Node sets of a structured `nx` x `ny` grid (ids as in the module doc).
pub fn structured_sets(nx: usize, ny: usize) -> BTreeMap<String, Vec<usize>> {
    let id = |i: usize, j: usize| j * (nx + 1) + i;
    let mut sets = BTreeMap::new();
    sets.insert(
        "top".to_string(),
        (0..=nx).map(|i| id(i, ny)).collect::<Vec<_>>(),
    );
    sets.insert("bottom".to_string(), (0..=nx).map(|i| id(i, 0)).collect());
    sets.insert("leading".to_string(), (0..=ny).map(|j| id(0, j)).collect());
    sets.insert(
        "trailing".to_string(),
        (0..=ny).map(|j| id(nx, j)).collect(),
    );
    let mut free: Vec<usize> = (0..=nx).map(|i| id(i, 0)).collect();
    for j in 1..ny {
        free.push(id(0, j));
        free.push(id(nx, j));
    }
    sets.insert("free".to_string(), free);
    for v in sets.values_mut() {
        v.sort_unstable();
    }
    sets
}

fn elements(nx: usize, ny: usize) -> Vec<[usize; 4]> {
    let id = |i: usize, j: usize| j * (nx + 1) + i;
    let mut el = Vec::with_capacity(nx * ny);
    for j in 0..ny {
        for i in 0..nx {
            el.push([id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    el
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
    let start = coons(spline, seed, nx, ny);
    let els = elements(nx, ny);
    let sets = structured_sets(nx, ny);
    let coons_mesh = QuadMesh {
        nodes: start.clone(),
        elements: els.clone(),
        node_sets: sets.clone(),
    };
    let mut p = start;
    let mut seed_out = seed.clone();
    let mut iterations = 0;
    if params.smoother != Smoother::None && nx >= 2 && ny >= 2 {
        let h = (coons_mesh.area().abs() / (nx * ny) as f64).sqrt();
        let winslow = params.smoother == Smoother::Winslow;
        for it in 0..params.max_iterations {
            iterations = it + 1;
            let mut max_move: f64 = 0.0;
            for j in 1..ny {
                for i in 1..nx {
                    let e = p[id(i + 1, j)];
                    let w = p[id(i - 1, j)];
                    let n = p[id(i, j + 1)];
                    let s = p[id(i, j - 1)];
                    let (alpha, beta, gamma, cross) = if winslow {
                        let xe = [0.5 * (e[0] - w[0]), 0.5 * (e[1] - w[1])];
                        let xn = [0.5 * (n[0] - s[0]), 0.5 * (n[1] - s[1])];
                        let ne = p[id(i + 1, j + 1)];
                        let se = p[id(i + 1, j - 1)];
                        let nw = p[id(i - 1, j + 1)];
                        let sw = p[id(i - 1, j - 1)];
                        (
                            xn[0] * xn[0] + xn[1] * xn[1],
                            xe[0] * xn[0] + xe[1] * xn[1],
                            xe[0] * xe[0] + xe[1] * xe[1],
                            [ne[0] - se[0] - nw[0] + sw[0], ne[1] - se[1] - nw[1] + sw[1]],
                        )
                    } else {
                        (1.0, 0.0, 1.0, [0.0, 0.0])
                    };
                    let den = 2.0 * (alpha + gamma);
                    if den.is_nan() || den <= 0.0 {
                        continue;
                    }
                    let old = p[id(i, j)];
                    let mut v = [0.0; 2];
                    for d in 0..2 {
                        let gs = (alpha * (e[d] + w[d]) + gamma * (n[d] + s[d])
                            - 0.5 * beta * cross[d])
                            / den;
                        v[d] = old[d] + params.omega * (gs - old[d]);
                    }
                    max_move = max_move.max((v[0] - old[0]).hypot(v[1] - old[1]));
                    p[id(i, j)] = v;
                }
            }
            // On a noisy spline the foot-point projection of a side node can
            // cycle between neighbouring local minima, so the sweeps never
            // meet the tolerance; the sides stop sliding after
            // `SLIDE_SWEEPS` sweeps (converging grids finish well before:
            // 45-57 sweeps on the benchmark contours) and the interior then
            // converges with them fixed.
            if params.slide_sides && it < SLIDE_SWEEPS {
                let before: Vec<[f64; 2]> =
                    (1..ny).flat_map(|j| [p[id(0, j)], p[id(nx, j)]]).collect();
                let l = slide(spline, &mut seed_out.leading, &seed.leading, |j| {
                    p[id(1, j)]
                });
                let r = slide(spline, &mut seed_out.trailing, &seed.trailing, |j| {
                    p[id(nx - 1, j)]
                });
                for j in 1..ny {
                    p[id(0, j)] = l[j - 1];
                    p[id(nx, j)] = r[j - 1];
                }
                for (k, j) in (1..ny).enumerate() {
                    let (a, b) = (before[2 * k], before[2 * k + 1]);
                    let (pa, pb) = (p[id(0, j)], p[id(nx, j)]);
                    max_move = max_move
                        .max((pa[0] - a[0]).hypot(pa[1] - a[1]))
                        .max((pb[0] - b[0]).hypot(pb[1] - b[1]));
                }
            }
            if max_move < params.tolerance * h {
                break;
            }
        }
    }
    let smoothed = QuadMesh {
        nodes: p,
        elements: els,
        node_sets: sets,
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
