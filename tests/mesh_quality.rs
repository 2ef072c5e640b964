//! Quality checks reject folded and badly shaped meshes, naming the element.

use treadwear::mesh::{
    check_hex, check_quad, extrude, quad_figures, MeshError, QuadMesh, QualityParams,
};

#[test]
fn folded_mesh_is_an_error_naming_the_element() {
    // 4 x 3 grid of 1 mm squares; node (1,1) pushed past node (2,1).
    let mut m = QuadMesh::rectangle(4.0, 3.0, 4, 3);
    let moved = 5 + 1; // id (i=1, j=1) = j (nx+1) + i
    m.nodes[moved][0] = 2.4;
    let first_bad = (0..m.elements.len())
        .find(|&e| quad_figures(m.elements[e].map(|n| m.nodes[n])).0 <= 0.0)
        .unwrap();
    match check_quad(&m, &QualityParams::default()) {
        Err(MeshError::Inverted {
            element,
            scaled_jacobian,
        }) => {
            assert_eq!(element, first_bad);
            assert!(m.elements[element].contains(&moved));
            assert!(scaled_jacobian <= 0.0);
            let msg = MeshError::Inverted {
                element,
                scaled_jacobian,
            }
            .to_string();
            assert!(msg.contains(&format!("element {element}")), "{msg}");
        }
        other => panic!("expected Inverted, got {other:?}"),
    }
    // The same fold in 3D.
    let h = extrude(&m, 2.0, 2).unwrap();
    assert!(matches!(
        check_hex(&h, &QualityParams::default()),
        Err(MeshError::Inverted { .. })
    ));
}

#[test]
fn sheared_element_is_bad_shape_and_long_one_is_stretched() {
    let mut m = QuadMesh::rectangle(4.0, 3.0, 4, 3);
    // Pull the top-right corner node (only in element 11, i=3, j=2) far
    // right: a valid but sharp element (sin of its smallest angle ~0.16).
    let n = 3 * 5 + 4;
    m.nodes[n] = [10.0, 0.0];
    let q = quad_figures(m.elements[11].map(|k| m.nodes[k]));
    assert!(q.0 > 0.0 && q.0 < 0.2, "{q:?}");
    match check_quad(&m, &QualityParams::default()) {
        Err(MeshError::BadShape { element, .. }) => assert_eq!(element, 11),
        other => panic!("expected BadShape, got {other:?}"),
    }
    let long = QuadMesh::rectangle(30.0, 1.0, 1, 1);
    assert!(matches!(
        check_quad(&long, &QualityParams::default()),
        Err(MeshError::Stretched { element: 0, .. })
    ));
    // The paper's unworn block passes with perfect figures.
    let q = check_quad(
        &QuadMesh::rectangle(30.0, 11.245, 25, 9),
        &QualityParams::default(),
    )
    .unwrap();
    assert!((q.min_scaled_jacobian - 1.0).abs() < 1e-12);
    assert!((q.min_angle_deg - 90.0).abs() < 1e-9 && (q.max_angle_deg - 90.0).abs() < 1e-9);
}
