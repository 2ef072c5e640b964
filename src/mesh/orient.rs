//! The leading edge carried by a mesh. It is decided once, from the block's
//! contour, by [`crate::geometry::orient::decide`] when the mesh is built
//! ([`super::mesh_contour`], [`super::block_mesh`]), and stored as the side
//! of the node set `leading` ([`QuadMesh::leading_side`]); the FE solver
//! reads it from the sets. [`apply_leading`] is what a later stage does
//! with a mesh it is given: keep the carried side, or put it where the user
//! says.

use super::{MeshError, QuadMesh};
use crate::geometry::orient::{detect, LeadingOption, OrientParams, Side};

/// Keep (`Auto`) or set (`MinX` / `MaxX`) the leading side of `mesh`;
/// returns the side and one line on why. With `Auto` the outline is measured
/// ([`detect`]) to say whether it agrees with the carried side. Errors when
/// the mesh carries no leading side (sets `leading`/`trailing` missing or
/// not on opposite sides).
pub fn apply_leading(
    mesh: &mut QuadMesh,
    option: LeadingOption,
) -> Result<(Side, String), MeshError> {
    let current = mesh.leading_side().ok_or(MeshError::NoLeadingSide {
        leading_nodes: mesh.node_sets.leading.len(),
        trailing_nodes: mesh.node_sets.trailing.len(),
    })?;
    let want = match option {
        LeadingOption::Auto => {
            let d = super::outline(mesh).and_then(|c| detect(&c, &OrientParams::default()).ok());
            let how = match d.map(|d| (d.leading, d)) {
                Some((Some(s), d)) if s == current => format!(
                    "; its outline is more worn there: bottom lift {:.3} mm at min x, {:.3} mm at max x",
                    d.lift_min_x_mm, d.lift_max_x_mm
                ),
                Some((Some(s), d)) => format!(
                    "; note: its outline looks more worn at {s} (bottom lift {:.3} mm at min x, {:.3} mm at max x): give --leading {s} if the counter surface reached that side first",
                    d.lift_min_x_mm, d.lift_max_x_mm
                ),
                _ => "; its outline is not clearly asymmetric".to_string(),
            };
            return Ok((
                current,
                format!("leading edge at {current} (the mesh's node set 'leading'{how})"),
            ));
        }
        LeadingOption::MinX => Side::MinX,
        LeadingOption::MaxX => Side::MaxX,
    };
    if mesh.orient(want) {
        Ok((
            want,
            format!("leading edge at {want} (given by --leading {want}; the mesh's node sets 'leading' and 'trailing' were swapped)"),
        ))
    } else {
        Ok((
            want,
            format!(
                "leading edge at {want} (given by --leading {want}, as in the mesh's node sets)"
            ),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `apply_leading` keeps or swaps the sets; a mesh without a carried
    /// side is refused.
    #[test]
    fn apply_leading_keeps_or_swaps() {
        let mut m = QuadMesh::rectangle(30.0, 11.245, 25, 9);
        assert_eq!(m.leading_side(), Some(Side::MinX));
        let (s, why) = apply_leading(&mut m, LeadingOption::Auto).unwrap();
        assert_eq!(s, Side::MinX);
        assert!(why.contains("not clearly asymmetric"), "{why}");
        let (s, why) = apply_leading(&mut m, LeadingOption::MaxX).unwrap();
        assert_eq!((s, m.leading_side()), (Side::MaxX, Some(Side::MaxX)));
        assert!(why.contains("swapped"), "{why}");
        m.node_sets.remove("trailing");
        assert!(apply_leading(&mut m, LeadingOption::Auto).is_err());
    }
}
