//! The boundary of a plane mesh as values the wear stage uses: the ordered
//! loop of boundary nodes (the outline) and the node normals of Eq. 51.

use super::QuadMesh;
use crate::geometry::Contour;
use std::collections::HashMap;

/// Boundary nodes in counter-clockwise order (boundary element faces
/// chained end to start), starting at the smallest boundary node id; `None`
/// if the boundary is not one loop.
pub fn boundary_nodes(mesh: &QuadMesh) -> Option<Vec<usize>> {
    let faces = mesh.boundary_faces();
    let next: HashMap<usize, usize> = faces
        .iter()
        .map(|&(e, k)| {
            let [a, b] = mesh.face_nodes(e, k);
            (a, b)
        })
        .collect();
    let start = *next.keys().min()?;
    let mut ids = vec![start];
    let mut n = next[&start];
    while n != start {
        if ids.len() > faces.len() {
            return None;
        }
        ids.push(n);
        n = *next.get(&n)?;
    }
    (ids.len() == faces.len()).then_some(ids)
}

/// The mesh's boundary as a closed counter-clockwise polygon of its nodes
/// ([`boundary_nodes`]), `None` if the boundary is not one loop.
pub fn outline(mesh: &QuadMesh) -> Option<Contour> {
    boundary_nodes(mesh).map(|ids| Contour::new(ids.iter().map(|&n| mesh.nodes[n]).collect()))
}

/// Unit outward normals of the nodes of the node set `set` in the
/// configuration `x` (one point per mesh node: reference or current
/// coordinates), as `(node, n_i)` in the order of the set. As for Eq. 51
/// (Hartung et al. 2021): "n_i is obtained by averaging the normal vectors
/// of all element faces that are connected to node i and belong to the
/// contact surface", i.e. `n_i = sum_f n_f / |sum_f n_f|` over the boundary
/// faces `f` of the set at node `i`, `n_f` the unit outward normal of face
/// `f` (for counter-clockwise elements, the edge a -> b turned clockwise).
/// A node of the set with no such face is left out.
pub fn node_normals(mesh: &QuadMesh, x: &[[f64; 2]], set: &str) -> Vec<(usize, [f64; 2])> {
    let faces: Vec<[usize; 2]> = mesh
        .face_set(set)
        .into_iter()
        .map(|(e, k)| mesh.face_nodes(e, k))
        .collect();
    let nodes = mesh.node_set(set).unwrap_or(&[]);
    nodes
        .iter()
        .zip(averaged_normals(x, &faces, nodes))
        .filter_map(|(&i, n)| Some((i, n?)))
        .collect()
}

/// Unit outward normals of `nodes` in the configuration `x`, averaged over
/// the given boundary faces (Eq. 51, as [`node_normals`] but for any node
/// list and face list, so a caller that keeps its faces can skip the
/// boundary search): `n_i = sum_f n_f / |sum_f n_f|` over the faces `f =
/// [a, b]` (counter-clockwise, a -> b) that contain node `i`, `n_f` the edge
/// a -> b turned clockwise and normalised. `None` for a node on no face of
/// non-zero length, or where the face normals cancel.
pub fn averaged_normals(
    x: &[[f64; 2]],
    faces: &[[usize; 2]],
    nodes: &[usize],
) -> Vec<Option<[f64; 2]>> {
    let mut sum: HashMap<usize, [f64; 2]> = nodes.iter().map(|&i| (i, [0.0; 2])).collect();
    for &[a, b] in faces {
        let t = [x[b][0] - x[a][0], x[b][1] - x[a][1]];
        let l = t[0].hypot(t[1]);
        if l.is_nan() || l <= 0.0 {
            continue;
        }
        let n = [t[1] / l, -t[0] / l];
        for node in [a, b] {
            if let Some(s) = sum.get_mut(&node) {
                s[0] += n[0];
                s[1] += n[1];
            }
        }
    }
    nodes
        .iter()
        .map(|i| {
            let s = sum[i];
            let l = s[0].hypot(s[1]);
            (l > 0.0).then(|| [s[0] / l, s[1] / l])
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The outline of a structured rectangle has every boundary node once,
    /// counter-clockwise, enclosing l x h.
    #[test]
    fn rectangle_outline() {
        let m = QuadMesh::rectangle(30.0, 11.245, 25, 9);
        let c = outline(&m).unwrap();
        assert_eq!(c.points.len(), 2 * (25 + 9));
        assert!((c.signed_area() - 30.0 * 11.245).abs() < 1e-9);
        assert_eq!(boundary_nodes(&m).unwrap()[..3], [0, 1, 2]);
    }

    /// Normals of the bottom of a rectangle point down (-y), the corner
    /// nodes included (only bottom faces are averaged); on a sheared
    /// configuration they follow the current faces.
    #[test]
    fn bottom_normals_point_down_and_follow_the_configuration() {
        let m = QuadMesh::rectangle(30.0, 10.0, 6, 2);
        let n = node_normals(&m, &m.nodes, "bottom");
        assert_eq!(n.len(), 7);
        assert!(n.iter().all(|(_, v)| v[0] == 0.0 && v[1] == -1.0), "{n:?}");
        // Tilt the bottom: y -> y + 0.1 x on the bottom nodes.
        let mut x = m.nodes.clone();
        for &i in m.node_set("bottom").unwrap() {
            x[i][1] += 0.1 * x[i][0];
        }
        let l = 0.1f64.hypot(1.0);
        for (_, v) in node_normals(&m, &x, "bottom") {
            assert!((v[0] - 0.1 / l).abs() < 1e-12 && (v[1] + 1.0 / l).abs() < 1e-12);
        }
        assert!(node_normals(&m, &m.nodes, "nothing").is_empty());
    }
}
