//! Bicubic (Keys) sampling of a grey image between pixel centres.

use crate::photo::GrayF32;

/// Keys cubic convolution weights (a = -0.5) for offsets -1, 0, 1, 2.
#[inline]
fn keys(t: f64) -> [f64; 4] {
    let t2 = t * t;
    let t3 = t2 * t;
    [
        -0.5 * t3 + t2 - 0.5 * t,
        1.5 * t3 - 2.5 * t2 + 1.0,
        -1.5 * t3 + 2.0 * t2 + 0.5 * t,
        0.5 * t3 - 0.5 * t2,
    ]
}

/// Bicubic sample of `img` at `(x, y)` = `(column, row)`, edges clamped.
pub(super) fn sample(img: &GrayF32, x: f64, y: f64) -> f64 {
    let (w, h) = (img.width() as i64, img.height() as i64);
    let (x0, y0) = (x.floor(), y.floor());
    let (wx, wy) = (keys(x - x0), keys(y - y0));
    let (x0, y0) = (x0 as i64, y0 as i64);
    let s = img.as_raw();
    let mut acc = 0.0;
    for (j, wyj) in wy.iter().enumerate() {
        let yy = (y0 - 1 + j as i64).clamp(0, h - 1);
        let row = (yy * w) as usize;
        let mut ra = 0.0;
        for (i, wxi) in wx.iter().enumerate() {
            let xx = (x0 - 1 + i as i64).clamp(0, w - 1);
            ra += wxi * s[row + xx as usize] as f64;
        }
        acc += wyj * ra;
    }
    acc
}
