//! Verification of the re-meshing by nodal wear (Hartung et al. 2021,
//! Section 2.4, Eq. 50-58, Fig. 8) on hand-checkable meshes and on a mesh of
//! the crate's mesher.
//!
//! The block of Fig. 8 is `QuadMesh::rectangle(30, 12, 3, 2)`: nodes `(i, j)`
//! at id `4 j + i`, x = 10 i, y = -12 + 6 j; bottom 0..=3 (worn), sides 4
//! (x = 0) and 7 (x = 30) at y = -6, inner 5 and 6, top 8..=11.

use nalgebra::{DMatrix, DVector};
use treadwear::bench::mesh::{preconditioned_block, BlockShape};
use treadwear::geometry::SeedParams;
use treadwear::mesh::{mesh_contour, quad_figures, MeshParams, QuadMesh};
use treadwear::wear::{
    tributary_lengths, FreeEdges, InnerRule, NodalWear, RemeshError, RemeshParams, Remesher,
};

fn fig8() -> QuadMesh {
    QuadMesh::rectangle(30.0, 12.0, 3, 2)
}

fn bottom(m: &QuadMesh) -> Vec<usize> {
    m.node_set("bottom").unwrap().to_vec()
}

/// Top nodes are never written: bit-exact.
fn assert_top_fixed(m: &QuadMesh, x: &[[f64; 2]]) {
    for &n in m.node_set("top").unwrap() {
        assert_eq!(x[n], m.nodes[n], "top node {n} moved");
    }
}

/// Eq. 50: A0 = half of each worn-boundary face at the node. Bottom edges
/// are 10 mm: corners 5, inner bottom nodes 10. With the side node 4 worn
/// too, the face 4-0 (6 mm) is worn boundary: A0_0 = 5 + 3 = 8, A0_4 = 3
/// (its face to the top node 8 is not). The free function agrees.
#[test]
fn fig8_tributary_lengths_by_hand() {
    let m = fig8();
    let r = Remesher::new(&m, &bottom(&m), RemeshParams::default()).unwrap();
    assert_eq!(r.a0(), &[5.0, 10.0, 10.0, 5.0]);
    let worn = [0, 1, 2, 3, 4];
    let r = Remesher::new(&m, &worn, RemeshParams::default()).unwrap();
    assert_eq!(r.a0(), &[8.0, 10.0, 10.0, 5.0, 3.0]);
    assert_eq!(tributary_lengths(&m, &m.nodes, &worn), r.a0());
    assert_eq!(r.inner(), &[5, 6]);
}

/// Uniform wear h = 0.5 on the bottom. Hand derivation: bottom nodes move
/// up by h to y = -11.5 (normals (0, -1)). Side node 4: mover 0, edges to 5
/// (d = (0,6)·(10,0) = 0) and 8 (d = (0,6)·(0,6) = 36): k = 8, d/ΔX = 6,
/// u = 0.5 * 6 / (6 + 6) = h/2 up: y = -5.75 (node 7 alike). Inner nodes,
/// Eq. 54 times -4 at node 5: 12 y5 = 4 y_bottom + 2 y4 + 2 y6 + 4 y_top;
/// by symmetry y6 = y5, so y5 = (4 (-11.5) + 2 (-5.75)) / 10 = -5.75, and
/// x5 = 10, x6 = 20 (12 x5 = 80 + 2 x6, 12 x6 = 220 + 2 x5). Area lost =
/// h * 30 = 15 = Σ h A0: the first move already matches (one iteration).
#[test]
fn fig8_uniform_wear_moves_by_hand() {
    let m = fig8();
    let r = Remesher::new(&m, &bottom(&m), RemeshParams::default()).unwrap();
    let h = 0.5;
    let mv = r
        .apply(&m.nodes, &m.nodes, NodalWear::Height(&[h; 4]))
        .unwrap();
    println!(
        "uniform: area lost {} mm^2, nodal {} mm^2, iterations {}",
        mv.area_lost_mm2, mv.nodal_volume_mm2, mv.abrasion_iterations
    );
    assert!((mv.area_lost_mm2 - h * 30.0).abs() < 1e-12);
    assert!((mv.nodal_volume_mm2 - h * 30.0).abs() < 1e-12);
    assert_eq!(mv.abrasion_iterations, 1);
    assert!(mv.abrasion_converged);
    let expect: [(usize, [f64; 2]); 8] = [
        (0, [0.0, -11.5]),
        (1, [10.0, -11.5]),
        (2, [20.0, -11.5]),
        (3, [30.0, -11.5]),
        (4, [0.0, -5.75]),
        (7, [30.0, -5.75]),
        (5, [10.0, -5.75]),
        (6, [20.0, -5.75]),
    ];
    for (n, p) in expect {
        let q = mv.nodes[n];
        assert!(
            (q[0] - p[0]).abs() < 1e-12 && (q[1] - p[1]).abs() < 1e-12,
            "node {n}: {q:?}, expected {p:?}"
        );
    }
    assert_eq!(mv.free_moved, 2);
    assert_top_fixed(&m, &mv.nodes);
    assert!((mv.min_scaled_jacobian - 1.0).abs() < 1e-12);
}

/// Linear profile h = [0.2, 0.4, 0.6, 0.8] (V = h A0 = [1, 4, 6, 4],
/// Σ V = 15). Without the iteration, the element volumes (half-edge quads)
/// are by hand E_0 = 5 (3 h_0 + h_1)/4 = 1.25, E_1 = 5 (3 h_1 + h_0)/4 +
/// 5 (3 h_1 + h_2)/4 = 4, E_2 = 6, E_3 = 3.75: on a straight bottom the
/// trapezoidal sum is exact in total (area lost = Σ V), but the end nodes
/// miss by ±0.25 mm^2. The iteration matches every node to 1e-9 Σ V.
#[test]
fn fig8_linear_wear_abrasion_iteration_matches_every_node() {
    let m = fig8();
    let h = [0.2, 0.4, 0.6, 0.8];
    let off = RemeshParams {
        abrasion: false,
        ..RemeshParams::default()
    };
    let r = Remesher::new(&m, &bottom(&m), off).unwrap();
    let mv = r.apply(&m.nodes, &m.nodes, NodalWear::Height(&h)).unwrap();
    println!(
        "linear, no iteration: E = {:?}, total mismatch {:e}, max node mismatch {:e}",
        mv.element_volume, mv.volume_mismatch, mv.max_node_mismatch
    );
    for (e, x) in mv.element_volume.iter().zip([1.25, 4.0, 6.0, 3.75]) {
        assert!((e - x).abs() < 1e-12, "{e} vs {x}");
    }
    assert!(mv.volume_mismatch.abs() < 1e-12);
    assert!((mv.max_node_mismatch - 0.25 / 15.0).abs() < 1e-12);
    assert!(!mv.abrasion_converged);

    let r = Remesher::new(&m, &bottom(&m), RemeshParams::default()).unwrap();
    let mv = r.apply(&m.nodes, &m.nodes, NodalWear::Height(&h)).unwrap();
    println!(
        "linear, iterated: {} moves, f = {:?}, total mismatch {:e}, max node mismatch {:e}",
        mv.abrasion_iterations, mv.abrasion_factors, mv.volume_mismatch, mv.max_node_mismatch
    );
    assert!(mv.abrasion_converged);
    assert!((mv.area_lost_mm2 - 15.0).abs() < 1e-9 * 15.0);
    for (e, v) in mv.element_volume.iter().zip([1.0, 4.0, 6.0, 4.0]) {
        assert!((e - v).abs() < 1e-9 * 15.0, "{e} vs {v}");
    }
    assert_top_fixed(&m, &mv.nodes);
}

/// Normals from a sheared current configuration (bottom y += 0.1 x): every
/// bottom node moves by h (-0.1, 1)/sqrt(1.01), so the bottom sweeps only
/// 30 h / sqrt(1.01): a total mismatch of 1/sqrt(1.01) - 1 = -0.496 %
/// without the iteration (to first order; the two corners' sideways moves
/// sweep opposite areas on the sides). The iteration removes it (1e-10).
#[test]
fn fig8_tilted_normals_total_mismatch_removed_by_iteration() {
    let m = fig8();
    let mut x_cur = m.nodes.clone();
    for &n in m.node_set("bottom").unwrap() {
        x_cur[n][1] += 0.1 * x_cur[n][0];
    }
    let h = [0.3; 4];
    let off = RemeshParams {
        abrasion: false,
        ..RemeshParams::default()
    };
    let mv0 = Remesher::new(&m, &bottom(&m), off)
        .unwrap()
        .apply(&m.nodes, &x_cur, NodalWear::Height(&h))
        .unwrap();
    let hand = 1.0 / 1.01f64.sqrt() - 1.0;
    let mv = Remesher::new(&m, &bottom(&m), RemeshParams::default())
        .unwrap()
        .apply(&m.nodes, &x_cur, NodalWear::Height(&h))
        .unwrap();
    println!(
        "tilted: mismatch without iteration {:.6e} (hand {hand:.6e}), with {:.3e} after {} moves, f = {:?}",
        mv0.volume_mismatch, mv.volume_mismatch, mv.abrasion_iterations, mv.abrasion_factors
    );
    assert!(
        (mv0.volume_mismatch - hand).abs() < 1e-4,
        "{}",
        mv0.volume_mismatch
    );
    assert!(mv.abrasion_converged && mv.volume_mismatch.abs() <= 1e-10);
    assert_top_fixed(&m, &mv.nodes);
}

/// Wear deeper than the block (h = 12.5 > 12): the bottom passes the top,
/// the mesh folds, and `apply` names the element with the lowest scaled
/// Jacobian (<= 0). Cross-check: the same move unchecked, scaled Jacobians
/// recomputed here, their minimum is at the named element with that value.
#[test]
fn fig8_too_deep_wear_names_the_inverted_element() {
    let m = fig8();
    let r = Remesher::new(&m, &bottom(&m), RemeshParams::default()).unwrap();
    let wear = NodalWear::Height(&[12.5; 4]);
    let err = r.apply(&m.nodes, &m.nodes, wear).unwrap_err();
    println!("{err}");
    let RemeshError::Inverted {
        element,
        scaled_jacobian,
    } = err
    else {
        panic!("expected Inverted, got {err:?}")
    };
    assert!(scaled_jacobian <= 0.0);
    let mv = r.apply_unchecked(&m.nodes, &m.nodes, wear, true).unwrap();
    let sj: Vec<f64> = m
        .elements
        .iter()
        .map(|el| quad_figures(el.map(|n| mv.nodes[n])).0)
        .collect();
    let min = sj.iter().copied().fold(f64::INFINITY, f64::min);
    assert_eq!(sj[element], min);
    assert_eq!(sj.iter().position(|&s| s == min), Some(element));
    assert_eq!(scaled_jacobian, min);
}

/// A smooth wear profile on a 6 x 4 mesh of the same block.
fn profile(n: usize) -> Vec<f64> {
    (0..n).map(|i| 0.3 + 0.2 * (i as f64).sin()).collect()
}

/// Eq. 54-56 against an independent dense solve: Eq. 54,
/// `f_i(x_in) = Σ_{e ∋ i} (centre_e - x_i)`, evaluated directly with the
/// outer nodes at their moved positions; it is affine in the inner
/// coordinates, so `K = [f(e_m) - f(0)]_m` and `r = -f(0)` (x and y
/// separately), solved by nalgebra's LU. Agreement to 1e-10 mm.
#[test]
fn inner_system_agrees_with_a_dense_solve() {
    let m = QuadMesh::rectangle(30.0, 12.0, 6, 4);
    let r = Remesher::new(&m, &bottom(&m), RemeshParams::default()).unwrap();
    let mv = r
        .apply(&m.nodes, &m.nodes, NodalWear::Height(&profile(7)))
        .unwrap();
    let inner = r.inner().to_vec();
    assert_eq!(inner.len(), 5 * 3);
    let f = |xin: &[f64], c: usize| -> Vec<f64> {
        let mut x: Vec<f64> = mv.nodes.iter().map(|p| p[c]).collect();
        for (k, &n) in inner.iter().enumerate() {
            x[n] = xin[k];
        }
        inner
            .iter()
            .map(|&i| {
                m.elements
                    .iter()
                    .filter(|el| el.contains(&i))
                    .map(|el| el.iter().map(|&a| x[a]).sum::<f64>() / 4.0 - x[i])
                    .sum()
            })
            .collect()
    };
    let n = inner.len();
    for c in 0..2 {
        let f0 = f(&vec![0.0; n], c);
        let mut k = DMatrix::<f64>::zeros(n, n);
        for col in 0..n {
            let mut e = vec![0.0; n];
            e[col] = 1.0;
            let fc = f(&e, c);
            for row in 0..n {
                k[(row, col)] = fc[row] - f0[row];
            }
        }
        let rhs = DVector::from_iterator(n, f0.iter().map(|v| -v));
        let sol = k.lu().solve(&rhs).unwrap();
        for (kk, &node) in inner.iter().enumerate() {
            let d = (sol[kk] - mv.nodes[node][c]).abs();
            assert!(d < 1e-10, "inner node {node} coordinate {c}: {d:e}");
        }
    }
    assert_top_fixed(&m, &mv.nodes);
}

/// Free boundary nodes on the sides of a rectangle (6 x 4, side rows at
/// y = -9, -6, -3, 3 mm apart) slide along the vertical sides: x stays
/// exactly 0 or 30. Eq. 53 row by row (module doc): row 1 moves
/// |u_corner| 3 / (3 + 3) = h/2, row 2 (mover row 1) h/4, row 3 (towards the top
/// node) h/8. Both edge choices of Eq. 52 give the same on a straight side.
#[test]
fn free_boundary_nodes_slide_along_the_sides() {
    let m = QuadMesh::rectangle(30.0, 12.0, 6, 4);
    let h = profile(7);
    for free_edges in [FreeEdges::ElementEdges, FreeEdges::BoundaryEdges] {
        let p = RemeshParams {
            free_edges,
            abrasion: false,
            ..RemeshParams::default()
        };
        let r = Remesher::new(&m, &bottom(&m), p).unwrap();
        let mv = r.apply(&m.nodes, &m.nodes, NodalWear::Height(&h)).unwrap();
        for (i, h_corner) in [(0, h[0]), (6, h[6])] {
            for j in 1..4 {
                let n = 7 * j + i;
                assert_eq!(mv.nodes[n][0], m.nodes[n][0], "node {n} left its side");
                let expect = m.nodes[n][1] + h_corner / 2f64.powi(j as i32);
                assert!((mv.nodes[n][1] - expect).abs() < 1e-12, "node {n}");
            }
        }
        assert_eq!(mv.free_moved, 6);
        assert_top_fixed(&m, &mv.nodes);
    }
}

/// Bad inputs are typed errors naming the node.
#[test]
fn bad_inputs_are_errors() {
    let m = fig8();
    let e = Remesher::new(&m, &[0, 1, 8], RemeshParams::default()).unwrap_err();
    assert!(matches!(e, RemeshError::WornNode { node: 8, .. }), "{e:?}");
    let e = Remesher::new(&m, &[0, 5], RemeshParams::default()).unwrap_err();
    assert!(matches!(e, RemeshError::WornNode { node: 5, .. }), "{e:?}");
    let e = Remesher::new(&m, &[0, 2], RemeshParams::default()).unwrap_err();
    assert!(
        matches!(e, RemeshError::NoTributaryLength { node: 0 }),
        "{e:?}"
    );
    let r = Remesher::new(&m, &bottom(&m), RemeshParams::default()).unwrap();
    let e = r
        .apply(
            &m.nodes,
            &m.nodes,
            NodalWear::Height(&[0.1, -0.1, 0.0, 0.0]),
        )
        .unwrap_err();
    assert!(matches!(e, RemeshError::BadWear { node: 1, .. }), "{e:?}");
    let bad = RemeshParams {
        f_max: 1.0,
        ..RemeshParams::default()
    };
    assert!(Remesher::new(&m, &bottom(&m), bad).is_err());
}

/// The pre-conditioned block of the crate's mesher (32 x 8, rounded leading
/// and trailing edges, S-shaped bottom), worn candidates = every boundary
/// node not on top (`free`), wear on the bottom only, rising linearly from
/// 0.01 to 0.03 mm along the block. Expected: the iteration matches area and
/// nodal volume to 1e-9, the mesh passes the check, top bit-exact. Then
/// without wear: the displacement rule moves nothing (bit-exact), the
/// position rule relaxes the graded interior (printed). Then AM: 50
/// increments of a fiftieth of the same wear without the iteration, the
/// reference updated each time: the area lost is printed against Σ V.
#[test]
fn preconditioned_block_mesh_from_the_mesher() {
    let (c, _) = preconditioned_block(&BlockShape::default());
    let p = MeshParams {
        seed: SeedParams::counts(32, 8),
        ..MeshParams::default()
    };
    let m = mesh_contour(&c, &p).unwrap().mesh;
    let worn = m.node_set("free").unwrap().to_vec();
    let on_bottom: Vec<bool> = worn
        .iter()
        .map(|n| m.node_set("bottom").unwrap().contains(n))
        .collect();
    let (x0, x1) = m
        .nodes
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
            (a.min(p[0]), b.max(p[0]))
        });
    let h: Vec<f64> = worn
        .iter()
        .zip(&on_bottom)
        .map(|(&n, &b)| {
            if b {
                0.01 + 0.02 * (m.nodes[n][0] - x0) / (x1 - x0)
            } else {
                0.0
            }
        })
        .collect();
    let r = Remesher::new(&m, &worn, RemeshParams::default()).unwrap();
    let no_iter = r
        .apply_unchecked(&m.nodes, &m.nodes, NodalWear::Height(&h), false)
        .unwrap();
    let mv = r.apply(&m.nodes, &m.nodes, NodalWear::Height(&h)).unwrap();
    println!(
        "32x8: Σ V {:.6} mm^2; mismatch without iteration {:.3e} (max node {:.3e}), with {:.3e} (max node {:.3e}) after {} moves; free nodes moved {}; min scaled Jacobian {:.4} (before {:.4})",
        mv.nodal_volume_mm2,
        no_iter.volume_mismatch,
        no_iter.max_node_mismatch,
        mv.volume_mismatch,
        mv.max_node_mismatch,
        mv.abrasion_iterations,
        mv.free_moved,
        mv.min_scaled_jacobian,
        r.check(&m.nodes).unwrap().0
    );
    assert!(mv.abrasion_converged);
    assert!(mv.volume_mismatch.abs() <= 1e-9);
    assert!(mv.min_scaled_jacobian >= 0.2);
    assert_top_fixed(&m, &mv.nodes);

    let zero = vec![0.0; worn.len()];
    let disp = RemeshParams {
        inner: InnerRule::Displacements,
        ..RemeshParams::default()
    };
    let rd = Remesher::new(&m, &worn, disp).unwrap();
    let still = rd
        .apply(&m.nodes, &m.nodes, NodalWear::Height(&zero))
        .unwrap();
    assert_eq!(still.nodes, m.nodes);
    let relaxed = r
        .apply(&m.nodes, &m.nodes, NodalWear::Height(&zero))
        .unwrap();
    let shift = relaxed
        .nodes
        .iter()
        .zip(&m.nodes)
        .map(|(a, b)| (a[0] - b[0]).hypot(a[1] - b[1]))
        .fold(0.0, f64::max);
    println!("32x8 without wear: position rule moves inner nodes by up to {shift:.4} mm, displacement rule by 0");
    assert_top_fixed(&m, &relaxed.nodes);

    let steps = 50;
    let dt = 0.1;
    let rate: Vec<f64> = h
        .iter()
        .zip(r.a0())
        .map(|(h, a)| h * a / (steps as f64 * dt))
        .collect();
    let mut x = m.nodes.clone();
    let mut lost = 0.0;
    let mut min_sj = f64::INFINITY;
    for _ in 0..steps {
        let inc = rd.apply_increment(&x, &x, &rate, dt, false).unwrap();
        lost += inc.area_lost_mm2;
        min_sj = min_sj.min(inc.min_scaled_jacobian);
        x = inc.nodes;
    }
    let am_mismatch = (lost - mv.nodal_volume_mm2) / mv.nodal_volume_mm2;
    println!(
        "32x8 AM, {steps} increments without iteration: area lost {lost:.6} mm^2 vs Σ V {:.6} ({am_mismatch:.3e}), min scaled Jacobian {min_sj:.4}",
        mv.nodal_volume_mm2
    );
    assert!(am_mismatch.abs() < 0.01);
    assert_top_fixed(&m, &x);
}
