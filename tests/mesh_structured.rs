//! Structured meshes of analytic and generated contours (Section 2.5.2,
//! Figs. 11-13): counts, orientation, node sets, quality, boundary fidelity
//! and areas.

use treadwear::bench::mesh::{ellipse, preconditioned_block, synth_contours, BlockShape};
use treadwear::geometry::{fit_smoothing_spline, seed_edges, Contour, SeedParams, SmoothingParams};
use treadwear::mesh::{
    boundary_fit, extrude, mesh_contour, structured_mesh, MeshParams, QuadMesh, StructuredParams,
};

fn params(nx: usize, ny: usize) -> MeshParams {
    MeshParams {
        seed: SeedParams { nx, ny },
        ..MeshParams::default()
    }
}

/// Goal: the mesh of a disc has the area of the inscribed polygon through
/// its boundary nodes. Corners are the points closest to the bounding-box
/// corners (45 degrees), each side is seeded with 4 equal arcs, so the
/// boundary is a regular 16-gon: A = 16/2 R^2 sin(2 pi / 16) (= 0.9745 pi R^2).
/// Reference: exact polygon area. Tolerance 1e-4 relative (the noise-free
/// fit deviates from the circle by < 1e-3 mm).
#[test]
fn disc_mesh_has_the_area_of_the_inscribed_16_gon() {
    let r = 5.0;
    let c = ellipse(r, r, [0.0, 0.0], 3000, 0.0, 1);
    let res = mesh_contour(&c, &params(4, 4)).unwrap();
    let exact = 8.0 * r * r * (std::f64::consts::TAU / 16.0).sin();
    let a = res.mesh.area();
    assert!(
        (a - exact).abs() < 1e-4 * exact,
        "mesh area {a}, 16-gon {exact}"
    );
    // Curved boundary edges would recover the disc: mesh + chord segments = spline area.
    let pi_r2 = std::f64::consts::PI * r * r;
    assert!((res.boundary.spline_area - pi_r2).abs() < 1e-4 * pi_r2);
    assert!(
        res.boundary.tiling_error.abs() < 1e-9 * pi_r2,
        "{:?}",
        res.boundary
    );
    assert_eq!(res.mesh.elements.len(), 16);
    assert!((0..16).all(|e| res.mesh.element_area(e) > 0.0));
}

/// An ellipse: area of the straight-edged mesh converges to pi a b at second
/// order in the seed spacing (chord sagitta ~ d^2).
#[test]
fn ellipse_area_error_falls_at_second_order() {
    let (a, b) = (6.0, 4.0);
    let c = ellipse(a, b, [10.0, -5.0], 4000, 0.0, 2);
    let exact = std::f64::consts::PI * a * b;
    let mut errs = Vec::new();
    for n in [4, 8, 16] {
        let mut p = params(n, n);
        p.structured.quality.min_scaled_jacobian = 0.05;
        let res = mesh_contour(&c, &p).unwrap();
        errs.push((exact - res.mesh.area()) / exact);
        assert!(res.boundary.tiling_error.abs() < 1e-9 * exact);
    }
    for k in 0..2 {
        let order = (errs[k] / errs[k + 1]).log2();
        assert!(
            (order - 2.0).abs() < 0.15,
            "observed order {order}, errors {errs:?}"
        );
    }
}

/// The acceptance checks of one contour at the paper's three densities.
fn accept(name: &str, c: &Contour, exact_area: Option<f64>) {
    let fit = fit_smoothing_spline(c, &SmoothingParams::default()).unwrap();
    for (nx, ny, elements) in [(25, 9, 225), (32, 8, 256), (54, 19, 1026)] {
        let seed = seed_edges(&fit.spline, &SeedParams { nx, ny }).unwrap();
        let m = structured_mesh(&fit.spline, &seed, &StructuredParams::default())
            .unwrap_or_else(|e| panic!("{name} {nx}x{ny}: {e}"));
        let mesh = &m.mesh;
        assert_eq!(mesh.elements.len(), elements);
        assert!(
            (0..elements).all(|e| mesh.element_area(e) > 0.0),
            "{name}: clockwise element"
        );
        if nx == 25 {
            assert!(
                m.quality.min_scaled_jacobian >= 0.5,
                "{name} 25x9: min scaled Jacobian {}",
                m.quality.min_scaled_jacobian
            );
        }
        let b = boundary_fit(&fit.spline, &m.seed, mesh);
        assert!(
            b.max_node_dev_mm < 0.005,
            "{name}: boundary node {} mm off",
            b.max_node_dev_mm
        );
        // Elements tile the region whose boundary follows the spline.
        assert!(b.tiling_error.abs() < 1e-9 * b.spline_area, "{name}: {b:?}");
        // Straight edges: chord sagitta only (see README, "Contour -> mesh").
        let limit = if nx == 54 { 0.0005 } else { 0.0015 };
        assert!(
            b.area_rel_error.abs() < limit,
            "{name} {nx}x{ny}: area error {}",
            b.area_rel_error
        );
        if let Some(a) = exact_area {
            assert!(
                (b.spline_area - a).abs() < 5e-4 * a,
                "{name}: spline area {} vs {a}",
                b.spline_area
            );
        }
        // Sets: the glued top at y = 0, contact nodes equidistant along the spline.
        let top = mesh.node_set("top").unwrap();
        assert_eq!(top.len(), nx + 1);
        // Interior top nodes on y = 0; the two top corners sit on the spline's
        // rounding of the sharp corner (below y = 0 by < the spline's max deviation).
        let ty: Vec<f64> = top.iter().map(|&n| mesh.nodes[n][1]).collect();
        assert!(
            ty[1..nx].iter().all(|y| y.abs() < 0.01),
            "{name}: top off y = 0: {ty:?}"
        );
        assert!(
            ty[0].abs() < 0.08 && ty[nx].abs() < 0.08,
            "{name}: top corners {ty:?}"
        );
        let arc: Vec<f64> = m
            .seed
            .bottom
            .iter()
            .map(|&t| fit.spline.arc_at(t))
            .collect();
        let d0 = arc[1] - arc[0];
        assert!(arc
            .windows(2)
            .all(|w| ((w[1] - w[0]) - d0).abs() < 1e-6 * d0));
        let free = mesh.node_set("free").unwrap();
        assert_eq!(free.len(), nx + 1 + 2 * (ny - 1));
        assert!(free.iter().all(|n| !top.contains(n)));
        let lead = mesh.node_set("leading").unwrap();
        let xl = lead
            .iter()
            .map(|&n| mesh.nodes[n][0])
            .fold(f64::MIN, f64::max);
        let xt = mesh
            .node_set("trailing")
            .unwrap()
            .iter()
            .map(|&n| mesh.nodes[n][0])
            .fold(f64::MAX, f64::min);
        assert!(xl < xt, "{name}: leading side must be at min x");
    }
}

#[test]
fn analytic_preconditioned_blocks_pass_acceptance() {
    for (k, shape) in [
        BlockShape::default(),
        BlockShape {
            px_per_mm: 25.0,
            seed: 2,
            ..BlockShape::default()
        },
        BlockShape {
            px_per_mm: 60.0,
            leading_radius: 1.0,
            s_amplitude: 0.2,
            seed: 3,
            ..BlockShape::default()
        },
    ]
    .iter()
    .enumerate()
    {
        let (noisy, exact) = preconditioned_block(shape);
        accept(&format!("analytic {k}"), &noisy, Some(exact.area()));
    }
}

#[test]
fn generated_photo_truth_contours_pass_acceptance() {
    let cases = synth_contours().unwrap();
    assert_eq!(cases.len(), 20);
    for (name, c, area) in &cases {
        accept(name, c, Some(*area));
    }
}

/// Fig. 13: 25 x 9 x 20 = 4500 (unworn) and 256 x 20 = 5120 (pre-conditioned)
/// hexahedra; volume = width x plane area.
#[test]
fn extrusions_have_the_papers_counts_and_volumes() {
    let q = QuadMesh::rectangle(30.0, 11.245, 25, 9);
    let h = extrude(&q, 20.0, 20).unwrap();
    assert_eq!(h.elements.len(), 4500);
    let (c, _) = preconditioned_block(&BlockShape::default());
    let res = mesh_contour(&c, &params(32, 8)).unwrap();
    let h = extrude(&res.mesh, 20.0, 20).unwrap();
    assert_eq!(h.elements.len(), 5120);
    assert_eq!(h.nodes.len(), 33 * 9 * 21);
    let v = h.volume();
    assert!((v - 20.0 * res.mesh.area()).abs() < 1e-9 * v, "{v}");
    assert!((0..h.elements.len()).all(|e| h.element_volume(e) > 0.0));
    // y renamed to z: the glued top is z = 0, the width runs along y.
    assert!(h
        .node_set("top")
        .unwrap()
        .iter()
        .all(|&n| h.nodes[n][2].abs() < 0.08));
    assert!(h
        .node_set("back")
        .unwrap()
        .iter()
        .all(|&n| h.nodes[n][1] == 20.0));
}
