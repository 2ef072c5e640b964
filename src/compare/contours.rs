//! Simulated against photo-measured worn contour (Section 3.3.3, Figs. 20
//! and 21).
//!
//! All four contours are in the before photo's mm frame (x along the block,
//! y up, block at y < 0): the photo pair's before and aligned after
//! contour, and the simulated block's outline before and after the wear
//! test (the mesh is built on the before contour, so it shares its frame).
//!
//! **Wear profiles.** `h_photo(x) = y_bottom(after photo) − y_bottom(before
//! photo)` and `h_sim(x) = y_bottom(after sim) − y_bottom(before sim)`,
//! positive where material was removed, on one uniform x grid over the
//! common x range of the four contours, shrunk by `edge_margin_mm` at both
//! ends where the side walls make the bottom steep. Choice: each profile is
//! taken against its *own* before contour, so the spline smoothing of the
//! mesher (sub-µm on the samples) does not enter the difference. The
//! difference is `d(x) = h_sim(x) − h_photo(x)`: positive where the
//! simulation removed more material than the photo shows.
//!
//! **Particles.** Rubber crumbs stuck to the worn bottom (the paper's "blue
//! filled circles" of Fig. 21) make the after photo's bottom lie lower than
//! the true worn surface. A grid point is flagged when the after contour
//! lies outside the before contour (`h_photo < −outside_tol_mm`), or when
//! it stands out below a running median of `h_photo` over
//! `median_window_mm` by more than `crumb_tol_mm` (a crumb is narrower
//! than the window, the worn profile is smooth over it). Flagged sections
//! are widened by `flag_margin_mm` on both sides, reported with their
//! length, and left out of the RMS, max, bias and region figures; on a
//! flagged point the photo profile is replaced by the running median (the
//! surface the crumb hides), which is what the profile figure shows.
//!
//! **Regions.** The leading, middle and trailing thirds of the grid's x
//! range, named after the block's leading edge (the edge the counter surface
//! runs onto, which the paper's discussion of Fig. 20b follows).

use crate::geometry::Contour;
use crate::polygon::distance_to_open_polyline;

use super::photo_wear::bottom_curve;

/// Settings of [`compare_contours`].
#[derive(Debug, Clone, PartialEq)]
pub struct CompareParams {
    /// Spacing of the profile grid, mm.
    pub profile_step_mm: f64,
    /// The grid stays this far from both ends of the common x range, mm.
    pub edge_margin_mm: f64,
    /// A point is flagged when the after photo lies more than this below the
    /// before contour, mm.
    pub outside_tol_mm: f64,
    /// ... or more than this below the running median of `h_photo`, mm.
    pub crumb_tol_mm: f64,
    /// Window of the running median, mm.
    pub median_window_mm: f64,
    /// Flagged sections are widened by this on both sides, mm.
    pub flag_margin_mm: f64,
}

impl Default for CompareParams {
    fn default() -> Self {
        CompareParams {
            profile_step_mm: 0.05,
            edge_margin_mm: 0.5,
            outside_tol_mm: 0.02,
            crumb_tol_mm: 0.02,
            median_window_mm: 1.0,
            flag_margin_mm: 0.2,
        }
    }
}

/// Which end of the block leads.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum LeadingEnd {
    /// The leading edge is at the smallest x.
    MinX,
    /// The leading edge is at the largest x.
    MaxX,
}

/// Figures of one region of the profile.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RegionFigures {
    /// "leading", "middle" or "trailing".
    pub name: &'static str,
    /// x range, mm.
    pub x_from_mm: f64,
    pub x_to_mm: f64,
    /// RMS of `d` over the region's unflagged points, mm.
    pub rms_mm: f64,
    /// Mean of `d` (bias), mm.
    pub bias_mm: f64,
    /// Mean `h_photo` and `h_sim`, mm.
    pub photo_mean_mm: f64,
    pub sim_mean_mm: f64,
}

/// A flagged section of the photo profile.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FlaggedSection {
    pub x_from_mm: f64,
    pub x_to_mm: f64,
    /// Lowest `h_photo − median` in the section (mm, negative: how far the
    /// crumb stands out).
    pub depth_mm: f64,
}

/// Simulated against photo-measured worn contour.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ContourComparison {
    /// RMS of `d = h_sim − h_photo` over the unflagged grid points, mm.
    pub profile_rms_mm: f64,
    /// Largest `|d|`, mm.
    pub profile_max_mm: f64,
    /// Mean `d` (positive: the simulation wore more), mm.
    pub profile_bias_mm: f64,
    /// Leading, middle, trailing thirds.
    pub regions: Vec<RegionFigures>,
    /// Hausdorff distance of the two worn bottom curves (unflagged points), mm.
    pub hausdorff_mm: f64,
    /// `∫ d dx` over the unflagged grid, mm² (per unit width).
    pub signed_area_mm2: f64,
    /// Total length of the flagged sections, mm.
    pub flagged_length_mm: f64,
    /// The flagged sections.
    pub flagged: Vec<FlaggedSection>,
    /// The profiles on the grid.
    #[serde(skip)]
    pub profile: ProfilePair,
}

/// Both profiles on the common grid.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ProfilePair {
    pub x_mm: Vec<f64>,
    /// Photo profile (flagged points replaced by the running median), mm.
    pub photo_mm: Vec<f64>,
    /// Photo profile as measured, mm.
    pub photo_raw_mm: Vec<f64>,
    pub sim_mm: Vec<f64>,
    pub flagged: Vec<bool>,
    /// Worn bottom curves y(x), mm.
    pub photo_bottom_mm: Vec<f64>,
    pub sim_bottom_mm: Vec<f64>,
    pub before_bottom_mm: Vec<f64>,
}

/// Why the comparison cannot be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CompareError {
    #[error("the {which} contour has {n} points (need at least 3)")]
    TooFewPoints { which: &'static str, n: usize },
    #[error("the contours share no x range longer than the profile margins (photo {photo:?}, simulation {sim:?} mm): they are not in one frame")]
    NoOverlap { photo: [f64; 2], sim: [f64; 2] },
    #[error("invalid comparison parameter {name} = {value}")]
    Param { name: &'static str, value: f64 },
    #[error("fewer than 10 unflagged profile points remain ({0}): the after photo shows no usable worn surface")]
    NoProfile(usize),
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn rms(v: impl Iterator<Item = f64>) -> (f64, f64, usize) {
    let (mut s, mut s2, mut n) = (0.0, 0.0, 0usize);
    for x in v {
        s += x;
        s2 += x * x;
        n += 1;
    }
    if n == 0 {
        return (f64::NAN, f64::NAN, 0);
    }
    ((s2 / n as f64).sqrt(), s / n as f64, n)
}

/// Symmetric Hausdorff distance of two polylines (vertices of one against
/// the segments of the other, both ways), mm.
pub fn hausdorff(a: &[[f64; 2]], b: &[[f64; 2]]) -> f64 {
    let one = |p: &[[f64; 2]], q: &[[f64; 2]]| {
        p.iter()
            .map(|&x| distance_to_open_polyline(x, q))
            .fold(0.0, f64::max)
    };
    one(a, b).max(one(b, a))
}

/// Compare the simulated with the photo-measured worn contour (module doc).
pub fn compare_contours(
    photo_before: &Contour,
    photo_after: &Contour,
    sim_before: &Contour,
    sim_after: &Contour,
    leading: LeadingEnd,
    p: &CompareParams,
) -> Result<ContourComparison, CompareError> {
    for (which, c) in [
        ("before photo", photo_before),
        ("after photo", photo_after),
        ("simulated before", sim_before),
        ("simulated after", sim_after),
    ] {
        if c.points.len() < 3 {
            return Err(CompareError::TooFewPoints {
                which,
                n: c.points.len(),
            });
        }
    }
    for (name, value) in [
        ("profile_step_mm", p.profile_step_mm),
        ("median_window_mm", p.median_window_mm),
        ("outside_tol_mm", p.outside_tol_mm),
        ("crumb_tol_mm", p.crumb_tol_mm),
    ] {
        if !(value > 0.0 && value.is_finite()) {
            return Err(CompareError::Param { name, value });
        }
    }
    for (name, value) in [
        ("edge_margin_mm", p.edge_margin_mm),
        ("flag_margin_mm", p.flag_margin_mm),
    ] {
        if !(value >= 0.0 && value.is_finite()) {
            return Err(CompareError::Param { name, value });
        }
    }
    let boxes = [
        photo_before.bbox(),
        photo_after.bbox(),
        sim_before.bbox(),
        sim_after.bbox(),
    ];
    let x0 = boxes.iter().map(|b| b[0]).fold(f64::NEG_INFINITY, f64::max) + p.edge_margin_mm;
    let x1 = boxes.iter().map(|b| b[2]).fold(f64::INFINITY, f64::min) - p.edge_margin_mm;
    if x1 - x0 < 3.0 * p.profile_step_mm {
        return Err(CompareError::NoOverlap {
            photo: [boxes[1][0], boxes[1][2]],
            sim: [boxes[3][0], boxes[3][2]],
        });
    }
    let n = ((x1 - x0) / p.profile_step_mm).floor() as usize + 1;
    let xs: Vec<f64> = (0..n).map(|i| x0 + i as f64 * p.profile_step_mm).collect();
    let [pb, pa, sb, sa] =
        [photo_before, photo_after, sim_before, sim_after].map(|c| bottom_curve(&c.points, &xs));
    let mut pair = ProfilePair::default();
    for i in 0..n {
        if [pb[i], pa[i], sb[i], sa[i]].iter().all(|v| v.is_finite()) {
            pair.x_mm.push(xs[i]);
            pair.photo_raw_mm.push(pa[i] - pb[i]);
            pair.sim_mm.push(sa[i] - sb[i]);
            pair.photo_bottom_mm.push(pa[i]);
            pair.sim_bottom_mm.push(sa[i]);
            pair.before_bottom_mm.push(pb[i]);
        }
    }
    let m = pair.x_mm.len();
    // Running median of the photo profile and the flags.
    let half = ((0.5 * p.median_window_mm / p.profile_step_mm).round() as usize).max(1);
    let med: Vec<f64> = (0..m)
        .map(|i| {
            let (a, b) = (i.saturating_sub(half), (i + half + 1).min(m));
            median(&mut pair.photo_raw_mm[a..b].to_vec())
        })
        .collect();
    let raw_flag: Vec<bool> = (0..m)
        .map(|i| {
            let h = pair.photo_raw_mm[i];
            h < -p.outside_tol_mm || h - med[i] < -p.crumb_tol_mm
        })
        .collect();
    let widen = (p.flag_margin_mm / p.profile_step_mm).round() as usize;
    pair.flagged = (0..m)
        .map(|i| {
            let (a, b) = (i.saturating_sub(widen), (i + widen + 1).min(m));
            raw_flag[a..b].iter().any(|&f| f)
        })
        .collect();
    pair.photo_mm = (0..m)
        .map(|i| {
            if pair.flagged[i] {
                med[i]
            } else {
                pair.photo_raw_mm[i]
            }
        })
        .collect();
    // Sections.
    let mut flagged = Vec::new();
    let mut i = 0;
    while i < m {
        if !pair.flagged[i] {
            i += 1;
            continue;
        }
        let start = i;
        let mut depth: f64 = 0.0;
        while i < m && pair.flagged[i] {
            depth = depth.min(pair.photo_raw_mm[i] - med[i]);
            i += 1;
        }
        flagged.push(FlaggedSection {
            x_from_mm: pair.x_mm[start],
            x_to_mm: pair.x_mm[i - 1],
            depth_mm: depth,
        });
    }
    let flagged_length_mm = pair.flagged.iter().filter(|&&f| f).count() as f64 * p.profile_step_mm;
    let keep: Vec<usize> = (0..m).filter(|&i| !pair.flagged[i]).collect();
    if keep.len() < 10 {
        return Err(CompareError::NoProfile(keep.len()));
    }
    let d = |i: usize| pair.sim_mm[i] - pair.photo_raw_mm[i];
    let (profile_rms_mm, profile_bias_mm, _) = rms(keep.iter().map(|&i| d(i)));
    let profile_max_mm = keep.iter().map(|&i| d(i).abs()).fold(0.0, f64::max);
    let signed_area_mm2 = keep.iter().map(|&i| d(i)).sum::<f64>() * p.profile_step_mm;
    // Regions by thirds of the grid's x range, named from the leading end.
    let (g0, g1) = (pair.x_mm[0], pair.x_mm[m - 1]);
    let third = (g1 - g0) / 3.0;
    let names = match leading {
        LeadingEnd::MinX => ["leading", "middle", "trailing"],
        LeadingEnd::MaxX => ["trailing", "middle", "leading"],
    };
    let mut regions: Vec<RegionFigures> = (0..3)
        .map(|k| {
            let (a, b) = (g0 + k as f64 * third, g0 + (k + 1) as f64 * third);
            let idx: Vec<usize> = keep
                .iter()
                .copied()
                .filter(|&i| {
                    let x = pair.x_mm[i];
                    x >= a && (x < b || (k == 2 && x <= b))
                })
                .collect();
            let (r, bias, cnt) = rms(idx.iter().map(|&i| d(i)));
            let mean = |v: &[f64]| {
                if cnt == 0 {
                    f64::NAN
                } else {
                    idx.iter().map(|&i| v[i]).sum::<f64>() / cnt as f64
                }
            };
            RegionFigures {
                name: names[k],
                x_from_mm: a,
                x_to_mm: b,
                rms_mm: r,
                bias_mm: bias,
                photo_mean_mm: mean(&pair.photo_raw_mm),
                sim_mean_mm: mean(&pair.sim_mm),
            }
        })
        .collect();
    // Report leading first.
    if leading == LeadingEnd::MaxX {
        regions.reverse();
    }
    let curve =
        |y: &[f64]| -> Vec<[f64; 2]> { keep.iter().map(|&i| [pair.x_mm[i], y[i]]).collect() };
    let hausdorff_mm = hausdorff(&curve(&pair.photo_bottom_mm), &curve(&pair.sim_bottom_mm));
    Ok(ContourComparison {
        profile_rms_mm,
        profile_max_mm,
        profile_bias_mm,
        regions,
        hausdorff_mm,
        signed_area_mm2,
        flagged_length_mm,
        flagged,
        profile: pair,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Block `[0, l] x [-hgt, 0]` whose bottom follows `y = -hgt + h(x)`.
    fn block(l: f64, hgt: f64, h: impl Fn(f64) -> f64, n: usize) -> Contour {
        let mut pts = Vec::new();
        for i in 0..=n {
            let x = l * i as f64 / n as f64;
            pts.push([x, -hgt + h(x)]);
        }
        pts.push([l, 0.0]);
        pts.push([0.0, 0.0]);
        Contour::new(pts)
    }

    #[test]
    fn known_difference_region_by_region() {
        // Photo wear 0.1 + 0.002 x, simulated wear 0.1 + 0.003 x: d = 0.001 x.
        let b = block(30.0, 11.0, |_| 0.0, 300);
        let pa = block(30.0, 11.0, |x| 0.1 + 0.002 * x, 3000);
        let sa = block(30.0, 11.0, |x| 0.1 + 0.003 * x, 3000);
        let c = compare_contours(
            &b,
            &pa,
            &b,
            &sa,
            LeadingEnd::MinX,
            &CompareParams::default(),
        )
        .unwrap();
        assert!(c.flagged.is_empty());
        let xs = &c.profile.x_mm;
        let mean_x = xs.iter().sum::<f64>() / xs.len() as f64;
        assert!((c.profile_bias_mm - 0.001 * mean_x).abs() < 1e-9);
        assert!((c.profile_max_mm - 0.001 * xs[xs.len() - 1]).abs() < 1e-9);
        assert_eq!(c.regions[0].name, "leading");
        assert!(c.regions[0].bias_mm < c.regions[1].bias_mm);
        assert!(c.regions[1].bias_mm < c.regions[2].bias_mm);
        // Leading at max x: the leading region is the high-x third.
        let c2 = compare_contours(
            &b,
            &pa,
            &b,
            &sa,
            LeadingEnd::MaxX,
            &CompareParams::default(),
        )
        .unwrap();
        assert_eq!(c2.regions[0].name, "leading");
        assert!((c2.regions[0].bias_mm - c.regions[2].bias_mm).abs() < 1e-12);
        // Signed area = ∫ 0.001 x dx over the grid (rectangle rule).
        let exact: f64 = xs.iter().map(|x| 0.001 * x).sum::<f64>() * 0.05;
        assert!((c.signed_area_mm2 - exact).abs() < 1e-9);
        // Hausdorff of the two bottoms: at most the largest vertical gap.
        assert!(c.hausdorff_mm <= c.profile_max_mm + 1e-12 && c.hausdorff_mm > 0.0);
    }

    #[test]
    fn a_crumb_is_flagged_and_excluded() {
        let b = block(30.0, 11.0, |_| 0.0, 300);
        let worn = |x: f64| 0.12 + 0.001 * (x - 15.0).powi(2) / 15.0;
        // A crumb of radius 0.07 mm at x = 12 hanging below the worn bottom.
        let crumb = |x: f64| {
            let r: f64 = 0.07;
            let dx = x - 12.0;
            if dx.abs() < r {
                -(r * r - dx * dx).sqrt() - r
            } else {
                0.0
            }
        };
        let pa = block(30.0, 11.0, |x| worn(x) + crumb(x), 30000);
        let sa = block(30.0, 11.0, worn, 3000);
        let c = compare_contours(
            &b,
            &pa,
            &b,
            &sa,
            LeadingEnd::MinX,
            &CompareParams::default(),
        )
        .unwrap();
        assert_eq!(c.flagged.len(), 1, "{:?}", c.flagged);
        let f = &c.flagged[0];
        assert!(f.x_from_mm < 12.0 && f.x_to_mm > 12.0);
        assert!(c.flagged_length_mm < 0.8, "{}", c.flagged_length_mm);
        // Excluded: the simulated and the photo profile are the same surface.
        assert!(c.profile_rms_mm < 1e-9, "{}", c.profile_rms_mm);
    }

    #[test]
    fn wrong_sign_or_frame_is_visible() {
        // The photo shows 0.1 mm of wear; a simulation that grew the block
        // by 0.1 mm (wrong sign) shows a bias of -0.2 mm, one shifted by 5 mm
        // in x (wrong frame) is refused or shows a profile mismatch.
        let b = block(30.0, 11.0, |_| 0.0, 300);
        let pa = block(30.0, 11.0, |x| 0.05 + 0.1 * (x / 30.0), 3000);
        let grown = block(30.0, 11.0, |x| -(0.05 + 0.1 * (x / 30.0)), 3000);
        let c = compare_contours(
            &b,
            &pa,
            &b,
            &grown,
            LeadingEnd::MinX,
            &CompareParams::default(),
        )
        .unwrap();
        assert!(
            (c.profile_bias_mm + 0.2).abs() < 0.01,
            "{}",
            c.profile_bias_mm
        );
        let far: Vec<[f64; 2]> = pa.points.iter().map(|p| [p[0] + 40.0, p[1]]).collect();
        assert!(matches!(
            compare_contours(
                &b,
                &Contour::new(far),
                &b,
                &pa,
                LeadingEnd::MinX,
                &CompareParams::default()
            ),
            Err(CompareError::NoOverlap { .. })
        ));
    }
}
