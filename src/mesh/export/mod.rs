//! Mesh files: VTK `.vtu` (XML, ASCII; ParaView), Abaqus/CalculiX `.inp`
//! (nodes, CPE4/C3D8 elements, node sets, element sets, element-face
//! surfaces) and Gmsh `.msh` v4.1 ASCII (physical groups for the sets).
//! Writers return the file text; the pipeline writes files.
//!
//! Set names in files: node sets `TOP`, `BOTTOM`, `LEADING`, `TRAILING`,
//! `FREE` (3D also `FRONT`, `BACK`) for the lowercase [`QuadMesh`] /
//! [`HexMesh`] sets; element sets `BLOCK` and `ALL`. The `.inp` also
//! carries the structured grid size in a comment line (see [`inp`]).

mod inp;
mod msh;
mod vtu;

pub use inp::{read_inp, read_inp_hex, write_inp, write_inp_hex};
pub use msh::{write_msh, write_msh_hex};
pub use vtu::{write_vtu, write_vtu_fields, write_vtu_hex, PointField};

use super::quality::{hex_elements, quad_elements};
use super::sets::{Grid, NodeSets};
use super::{HexMesh, QuadMesh};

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
    node_sets: NodeSets,
    /// Structured grid of the (extruded) plane mesh, and layers in 3D.
    grid: Option<Grid>,
    layers: Option<usize>,
    /// (set name, faces as (element, local face, face node ids)).
    face_sets: Vec<(String, Faces)>,
    scaled_jacobian: Vec<f64>,
}

impl View {
    /// Face sets of `names` present in `sets`, from `face_set(name)` and
    /// the face nodes `face_nodes(e, f)`.
    fn face_sets<F: AsRef<[usize]>>(
        names: &[&str],
        sets: &NodeSets,
        face_set: impl Fn(&str) -> Vec<(usize, usize)>,
        face_nodes: impl Fn(usize, usize) -> F,
    ) -> Vec<(String, Faces)> {
        names
            .iter()
            .filter(|n| sets.contains_key(n))
            .map(|n| {
                let faces = face_set(n)
                    .into_iter()
                    .map(|(e, f)| (e, f, face_nodes(e, f).as_ref().to_vec()))
                    .collect();
                (n.to_string(), faces)
            })
            .collect()
    }

    fn quad(m: &QuadMesh) -> View {
        View {
            dim: 2,
            points: m.nodes.iter().map(|p| [p[0], p[1], 0.0]).collect(),
            cells: m.elements.iter().map(|e| e.to_vec()).collect(),
            node_sets: m.node_sets.clone(),
            grid: m.grid,
            layers: None,
            face_sets: View::face_sets(
                &FACE_SETS_2D,
                &m.node_sets,
                |n| m.face_set(n),
                |e, f| m.face_nodes(e, f),
            ),
            scaled_jacobian: quad_elements(m).iter().map(|f| f.0).collect(),
        }
    }

    fn hex(m: &HexMesh) -> View {
        View {
            dim: 3,
            points: m.nodes.clone(),
            cells: m.elements.iter().map(|e| e.to_vec()).collect(),
            node_sets: m.node_sets.clone(),
            grid: m.grid,
            layers: m.layers,
            face_sets: View::face_sets(
                &FACE_SETS_3D,
                &m.node_sets,
                |n| m.face_set(n),
                |e, f| m.face_nodes(e, f),
            ),
            scaled_jacobian: hex_elements(m).iter().map(|f| f.0).collect(),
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
