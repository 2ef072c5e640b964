//! Pixel contour -> contour in mm (Section 2.5.2, "Contour scaling", Fig. 11a).

use super::PixelContour;
use crate::error::{Error, Result};
use crate::geometry::Contour;

/// A contour scaled to millimetres with the scale and origin that were used.
#[derive(Debug, Clone, PartialEq)]
pub struct Scaled {
    /// Block contour in mm: x from the block's leftmost point, y up, y = 0 at
    /// the top surface (block at y < 0), counter-clockwise.
    pub contour: Contour,
    /// Scale in px per mm.
    pub px_per_mm: f64,
    /// Row of the top surface (px) that maps to y = 0.
    pub top_y_px: f64,
    /// Column of the leftmost contour point (px) that maps to x = 0.
    pub x0_px: f64,
}

/// Scale a pixel contour to mm (Section 2.5.2): the two contour points with
/// the largest horizontal distance (the leftmost and the rightmost, Fig. 11a's
/// two black circles) are `length_mm` apart, so
/// `px_per_mm = (col_max - col_min) / length_mm`; then
/// `x = (col - col_min) / px_per_mm` and `y = (top_y - row) / px_per_mm`.
///
/// The top surface row is `top_y_px` when given (the paper's user-defined
/// top, FORMATS.md `top_y_px`), else the topmost contour row: the contour
/// chains of this module close along the top surface row, so their topmost
/// row is the top surface.
pub fn scale_to_mm(pixel: &PixelContour, length_mm: f64, top_y_px: Option<f64>) -> Result<Scaled> {
    if !(length_mm.is_finite() && length_mm > 0.0) {
        return Err(Error::Argument {
            name: "length_mm".into(),
            value: length_mm.to_string(),
            reason: "the block length must be a positive number of mm".into(),
        });
    }
    if pixel.points.len() < 3 {
        return Err(Error::stage(
            "contour scaling",
            format!(
                "the contour has {} points, at least 3 are needed",
                pixel.points.len()
            ),
        ));
    }
    let (mut cmin, mut cmax, mut rmin) = (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY);
    for p in &pixel.points {
        cmin = cmin.min(p[0]);
        cmax = cmax.max(p[0]);
        rmin = rmin.min(p[1]);
    }
    let span = cmax - cmin;
    if span.is_nan() || span <= 0.0 {
        return Err(Error::stage(
            "contour scaling",
            "the contour has no horizontal extent",
        ));
    }
    if let Some(t) = top_y_px {
        if !t.is_finite() {
            return Err(Error::Argument {
                name: "top_y".into(),
                value: t.to_string(),
                reason: "must be a finite row in px".into(),
            });
        }
    }
    let px_per_mm = span / length_mm;
    let top = top_y_px.unwrap_or(rmin);
    Ok(Scaled {
        contour: pixel_to_mm(pixel, px_per_mm, cmin, top),
        px_per_mm,
        top_y_px: top,
        x0_px: cmin,
    })
}

/// Apply a known scale and origin (Section 2.5.2):
/// `x = (col - x0_px) / px_per_mm`, `y = (top_y_px - row) / px_per_mm`.
/// The orientation is kept counter-clockwise (the row axis flips, so a
/// world-CCW pixel contour stays CCW in mm). Used for the after photo in the
/// frame of the before photo.
pub fn pixel_to_mm(pixel: &PixelContour, px_per_mm: f64, x0_px: f64, top_y_px: f64) -> Contour {
    let pts = pixel
        .points
        .iter()
        .map(|p| [(p[0] - x0_px) / px_per_mm, (top_y_px - p[1]) / px_per_mm])
        .collect();
    Contour::new(pts)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rect_px() -> PixelContour {
        // Block from column 100 to 700, rows 50 (top) to 250, CCW in the world sense.
        PixelContour::new(vec![
            [100.0, 50.0],
            [100.0, 250.0],
            [700.0, 250.0],
            [700.0, 50.0],
        ])
    }

    #[test]
    fn scaling_maps_extreme_points_to_the_length_and_top_to_zero() {
        let s = scale_to_mm(&rect_px(), 30.0, None).unwrap();
        assert!((s.px_per_mm - 20.0).abs() < 1e-12);
        assert_eq!(s.top_y_px, 50.0);
        assert_eq!(s.x0_px, 100.0);
        let b = s.contour.bbox();
        assert!((b[0] - 0.0).abs() < 1e-12 && (b[2] - 30.0).abs() < 1e-12);
        assert!((b[1] + 10.0).abs() < 1e-12 && b[3].abs() < 1e-12);
        assert!(s.contour.signed_area() > 0.0);
        assert!((s.contour.area() - 300.0).abs() < 1e-9);
    }

    #[test]
    fn given_top_row_shifts_y_and_pixel_to_mm_applies_a_known_frame() {
        let s = scale_to_mm(&rect_px(), 30.0, Some(40.0)).unwrap();
        let b = s.contour.bbox();
        assert!(
            (b[3] + 0.5).abs() < 1e-12,
            "top at y = -10 px / 20 = -0.5 mm"
        );
        let c = pixel_to_mm(&rect_px(), 10.0, 0.0, 0.0);
        assert!(c.points.contains(&[10.0, -5.0]));
        assert!(c.signed_area() > 0.0);
    }

    #[test]
    fn bad_length_and_degenerate_contours_are_rejected() {
        for l in [0.0, -3.0, f64::NAN] {
            let e = scale_to_mm(&rect_px(), l, None).unwrap_err().to_string();
            assert!(e.contains("positive"), "{e}");
        }
        let flat = PixelContour {
            points: vec![[1.0, 1.0], [1.0, 2.0], [1.0, 3.0]],
        };
        assert!(scale_to_mm(&flat, 30.0, None).is_err());
    }
}
