//! Exports read back by independent readers: meshio (Python) for `.vtu` and
//! `.msh`, CalculiX `ccx` for `.inp` in a one-step linear static run, and our
//! own `read_inp` for the round trip. The external checks print a note and
//! return if the tool is not installed (`.ci/run` installs both).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use treadwear::bench::mesh::{preconditioned_block, BlockShape};
use treadwear::mesh::{
    extrude, mesh_contour, read_inp, read_inp_hex, write_inp, write_inp_hex, write_msh,
    write_msh_hex, write_vtu, write_vtu_hex, Grid, HexMesh, MeshParams, NodeSets, QuadMesh,
};

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("tw-mesh-export-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn contour_mesh() -> QuadMesh {
    let (c, _) = preconditioned_block(&BlockShape::default());
    let mut p = MeshParams::default();
    p.seed.nx = 32;
    p.seed.ny = 8;
    mesh_contour(&c, &p).unwrap().mesh
}

const MESHIO: &str = r#"
import json, sys, meshio
m = meshio.read(sys.argv[1])
out = {"points": int(m.points.shape[0]), "cells": {}, "point_data": {}, "cell_sets": {}, "set_nodes": {}}
for b in m.cells:
    out["cells"][b.type] = out["cells"].get(b.type, 0) + int(len(b.data))
for k, v in m.point_data.items():
    if k.startswith("gmsh:"):
        continue
    out["point_data"][k] = int(v.sum())
for name, blocks in m.cell_sets.items():
    if name.startswith("gmsh:"):
        continue
    n = 0
    nodes = set()
    for b, idx in zip(m.cells, blocks):
        if idx is None:
            continue
        n += len(idx)
        for i in idx:
            nodes.update(int(x) for x in b.data[i])
    out["cell_sets"][name] = n
    out["set_nodes"][name] = sorted(nodes)
print(json.dumps(out))
"#;

fn meshio_available() -> bool {
    Command::new("python3")
        .args(["-c", "import meshio"])
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false)
}

fn meshio_read(path: &Path) -> serde_json::Value {
    let o = Command::new("python3")
        .arg("-c")
        .arg(MESHIO)
        .arg(path)
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "meshio failed on {}: {}",
        path.display(),
        String::from_utf8_lossy(&o.stderr)
    );
    serde_json::from_slice(&o.stdout).unwrap()
}

fn nodes_of(v: &serde_json::Value, name: &str) -> Vec<usize> {
    v["set_nodes"][name]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_u64().unwrap() as usize)
        .collect()
}

/// Checks shared by 2D and 3D: counts, one point-data flag array per node
/// set in the .vtu, one physical group per boundary set in the .msh.
#[allow(clippy::too_many_arguments)]
fn check_meshio(
    dir: &Path,
    vtu: String,
    msh: String,
    n_nodes: usize,
    n_cells: usize,
    cell: &str,
    face: &str,
    sets: &NodeSets,
    faces: &BTreeMap<String, usize>,
) {
    std::fs::write(dir.join("mesh.vtu"), vtu).unwrap();
    std::fs::write(dir.join("mesh.msh"), msh).unwrap();
    let v = meshio_read(&dir.join("mesh.vtu"));
    assert_eq!(v["points"], n_nodes);
    assert_eq!(v["cells"][cell], n_cells);
    for (name, set) in sets.iter() {
        assert_eq!(v["point_data"][name], set.len(), "vtu set {name}");
    }
    let g = meshio_read(&dir.join("mesh.msh"));
    assert_eq!(g["points"], n_nodes);
    assert_eq!(g["cells"][cell], n_cells);
    assert_eq!(g["cell_sets"]["BLOCK"], n_cells);
    let total_faces: usize = faces.values().sum();
    assert_eq!(g["cells"][face], total_faces);
    for (name, count) in faces {
        let up = name.to_uppercase();
        assert_eq!(g["cell_sets"][up.as_str()], *count, "msh group {up}");
        assert_eq!(
            nodes_of(&g, &up),
            sets[name.as_str()],
            "msh group {up} nodes"
        );
    }
    // free = nodes of FREE minus nodes of TOP.
    let top = nodes_of(&g, "TOP");
    let free: Vec<usize> = nodes_of(&g, "FREE")
        .into_iter()
        .filter(|n| !top.contains(n))
        .collect();
    assert_eq!(free, sets["free"]);
}

#[test]
fn meshio_reads_vtu_and_msh_2d_and_3d() {
    if !meshio_available() {
        eprintln!("NOTE: python3 with meshio not found; skipping the meshio read-back (pip install meshio)");
        return;
    }
    let dir = tmp("meshio");
    let q = contour_mesh();
    let faces: BTreeMap<String, usize> = ["bottom", "trailing", "top", "leading"]
        .iter()
        .map(|n| (n.to_string(), q.face_set(n).len()))
        .collect();
    assert_eq!(faces["bottom"], 32);
    assert_eq!(faces["leading"], 8);
    check_meshio(
        &dir,
        write_vtu(&q),
        write_msh(&q),
        q.nodes.len(),
        256,
        "quad",
        "line",
        &q.node_sets,
        &faces,
    );
    let h: HexMesh = extrude(&q, 20.0, 20).unwrap();
    let faces: BTreeMap<String, usize> = ["bottom", "trailing", "top", "leading", "front", "back"]
        .iter()
        .map(|n| (n.to_string(), h.face_set(n).len()))
        .collect();
    assert_eq!(faces["front"], 256);
    check_meshio(
        &dir,
        write_vtu_hex(&h),
        write_msh_hex(&h),
        h.nodes.len(),
        5120,
        "hexahedron",
        "quad",
        &h.node_sets,
        &faces,
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn inp_round_trip_of_a_contour_mesh() {
    let q = contour_mesh();
    // Coordinates are written with >= 14 significant digits (20-character fields).
    let back = read_inp(&write_inp(&q), Path::new("mesh.inp")).unwrap();
    assert_eq!(back.elements, q.elements);
    assert_eq!(back.node_sets, q.node_sets);
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-13 * a.abs().max(1.0);
    assert!(back
        .nodes
        .iter()
        .zip(&q.nodes)
        .all(|(a, b)| close(a[0], b[0]) && close(a[1], b[1])));
    let h = extrude(&q, 20.0, 20).unwrap();
    let hb = read_inp_hex(&write_inp_hex(&h), Path::new("mesh.inp")).unwrap();
    assert_eq!(hb.elements, h.elements);
    assert_eq!(hb.node_sets, h.node_sets);
    assert!(hb
        .nodes
        .iter()
        .zip(&h.nodes)
        .all(|(a, b)| (0..3).all(|d| close(a[d], b[d]))));
    // Every number field fits CalculiX's 20 characters.
    for line in write_inp(&q).lines().filter(|l| !l.starts_with('*')) {
        assert!(line.split(',').all(|f| f.trim().len() <= 20), "{line}");
    }
}

/// Goal: the typed node sets (top, bottom, leading, trailing, free; 3D
/// also front, back) and the structured grid size survive a `.inp` round
/// trip, with the leading edge on either side (the sliding direction the
/// mesh carries), and a grid line that contradicts the counts is an error
/// naming the line. Reference: the written mesh. Tolerance: exact sets and
/// grid, coordinates to 1e-13 relative.
#[test]
fn inp_round_trip_keeps_typed_sets_grid_and_leading_side() {
    let q = contour_mesh();
    assert_eq!(q.grid, Some(Grid { nx: 32, ny: 8 }));
    let mut turned = q.clone();
    assert!(turned.orient(treadwear::geometry::orient::Side::MaxX));
    for m in [&q, &turned] {
        let text = write_inp(m);
        assert!(
            text.contains("\n** grid: nx = 32, ny = 8\n"),
            "{}",
            &text[..300]
        );
        let back = read_inp(&text, Path::new("mesh.inp")).unwrap();
        assert_eq!(back.grid, m.grid);
        assert_eq!(back.node_sets, m.node_sets);
        assert_eq!(back.leading_side(), m.leading_side());
        for (set, len) in [("top", 33), ("bottom", 33), ("leading", 9), ("trailing", 9)] {
            assert_eq!(
                back.node_sets.get(set).map(<[usize]>::len),
                Some(len),
                "{set}"
            );
        }
        assert_eq!(back.node_sets.free.len(), 33 + 2 * 7);
        assert!(back.node_sets.other.is_empty() && back.node_sets.front.is_empty());
    }
    let h: HexMesh = extrude(&turned, 20.0, 4).unwrap();
    let text = write_inp_hex(&h);
    assert!(text.contains("\n** grid: nx = 32, ny = 8, nz = 4\n"));
    let hb = read_inp_hex(&text, Path::new("h.inp")).unwrap();
    assert_eq!(
        (hb.grid, hb.layers),
        (Some(Grid { nx: 32, ny: 8 }), Some(4))
    );
    assert_eq!(hb.node_sets, h.node_sets);
    assert_eq!(hb.node_sets.front.len(), 33 * 9);
    // An unstructured mesh has no grid line and reads back without a grid.
    let mut u = q.clone();
    u.grid = None;
    let back = read_inp(&write_inp(&u), Path::new("u.inp")).unwrap();
    assert_eq!((back.grid, &back.node_sets), (None, &u.node_sets));
    // A grid line that does not match the counts names the file and line.
    let bad = write_inp(&q).replace("nx = 32, ny = 8", "nx = 31, ny = 8");
    let e = read_inp(&bad, Path::new("b.inp")).unwrap_err().to_string();
    assert!(e.starts_with("b.inp:3:") && e.contains("nx = 31"), "{e}");
    let bad = write_inp(&q).replace("nx = 32, ny = 8", "nx = many");
    let e = read_inp(&bad, Path::new("b.inp")).unwrap_err().to_string();
    assert!(e.starts_with("b.inp:3:") && e.contains("many"), "{e}");
    // Named sets other than the typed ones are kept by name.
    let mut extra = q.clone();
    extra.node_sets.insert("probe".into(), vec![5, 1]);
    let back = read_inp(&write_inp(&extra), Path::new("e.inp")).unwrap();
    assert_eq!(back.node_set("probe"), Some(&[1, 5][..]));
    assert_eq!(back.node_sets, extra.node_sets);
}

/// Run ccx on `mesh.inp` + a deck: linear elastic rubber, TOP fixed, BOTTOM
/// pushed up 0.1 mm (`bc`); returns (.dat text, .frd text).
fn run_ccx(dir: &Path, mesh_text: String, section: &str, bc: &str) -> Option<(String, String)> {
    std::fs::write(dir.join("mesh.inp"), mesh_text).unwrap();
    let deck = format!(
        "*INCLUDE, INPUT=mesh.inp\n*MATERIAL, NAME=RUBBER\n*ELASTIC\n5.0, 0.45\n{section}\
         *STEP\n*STATIC\n*BOUNDARY\n{bc}\
         *NODE PRINT, NSET=BOTTOM\nU\n*NODE FILE\nU\n*END STEP\n"
    );
    std::fs::write(dir.join("deck.inp"), deck).unwrap();
    let o = match Command::new("ccx")
        .arg("-i")
        .arg("deck")
        .current_dir(dir)
        .output()
    {
        Ok(o) => o,
        Err(_) => {
            eprintln!("NOTE: ccx (CalculiX, Debian package calculix-ccx) not found; skipping");
            return None;
        }
    };
    let log = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(
        o.status.success(),
        "ccx failed: {log}\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(!log.contains("*ERROR"), "ccx reported an error:\n{log}");
    Some((
        std::fs::read_to_string(dir.join("deck.dat")).unwrap(),
        std::fs::read_to_string(dir.join("deck.frd")).unwrap(),
    ))
}

fn frd_node_count(frd: &str) -> usize {
    let line = frd
        .lines()
        .find(|l| l.starts_with("    2C"))
        .expect("no node block in .frd");
    line.split_whitespace().nth(1).unwrap().parse().unwrap()
}

fn dat_rows(dat: &str) -> usize {
    dat.lines()
        .filter(|l| {
            let t: Vec<&str> = l.split_whitespace().collect();
            t.len() == 4 && t[0].parse::<usize>().is_ok() && t[2].parse::<f64>().is_ok()
        })
        .count()
}

#[test]
fn calculix_accepts_the_inp_2d_and_3d() {
    let dir = tmp("ccx");
    let q = contour_mesh();
    let Some((dat, frd)) = run_ccx(
        &dir,
        write_inp(&q),
        "*SOLID SECTION, ELSET=ALL, MATERIAL=RUBBER\n1.0\n",
        "TOP, 1, 2\nBOTTOM, 2, 2, 0.1\n",
    ) else {
        return;
    };
    assert_eq!(frd_node_count(&frd), q.nodes.len());
    assert_eq!(dat_rows(&dat), q.node_set("bottom").unwrap().len());
    // The prescribed displacement arrives at the contact nodes.
    assert!(dat.contains(" 1.000000E-01"), "{dat}");
    let h = extrude(&q, 20.0, 4).unwrap();
    let (dat, frd) = run_ccx(
        &dir,
        write_inp_hex(&h),
        "*SOLID SECTION, ELSET=ALL, MATERIAL=RUBBER\n",
        "TOP, 1, 3\nBOTTOM, 3, 3, 0.1\n",
    )
    .unwrap();
    assert_eq!(frd_node_count(&frd), h.nodes.len());
    assert_eq!(dat_rows(&dat), h.node_set("bottom").unwrap().len());
    let _ = std::fs::remove_dir_all(&dir);
}
