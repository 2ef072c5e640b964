//! Sobel edge magnitude (Section 2.5.1, Fig. 9d).

use super::GrayF32;

/// Sobel-Feldman gradient magnitude (Section 2.5.1, Fig. 9d; the paper's [25]),
/// normalised as scikit-image's `filters.sobel`:
/// `G = sqrt((G_h^2 + G_v^2) / 2)` with the kernels `[1, 2, 1]/4 (x) [1, 0, -1]`,
/// borders by reflection (`d c b | a b c d | c b a` without repeating the edge
/// pixel, scipy's `mirror`). A unit step gives `G = 1/sqrt 2` on both sides
/// of the edge; a ramp of slope `s` per px gives `sqrt 2 s`.
///
/// Written by hand (not `imageproc::gradients`) because imageproc works on
/// 8-bit input with integer kernels and the paper's flood tolerance of 0.01 is
/// defined on this float magnitude.
pub fn sobel(img: &GrayF32) -> GrayF32 {
    let (w, h) = img.dimensions();
    let (wi, hi) = (w as i64, h as i64);
    let src = img.as_raw();
    let refl = |i: i64, n: i64| -> usize {
        if n == 1 {
            return 0;
        }
        let mut i = i;
        if i < 0 {
            i = -i;
        }
        if i >= n {
            i = 2 * (n - 1) - i;
        }
        i as usize
    };
    let mut out = vec![0f32; (w * h) as usize];
    for r in 0..hi {
        let rm = refl(r - 1, hi) * w as usize;
        let r0 = r as usize * w as usize;
        let rp = refl(r + 1, hi) * w as usize;
        for c in 0..wi {
            let cm = refl(c - 1, wi);
            let c0 = c as usize;
            let cp = refl(c + 1, wi);
            let a = |ro: usize, co: usize| src[ro + co];
            // Horizontal edges (derivative along rows).
            let gh =
                (a(rm, cm) + 2.0 * a(rm, c0) + a(rm, cp) - a(rp, cm) - 2.0 * a(rp, c0) - a(rp, cp))
                    / 4.0;
            // Vertical edges (derivative along columns).
            let gv =
                (a(rm, cm) + 2.0 * a(r0, cm) + a(rp, cm) - a(rm, cp) - 2.0 * a(r0, cp) - a(rp, cp))
                    / 4.0;
            out[r0 + c0] = ((gh * gh + gv * gv) / 2.0).sqrt();
        }
    }
    GrayF32::from_raw(w, h, out).expect("size matches")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ramp_gives_sqrt2_times_slope_and_flat_gives_zero() {
        let s = 0.01f32;
        let img = GrayF32::from_fn(16, 9, |c, _| image::Luma([0.3 + s * c as f32]));
        let g = sobel(&img);
        for r in 0..9 {
            for c in 1..15 {
                let v = g.get_pixel(c, r)[0];
                assert!((v - 2f32.sqrt() * s).abs() < 1e-6, "({c},{r}) {v}");
            }
        }
        let flat = GrayF32::from_pixel(5, 5, image::Luma([0.7]));
        assert!(sobel(&flat).as_raw().iter().all(|&v| v.abs() < 1e-7));
    }

    #[test]
    fn unit_step_magnitude_next_to_the_edge() {
        let img = GrayF32::from_fn(10, 10, |c, _| image::Luma([if c < 5 { 0.0 } else { 1.0 }]));
        let g = sobel(&img);
        let expect = 1.0 / 2f32.sqrt();
        assert!((g.get_pixel(4, 5)[0] - expect).abs() < 1e-6);
        assert!((g.get_pixel(5, 5)[0] - expect).abs() < 1e-6);
        assert!(g.get_pixel(2, 5)[0].abs() < 1e-7);
        assert!(g.get_pixel(8, 5)[0].abs() < 1e-7);
    }
}
