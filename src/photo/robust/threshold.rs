//! Step 2 of the robust chain: the local two-class (isodata) threshold.

use super::roi::Roi;
use super::{BlockDetection, RobustParams};
use crate::photo::GrayF32;

/// Smallest share of the window that each class must hold for the local
/// class means to be used: with fewer pixels a class mean is noise (inside
/// the block or far out on the board the field keeps its previous value).
const MIN_CLASS_FRACTION: f64 = 0.1;
/// Isodata iterations from the global split: the module documentation's
/// three, the count the benchmark figures were measured with (each one is
/// two integral-image passes over the coarse ROI).
const TWO_CLASS_ITERATIONS: u32 = 3;
/// Smallest window radius of the two-class model, coarse pixels (a 7 x 7
/// window at least, so that both class means average over many pixels).
const MIN_WINDOW_RADIUS: usize = 3;
/// Margin of the coarse sub-image beyond the window radius, coarse pixels:
/// bilinear interpolation of the field reads one coarse pixel beyond the
/// block's box, plus one of slack.
const FIELD_MARGIN: usize = 2;
/// Lattice on which the full-resolution threshold is interpolated from the
/// coarse field along each row, px (the field varies over a window radius,
/// tens of px: linear interpolation between lattice points is exact to a
/// fraction of a grey level).
const FIELD_LATTICE_PX: usize = 4;

/// Local two-class model (step 2): starting from the scalar
/// `initial`, `iterations` times: split the pixels at the current field, take
/// the dark-class and bright-class means over the `(2 radius + 1)^2` window
/// (integral images) and set the field to their mid-level where both classes
/// hold at least 10 % of the window; elsewhere the field keeps its value.
pub fn local_two_class(gray: &GrayF32, initial: f32, radius: u32, iterations: u32) -> LocalClasses {
    let (w, h) = gray.dimensions();
    let (wu, hu) = (w as usize, h as usize);
    let v = gray.as_raw();
    let mut t = vec![initial; wu * hu];
    let stride = wu + 1;
    let mut sd = vec![0f64; stride * (hu + 1)];
    let mut nd = vec![0f64; stride * (hu + 1)];
    let mut sa = vec![0f64; stride * (hu + 1)];
    let mut na = vec![0f64; stride * (hu + 1)];
    let rad = radius as usize;
    let mut dark = vec![f32::NAN; wu * hu];
    let mut bright = vec![f32::NAN; wu * hu];
    for _ in 0..iterations {
        for r in 0..hu {
            let (mut rsd, mut rnd, mut rsa, mut rna) = (0f64, 0f64, 0f64, 0f64);
            for c in 0..wu {
                let i = r * wu + c;
                if v[i] < t[i] {
                    rsd += v[i] as f64;
                    rnd += 1.0;
                } else {
                    rsa += v[i] as f64;
                    rna += 1.0;
                }
                let j = (r + 1) * stride + c + 1;
                sd[j] = sd[j - stride] + rsd;
                nd[j] = nd[j - stride] + rnd;
                sa[j] = sa[j - stride] + rsa;
                na[j] = na[j - stride] + rna;
            }
        }
        let rect = |a: &[f64], c0: usize, r0: usize, c1: usize, r1: usize| {
            a[r1 * stride + c1] - a[r0 * stride + c1] - a[r1 * stride + c0] + a[r0 * stride + c0]
        };
        let mut next = t.clone();
        for r in 0..hu {
            let (r0, r1) = (r.saturating_sub(rad), (r + rad + 1).min(hu));
            for c in 0..wu {
                let (c0, c1) = (c.saturating_sub(rad), (c + rad + 1).min(wu));
                let area = ((r1 - r0) * (c1 - c0)) as f64;
                let n_d = rect(&nd, c0, r0, c1, r1);
                let n_a = rect(&na, c0, r0, c1, r1);
                if n_d >= MIN_CLASS_FRACTION * area && n_a >= MIN_CLASS_FRACTION * area {
                    let md = rect(&sd, c0, r0, c1, r1) / n_d;
                    let ma = rect(&sa, c0, r0, c1, r1) / n_a;
                    next[r * wu + c] = (0.5 * (md + ma)) as f32;
                    dark[r * wu + c] = md as f32;
                    bright[r * wu + c] = ma as f32;
                }
            }
        }
        t = next;
    }
    let img = |v: Vec<f32>| GrayF32::from_raw(w, h, v).expect("size matches");
    LocalClasses {
        threshold: img(t),
        dark: img(dark),
        bright: img(bright),
    }
}

/// The local two-class model of [`local_two_class`].
#[derive(Debug, Clone)]
pub struct LocalClasses {
    /// Mid-level between the local class means (the isodata threshold).
    pub threshold: GrayF32,
    /// Local dark-class (block) mean; NaN where a class is too small.
    pub dark: GrayF32,
    /// Local bright-class (background) mean; NaN where a class is too small.
    pub bright: GrayF32,
}

/// Local two-class threshold field (step 2): the isodata mid-level of
/// [`local_two_class`].
pub fn local_threshold(gray: &GrayF32, initial: f32, radius: u32, iterations: u32) -> GrayF32 {
    local_two_class(gray, initial, radius, iterations).threshold
}

/// The region threshold of step 2 on the coarse grid around the block, read
/// at full-resolution ROI pixels: a fraction `region_level` of the way from
/// the local block level to the local background level (default 0.5, the
/// isodata mid-level); the sub-pixel edge is placed later from the gradient.
pub(super) struct ThresholdField {
    /// The field on the coarse sub-grid.
    field: GrayF32,
    /// Downsampling factor.
    factor: f64,
    /// ROI origin in photo px.
    roi_origin: [f64; 2],
    /// Origin of the coarse sub-grid, coarse px.
    sub_origin: [f64; 2],
}

impl ThresholdField {
    /// The local two-class model on the coarse ROI of the detection.
    pub fn new(det: &BlockDetection, roi: &Roi, rp: &RobustParams) -> Self {
        let f = det.factor as usize;
        let bb = det.bbox_px;
        let cbb = [
            bb[0] as usize / f,
            bb[1] as usize / f,
            bb[2] as usize / f,
            bb[3] as usize / f,
        ];
        let side = (cbb[2] - cbb[0] + 1).min(cbb[3] - cbb[1] + 1) as f64;
        let radius = ((rp.window_frac * side).round() as usize).max(MIN_WINDOW_RADIUS);
        let (cwid, chei) = (det.coarse.width() as usize, det.coarse.height() as usize);
        let cx0 = cbb[0].saturating_sub(radius + FIELD_MARGIN);
        let cy0 = cbb[1].saturating_sub(radius + FIELD_MARGIN);
        let cx1 = (cbb[2] + radius + FIELD_MARGIN).min(cwid - 1);
        let cy1 = (cbb[3] + radius + FIELD_MARGIN).min(chei - 1);
        let sub = GrayF32::from_fn((cx1 - cx0 + 1) as u32, (cy1 - cy0 + 1) as u32, |c, r| {
            *det.coarse.get_pixel(c + cx0 as u32, r + cy0 as u32)
        });
        let classes = local_two_class(&sub, det.threshold, radius as u32, TWO_CLASS_ITERATIONS);
        let frac = rp.region_level as f32;
        let field = GrayF32::from_fn(sub.width(), sub.height(), |c, r| {
            let (d, b) = (
                classes.dark.get_pixel(c, r)[0],
                classes.bright.get_pixel(c, r)[0],
            );
            if d.is_finite() && b.is_finite() && b > d {
                image::Luma([d + frac * (b - d)])
            } else {
                *classes.threshold.get_pixel(c, r)
            }
        });
        ThresholdField {
            field,
            factor: f as f64,
            roi_origin: [roi.x0 as f64, roi.y0 as f64],
            sub_origin: [cx0 as f64, cy0 as f64],
        }
    }

    /// The threshold at ROI pixel `(x, y)`, bilinear between the coarse
    /// pixel centres.
    pub fn at(&self, x: f64, y: f64) -> f32 {
        let (tw, th) = (self.field.width() as i64, self.field.height() as i64);
        let tv = self.field.as_raw();
        let f = self.factor;
        let u = ((x + self.roi_origin[0] + 0.5) / f - 0.5 - self.sub_origin[0])
            .clamp(0.0, (tw - 1) as f64);
        let v = ((y + self.roi_origin[1] + 0.5) / f - 0.5 - self.sub_origin[1])
            .clamp(0.0, (th - 1) as f64);
        let (u0, v0) = (u.floor() as i64, v.floor() as i64);
        let (u1, v1) = ((u0 + 1).min(tw - 1), (v0 + 1).min(th - 1));
        let (fu, fv) = ((u - u0 as f64) as f32, (v - v0 as f64) as f32);
        let g = |a: i64, b: i64| tv[(b * tw + a) as usize];
        (1.0 - fv) * ((1.0 - fu) * g(u0, v0) + fu * g(u1, v0))
            + fv * ((1.0 - fu) * g(u0, v1) + fu * g(u1, v1))
    }

    /// The below-threshold pixels of the smoothed ROI luma (the field is
    /// evaluated on a [`FIELD_LATTICE_PX`] lattice along each row and
    /// interpolated linearly between).
    pub fn region(&self, smooth: &GrayF32) -> Vec<bool> {
        let (rwu, rhu) = (smooth.width() as usize, smooth.height() as usize);
        let sv = smooth.as_raw();
        let step = FIELD_LATTICE_PX;
        let mut region = vec![false; rwu * rhu];
        for r in 0..rhu {
            let mut c = 0;
            let mut ta = self.at(0.0, r as f64);
            while c < rwu {
                let c_end = (c + step).min(rwu);
                let tb = self.at(c_end as f64, r as f64);
                for k in c..c_end {
                    let tt = ta + (tb - ta) * ((k - c) as f32 / step as f32);
                    region[r * rwu + k] = sv[r * rwu + k] < tt;
                }
                (c, ta) = (c_end, tb);
            }
        }
        region
    }
}
