//! VTK XML unstructured grid (`.vtu`, ASCII) for ParaView: points (z = 0 in
//! 2D), VTK_QUAD (9) or VTK_HEXAHEDRON (12) cells, one 0/1 point-data array
//! per node set (`top`, `bottom`, ...), further point-data fields (a
//! simulation frame's displacement and contact pressure) and the element
//! scaled Jacobian as cell data.

use super::View;
use crate::mesh::{HexMesh, QuadMesh};
use std::fmt::Write;

/// A point-data array: `components` values per node (1 = scalar, 3 = vector).
#[derive(Debug, Clone, PartialEq)]
pub struct PointField<'a> {
    pub name: &'a str,
    pub components: usize,
    /// `components` x nodes values, node by node.
    pub values: Vec<f64>,
}

/// `.vtu` text of a quad mesh.
pub fn write_vtu(mesh: &QuadMesh) -> String {
    render(&View::quad(mesh), &[])
}

/// `.vtu` text of a hex mesh.
pub fn write_vtu_hex(mesh: &HexMesh) -> String {
    render(&View::hex(mesh), &[])
}

/// `.vtu` text of a quad mesh drawn at the node positions `points` (e.g. the
/// current configuration), with the point-data `fields` after the node-set
/// flags; the scaled Jacobian is that of `points`. The first vector and the
/// first scalar field are ParaView's defaults.
pub fn write_vtu_fields(mesh: &QuadMesh, points: &[[f64; 2]], fields: &[PointField]) -> String {
    debug_assert_eq!(points.len(), mesh.nodes.len());
    let moved = QuadMesh {
        nodes: points.to_vec(),
        ..mesh.clone()
    };
    render(&View::quad(&moved), fields)
}

/// Text of a number: the shortest form that reads back to the same value
/// (`0` for zero), in exponent form outside 1e-4..1e15 (XML has no field
/// width limit).
fn num(v: f64) -> String {
    if v == 0.0 || (1e-4..1e15).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

fn render(v: &View, fields: &[PointField]) -> String {
    let mut s = String::new();
    let n = v.points.len();
    let e = v.cells.len();
    let vtk_type = if v.dim == 2 { 9 } else { 12 };
    s.push_str("<?xml version=\"1.0\"?>\n");
    s.push_str("<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n");
    s.push_str("<UnstructuredGrid>\n");
    let _ = writeln!(s, "<Piece NumberOfPoints=\"{n}\" NumberOfCells=\"{e}\">");
    let default = |c: &dyn Fn(usize) -> bool, what: &str| {
        fields
            .iter()
            .find(|f| c(f.components))
            .map(|f| format!(" {what}=\"{}\"", f.name))
            .unwrap_or_default()
    };
    let _ = writeln!(
        s,
        "<PointData{}{}>",
        default(&|c| c == 3, "Vectors"),
        default(&|c| c == 1, "Scalars")
    );
    for (name, set) in v.node_sets.iter() {
        let mut flag = vec![0u8; n];
        for &i in set {
            flag[i] = 1;
        }
        let _ = writeln!(
            s,
            "<DataArray type=\"Int32\" Name=\"{name}\" format=\"ascii\">"
        );
        for chunk in flag.chunks(40) {
            let line: Vec<String> = chunk.iter().map(|f| f.to_string()).collect();
            let _ = writeln!(s, "{}", line.join(" "));
        }
        s.push_str("</DataArray>\n");
    }
    for f in fields {
        debug_assert_eq!(f.values.len(), f.components * n);
        let _ = writeln!(
            s,
            "<DataArray type=\"Float64\" Name=\"{}\" NumberOfComponents=\"{}\" format=\"ascii\">",
            f.name, f.components
        );
        for node in f.values.chunks(f.components.max(1)) {
            let line: Vec<String> = node.iter().map(|x| num(*x)).collect();
            let _ = writeln!(s, "{}", line.join(" "));
        }
        s.push_str("</DataArray>\n");
    }
    s.push_str("</PointData>\n<CellData>\n");
    s.push_str("<DataArray type=\"Float64\" Name=\"scaled_jacobian\" format=\"ascii\">\n");
    for chunk in v.scaled_jacobian.chunks(8) {
        let line: Vec<String> = chunk.iter().map(|x| num(*x)).collect();
        let _ = writeln!(s, "{}", line.join(" "));
    }
    s.push_str("</DataArray>\n</CellData>\n<Points>\n");
    s.push_str("<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n");
    for p in &v.points {
        let _ = writeln!(s, "{} {} {}", num(p[0]), num(p[1]), num(p[2]));
    }
    s.push_str("</DataArray>\n</Points>\n<Cells>\n");
    s.push_str("<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n");
    for c in &v.cells {
        let line: Vec<String> = c.iter().map(|i| i.to_string()).collect();
        let _ = writeln!(s, "{}", line.join(" "));
    }
    s.push_str("</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n");
    let mut off = 0;
    for (k, c) in v.cells.iter().enumerate() {
        off += c.len();
        let _ = write!(s, "{off}{}", if k % 20 == 19 { "\n" } else { " " });
    }
    s.push_str("\n</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n");
    for k in 0..e {
        let _ = write!(s, "{vtk_type}{}", if k % 40 == 39 { "\n" } else { " " });
    }
    s.push_str("\n</DataArray>\n</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n");
    s
}
