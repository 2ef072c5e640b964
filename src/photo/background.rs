//! Background removal by a minimal blue contribution (Section 2.5.1, Fig. 9c).

use super::RgbF32;

/// Background deletion by a minimal blue contribution (Section 2.5.1, Fig. 9c):
/// after [`super::invert`], every pixel whose normalised blue channel is below
/// `blue_min` (paper: 0.85, i.e. 217 of 255) is deleted (set to black); the
/// others are kept unchanged.
///
/// The paper does not say whether "deleted" means black or white, nor whether
/// the comparison is strict. Choice: pixels with `blue < blue_min` become
/// black, `blue >= blue_min` are kept. With this reading the inverted (white)
/// block, whose blue channel is near 1, survives, and the darker inverted
/// board and the grey mount are removed, which is what Fig. 9c shows.
pub fn remove_background(img: &RgbF32, blue_min: f32) -> RgbF32 {
    let mut out = img.clone();
    for p in out.pixels_mut() {
        if p[2] < blue_min {
            p.0 = [0.0, 0.0, 0.0];
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pixels_below_minimal_blue_are_deleted_others_kept() {
        let img =
            RgbF32::from_raw(3, 1, vec![0.9, 0.9, 0.95, 0.2, 0.3, 0.8499, 0.1, 0.2, 0.85]).unwrap();
        let out = remove_background(&img, 0.85);
        assert_eq!(out.get_pixel(0, 0).0, [0.9, 0.9, 0.95]);
        assert_eq!(out.get_pixel(1, 0).0, [0.0, 0.0, 0.0]);
        assert_eq!(out.get_pixel(2, 0).0, [0.1, 0.2, 0.85]);
    }
}
