//! Propagation of the per-point edge standard errors
//! ([`ContourOutput::edge_se_px`], `robust/edge_se.rs`) to the figures the
//! photo stage reports: the RMS of the bottom, the wear profile `h(x)`,
//! the signed worn area of the bottom band and the photo-derived mass loss.
//!
//! Analytic, first order (Taylor 1997, *An Introduction to Error
//! Analysis*, Eq. 3.47), the errors of the two photos independent:
//!
//! - `h(x) = b_after(x) - b_before(x)`: `se_h(x)^2 = se_b(x)^2 + se_a(x)^2`,
//!   with each photo's bottom standard error at `x` (the after photo's at
//!   the same fraction of its bottom's length: the camera moves by a
//!   similarity, and the standard error varies over millimetres).
//! - A normal displacement `e_k` of the contour point `k` over its arc
//!   length `ds_k` changes the enclosed area by `e_k ds_k`; with errors
//!   correlated over `ell` ([`ContourOutput::edge_se_corr_px`]), the
//!   area of the bottom band has `Var A = sum_k se_k^2 ell ds_k` (sum over
//!   the points of the band, the integral of the autocorrelation; checked
//!   against a bootstrap in the tests below), and `A = A_before - A_after`
//!   adds the two variances.
//! - Mass loss `m = A w rho` (Section 3.3.2): `se_m = w rho se_A`.

use super::{ContourOutput, PixelContour};

/// Outward normals facing down by more than this (row component of the
/// unit normal, image rows down) count as bottom: 45 degrees, the
/// benchmark's definition of the bottom (`bench contour`).
pub const BOTTOM_NORMAL_MIN: f64 = std::f64::consts::FRAC_1_SQRT_2;

/// Outward unit normal of point `i` of a world-CCW pixel contour (image
/// coordinates, central difference).
fn normal(p: &[[f64; 2]], i: usize) -> [f64; 2] {
    let n = p.len();
    let (a, b) = (p[(i + n - 1) % n], p[(i + 1) % n]);
    let (tc, tr) = (b[0] - a[0], b[1] - a[1]);
    let l = (tc * tc + tr * tr).sqrt().max(1e-12);
    [-tr / l, tc / l]
}

/// Lowest row of a contour.
fn lowest_row(c: &PixelContour) -> f64 {
    c.points
        .iter()
        .map(|p| p[1])
        .fold(f64::NEG_INFINITY, f64::max)
}

/// Indices of the bottom points of `out` with a finite standard error:
/// below the mid-height between the top row and the lowest row, outward
/// normal facing down by more than 45 degrees.
pub fn bottom_indices(out: &ContourOutput) -> Vec<usize> {
    let p = &out.pixel.points;
    if out.edge_se_px.len() != p.len() {
        return Vec::new();
    }
    let mid = 0.5 * (out.top_y_px + lowest_row(&out.pixel));
    (0..p.len())
        .filter(|&i| {
            p[i][1] > mid && out.edge_se_px[i].is_finite() && normal(p, i)[1] > BOTTOM_NORMAL_MIN
        })
        .collect()
}

/// RMS of the standard errors of the bottom points, px (the expected RMS
/// error of the bottom if the errors are those stated); `None` without
/// estimates.
pub fn bottom_rms_se_px(out: &ContourOutput) -> Option<f64> {
    let idx = bottom_indices(out);
    if idx.is_empty() {
        return None;
    }
    let ss: f64 = idx.iter().map(|&i| out.edge_se_px[i].powi(2)).sum();
    Some((ss / idx.len() as f64).sqrt())
}

/// Variance of the area of the band below `band_fraction` of the height
/// (from the lowest row up, as `compare::photo_wear`'s bottom band), px^4:
/// `sum se_k^2 ell ds_k` over the points of the band.
pub fn band_area_variance_px4(out: &ContourOutput, band_fraction: f64) -> Option<f64> {
    let p = &out.pixel.points;
    let n = p.len();
    if out.edge_se_px.len() != n || !out.edge_se_corr_px.is_finite() {
        return None;
    }
    let low = lowest_row(&out.pixel);
    let cut = low - band_fraction * (low - out.top_y_px);
    let mut var = 0.0;
    let mut any = false;
    for i in 0..n {
        let se = out.edge_se_px[i];
        if p[i][1] <= cut || !se.is_finite() {
            continue;
        }
        let (a, b) = (p[(i + n - 1) % n], p[(i + 1) % n]);
        let ds = 0.5 * ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
        var += se * se * out.edge_se_corr_px * ds;
        any = true;
    }
    any.then_some(var)
}

/// The bottom standard error as a function of the column: `(column, se)`
/// of the bottom points, sorted by column.
fn bottom_profile(out: &ContourOutput) -> Vec<[f64; 2]> {
    let mut v: Vec<[f64; 2]> = bottom_indices(out)
        .into_iter()
        .map(|i| [out.pixel.points[i][0], out.edge_se_px[i]])
        .collect();
    v.sort_by(|a, b| a[0].total_cmp(&b[0]));
    v
}

/// Standard error at column `c` of a [`bottom_profile`]: the mean of the
/// values within `half` columns, else the nearest one.
fn profile_at(prof: &[[f64; 2]], c: f64, half: f64) -> f64 {
    if prof.is_empty() {
        return f64::NAN;
    }
    let lo = prof.partition_point(|q| q[0] < c - half);
    let hi = prof.partition_point(|q| q[0] <= c + half);
    if hi > lo {
        return prof[lo..hi].iter().map(|q| q[1]).sum::<f64>() / (hi - lo) as f64;
    }
    let k = lo.min(prof.len() - 1);
    let j = k.saturating_sub(1);
    if (prof[j][0] - c).abs() < (prof[k][0] - c).abs() {
        prof[j][1]
    } else {
        prof[k][1]
    }
}

/// Standard errors of a photo pair's results.
#[derive(Debug, Clone, PartialEq)]
pub struct PairUncertainty {
    /// Standard error of `h(x)` at each profile abscissa, mm.
    pub wear_se_mm: Vec<f64>,
    /// Standard error of the signed worn area of the bottom band, mm^2.
    pub area_se_mm2: f64,
    /// Standard error of the photo-derived mass loss, mg.
    pub mass_loss_se_mg: f64,
}

/// The frame of a photo pair in which the profile is given.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairFrame {
    /// Scale of the before photo, px per mm.
    pub px_per_mm: f64,
    /// Before-photo column of `x = 0`, px.
    pub x0_px: f64,
    /// Scale of the after photo relative to the before photo (after px per
    /// before px).
    pub after_scale: f64,
    /// Bottom band of the worn area, fraction of the height
    /// (`PhotoWearParams::band_fraction`).
    pub band_fraction: f64,
    /// Block width, mm, and density, g/mm^3 (mass = area x width x density).
    pub width_mm: f64,
    pub density_g_per_mm3: f64,
}

impl PairFrame {
    /// The frame of a measured pair: the before photo's scaling and the
    /// alignment's scale (after px per before px).
    pub fn of_pair(
        scale: &super::Scaled,
        al: &super::align::Alignment,
        band_fraction: f64,
        width_mm: f64,
        density_g_per_mm3: f64,
    ) -> Self {
        let m = &al.before_to_after.m;
        PairFrame {
            px_per_mm: scale.px_per_mm,
            x0_px: scale.x0_px,
            after_scale: (m[0][0] * m[0][0] + m[1][0] * m[1][0]).sqrt(),
            band_fraction,
            width_mm,
            density_g_per_mm3,
        }
    }
}

/// [`pair_uncertainty`] from the two photos: their contours with the edge
/// standard errors (the contour stage run with `before_params` /
/// `after_params`).
pub fn pair_uncertainty_of_photos(
    before: &image::RgbImage,
    after: &image::RgbImage,
    before_params: &super::ContourParams,
    after_params: &super::ContourParams,
    frame: &PairFrame,
    profile_x_mm: &[f64],
) -> crate::Result<Option<PairUncertainty>> {
    let cb = super::contour_from_photo(before, before_params)?;
    let ca = super::contour_from_photo(after, after_params)?;
    Ok(pair_uncertainty(&cb, &ca, frame, profile_x_mm))
}

/// Propagate the edge standard errors of both photos to the wear profile
/// at `profile_x_mm` (before frame), the worn area and the mass loss
/// (module documentation). `None` when either photo has no estimates.
pub fn pair_uncertainty(
    before: &ContourOutput,
    after: &ContourOutput,
    frame: &PairFrame,
    profile_x_mm: &[f64],
) -> Option<PairUncertainty> {
    let ppm_b = frame.px_per_mm;
    let ppm_a = frame.px_per_mm * frame.after_scale;
    let (pb, pa) = (bottom_profile(before), bottom_profile(after));
    if pb.is_empty() || pa.is_empty() {
        return None;
    }
    let span = |p: &PixelContour| {
        p.points
            .iter()
            .fold([f64::INFINITY, f64::NEG_INFINITY], |s, q| {
                [s[0].min(q[0]), s[1].max(q[0])]
            })
    };
    let (sb, sa) = (span(&before.pixel), span(&after.pixel));
    // Half a profile step around each abscissa (0.05 mm grid), at least 1 px.
    let half_b = (0.025 * ppm_b).max(1.0);
    let half_a = (0.025 * ppm_a).max(1.0);
    let wear_se_mm = profile_x_mm
        .iter()
        .map(|&x| {
            let cb = frame.x0_px + x * ppm_b;
            let t = (cb - sb[0]) / (sb[1] - sb[0]);
            let ca = sa[0] + t * (sa[1] - sa[0]);
            let eb = profile_at(&pb, cb, half_b) / ppm_b;
            let ea = profile_at(&pa, ca, half_a) / ppm_a;
            (eb * eb + ea * ea).sqrt()
        })
        .collect();
    let vb = band_area_variance_px4(before, frame.band_fraction)? / ppm_b.powi(4);
    let va = band_area_variance_px4(after, frame.band_fraction)? / ppm_a.powi(4);
    let area_se_mm2 = (vb + va).sqrt();
    Some(PairUncertainty {
        wear_se_mm,
        area_se_mm2,
        mass_loss_se_mg: area_se_mm2 * frame.width_mm * frame.density_g_per_mm3 * 1000.0,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Deterministic standard normal numbers (splitmix64 + Box-Muller).
    struct Normal(u64);
    impl Normal {
        fn uniform(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9E3779B97F4A7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58476D1CE4E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D049BB133111EB);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        }
        fn next(&mut self) -> f64 {
            let (u, v) = (self.uniform().max(1e-300), self.uniform());
            (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
        }
    }

    /// A 200 x 80 px rectangle, top at row 10, bottom at row 90, points
    /// 1 px apart, world-CCW: down the left wall, along the bottom, up
    /// the right wall, along the top.
    fn rectangle() -> Vec<[f64; 2]> {
        let mut p = Vec::new();
        for r in 10..90 {
            p.push([0.0, r as f64]);
        }
        for c in 0..200 {
            p.push([c as f64, 90.0]);
        }
        for r in (11..=90).rev() {
            p.push([200.0, r as f64]);
        }
        for c in (1..=200).rev() {
            p.push([c as f64, 10.0]);
        }
        p
    }

    /// Bootstrap of the analytic band-area variance: errors along the
    /// contour drawn as white noise smoothed by a Gaussian of `sigma`
    /// vertices (the correlation the edge stage has), scaled to a point
    /// standard error that varies along the contour; the empirical
    /// standard deviation of the shoelace area of the lower half over 2000
    /// draws matches `sqrt(band_area_variance_px4)` within 6 % (the
    /// sampling error of a standard deviation from 2000 draws is 1.6 %; the
    /// discrete Gaussian and the corners add a little).
    #[test]
    fn band_area_variance_matches_a_bootstrap() {
        let pts = rectangle();
        let n = pts.len();
        let sigma = (1.0f64 + 1.5 * 1.5).sqrt();
        let se: Vec<f64> = (0..n)
            .map(|i| 0.05 + 0.03 * (i as f64 / 40.0).sin().abs())
            .collect();
        let out = ContourOutput {
            pixel: PixelContour::new(pts.clone()),
            stages: vec![],
            stage_wall_s: vec![],
            block_mask_bbox: [0, 10, 200, 90],
            top_y_px: 10.0,
            top_slope: 0.0,
            top_col_px: 100.0,
            seed_px: [100.0, 50.0],
            edge_se_px: se.clone(),
            edge_se_corr_px: 2.0 * std::f64::consts::PI.sqrt() * sigma,
        };
        assert_eq!(out.pixel.points, pts, "already world-CCW");
        let var = band_area_variance_px4(&out, 0.5).unwrap();
        let r = (4.0 * sigma).ceil() as i64;
        let k: Vec<f64> = (-r..=r)
            .map(|j| (-(j * j) as f64 / (2.0 * sigma * sigma)).exp())
            .collect();
        let k_norm = k.iter().map(|v| v * v).sum::<f64>().sqrt();
        let normals: Vec<[f64; 2]> = (0..n).map(|i| normal(&pts, i)).collect();
        let cut = 50.0;
        // The compare stage's bottom band (y up: y = -row, below y = -cut).
        let band_area = |p: &[[f64; 2]]| -> f64 {
            let up: Vec<[f64; 2]> = p.iter().map(|q| [q[0], -q[1]]).collect();
            crate::polygon::signed_area(&crate::compare::clip_below(&up, -cut)).abs()
        };
        let a0 = band_area(&pts);
        let mut g = Normal(7);
        let draws = 2000;
        let mut ss = 0.0;
        for _ in 0..draws {
            let w: Vec<f64> = (0..n).map(|_| g.next()).collect();
            let moved: Vec<[f64; 2]> = (0..n)
                .map(|i| {
                    let e: f64 = (-r..=r)
                        .map(|j| {
                            k[(j + r) as usize] * w[(i as i64 + j).rem_euclid(n as i64) as usize]
                        })
                        .sum::<f64>()
                        / k_norm
                        * se[i];
                    [pts[i][0] + e * normals[i][0], pts[i][1] + e * normals[i][1]]
                })
                .collect();
            ss += (band_area(&moved) - a0).powi(2);
        }
        let sd_boot = (ss / draws as f64).sqrt();
        let sd = var.sqrt();
        assert!(
            (sd_boot / sd - 1.0).abs() < 0.06,
            "bootstrap {sd_boot:.4} px^2 vs analytic {sd:.4} px^2"
        );
    }
}
