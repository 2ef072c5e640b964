//! Subset of the paper's (p, v) grid on the 256-element pre-conditioned mesh
//! (32 x 8, meshed from the analytic pre-conditioned outline): the five steps
//! with the viscoelastic rubber complete and reach steady sliding, F_T/F_N
//! within 1 % of μ_sp over the last 10 % of the abrasive track (acceptance
//! criterion of issue 6). The full 20-condition grid is `treadwear bench fe --grid`.

use treadwear::bench::fe::{five_steps, preconditioned_mesh};

#[test]
fn preconditioned_block_reaches_steady_sliding_at_grid_subset() {
    let mesh = preconditioned_mesh(32, 8).unwrap();
    assert_eq!(mesh.elements.len(), 256);
    for &(p, v, mu) in &[(1.2, 100.0, 0.95), (0.4, 10.0, 1.2), (1.6, 3000.0, 0.8)] {
        let r = five_steps(&mesh, p, v, mu, 0.35).unwrap();
        println!(
            "p = {p}, v = {v}: completed {}, {} increments, {} Newton, steady error {:.3} %, {:?}",
            r.completed,
            r.increments,
            r.newton,
            100.0 * r.steady_error,
            r.failure
        );
        assert!(r.completed, "{:?}", r.failure);
        assert!(r.steady_error <= 0.01);
    }
}
