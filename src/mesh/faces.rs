//! Boundary faces of quad and hex meshes: a face (an edge of a quad, a quad
//! face of a hexahedron) is on the boundary when no other element shares it.

use std::collections::{HashMap, HashSet};

/// Face key independent of the node order (unused slots `usize::MAX`).
fn key(nodes: &[usize]) -> [usize; 4] {
    let mut k = [usize::MAX; 4];
    k[..nodes.len()].copy_from_slice(nodes);
    k.sort_unstable();
    k
}

/// Boundary faces `(element, local face)` of a mesh of `n_elements`
/// elements with `n_faces` faces each, face `(e, f)` having the nodes
/// `face(e, f)` (at most four).
pub(crate) fn boundary_faces<F: AsRef<[usize]>>(
    n_elements: usize,
    n_faces: usize,
    face: impl Fn(usize, usize) -> F,
) -> Vec<(usize, usize)> {
    let mut count: HashMap<[usize; 4], usize> = HashMap::new();
    for e in 0..n_elements {
        for f in 0..n_faces {
            *count.entry(key(face(e, f).as_ref())).or_default() += 1;
        }
    }
    let mut out = Vec::new();
    for e in 0..n_elements {
        for f in 0..n_faces {
            if count[&key(face(e, f).as_ref())] == 1 {
                out.push((e, f));
            }
        }
    }
    out
}

/// The faces of `boundary` whose nodes all lie in `set` (none when the set
/// is absent).
pub(crate) fn faces_in_set<F: AsRef<[usize]>>(
    boundary: Vec<(usize, usize)>,
    set: Option<&[usize]>,
    face: impl Fn(usize, usize) -> F,
) -> Vec<(usize, usize)> {
    let Some(set) = set else {
        return Vec::new();
    };
    let member: HashSet<usize> = set.iter().copied().collect();
    boundary
        .into_iter()
        .filter(|&(e, f)| face(e, f).as_ref().iter().all(|n| member.contains(n)))
        .collect()
}
