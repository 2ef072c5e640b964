//! Peer check against CalculiX (ccx): frictionless compression of the glued
//! unworn block (25 x 9 Q4, 30 x 11.245 mm) with the long-term Yeoh law of
//! the paper (Table 1, κ0 of Eq. 19), p = 0.4, 0.8, 1.2 MPa.
//! Reference: ccx 2.x, one-element-thick C3D20R slab on the same element
//! layout (see `fe::calculix`). Acceptance: compression within 1.5 % at each
//! pressure (issue 6); the centre pressure within 3 % (nodal N/A against
//! extrapolated nodal stress, two different estimators of the same field).
//! Skipped with a note when `ccx` is not installed.

use treadwear::material::Yeoh;
use treadwear::mesh::QuadMesh;
use treadwear::pipeline::simulate::{ccx_available, compare_with_calculix};

#[test]
fn frictionless_compression_matches_calculix_within_1_5_percent() {
    if !ccx_available() {
        println!("NOTE: ccx (CalculiX) not found on PATH; peer comparison skipped (apt-get install calculix-ccx)");
        return;
    }
    let mesh = QuadMesh::rectangle(30.0, 11.245, 25, 9);
    let work = std::env::temp_dir().join(format!("treadwear-ccx-test-{}", std::process::id()));
    let c = compare_with_calculix(&mesh, &Yeoh::paper(), &[0.4, 0.8, 1.2], &work).unwrap();
    println!(
        "ccx wall {:.3} s, {} increments",
        c.ccx_wall_s, c.ccx_increments
    );
    for r in &c.rows {
        let e = (r.compression_fe_mm - r.compression_ccx_mm) / r.compression_ccx_mm;
        let ep = (r.centre_pressure_fe_mpa - r.centre_pressure_ccx_mpa) / r.centre_pressure_ccx_mpa;
        println!(
            "p = {:.1}: compression treadwear {:.5} mm, ccx {:.5} mm ({:+.3} %); centre pressure {:.4} vs {:.4} MPa ({:+.3} %); full contact {}",
            r.pressure_mpa, r.compression_fe_mm, r.compression_ccx_mm, 100.0 * e, r.centre_pressure_fe_mpa, r.centre_pressure_ccx_mpa, 100.0 * ep, r.full_contact
        );
        assert!(
            r.full_contact,
            "the rigid-plate deck assumes full bottom contact"
        );
        assert!(e.abs() < 0.015, "compression differs by {:.3} %", 100.0 * e);
        assert!(
            ep.abs() < 0.03,
            "centre pressure differs by {:.3} %",
            100.0 * ep
        );
    }
    let _ = std::fs::remove_dir_all(&work);
}
