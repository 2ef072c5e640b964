//! Plausibility of a contour handed to the mesh stage (docs/mesh.md,
//! "Plausibility thresholds"): a contour in the wrong unit (µm, m), upside
//! down or with the block above y = 0 meshes without complaint and gives a
//! simulation of another block; these checks refuse it with the value found
//! and the limit.

use super::MeshError;
use crate::photo::plausible::{
    top_corner_deficit, BLOCK_LENGTH_RANGE_MM, MAX_HEIGHT_TO_LENGTH, MAX_TOP_CORNER_DEFICIT,
    TOP_CORNER_DEPTH_FRACTION,
};
use crate::polygon::Contour;

/// Smallest block height, mm: a block worn down to 0.1 mm has no tread left
/// to test, and a contour this flat is a contour in another unit.
pub const MIN_BLOCK_HEIGHT_MM: f64 = 0.1;

/// Largest part of the block's height that may lie above y = 0, the glued
/// top (the contour stage closes the contour along the top line at y = 0;
/// a hand-drawn contour may leave the top a little off). A contour mostly
/// at y > 0 is upside down or measured from the bottom.
pub const MAX_ABOVE_TOP_FRACTION: f64 = 0.05;

/// A length for a message: plain mm in the plausible range, else in
/// exponent form (1e300 is not 300 digits).
fn mm(v: f64) -> String {
    if v.abs() >= 1e5 || (v != 0.0 && v.abs() < 1e-3) {
        format!("{v:.3e}")
    } else {
        format!("{}", (v * 1e4).round() / 1e4)
    }
}

/// Check the size (length in [`BLOCK_LENGTH_RANGE_MM`], height between
/// [`MIN_BLOCK_HEIGHT_MM`] and [`MAX_HEIGHT_TO_LENGTH`] times the length) of
/// an unworn block `length` x `height`, mm.
pub fn check_block_size(length: f64, height: f64) -> Result<(), MeshError> {
    let [lo, hi] = BLOCK_LENGTH_RANGE_MM;
    if !(lo..=hi).contains(&length) {
        return Err(MeshError::Implausible(format!(
            "the block is {} mm long, outside the plausible tread block length {lo}..{hi} mm: \
             give the contour and --block in mm",
            mm(length)
        )));
    }
    if !(height >= MIN_BLOCK_HEIGHT_MM && height <= MAX_HEIGHT_TO_LENGTH * length) {
        return Err(MeshError::Implausible(format!(
            "the block is {} mm high for {} mm long (plausible: {MIN_BLOCK_HEIGHT_MM} mm .. \
             {MAX_HEIGHT_TO_LENGTH} x the length): a tread block is longer than high; \
             check the unit (mm) and the order length x height",
            mm(height),
            mm(length)
        )));
    }
    Ok(())
}

/// Check a block contour in mm: its size ([`check_block_size`]), the glued
/// top at y = 0 with the block below it ([`MAX_ABOVE_TOP_FRACTION`]) and
/// square top corners ([`MAX_TOP_CORNER_DEFICIT`]: rounded ones are the worn
/// face, i.e. the contour is upside down).
pub fn check_contour(c: &Contour) -> Result<(), MeshError> {
    let b = c.bbox();
    let (l, h) = (b[2] - b[0], b[3] - b[1]);
    check_block_size(l, h)?;
    if b[3].is_nan() || b[3] > MAX_ABOVE_TOP_FRACTION * h {
        return Err(MeshError::Implausible(format!(
            "the contour reaches y = {:.3} mm, {:.0} % of its height above y = 0 (limit {:.0} %): \
             y = 0 is the glued top and the block lies below it (y < 0), as `treadwear contour` writes it; \
             a contour at y > 0 is upside down or measured from the bottom",
            b[3],
            100.0 * b[3] / h,
            100.0 * MAX_ABOVE_TOP_FRACTION
        )));
    }
    let d = top_corner_deficit(c);
    if d > MAX_TOP_CORNER_DEFICIT {
        return Err(MeshError::Implausible(format!(
            "the top corners of the contour are rounded: {:.1} % of its width is missing {:.3} mm below the top \
             (limit {:.0} %; the glued top has square corners): the contour is probably upside down, with the worn \
             face at y = 0; mirror it (y -> -height - y)",
            100.0 * d,
            TOP_CORNER_DEPTH_FRACTION * h,
            100.0 * MAX_TOP_CORNER_DEFICIT
        )));
    }
    Ok(())
}

/// The quality figures must be finite numbers (an overflow in a mesh of an
/// absurd size gave "min scaled Jacobian inf").
pub fn check_finite_quality(
    min_scaled_jacobian: f64,
    max_aspect_ratio: f64,
) -> Result<(), MeshError> {
    if !(min_scaled_jacobian.is_finite() && max_aspect_ratio.is_finite()) {
        return Err(MeshError::Implausible(format!(
            "the mesh quality is not a finite number (min scaled Jacobian {min_scaled_jacobian}, \
             max aspect ratio {max_aspect_ratio}): the coordinates overflow; give the block in mm"
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rect(l: f64, h: f64, y0: f64) -> Contour {
        Contour::new(vec![[0.0, y0], [0.0, y0 - h], [l, y0 - h], [l, y0]])
    }

    #[test]
    fn sizes_outside_a_tread_block_are_refused() {
        assert!(check_block_size(30.0, 11.245).is_ok());
        for (l, h) in [
            (1e300, 1e300),
            (30e3, 11e3),
            (0.03, 0.011),
            (30.0, 78.0),
            (30.0, 0.01),
        ] {
            let e = check_block_size(l, h).unwrap_err().to_string();
            assert!(e.contains("mm"), "{e}");
        }
        assert!(check_finite_quality(0.6, 2.0).is_ok());
        assert!(check_finite_quality(f64::INFINITY, 2.0)
            .unwrap_err()
            .to_string()
            .contains("inf"));
    }

    #[test]
    fn huge_values_are_written_in_exponent_form() {
        let e = check_block_size(1e300, 1e300).unwrap_err().to_string();
        assert!(e.contains("1.000e300 mm long"), "{e}");
        assert_eq!(mm(30.00001), "30");
    }

    #[test]
    fn a_contour_above_y0_is_refused() {
        assert!(check_contour(&rect(30.0, 11.0, 0.0)).is_ok());
        let e = check_contour(&rect(30.0, 11.0, 11.0))
            .unwrap_err()
            .to_string();
        assert!(e.contains("above y = 0") && e.contains("limit 5 %"), "{e}");
    }
}
