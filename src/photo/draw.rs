//! Debug images of the stages (like Fig. 9a-f). Pure: values in, images out.

use super::{GrayF32, RgbF32};
use image::{Rgb, RgbImage};

/// Float RGB in [0, 1] -> 8-bit.
pub(crate) fn rgbf_to_u8(img: &RgbF32) -> RgbImage {
    let (w, h) = img.dimensions();
    let data = img
        .as_raw()
        .iter()
        .map(|&v| (v.clamp(0.0, 1.0) * 255.0 + 0.5) as u8)
        .collect();
    RgbImage::from_raw(w, h, data).expect("size matches")
}

/// Grey float in [lo, hi] -> 8-bit RGB (optionally inverted, as Fig. 9d).
pub(crate) fn gray_to_rgb(img: &GrayF32, lo: f32, hi: f32, inverted: bool) -> RgbImage {
    let (w, h) = img.dimensions();
    let span = (hi - lo).max(1e-12);
    let mut out = RgbImage::new(w, h);
    for (o, &v) in out.pixels_mut().zip(img.as_raw()) {
        let mut t = ((v - lo) / span).clamp(0.0, 1.0);
        if inverted {
            t = 1.0 - t;
        }
        let b = (t * 255.0 + 0.5) as u8;
        *o = Rgb([b, b, b]);
    }
    out
}

/// Tint the pixels where `mask` is set (0..1 opacity `alpha`).
pub(crate) fn tint(img: &mut RgbImage, mask: &[bool], color: [u8; 3], alpha: f32) {
    for (p, &m) in img.pixels_mut().zip(mask) {
        if m {
            for k in 0..3 {
                p[k] = ((1.0 - alpha) * p[k] as f32 + alpha * color[k] as f32) as u8;
            }
        }
    }
}

/// Draw a closed polyline given in the image's pixel coordinates.
pub(crate) fn polyline(img: &mut RgbImage, pts: &[[f64; 2]], color: [u8; 3], closed: bool) {
    let n = pts.len();
    if n < 2 {
        return;
    }
    let m = if closed { n } else { n - 1 };
    for i in 0..m {
        let a = pts[i];
        let b = pts[(i + 1) % n];
        imageproc::drawing::draw_line_segment_mut(
            img,
            (a[0] as f32, a[1] as f32),
            (b[0] as f32, b[1] as f32),
            Rgb(color),
        );
    }
}

/// A small cross marker.
pub(crate) fn cross(img: &mut RgbImage, p: [f64; 2], size: f32, color: [u8; 3]) {
    let (x, y) = (p[0] as f32, p[1] as f32);
    imageproc::drawing::draw_line_segment_mut(img, (x - size, y), (x + size, y), Rgb(color));
    imageproc::drawing::draw_line_segment_mut(img, (x, y - size), (x, y + size), Rgb(color));
}
