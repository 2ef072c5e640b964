//! The synthetic experiment with a known answer (Section 3.3.3).
//!
//! The bundled campaign's after photos show an analytic worn shape
//! ([`super::shape`], with a `center_excess` that only the balance sees):
//! the model-free case, where the difference between experiment and
//! simulation is unknown. Here the after photo shows instead what the
//! project's own wear simulation made of the before block with a declared
//! truth law: the before contour is meshed as `treadwear run` meshes it (by
//! default the very contour the photo chain measures on the before photo,
//! so that `run` rebuilds the same mesh and simulation), the multi-run wear
//! test runs on it (the caller does both,
//! [`crate::pipeline::samples::simulated_experiment`]), and the simulated
//! wear is drawn into the after photo. Then
//!
//! - run with the truth law, `treadwear run` must find no difference between
//!   the simulated and the photo-measured worn contour beyond the accuracy
//!   of the photo chain, and the photo mass loss must equal the simulated one;
//! - run with another law, the difference must be the difference of the two
//!   simulations, region by region.
//!
//! **The worn outline.** The simulation's worn outline is the mesh's
//! boundary polygon (a node every ~1 mm along the bottom). Drawn as it is,
//! its chords would cut the smooth pre-conditioned outline where nothing
//! wore (the fillets and sides) and shift the photo area by the chord
//! deficit of the mesh. So the simulated *displacement* of the boundary
//! nodes is drawn instead: every vertex of the dense truth before outline is
//! moved by the displacement interpolated linearly between the two boundary
//! nodes of the mesh segment nearest to it ([`transfer_displacement`]).
//! Where the mesh did not move (top, sides above the contact) the after
//! outline is the before outline exactly; along the bottom the wear depth
//! of the photo is the simulation's, linear between nodes, as
//! `compare_contours` reads the simulated outline.

use super::render::{render_pair_with_after, spec_shapes, SynthPair};
use super::spec::CaseSpec;
use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// Largest distance of a truth outline vertex from the before mesh outline
/// accepted by [`transfer_displacement`], mm. The mesh is built on that
/// outline, so the gap is the chord sag of the mesh: a few µm along the
/// bottom, but 0.11 mm on the leading fillet of `samples/lab-a`'s
/// `p1.2-v100` (radius ~1.5 mm, 8 elements through the height: sag =
/// c^2 / 8r). More means the two are not in the same frame.
pub const MAX_TRANSFER_GAP_MM: f64 = 0.25;

/// The wear simulation behind a synthetic experiment (`truth.json` key
/// `simulation`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SimulatedWear {
    /// The declared truth law V̇_w = k_w Ḋ_s^a_w (Eq. 42), whole-block basis.
    pub k_w: f64,
    pub a_w: f64,
    /// "block" (Eq. 59-60).
    pub basis: String,
    /// Where the law came from.
    pub law_source: String,
    /// "post-processing" or "adaptive".
    pub algorithm: String,
    /// Runs simulated.
    pub runs: usize,
    /// Mesh density (elements along the contact surface, through the height).
    pub nx: usize,
    pub ny: usize,
    /// Wear spreading length, mm.
    pub spread_mm: f64,
    /// Test condition and the friction coefficient used.
    pub pressure_mpa: f64,
    pub velocity_mm_s: f64,
    pub mu_sp: f64,
    /// Boundary of the mesh before and after the wear test (same nodes in
    /// the same order), block frame, mm.
    pub mesh_before_mm: Vec<[f64; 2]>,
    pub mesh_after_mm: Vec<[f64; 2]>,
    /// Simulated cumulative mass loss after each run, mg.
    pub mass_loss_mg: Vec<f64>,
}

/// The nearest point of the closed polyline `poly` to `p`: (segment index
/// i from vertex i to i + 1, parameter t in 0..1, distance).
fn nearest_on_closed(p: [f64; 2], poly: &[[f64; 2]]) -> (usize, f64, f64) {
    let n = poly.len();
    let mut best = (0, 0.0, f64::INFINITY);
    for i in 0..n {
        let a = poly[i];
        let b = poly[(i + 1) % n];
        let d = [b[0] - a[0], b[1] - a[1]];
        let l2 = d[0] * d[0] + d[1] * d[1];
        let t = if l2 > 0.0 {
            (((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / l2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let q = [a[0] + t * d[0], a[1] + t * d[1]];
        let dist = ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt();
        if dist < best.2 {
            best = (i, t, dist);
        }
    }
    best
}

/// Move every vertex of `outline` by the displacement of the mesh boundary
/// from `mesh_before` to `mesh_after` (same nodes, same order), linear
/// between the two nodes of the `mesh_before` segment nearest to the
/// vertex. Errors if the two node lists differ in length or a vertex lies
/// more than [`MAX_TRANSFER_GAP_MM`] from `mesh_before`.
pub fn transfer_displacement(
    outline: &[[f64; 2]],
    mesh_before: &[[f64; 2]],
    mesh_after: &[[f64; 2]],
) -> Result<Vec<[f64; 2]>> {
    let bad = |value: String, reason: &str| Error::Argument {
        name: "simulated worn outline".into(),
        value,
        reason: reason.into(),
    };
    if mesh_before.len() != mesh_after.len() || mesh_before.len() < 3 {
        return Err(bad(
            format!("{} vs {} nodes", mesh_before.len(), mesh_after.len()),
            "the mesh boundary before and after the wear test must have the same nodes (>= 3)",
        ));
    }
    let n = mesh_before.len();
    let disp: Vec<[f64; 2]> = mesh_before
        .iter()
        .zip(mesh_after)
        .map(|(b, a)| [a[0] - b[0], a[1] - b[1]])
        .collect();
    outline
        .iter()
        .map(|&p| {
            let (i, t, dist) = nearest_on_closed(p, mesh_before);
            if dist > MAX_TRANSFER_GAP_MM {
                return Err(bad(
                    format!("vertex ({:.4}, {:.4}) mm, {dist:.4} mm away", p[0], p[1]),
                    "the outline and the mesh boundary are not in the same frame",
                ));
            }
            let (d0, d1) = (disp[i], disp[(i + 1) % n]);
            Ok([
                p[0] + (1.0 - t) * d0[0] + t * d1[0],
                p[1] + (1.0 - t) * d0[1] + t * d1[1],
            ])
        })
        .collect()
}

/// The photo case of a synthetic experiment: `spec` without stuck
/// particles, centre excess or shadow (see [`render_pair_with_after`]).
pub fn experiment_spec(spec: &CaseSpec) -> CaseSpec {
    let mut s = spec.clone();
    s.particles = 0;
    s.center_excess = 0.0;
    s.shadow = false;
    s
}

/// The pre-conditioned outline of `spec` in the block frame, mm (what the
/// simulation must be meshed on).
pub fn before_outline(spec: &CaseSpec) -> Result<Vec<[f64; 2]>> {
    Ok(spec_shapes(&experiment_spec(spec))?.before_poly)
}

/// Render the synthetic experiment of `spec` after the simulation `sim`
/// (run on a mesh of the case's before outline, in the block frame or the
/// photo chain's mm frame, which agree to a few µm): the before photo of the case,
/// the after photo with the simulated displacement applied to the exact
/// before outline ([`transfer_displacement`]). The truth's weighed mass loss
/// is the simulated one (the simulation is the experiment), `simulation`
/// is `sim`, `after_contour_mm` the rendered worn outline. Deterministic.
pub fn experiment_pair(spec: &CaseSpec, sim: SimulatedWear) -> Result<SynthPair> {
    let spec = experiment_spec(spec);
    let before = spec_shapes(&spec)?.before_poly;
    let worn = transfer_displacement(&before, &sim.mesh_before_mm, &sim.mesh_after_mm)?;
    let worn: Vec<[f64; 2]> = worn
        .into_iter()
        .map(|p| [(p[0] * 1e6).round() / 1e6, (p[1] * 1e6).round() / 1e6])
        .collect();
    let mut pair = render_pair_with_after(&spec, &worn)?;
    pair.truth.mass_loss_weighed_mg = sim.mass_loss_mg.last().copied().unwrap_or(0.0);
    pair.truth.simulation = Some(sim);
    Ok(pair)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn transfer_moves_with_the_nodes_and_keeps_the_rest() {
        // unit square mesh boundary, the bottom edge lifted by 0.1 at x = 1
        let before = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        let after = [[0.0, 0.0], [1.0, 0.1], [1.0, 1.0], [0.0, 1.0]];
        let outline = [[0.5, 0.0], [0.0, 0.5], [0.5, 1.0], [1.0, 0.0]];
        let w = transfer_displacement(&outline, &before, &after).unwrap();
        assert!((w[0][1] - 0.05).abs() < 1e-12, "{w:?}");
        assert_eq!(w[1], [0.0, 0.5]);
        assert_eq!(w[2], [0.5, 1.0]);
        assert!((w[3][1] - 0.1).abs() < 1e-12);
        // a vertex far from the mesh is an error (another frame)
        assert!(transfer_displacement(&[[3.0, 3.0]], &before, &after).is_err());
        assert!(transfer_displacement(&outline, &before, &after[..3]).is_err());
    }
}
