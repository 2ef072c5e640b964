//! Flood fill from a seed within a tolerance (Section 2.5.1, "flood tool").

use super::region::{grow_region, Connectivity};
use super::GrayF32;
use image::GrayImage;

/// Flood fill (scikit-image `segmentation.flood`, used in Section 2.5.1):
/// the pixels connected to `seed = (x = column, y = row)` whose value lies
/// within `tolerance` of the seed value (`|v - v_seed| <= tolerance`, paper:
/// 0.01). Connectivity: 8 neighbours (scikit-image's default for `flood`,
/// full connectivity). Returns a mask, 255 for filled pixels, 0 elsewhere; a
/// seed outside the image gives an empty mask.
///
/// Written by hand (imageproc has no tolerance flood) on the shared region
/// growing of `region.rs`.
pub fn flood_fill(img: &GrayF32, seed: (u32, u32), tolerance: f32) -> GrayImage {
    let (w, h) = img.dimensions();
    let mut mask = GrayImage::new(w, h);
    if seed.0 >= w || seed.1 >= h {
        return mask;
    }
    let src = img.as_raw();
    let (wu, hu) = (w as usize, h as usize);
    let s = seed.1 as usize * wu + seed.0 as usize;
    let v0 = src[s];
    let mut reached = vec![false; wu * hu];
    let m = mask.as_mut();
    grow_region(
        wu,
        hu,
        Connectivity::Eight,
        &mut reached,
        [s],
        |i| (src[i] - v0).abs() <= tolerance,
        |i| m[i] = 255,
    );
    mask
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fills_connected_region_within_tolerance_only() {
        // Left half 0.50 +- 0.005 noise pattern, a wall of 0.8 at column 5,
        // right half 0.50 again (not connected).
        let img = GrayF32::from_fn(10, 6, |c, r| {
            let v = if c == 5 {
                0.8
            } else {
                0.5 + if (c + r) % 2 == 0 { 0.005 } else { -0.005 }
            };
            image::Luma([v])
        });
        let m = flood_fill(&img, (1, 1), 0.01);
        for r in 0..6 {
            for c in 0..10 {
                let filled = m.get_pixel(c, r)[0] == 255;
                assert_eq!(filled, c < 5, "({c},{r})");
            }
        }
        // Tolerance 0.009 from a +0.005 seed still reaches -0.005 pixels? No:
        // |(-0.005) - 0.005| = 0.01 > 0.009, so only same-parity pixels, which
        // are 8-connected diagonally.
        let m2 = flood_fill(&img, (0, 0), 0.009);
        assert_eq!(m2.get_pixel(1, 1)[0], 255);
        assert_eq!(m2.get_pixel(1, 0)[0], 0);
        assert_eq!(
            flood_fill(&img, (10, 0), 0.5)
                .as_raw()
                .iter()
                .filter(|&&v| v > 0)
                .count(),
            0
        );
    }
}
