//! Element quality: scaled Jacobian, aspect ratio, corner angles; a mesh that
//! fails the limits is an error naming the element.
//!
//! Definitions (as in the Verdict library):
//! - scaled Jacobian of a quad corner: `(e1 x e2) / (|e1| |e2|)` with `e1`, `e2`
//!   the edges leaving the corner counter-clockwise (= sine of the corner
//!   angle); of a hex corner: the determinant of its three unit edge vectors;
//!   the element value is the minimum over its corners (1 for a square/cube,
//!   <= 0 for an inverted element);
//! - aspect ratio: longest over shortest edge of the element;
//! - angles: interior corner angles of the quads (for hexes, of their faces).

use super::{HexMesh, MeshError, QuadMesh};

/// Limits of an acceptable mesh.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QualityParams {
    /// Smallest acceptable element scaled Jacobian (0 < value <= 1).
    pub min_scaled_jacobian: f64,
    /// Largest acceptable aspect ratio.
    pub max_aspect_ratio: f64,
}

impl Default for QualityParams {
    fn default() -> Self {
        QualityParams {
            min_scaled_jacobian: 0.2,
            max_aspect_ratio: 20.0,
        }
    }
}

/// Quality figures of a mesh.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Quality {
    pub elements: usize,
    pub min_scaled_jacobian: f64,
    /// Element with the smallest scaled Jacobian.
    pub worst_element: usize,
    pub max_aspect_ratio: f64,
    pub min_angle_deg: f64,
    pub max_angle_deg: f64,
}

fn sub2(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

/// Element figures `(scaled Jacobian, aspect ratio, min angle, max angle)`.
pub type Figures = (f64, f64, f64, f64);

/// Longest over shortest edge (infinite for a zero-length edge).
fn aspect_ratio(lmin: f64, lmax: f64) -> f64 {
    if lmin > 0.0 {
        lmax / lmin
    } else {
        f64::INFINITY
    }
}

/// Figures of every element `elements` (node ids into `nodes`) by `figures`.
fn per_element<const K: usize, P: Copy>(
    elements: &[[usize; K]],
    nodes: &[P],
    figures: fn([P; K]) -> Figures,
) -> Vec<Figures> {
    elements
        .iter()
        .map(|el| figures(el.map(|n| nodes[n])))
        .collect()
}

/// Scaled Jacobian, aspect ratio, min and max corner angle (deg) of a quad
/// with counter-clockwise corners `c`.
pub fn quad_figures(c: [[f64; 2]; 4]) -> Figures {
    let mut sj = f64::INFINITY;
    let (mut amin, mut amax) = (f64::INFINITY, f64::NEG_INFINITY);
    let (mut lmin, mut lmax) = (f64::INFINITY, 0.0_f64);
    for k in 0..4 {
        let e1 = sub2(c[(k + 1) % 4], c[k]);
        let e2 = sub2(c[(k + 3) % 4], c[k]);
        let (l1, l2) = (e1[0].hypot(e1[1]), e2[0].hypot(e2[1]));
        lmin = lmin.min(l1);
        lmax = lmax.max(l1);
        let cr = e1[0] * e2[1] - e1[1] * e2[0];
        let dot = e1[0] * e2[0] + e1[1] * e2[1];
        let s = if l1 > 0.0 && l2 > 0.0 {
            cr / (l1 * l2)
        } else {
            0.0
        };
        sj = sj.min(s);
        // Angle measured counter-clockwise from e1 to e2: in (0, 360).
        let mut a = cr.atan2(dot).to_degrees();
        if a < 0.0 {
            a += 360.0;
        }
        amin = amin.min(a);
        amax = amax.max(a);
    }
    (sj, aspect_ratio(lmin, lmax), amin, amax)
}

/// Per-element figures of a quad mesh.
pub(super) fn quad_elements(mesh: &QuadMesh) -> Vec<Figures> {
    per_element(&mesh.elements, &mesh.nodes, quad_figures)
}

/// Quality figures of a quad mesh (no limits applied).
pub fn quad_quality(mesh: &QuadMesh) -> Quality {
    reduce(&quad_elements(mesh))
}

fn limits(
    per_element: impl Iterator<Item = (f64, f64)>,
    params: &QualityParams,
) -> Result<(), MeshError> {
    let mut first_bad: Option<MeshError> = None;
    for (element, (sj, ar)) in per_element.enumerate() {
        if sj.is_nan() || sj <= 0.0 {
            return Err(MeshError::Inverted {
                element,
                scaled_jacobian: sj,
            });
        }
        if first_bad.is_none() {
            if sj < params.min_scaled_jacobian {
                first_bad = Some(MeshError::BadShape {
                    element,
                    scaled_jacobian: sj,
                    min_allowed: params.min_scaled_jacobian,
                });
            } else if ar.is_nan() || ar > params.max_aspect_ratio {
                first_bad = Some(MeshError::Stretched {
                    element,
                    aspect_ratio: ar,
                    max_allowed: params.max_aspect_ratio,
                });
            }
        }
    }
    first_bad.map_or(Ok(()), Err)
}

/// Quality of a mesh with per-element `figures`, or the first error of
/// [`limits`].
fn check(figures: &[Figures], params: &QualityParams) -> Result<Quality, MeshError> {
    limits(figures.iter().map(|f| (f.0, f.1)), params)?;
    Ok(reduce(figures))
}

/// Quality of a quad mesh, or an error naming the first inverted element
/// (checked before shape) or the first element outside the limits.
pub fn check_quad(mesh: &QuadMesh, params: &QualityParams) -> Result<Quality, MeshError> {
    check(&quad_elements(mesh), params)
}

/// Corner neighbours of the 8-node hexahedron (Abaqus C3D8 / VTK order) such
/// that the three edges form a right-handed frame in a valid element.
const HEX_CORNERS: [[usize; 4]; 8] = [
    [0, 1, 3, 4],
    [1, 2, 0, 5],
    [2, 3, 1, 6],
    [3, 0, 2, 7],
    [4, 7, 5, 0],
    [5, 4, 6, 1],
    [6, 5, 7, 2],
    [7, 6, 4, 3],
];

/// Quad faces of a hexahedron, outward normal by the right-hand rule
/// (Abaqus face S1..S6).
pub const HEX_FACES: [[usize; 4]; 6] = [
    [0, 3, 2, 1],
    [4, 5, 6, 7],
    [0, 1, 5, 4],
    [1, 2, 6, 5],
    [2, 3, 7, 6],
    [3, 0, 4, 7],
];

fn sub3(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn unit(a: [f64; 3]) -> [f64; 3] {
    let l = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    if l > 0.0 {
        [a[0] / l, a[1] / l, a[2] / l]
    } else {
        [0.0; 3]
    }
}

/// Scaled Jacobian, aspect ratio, min and max face-corner angle (deg) of a hexahedron.
pub fn hex_figures(c: [[f64; 3]; 8]) -> Figures {
    let mut sj = f64::INFINITY;
    let (mut lmin, mut lmax) = (f64::INFINITY, 0.0_f64);
    for k in HEX_CORNERS {
        let a = unit(sub3(c[k[1]], c[k[0]]));
        let b = unit(sub3(c[k[2]], c[k[0]]));
        let d = unit(sub3(c[k[3]], c[k[0]]));
        let det = a[0] * (b[1] * d[2] - b[2] * d[1]) - a[1] * (b[0] * d[2] - b[2] * d[0])
            + a[2] * (b[0] * d[1] - b[1] * d[0]);
        sj = sj.min(det);
        for e in [k[1], k[2], k[3]] {
            let v = sub3(c[e], c[k[0]]);
            let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            lmin = lmin.min(l);
            lmax = lmax.max(l);
        }
    }
    let (mut amin, mut amax) = (f64::INFINITY, f64::NEG_INFINITY);
    for f in HEX_FACES {
        for k in 0..4 {
            let o = c[f[k]];
            let e1 = sub3(c[f[(k + 1) % 4]], o);
            let e2 = sub3(c[f[(k + 3) % 4]], o);
            let (u, v) = (unit(e1), unit(e2));
            let a = (u[0] * v[0] + u[1] * v[1] + u[2] * v[2])
                .clamp(-1.0, 1.0)
                .acos()
                .to_degrees();
            amin = amin.min(a);
            amax = amax.max(a);
        }
    }
    (sj, aspect_ratio(lmin, lmax), amin, amax)
}

/// Per-element figures of a hex mesh.
pub(super) fn hex_elements(mesh: &HexMesh) -> Vec<Figures> {
    per_element(&mesh.elements, &mesh.nodes, hex_figures)
}

/// Quality figures of a hex mesh.
pub fn hex_quality(mesh: &HexMesh) -> Quality {
    reduce(&hex_elements(mesh))
}

/// Quality of a hex mesh, or an error naming the element (see [`check_quad`]).
pub fn check_hex(mesh: &HexMesh, params: &QualityParams) -> Result<Quality, MeshError> {
    check(&hex_elements(mesh), params)
}

/// Fold per-element figures `(scaled Jacobian, aspect ratio, min angle, max
/// angle)` into mesh figures, remembering the element with the lowest scaled
/// Jacobian.
fn reduce(figures: &[Figures]) -> Quality {
    let mut q = Quality {
        elements: 0,
        min_scaled_jacobian: f64::INFINITY,
        worst_element: 0,
        max_aspect_ratio: 0.0,
        min_angle_deg: f64::INFINITY,
        max_angle_deg: f64::NEG_INFINITY,
    };
    for (e, &(sj, ar, amin, amax)) in figures.iter().enumerate() {
        q.elements += 1;
        if sj < q.min_scaled_jacobian {
            q.min_scaled_jacobian = sj;
            q.worst_element = e;
        }
        q.max_aspect_ratio = q.max_aspect_ratio.max(ar);
        q.min_angle_deg = q.min_angle_deg.min(amin);
        q.max_angle_deg = q.max_angle_deg.max(amax);
    }
    q
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn square_and_parallelogram_figures() {
        let (sj, ar, a0, a1) = quad_figures([[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [0.0, 1.0]]);
        assert!((sj - 1.0).abs() < 1e-15 && (ar - 2.0).abs() < 1e-15);
        assert!((a0 - 90.0).abs() < 1e-12 && (a1 - 90.0).abs() < 1e-12);
        // 60 degree rhombus: scaled Jacobian = sin 60.
        let s = 3f64.sqrt() / 2.0;
        let (sj, _, a0, a1) = quad_figures([[0.0, 0.0], [1.0, 0.0], [1.5, s], [0.5, s]]);
        assert!((sj - s).abs() < 1e-12 && (a0 - 60.0).abs() < 1e-9 && (a1 - 120.0).abs() < 1e-9);
        // Clockwise square is inverted.
        let (sj, ..) = quad_figures([[0.0, 0.0], [0.0, 1.0], [1.0, 1.0], [1.0, 0.0]]);
        assert!((sj + 1.0).abs() < 1e-15);
    }
}
