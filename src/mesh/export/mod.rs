//! Mesh files: VTK `.vtu` (XML, ASCII; ParaView), Abaqus/CalculiX `.inp`
//! (nodes, CPE4/C3D8 elements, node sets, element sets, element-face
//! surfaces) and Gmsh `.msh` v4.1 ASCII (physical groups for the sets).
//! Writers return the file text; the pipeline writes files.
//!
//! Set names in files: node sets `TOP`, `BOTTOM`, `LEADING`, `TRAILING`,
//! `FREE` (3D also `FRONT`, `BACK`) for the lowercase [`QuadMesh`] /
//! [`HexMesh`] sets; element sets `BLOCK` and `ALL`.

mod inp;
mod msh;
mod vtu;

pub use inp::{read_inp, read_inp_hex, write_inp, write_inp_hex};
pub use msh::{write_msh, write_msh_hex};
pub use vtu::{write_vtu, write_vtu_hex};

use super::quality::{hex_figures, quad_figures, HEX_FACES};
use super::{HexMesh, QuadMesh};
use std::collections::BTreeMap;

/// Boundary face sets written to the files, in this order.
const FACE_SETS_2D: [&str; 4] = ["bottom", "trailing", "top", "leading"];
const FACE_SETS_3D: [&str; 6] = ["bottom", "trailing", "top", "leading", "front", "back"];

/// Faces of one boundary set: (element, local face, face node ids).
type Faces = Vec<(usize, usize, Vec<usize>)>;

/// A dimension-independent view of a mesh for the writers.
struct View {
    dim: usize,
    points: Vec<[f64; 3]>,
    cells: Vec<Vec<usize>>,
    node_sets: BTreeMap<String, Vec<usize>>,
    /// (set name, faces as (element, local face, face node ids)).
    face_sets: Vec<(String, Faces)>,
    scaled_jacobian: Vec<f64>,
}

impl View {
    fn quad(m: &QuadMesh) -> View {
        let face_sets = FACE_SETS_2D
            .iter()
            .filter(|n| m.node_sets.contains_key(**n))
            .map(|n| {
                let faces = m
                    .face_set(n)
                    .into_iter()
                    .map(|(e, k)| (e, k, vec![m.elements[e][k], m.elements[e][(k + 1) % 4]]))
                    .collect();
                (n.to_string(), faces)
            })
            .collect();
        View {
            dim: 2,
            points: m.nodes.iter().map(|p| [p[0], p[1], 0.0]).collect(),
            cells: m.elements.iter().map(|e| e.to_vec()).collect(),
            node_sets: m.node_sets.clone(),
            face_sets,
            scaled_jacobian: m
                .elements
                .iter()
                .map(|el| quad_figures(el.map(|n| m.nodes[n])).0)
                .collect(),
        }
    }

    fn hex(m: &HexMesh) -> View {
        let face_sets = FACE_SETS_3D
            .iter()
            .filter(|n| m.node_sets.contains_key(**n))
            .map(|n| {
                let faces = m
                    .face_set(n)
                    .into_iter()
                    .map(|(e, f)| {
                        (
                            e,
                            f,
                            HEX_FACES[f].iter().map(|&i| m.elements[e][i]).collect(),
                        )
                    })
                    .collect();
                (n.to_string(), faces)
            })
            .collect();
        View {
            dim: 3,
            points: m.nodes.clone(),
            cells: m.elements.iter().map(|e| e.to_vec()).collect(),
            node_sets: m.node_sets.clone(),
            face_sets,
            scaled_jacobian: m
                .elements
                .iter()
                .map(|el| hex_figures(el.map(|n| m.nodes[n])).0)
                .collect(),
        }
    }
}

/// Text of a coordinate: the shortest round-trip form (exponent form outside
/// 1e-3..1e6), cut to at most 20 characters (CalculiX reads at most 20
/// characters per number), which keeps >= 14 significant digits.
fn num(v: f64) -> String {
    let a = v.abs();
    let s = if v == 0.0 {
        "0.0".to_string()
    } else if (1e-3..1e6).contains(&a) {
        let s = format!("{v}");
        if s.contains('.') {
            s
        } else {
            s + ".0"
        }
    } else {
        format!("{v:e}")
    };
    if s.len() <= 20 {
        return s;
    }
    (1..=16)
        .rev()
        .map(|p| format!("{v:.p$e}"))
        .find(|s| s.len() <= 20)
        .unwrap_or(s)
}
