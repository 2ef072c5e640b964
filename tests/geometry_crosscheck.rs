//! Independent checks of the contour and mesh areas and of interpolating a
//! coarse outline, with the two crates used for that:
//!
//! * `delaunator` (`geometry::triangulate`): the Delaunay triangles inside a
//!   contour tile it, so their area equals the shoelace area of the contour,
//!   and the triangles of a quad mesh's outline cover exactly the quad
//!   elements' area (no gap, no overlap).
//! * `splines` (`geometry::resample`): a coarse outline (a node every ~1 mm,
//!   as the boundary of a wear mesh) interpolated by Catmull-Rom lies closer
//!   to the dense contour it was taken from than its chords do.

use std::path::Path;
use treadwear::geometry::resample::{resample_closed, ClosedCurve, CORNER_DEG};
use treadwear::geometry::triangulate::{triangulate_contour, triangulate_polygon};
use treadwear::geometry::Contour;
use treadwear::mesh::{mesh_contour, outline, MeshParams};
use treadwear::polygon::{distance_to_polyline, signed_area};

/// The sample's ground-truth contours (mm): (name, points).
fn sample_contours() -> Vec<(String, Vec<[f64; 2]>)> {
    let mut out = Vec::new();
    for t in ["p0.8-v10", "p1.2-v100"] {
        let p = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("samples/lab-a/tests")
            .join(t)
            .join("truth.json");
        let truth: serde_json::Value = serde_json::from_slice(&std::fs::read(&p).unwrap()).unwrap();
        for key in ["before_contour_mm", "after_contour_mm"] {
            let pts = truth[key]
                .as_array()
                .unwrap()
                .iter()
                .map(|p| [p[0].as_f64().unwrap(), p[1].as_f64().unwrap()])
                .collect();
            out.push((format!("{t} {key}"), pts));
        }
    }
    out
}

#[test]
fn delaunay_triangles_tile_the_sample_contours() {
    for (name, pts) in sample_contours() {
        let c = Contour::new(pts);
        let t = triangulate_contour(&c);
        let (tri, shoelace) = (t.area(), c.area());
        println!(
            "{name}: {} points, {} triangles, {} contour edges missing, triangles {tri:.6} mm^2, shoelace {shoelace:.6} mm^2",
            c.points.len(),
            t.triangles.len(),
            t.missing_edges()
        );
        assert_eq!(t.missing_edges(), 0, "{name}");
        assert!(
            ((tri - shoelace) / shoelace).abs() < 1e-12,
            "{name}: {tri} vs {shoelace}"
        );
    }
}

#[test]
fn a_quad_mesh_covers_its_outline_exactly() {
    let (_, pts) = &sample_contours()[0];
    let params = MeshParams::default();
    let m = mesh_contour(&Contour::new(pts.clone()), &params)
        .unwrap()
        .mesh;
    let o = outline(&m).unwrap();
    let t = triangulate_contour(&o);
    assert_eq!(t.missing_edges(), 0);
    let (quads, tri) = (m.area(), t.area());
    println!(
        "mesh of {} elements: quads {quads:.9} mm^2, Delaunay triangles of its outline {tri:.9} mm^2",
        m.elements.len()
    );
    assert!(((quads - tri) / tri).abs() < 1e-12, "{quads} vs {tri}");
    // every element has positive area: no element folds over another
    assert!((0..m.elements.len()).all(|e| m.element_area(e) > 0.0));
}

/// Distance statistics (RMS, max) of `pts` from the closed polyline `to`.
fn deviation(pts: &[[f64; 2]], to: &[[f64; 2]]) -> (f64, f64) {
    let d: Vec<f64> = pts.iter().map(|&p| distance_to_polyline(p, to)).collect();
    let rms = (d.iter().map(|x| x * x).sum::<f64>() / d.len() as f64).sqrt();
    (rms, d.iter().cloned().fold(0.0, f64::max))
}

/// Points of a closed polyline at `n` equal arc-length steps along its chords.
fn along_chords(p: &[[f64; 2]], n: usize) -> Vec<[f64; 2]> {
    let m = p.len();
    let mut s = vec![0.0];
    for k in 0..m {
        let (a, b) = (p[k], p[(k + 1) % m]);
        s.push(s[k] + (b[0] - a[0]).hypot(b[1] - a[1]));
    }
    let mut out = Vec::with_capacity(n);
    let mut k = 0;
    for j in 0..n {
        let t = s[m] * j as f64 / n as f64;
        while s[k + 1] < t {
            k += 1;
        }
        let u = (t - s[k]) / (s[k + 1] - s[k]);
        let (a, b) = (p[k], p[(k + 1) % m]);
        out.push([a[0] + u * (b[0] - a[0]), a[1] + u * (b[1] - a[1])]);
    }
    out
}

/// Every `step`-th point of `p`, as a mesh boundary takes a node every
/// `step` contour points.
fn coarse(p: &[[f64; 2]], step: usize) -> Vec<[f64; 2]> {
    p.iter().step_by(step).copied().collect()
}

#[test]
fn catmull_rom_follows_a_coarse_outline_closer_than_its_chords() {
    // An ellipse 30 x 11 mm with 48 points: the exact curve is known.
    let (a, b) = (15.0, 5.5);
    let ell = |n: usize| -> Vec<[f64; 2]> {
        (0..n)
            .map(|k| {
                let t = std::f64::consts::TAU * k as f64 / n as f64;
                [a * t.cos(), b * t.sin()]
            })
            .collect()
    };
    let truth = ell(20_000);
    let pts = ell(48);
    let (cr, lin) = (
        resample_closed(&pts, 2000).unwrap(),
        along_chords(&pts, 2000),
    );
    let (d_cr, d_lin) = (deviation(&cr, &truth), deviation(&lin, &truth));
    let exact = std::f64::consts::PI * a * b;
    let (e_cr, e_lin) = (
        signed_area(&cr) / exact - 1.0,
        signed_area(&lin) / exact - 1.0,
    );
    println!(
        "ellipse, 48 points: Catmull-Rom RMS {:.2e} max {:.2e} mm, area {e_cr:+.2e}; chords RMS {:.2e} max {:.2e} mm, area {e_lin:+.2e}",
        d_cr.0, d_cr.1, d_lin.0, d_lin.1
    );
    assert!(d_cr.1 < 0.1 * d_lin.1 && e_cr.abs() < 0.1 * e_lin.abs());

    // The sample's contours, every 50th point (~1 mm apart, the node spacing
    // of the bottom of a 32 x 8 wear mesh), against the dense contour.
    for (name, dense) in sample_contours() {
        let c = coarse(&dense, 50);
        let (cr, lin) = (resample_closed(&c, 4000).unwrap(), along_chords(&c, 4000));
        let (d_cr, d_lin) = (deviation(&cr, &dense), deviation(&lin, &dense));
        let area = signed_area(&dense).abs();
        let (e_cr, e_lin) = (
            signed_area(&cr).abs() - area,
            signed_area(&lin).abs() - area,
        );
        println!(
            "{name}, {} of {} points: Catmull-Rom RMS {:.4} max {:.4} mm, area {e_cr:+.4} mm^2; chords RMS {:.4} max {:.4} mm, area {e_lin:+.4} mm^2",
            c.len(),
            dense.len(),
            d_cr.0,
            d_cr.1,
            d_lin.0,
            d_lin.1
        );
        // the corners between samples are cut by both; the rounded parts less
        assert!(e_cr.abs() < e_lin.abs(), "{name}");
    }
    // The outline of the 25 x 9 mesh of the before contour (corners are nodes).
    let (_, dense) = &sample_contours()[0];
    let m = mesh_contour(&Contour::new(dense.clone()), &MeshParams::default())
        .unwrap()
        .mesh;
    let o = outline(&m).unwrap().points;
    let (cr, lin) = (resample_closed(&o, 4000).unwrap(), along_chords(&o, 4000));
    let (d_cr, d_lin) = (deviation(&cr, dense), deviation(&lin, dense));
    let area = signed_area(dense).abs();
    let (e_cr, e_lin) = (
        signed_area(&cr).abs() - area,
        signed_area(&lin).abs() - area,
    );
    println!(
        "mesh outline, {} nodes: Catmull-Rom RMS {:.4} max {:.4} mm, area {e_cr:+.4} mm^2; chords RMS {:.4} max {:.4} mm, area {e_lin:+.4} mm^2",
        o.len(),
        d_cr.0,
        d_cr.1,
        d_lin.0,
        d_lin.1
    );
    assert!(d_cr.0 < 0.7 * d_lin.0 && d_cr.1 < 0.7 * d_lin.1);
    assert!(e_cr.abs() < 0.1 * e_lin.abs());
}

#[test]
fn the_curve_passes_through_its_points() {
    let (_, dense) = &sample_contours()[0];
    let c = coarse(dense, 50);
    let curve = ClosedCurve::new(&c, CORNER_DEG).unwrap();
    let mut s = 0.0;
    for k in 0..c.len() {
        let q = curve.point(s);
        assert!((q[0] - c[k][0]).abs() < 1e-9 && (q[1] - c[k][1]).abs() < 1e-9);
        let n = c[(k + 1) % c.len()];
        s += (n[0] - c[k][0]).hypot(n[1] - c[k][1]);
    }
    assert!((s - curve.chord_length()).abs() < 1e-9);
    // the Delaunay triangles of the resampled curve agree with its shoelace area
    let r = resample_closed(&c, 1500).unwrap();
    let t = triangulate_polygon(&r);
    assert_eq!(t.missing_edges(), 0);
    assert!((t.area() / signed_area(&r).abs() - 1.0).abs() < 1e-12);
}
