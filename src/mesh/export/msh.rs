//! Gmsh MSH 4.1 ASCII. Entities: one surface (2D) or volume (3D) holding
//! all nodes and the quads/hexahedra (physical group `BLOCK`), and one
//! curve (2D: 2-node lines) or surface (3D: 4-node quads) per boundary set
//! `BOTTOM`, `TRAILING`, `TOP`, `LEADING` (3D also `FRONT`, `BACK`), each
//! in its own physical group; the non-top boundary entities are also in the
//! physical group `FREE`. Node set `free` = nodes of `FREE` minus nodes of
//! `TOP`. Element tags: cells `1..=E` (as in the `.inp`), boundary elements after.

use super::{num, View};
use crate::mesh::{HexMesh, QuadMesh};
use std::fmt::Write;

/// `.msh` text of a quad mesh.
pub fn write_msh(mesh: &QuadMesh) -> String {
    render(&View::quad(mesh))
}

/// `.msh` text of a hex mesh.
pub fn write_msh_hex(mesh: &HexMesh) -> String {
    render(&View::hex(mesh))
}

fn bbox(v: &View, nodes: impl Iterator<Item = usize>) -> [f64; 6] {
    let mut b = [
        f64::INFINITY,
        f64::INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NEG_INFINITY,
        f64::NEG_INFINITY,
    ];
    for n in nodes {
        let p = v.points[n];
        for d in 0..3 {
            b[d] = b[d].min(p[d]);
            b[d + 3] = b[d + 3].max(p[d]);
        }
    }
    if !b[0].is_finite() {
        b = [0.0; 6];
    }
    b
}

fn render(v: &View) -> String {
    let d = v.dim;
    let mut s = String::new();
    s.push_str("$MeshFormat\n4.1 0 8\n$EndMeshFormat\n");
    // Physical groups: 1 = BLOCK (dim d), 2.. = face sets (dim d-1), last = FREE.
    let nf = v.face_sets.len();
    let free_tag = nf + 2;
    let _ = writeln!(s, "$PhysicalNames\n{}", nf + 2);
    let _ = writeln!(s, "{d} 1 \"BLOCK\"");
    for (k, (name, _)) in v.face_sets.iter().enumerate() {
        let _ = writeln!(s, "{} {} \"{}\"", d - 1, k + 2, name.to_uppercase());
    }
    let _ = writeln!(s, "{} {free_tag} \"FREE\"\n$EndPhysicalNames", d - 1);
    // Entities.
    s.push_str("$Entities\n");
    if d == 2 {
        let _ = writeln!(s, "0 {nf} 1 0");
    } else {
        let _ = writeln!(s, "0 0 {nf} 1");
    }
    for (k, (name, faces)) in v.face_sets.iter().enumerate() {
        let b = bbox(v, faces.iter().flat_map(|f| f.2.iter().copied()));
        let phys = if name == "top" {
            format!("1 {}", k + 2)
        } else {
            format!("2 {} {free_tag}", k + 2)
        };
        let _ = writeln!(
            s,
            "{} {} {} {} {} {} {} {phys} 0",
            k + 1,
            num(b[0]),
            num(b[1]),
            num(b[2]),
            num(b[3]),
            num(b[4]),
            num(b[5])
        );
    }
    let b = bbox(v, 0..v.points.len());
    let bounding: Vec<String> = (1..=nf).map(|k| k.to_string()).collect();
    let _ = writeln!(
        s,
        "1 {} {} {} {} {} {} 1 1 {} {}",
        num(b[0]),
        num(b[1]),
        num(b[2]),
        num(b[3]),
        num(b[4]),
        num(b[5]),
        nf,
        bounding.join(" ")
    );
    s.push_str("$EndEntities\n");
    // Nodes: one block on the block entity.
    let n = v.points.len();
    let _ = writeln!(s, "$Nodes\n1 {n} 1 {n}\n{d} 1 0 {n}");
    for i in 1..=n {
        let _ = writeln!(s, "{i}");
    }
    for p in &v.points {
        let _ = writeln!(s, "{} {} {}", num(p[0]), num(p[1]), num(p[2]));
    }
    s.push_str("$EndNodes\n");
    // Elements.
    let e = v.cells.len();
    let nfaces: usize = v.face_sets.iter().map(|f| f.1.len()).sum();
    let total = e + nfaces;
    let (cell_type, face_type) = if d == 2 { (3, 1) } else { (5, 3) };
    let _ = writeln!(s, "$Elements\n{} {total} 1 {total}", nf + 1);
    let _ = writeln!(s, "{d} 1 {cell_type} {e}");
    for (k, c) in v.cells.iter().enumerate() {
        let ids: Vec<String> = c.iter().map(|i| (i + 1).to_string()).collect();
        let _ = writeln!(s, "{} {}", k + 1, ids.join(" "));
    }
    let mut tag = e;
    for (k, (_, faces)) in v.face_sets.iter().enumerate() {
        let _ = writeln!(s, "{} {} {face_type} {}", d - 1, k + 1, faces.len());
        for f in faces {
            tag += 1;
            let ids: Vec<String> = f.2.iter().map(|i| (i + 1).to_string()).collect();
            let _ = writeln!(s, "{tag} {}", ids.join(" "));
        }
    }
    s.push_str("$EndElements\n");
    s
}
