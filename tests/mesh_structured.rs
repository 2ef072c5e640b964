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
        seed: SeedParams::counts(nx, ny),
        ..MeshParams::default()
    }
}

/// Goal: the mesh of a disc has the area of the inscribed polygon through
/// its boundary nodes. Uniform seed (no grading, corners mid-edge). Corners are the points closest to the bounding-box
/// corners (45 degrees), each side is seeded with 4 equal arcs, so the
/// boundary is a regular 16-gon: A = 16/2 R^2 sin(2 pi / 16) (= 0.9745 pi R^2).
/// Reference: exact polygon area. Tolerance 1e-4 relative (the noise-free
/// fit deviates from the circle by < 1e-3 mm).
#[test]
fn disc_mesh_has_the_area_of_the_inscribed_16_gon() {
    let r = 5.0;
    let c = ellipse(r, r, [0.0, 0.0], 3000, 0.0, 1);
    let mut p = params(4, 4);
    p.seed = SeedParams::uniform(4, 4);
    let res = mesh_contour(&c, &p).unwrap();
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
/// order in the seed spacing (chord sagitta ~ d^2), uniform seed.
#[test]
fn ellipse_area_error_falls_at_second_order() {
    let (a, b) = (6.0, 4.0);
    let c = ellipse(a, b, [10.0, -5.0], 4000, 0.0, 2);
    let exact = std::f64::consts::PI * a * b;
    let mut errs = Vec::new();
    for n in [4, 8, 16] {
        let mut p = params(n, n);
        p.seed = SeedParams::uniform(n, n);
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
        let seed = seed_edges(&fit.spline, &SeedParams::counts(nx, ny)).unwrap();
        let m = structured_mesh(&fit.spline, &seed, &StructuredParams::default())
            .unwrap_or_else(|e| panic!("{name} {nx}x{ny}: {e}"));
        let mesh = &m.mesh;
        assert_eq!(mesh.elements.len(), elements);
        assert!(
            (0..elements).all(|e| mesh.element_area(e) > 0.0),
            "{name}: clockwise element"
        );
        // The corner-angle bound of the seed (149 deg) holds at every density.
        assert!(
            m.quality.min_scaled_jacobian >= 0.5,
            "{name} {nx}x{ny}: min scaled Jacobian {}",
            m.quality.min_scaled_jacobian
        );
        let b = boundary_fit(&fit.spline, &m.seed, mesh);
        assert!(
            b.max_node_dev_mm < 0.005,
            "{name}: boundary node {} mm off",
            b.max_node_dev_mm
        );
        // Elements tile the region whose boundary follows the spline.
        assert!(b.tiling_error.abs() < 1e-9 * b.spline_area, "{name}: {b:?}");
        // Straight edges: chord sagitta only (see README, "Contour -> mesh"),
        // within the acceptance of 0.1 % at every density with the graded seed.
        assert!(
            b.area_rel_error.abs() < 0.001,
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
        // Every top node on the glued line y = 0, corners included (the
        // glued-top fit has sharp corners on the top line).
        let ty: Vec<f64> = top.iter().map(|&n| mesh.nodes[n][1]).collect();
        assert!(
            ty.iter().all(|y| y.abs() < 1e-12),
            "{name}: top off y = 0: {ty:?}"
        );
        // The top corners are the spline's sharp corners, where the fitted
        // sides meet the top line.
        assert_eq!(fit.spline.sharp_corners().len(), 2, "{name}");
        for &n in &[top[0], top[nx]] {
            let p = mesh.nodes[n];
            assert!(
                fit.spline
                    .sharp_corners()
                    .iter()
                    .any(|&t| { (fit.spline.eval(t)[0] - p[0]).abs() < 1e-12 }),
                "{name}: top corner {p:?} is not a sharp corner of the spline"
            );
        }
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
    // y renamed to z: the glued top is z = 0 (exactly: glued-top fit), the
    // width runs along y.
    assert!(h
        .node_set("top")
        .unwrap()
        .iter()
        .all(|&n| h.nodes[n][2].abs() < 1e-12));
    assert!(h
        .node_set("back")
        .unwrap()
        .iter()
        .all(|&n| h.nodes[n][1] == 20.0));
}

/// Goal: the graded seed resolves a rounded corner of known radius while the
/// contact surface keeps the paper's equidistant spacing (Fig. 11b).
/// Shape: the 30 x 11.245 mm block with a quarter-circle fillet of radius
/// 1.5 mm at the leading (min-x) bottom corner and 0.5 mm at the trailing
/// one, flat contact surface, sharp top corners, noise-free and dense
/// (40 points per mm). Exact area: l h - (1 - pi/4) (R^2 + r^2).
/// Checks at 25 x 9: the straight-edged mesh area within 0.1 % of the exact
/// area (the earlier uniform seed is printed for comparison and must be
/// worse); the contact nodes on the flat part exactly equidistant, at
/// d = l_c / 25 with l_c the contact length between the bottom corners
/// (leading corner at the fillet's 45-degree point as R >= d, trailing one
/// where the 0.5 mm fillet has turned 20 degrees, as r < d; tolerance 0.2 %
/// for the spline's corner positions); the corner element's angle <= 149 deg.
#[test]
fn fillet_of_known_radius_is_resolved_with_equidistant_contact_nodes() {
    let (l, h, big, small) = (30.0, 11.245, 1.5, 0.5);
    let shape = BlockShape {
        length: l,
        height: h,
        leading_radius: big,
        trailing_radius: small,
        s_amplitude: 0.0,
        noise_px: 0.0,
        ..BlockShape::default()
    };
    let (_, c) = preconditioned_block(&shape);
    let pi = std::f64::consts::PI;
    let exact = l * h - (1.0 - pi / 4.0) * (big * big + small * small);
    let fit = fit_smoothing_spline(&c, &SmoothingParams::default()).unwrap();
    let s = &fit.spline;
    let mut errs = Vec::new();
    let mut on_fillet = Vec::new();
    for sp in [SeedParams::counts(25, 9), SeedParams::uniform(25, 9)] {
        let seed = seed_edges(s, &sp).unwrap();
        let m = structured_mesh(s, &seed, &StructuredParams::default()).unwrap();
        let err = (m.mesh.area() - exact) / exact;
        eprintln!("{sp:?}: area error {:+.4} %", 100.0 * err);
        errs.push(err);
        // Leading-side nodes above the corner and on the fillet (y < -h + R).
        on_fillet.push(
            m.seed.leading[1..]
                .iter()
                .filter(|&&t| s.eval(t)[1] < -h + big)
                .count(),
        );
        if errs.len() > 1 {
            break;
        }
        let b = boundary_fit(s, &m.seed, &m.mesh);
        assert!(b.max_node_dev_mm < 1e-9, "{b:?}");
        assert!(m.quality.min_scaled_jacobian >= (149f64).to_radians().sin() - 1e-9);
        // Contact nodes: equal arcs, straight (equal chords) on the flat part.
        let bottom: Vec<[f64; 2]> = m.seed.bottom.iter().map(|&t| s.eval(t)).collect();
        let arcs: Vec<f64> = m.seed.bottom.iter().map(|&t| s.arc_at(t)).collect();
        let lc = arcs[25] - arcs[0];
        let d = lc / 25.0;
        let lc_exact = (l - big - small) + big * pi / 4.0 + small * 20f64.to_radians();
        assert!(
            (lc - lc_exact).abs() < 2e-3 * lc_exact,
            "contact length {lc} vs {lc_exact}"
        );
        for i in 0..25 {
            let (p, q) = (bottom[i], bottom[i + 1]);
            let arc = arcs[i + 1] - arcs[i];
            assert!((arc - d).abs() < 1e-6 * d, "segment {i}: arc {arc}, d {d}");
            if p[0] >= big && q[0] <= l - small {
                let chord = (q[0] - p[0]).hypot(q[1] - p[1]);
                assert!(
                    (chord - d).abs() < 1e-6 * d,
                    "flat segment {i}: {chord} vs {d}"
                );
                assert!((p[1] + h).abs() < 1e-3, "flat node {i} at y = {}", p[1]);
            }
        }
    }
    assert!(errs[0].abs() < 1e-3, "graded seed: area error {}", errs[0]);
    assert!(
        errs[1].abs() > 1.5 * errs[0].abs(),
        "uniform {} vs graded {}",
        errs[1],
        errs[0]
    );
    // The graded side puts a node on the fillet's arc; the uniform one
    // (1.2 mm steps along a 1.18 mm half-arc) does not.
    assert_eq!(on_fillet[1], 0, "{on_fillet:?}");
    assert!(on_fillet[0] >= 1, "{on_fillet:?}");
}
