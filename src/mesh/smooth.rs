//! Elliptic smoothing of a structured quad grid with a fixed-node mask: the
//! interior of a new mesh ([`super::structured_mesh`]) and, after boundary
//! nodes moved (re-meshing, Sec. 2.4.2), the interior of a worn mesh.
//!
//! Winslow smoothing (default; Laplace is the option with `beta = 0`,
//! `alpha = gamma = 1`): successive over-relaxation sweeps (omega = 1.8;
//! plain Gauss-Seidel needs ~5x more sweeps on a 54 x 19 grid) of
//! `alpha x_{xi xi} - 2 beta x_{xi eta} + gamma x_{eta eta} = 0`,
//! `alpha = |x_eta|^2, beta = x_xi . x_eta, gamma = |x_xi|^2`, which keeps
//! grid lines from folding on concave boundaries (a Laplace smoother can).
//! Only nodes of the grid interior that the mask leaves free move; grid
//! boundary nodes never move here (their stencil is incomplete).

use super::sets::Grid;
use super::{MeshError, QuadMesh};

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

/// Parameters of [`smooth_interior`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SmoothParams {
    pub smoother: Smoother,
    /// Maximum sweeps.
    pub max_iterations: usize,
    /// Stop when no node moves more than `tolerance` x the mean element size.
    pub tolerance: f64,
    /// Over-relaxation factor of the sweeps (1 = Gauss-Seidel; 1 < omega < 2 SOR).
    pub omega: f64,
}

impl Default for SmoothParams {
    fn default() -> Self {
        SmoothParams {
            smoother: Smoother::Winslow,
            max_iterations: 400,
            tolerance: 1e-4,
            omega: 1.8,
        }
    }
}

/// One SOR sweep over the free interior nodes of `p`; returns the largest
/// node move.
fn sweep(p: &mut [[f64; 2]], grid: Grid, fixed: &[bool], params: &SmoothParams) -> f64 {
    let Grid { nx, ny } = grid;
    let id = |i: usize, j: usize| j * (nx + 1) + i;
    let winslow = params.smoother == Smoother::Winslow;
    let mut max_move: f64 = 0.0;
    for j in 1..ny {
        for i in 1..nx {
            if fixed[id(i, j)] {
                continue;
            }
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
                let gs =
                    (alpha * (e[d] + w[d]) + gamma * (n[d] + s[d]) - 0.5 * beta * cross[d]) / den;
                v[d] = old[d] + params.omega * (gs - old[d]);
            }
            max_move = max_move.max((v[0] - old[0]).hypot(v[1] - old[1]));
            p[id(i, j)] = v;
        }
    }
    max_move
}

/// Smooth the nodes `p` of a structured grid (layout of
/// [`super::structured`]) until no node moves more than `tolerance` x the
/// mean element size `h` (or `max_iterations` sweeps). After sweep `it`
/// (0-based), `after_sweep(it, p)` may move further nodes (the mesher slides
/// the side nodes on the spline) and returns the largest of those moves,
/// which counts towards convergence. Returns the sweeps done (0 for
/// [`Smoother::None`] or a grid without interior nodes).
pub(crate) fn smooth_grid(
    p: &mut [[f64; 2]],
    grid: Grid,
    fixed: &[bool],
    h: f64,
    params: &SmoothParams,
    mut after_sweep: impl FnMut(usize, &mut [[f64; 2]]) -> f64,
) -> usize {
    let mut iterations = 0;
    if params.smoother == Smoother::None || grid.nx < 2 || grid.ny < 2 {
        return iterations;
    }
    for it in 0..params.max_iterations {
        iterations = it + 1;
        let moved = sweep(p, grid, fixed, params);
        let max_move = moved.max(after_sweep(it, p));
        if max_move < params.tolerance * h {
            break;
        }
    }
    iterations
}

/// Smooth the interior of a structured mesh in place: every node with
/// `fixed[n] == false` that is not on the grid boundary moves (see the
/// module doc). Re-meshing moves the boundary nodes first and calls this for
/// the interior. Returns the sweeps done; errors when the mesh carries no
/// structured grid or the mask does not match its nodes.
pub fn smooth_interior(
    mesh: &mut QuadMesh,
    fixed: &[bool],
    params: &SmoothParams,
) -> Result<usize, MeshError> {
    let grid = mesh.grid.ok_or_else(|| MeshError::Param {
        name: "mesh",
        value: format!("{} nodes, no grid size", mesh.nodes.len()),
        reason: "the interior smoother needs a structured mesh (nx, ny)".into(),
    })?;
    let n = (grid.nx + 1) * (grid.ny + 1);
    if mesh.nodes.len() != n || fixed.len() != n {
        return Err(MeshError::Param {
            name: "fixed",
            value: format!("{} flags, {} nodes", fixed.len(), mesh.nodes.len()),
            reason: format!(
                "a {} x {} grid has {n} nodes, one flag each",
                grid.nx, grid.ny
            ),
        });
    }
    let h = (mesh.area().abs() / (grid.nx * grid.ny) as f64).sqrt();
    Ok(smooth_grid(
        &mut mesh.nodes,
        grid,
        fixed,
        h,
        params,
        |_, _| 0.0,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Goal: a distorted interior of a rectangle returns to the uniform
    /// grid (the Winslow and Laplace solution on a rectangle); a fixed node
    /// stays where it is. Tolerance: 1e-6 mm after sweeping until no node
    /// moves more than 1e-10 h.
    #[test]
    fn distorted_rectangle_interior_returns_to_the_uniform_grid() {
        let exact = QuadMesh::rectangle(30.0, 10.0, 6, 4);
        for smoother in [Smoother::Laplace, Smoother::Winslow] {
            let mut m = exact.clone();
            for (k, p) in m.nodes.iter_mut().enumerate() {
                let (i, j) = (k % 7, k / 7);
                if (1..6).contains(&i) && (1..4).contains(&j) {
                    p[0] += 0.8 * ((k as f64) * 1.3).sin();
                    p[1] += 0.6 * ((k as f64) * 0.7).cos();
                }
            }
            // One interior node is held at its place in the uniform grid.
            let pinned = 2 * 7 + 3;
            m.nodes[pinned] = exact.nodes[pinned];
            let mut fixed = vec![false; m.nodes.len()];
            fixed[pinned] = true;
            let params = SmoothParams {
                smoother,
                max_iterations: 5000,
                tolerance: 1e-10,
                omega: 1.5,
            };
            let sweeps = smooth_interior(&mut m, &fixed, &params).unwrap();
            assert!(sweeps > 1 && sweeps < 5000, "{smoother:?}: {sweeps}");
            assert_eq!(m.nodes[pinned], exact.nodes[pinned]);
            for (k, (a, b)) in m.nodes.iter().zip(&exact.nodes).enumerate() {
                assert!(
                    (a[0] - b[0]).hypot(a[1] - b[1]) < 1e-6,
                    "{smoother:?} node {k}: {a:?} vs {b:?}"
                );
            }
        }
        let mut m = exact.clone();
        m.grid = None;
        assert!(smooth_interior(&mut m, &[false; 35], &SmoothParams::default()).is_err());
        let mut m = exact.clone();
        assert!(smooth_interior(&mut m, &[false; 3], &SmoothParams::default()).is_err());
    }
}
