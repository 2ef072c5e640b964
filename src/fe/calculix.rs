//! CalculiX (`ccx`) as an independent peer for the frictionless compression
//! of the glued block (long-term Yeoh, Eq. 16-18).
//!
//! The deck models the same plane-strain problem on the same element layout:
//! each Q4 of the mesh becomes a one-element-thick C3D20R brick (20 nodes,
//! reduced integration, free of volumetric locking; the mid-edge nodes are
//! added on the straight Q4 edges) with u_z = 0 everywhere (plane strain,
//! forces per mm of width since the slab is 1 mm thick). 2D CPE4 elements
//! were not used: ccx expands them internally to full-integration C3D8,
//! which locks at the paper's bulk-to-shear ratio (~2000) and would make
//! the comparison meaningless.
//!
//! Boundary conditions: the top face (y = y_max) is fixed (glued); the
//! bottom face is moved up rigidly by u_y = t·δ_max with u_x free — exactly a
//! frictionless rigid flat plate as long as the whole bottom stays in
//! contact, which the treadwear solution at the same load confirms (every
//! bottom node carries pressure). The plate force F(δ) is printed per
//! increment (fixed increments), so the compression at F = p·A is found by
//! interpolation; the nodal stresses (`.frd`) give the centre pressure −σ_yy.
//!
//! Material: `*HYPERELASTIC, YEOH` with U = Σ C_i0 (Ī1 − 3)^i + Σ (J − 1)^{2i}/D_i,
//! so D1 = 2/κ0 matches Ψ_vol = κ0/2 (J − 1)² (Eq. 18); D2 = D3 are set
//! to 1e30 (no higher volumetric terms).

use crate::material::Yeoh;
use crate::mesh::QuadMesh;
use std::collections::BTreeMap;
use std::fmt::Write;

/// A generated deck and the node ids needed to read its results.
#[derive(Debug, Clone)]
pub struct Deck {
    /// The `.inp` text.
    pub text: String,
    /// ccx node id of the bottom centre node (z = 0).
    pub centre_node: usize,
    /// Largest plate displacement δ_max (mm).
    pub delta_max_mm: f64,
    /// Number of fixed increments.
    pub increments: usize,
}

/// Deck of the frictionless compression of `mesh` (a block with a flat
/// bottom at min y and a flat top at max y) up to δ_max in `increments`.
pub fn compression_deck(
    mesh: &QuadMesh,
    yeoh: &Yeoh,
    delta_max_mm: f64,
    increments: usize,
    centre: usize,
) -> Deck {
    let n = mesh.nodes.len();
    let ymin = mesh
        .nodes
        .iter()
        .map(|p| p[1])
        .fold(f64::INFINITY, f64::min);
    let ymax = mesh
        .nodes
        .iter()
        .map(|p| p[1])
        .fold(f64::NEG_INFINITY, f64::max);
    let tol = 1e-9 * (ymax - ymin);
    // ids: corner node i -> z0: i+1, z1: n+i+1, mid-vertical: 2n+i+1; edges after.
    let mut edges: BTreeMap<(usize, usize), usize> = BTreeMap::new();
    for el in &mesh.elements {
        for k in 0..4 {
            let (a, b) = (el[k], el[(k + 1) % 4]);
            let key = (a.min(b), a.max(b));
            let next = edges.len();
            edges.entry(key).or_insert(next);
        }
    }
    let ne = edges.len();
    let z0 = |i: usize| i + 1;
    let z1 = |i: usize| n + i + 1;
    let zm = |i: usize| 2 * n + i + 1;
    let e0 = |k: usize| 3 * n + k + 1;
    let e1 = |k: usize| 3 * n + ne + k + 1;
    let mut s = String::new();
    let _ = writeln!(s, "*HEADING\ntreadwear: frictionless compression of the glued block (plane strain slab, C3D20R)");
    let _ = writeln!(s, "*NODE, NSET=NALL");
    let mut coords: Vec<(usize, [f64; 3])> = Vec::new();
    for (i, p) in mesh.nodes.iter().enumerate() {
        coords.push((z0(i), [p[0], p[1], 0.0]));
        coords.push((z1(i), [p[0], p[1], 1.0]));
        coords.push((zm(i), [p[0], p[1], 0.5]));
    }
    for (&(a, b), &k) in &edges {
        let (pa, pb) = (mesh.nodes[a], mesh.nodes[b]);
        let m = [0.5 * (pa[0] + pb[0]), 0.5 * (pa[1] + pb[1])];
        coords.push((e0(k), [m[0], m[1], 0.0]));
        coords.push((e1(k), [m[0], m[1], 1.0]));
    }
    coords.sort_by_key(|c| c.0);
    for (id, c) in &coords {
        let _ = writeln!(s, "{id}, {:.12e}, {:.12e}, {:.12e}", c[0], c[1], c[2]);
    }
    let _ = writeln!(s, "*ELEMENT, TYPE=C3D20R, ELSET=EALL");
    for (e, el) in mesh.elements.iter().enumerate() {
        let ed = |k: usize| {
            let (a, b) = (el[k], el[(k + 1) % 4]);
            edges[&(a.min(b), a.max(b))]
        };
        let ids: Vec<usize> = vec![
            z0(el[0]),
            z0(el[1]),
            z0(el[2]),
            z0(el[3]),
            z1(el[0]),
            z1(el[1]),
            z1(el[2]),
            z1(el[3]),
            e0(ed(0)),
            e0(ed(1)),
            e0(ed(2)),
            e0(ed(3)),
            e1(ed(0)),
            e1(ed(1)),
            e1(ed(2)),
            e1(ed(3)),
            zm(el[0]),
            zm(el[1]),
            zm(el[2]),
            zm(el[3]),
        ];
        let strs: Vec<String> = ids.iter().map(|v| v.to_string()).collect();
        let _ = writeln!(s, "{}, {},", e + 1, strs[..15].join(", "));
        let _ = writeln!(s, "{}", strs[15..].join(", "));
    }
    let set = |s: &mut String, name: &str, ids: &[usize]| {
        let _ = writeln!(s, "*NSET, NSET={name}");
        for chunk in ids.chunks(10) {
            let v: Vec<String> = chunk.iter().map(|i| i.to_string()).collect();
            let _ = writeln!(s, "{},", v.join(", "));
        }
    };
    let top: Vec<usize> = coords
        .iter()
        .filter(|c| (c.1[1] - ymax).abs() <= tol)
        .map(|c| c.0)
        .collect();
    let bot: Vec<usize> = coords
        .iter()
        .filter(|c| (c.1[1] - ymin).abs() <= tol)
        .map(|c| c.0)
        .collect();
    set(&mut s, "NTOP", &top);
    set(&mut s, "NBOT", &bot);
    set(&mut s, "NCEN", &[z0(centre)]);
    let d1 = 2.0 / yeoh.vol.kappa0;
    let _ = writeln!(s, "*MATERIAL, NAME=RUBBER\n*HYPERELASTIC, YEOH\n{:.10e}, {:.10e}, {:.10e}, {:.10e}, 1e30, 1e30", yeoh.c10, yeoh.c20, yeoh.c30, d1);
    let _ = writeln!(s, "*SOLID SECTION, ELSET=EALL, MATERIAL=RUBBER");
    let _ = writeln!(s, "*BOUNDARY\nNALL, 3, 3, 0.\nNTOP, 1, 2, 0.");
    let dt = 1.0 / increments as f64;
    let _ = writeln!(
        s,
        "*STEP, NLGEOM, INC=100000\n*STATIC, DIRECT\n{dt:.10e}, 1.0"
    );
    let _ = writeln!(s, "*BOUNDARY\nNBOT, 2, 2, {delta_max_mm:.10e}");
    let _ = writeln!(s, "*NODE PRINT, NSET=NBOT, TOTALS=ONLY\nRF");
    let _ = writeln!(s, "*NODE FILE, NSET=NCEN\nU");
    let _ = writeln!(s, "*EL FILE\nS");
    let _ = writeln!(s, "*END STEP");
    Deck {
        text: s,
        centre_node: z0(centre),
        delta_max_mm,
        increments,
    }
}

/// Total reaction force per increment from the `.dat` file: (time, [fx, fy, fz]).
pub fn parse_totals(dat: &str) -> Vec<(f64, [f64; 3])> {
    let lines: Vec<&str> = dat.lines().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < lines.len() {
        if lines[i].contains("total force") {
            let t: f64 = lines[i]
                .split_whitespace()
                .last()
                .and_then(|v| v.parse().ok())
                .unwrap_or(f64::NAN);
            let mut j = i + 1;
            while j < lines.len() && lines[j].trim().is_empty() {
                j += 1;
            }
            if j < lines.len() {
                let v: Vec<f64> = lines[j]
                    .split_whitespace()
                    .filter_map(|x| x.parse().ok())
                    .collect();
                if v.len() >= 3 {
                    out.push((t, [v[0], v[1], v[2]]));
                }
            }
            i = j;
        }
        i += 1;
    }
    out
}

/// Nodal values of `node` in every block named `name` (e.g. "STRESS") of an
/// ASCII `.frd` file (fixed width: " -1", I10, then E12.5 fields).
pub fn parse_frd(frd: &str, name: &str, node: usize) -> Vec<Vec<f64>> {
    let mut out = Vec::new();
    let mut in_block = false;
    for line in frd.lines() {
        if let Some(rest) = line.strip_prefix(" -4") {
            in_block = rest.trim_start().starts_with(name);
            continue;
        }
        if line.starts_with(" -3") {
            in_block = false;
            continue;
        }
        if in_block && line.starts_with(" -1") && line.len() >= 13 {
            let id: usize = line[3..13].trim().parse().unwrap_or(0);
            if id == node {
                let mut v = Vec::new();
                let mut k = 13;
                while k + 12 <= line.len() {
                    v.push(line[k..k + 12].trim().parse().unwrap_or(f64::NAN));
                    k += 12;
                }
                out.push(v);
            }
        }
    }
    out
}

/// Value at `x` of the curve (xs, ys) (xs increasing) by quadratic
/// interpolation through the three nearest points.
pub fn interpolate(xs: &[f64], ys: &[f64], x: f64) -> Option<f64> {
    if xs.len() < 3 || x < xs[0] || x > *xs.last()? {
        return None;
    }
    let i = xs.iter().position(|&v| v >= x)?.clamp(1, xs.len() - 2);
    let (x0, x1, x2) = (xs[i - 1], xs[i], xs[i + 1]);
    let (y0, y1, y2) = (ys[i - 1], ys[i], ys[i + 1]);
    let l0 = (x - x1) * (x - x2) / ((x0 - x1) * (x0 - x2));
    let l1 = (x - x0) * (x - x2) / ((x1 - x0) * (x1 - x2));
    let l2 = (x - x0) * (x - x1) / ((x2 - x0) * (x2 - x1));
    Some(y0 * l0 + y1 * l1 + y2 * l2)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn deck_counts_and_parsers() {
        let m = QuadMesh::rectangle(2.0, 1.0, 2, 1);
        let d = compression_deck(&m, &Yeoh::paper(), 0.1, 10, 1);
        // 6 corner nodes x 3 + 7 edges x 2
        let nodes = d
            .text
            .split("*NODE, NSET=NALL\n")
            .nth(1)
            .unwrap()
            .split("*ELEMENT")
            .next()
            .unwrap()
            .lines()
            .count();
        assert_eq!(nodes, 6 * 3 + 7 * 2);
        assert!(d.text.contains("C3D20R"));
        let dat = " total force (fx,fy,fz) for set NBOT and time  0.1000000E+00\n\n        1.0E-01  2.5E+00  0.0E+00\n";
        assert_eq!(parse_totals(dat), vec![(0.1, [0.1, 2.5, 0.0])]);
        let ys = [0.0, 1.0, 4.0, 9.0];
        assert!((interpolate(&[0.0, 1.0, 2.0, 3.0], &ys, 1.5).unwrap() - 2.25).abs() < 1e-12);
    }
}
