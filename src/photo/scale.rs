//! Pixel contour -> contour in mm (Section 2.5.2, "Contour scaling", Fig. 11a).

use super::PixelContour;
use crate::error::{Error, Result};
use crate::polygon::Contour;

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
    /// The fitted side walls [left, right] the scale came from; `None` when
    /// the extreme contour points were used.
    pub walls: Option<[WallLine; 2]>,
}

/// Scale a pixel contour to mm (Section 2.5.2): the two contour points with
/// the largest horizontal distance (the leftmost and the rightmost, Fig. 11a's
/// two black circles) are `length_mm` apart, so
/// `px_per_mm = (col_max - col_min) / length_mm`; then
/// `x = (col - col_min) / px_per_mm` and `y = (top_y - row) / px_per_mm`.
///
/// Choice (the paper takes the two extreme contour points as they are): the
/// extreme columns are read off straight lines fitted to the two side walls
/// ([`fit_walls`]), not off single contour points. A single point is where
/// every local disturbance of the contour ends up: a shadow or the glue
/// overhang at a top corner pulls one point several px outwards, and 5 px
/// on a 1200 px block is 0.4 % of the scale, i.e. 0.05 mm at the bottom of
/// an 11 mm block. A line fitted to the straight middle of each wall (robust
/// least squares) is good to a small fraction of a pixel, and the extreme
/// column of the wall is the line at the end of the wall's straight part
/// where the line lies outermost (blocks lean a fraction of a degree, so
/// the extreme point of Fig. 11a is where a fillet meets a wall). If a wall
/// cannot be fitted (fewer than 10 wall points, e.g. a polygon without
/// straight sides), the extreme points are used as the paper does.
///
/// The top surface row is `top_y_px` when given (the paper's user-defined
/// top, docs/formats.md `top_y_px`), else the topmost contour row: the contour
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
    if let Some(t) = top_y_px {
        if !t.is_finite() {
            return Err(Error::Argument {
                name: "top_y".into(),
                value: t.to_string(),
                reason: "must be a finite row in px".into(),
            });
        }
    }
    let top = top_y_px.unwrap_or(rmin);
    let walls = fit_walls(pixel, top);
    if let Some([l, r]) = &walls {
        cmin = l.extreme_col;
        cmax = r.extreme_col;
    }
    let span = cmax - cmin;
    if span.is_nan() || span <= 0.0 {
        return Err(Error::stage(
            "contour scaling",
            "the contour has no horizontal extent",
        ));
    }
    let px_per_mm = span / length_mm;
    // Sub-pixel edge points can fold back where two edge estimates meet at a
    // rounded corner (or beside a removed particle); such loops, of at most
    // 1/32 of the contour's points (at least 8), are cut at their crossing so
    // the contour is a simple polygon. Larger crossings stay and are reported
    // by the mesh stage's contour check.
    let span_max = (pixel.points.len() / 32).max(8);
    let (contour, _) = pixel_to_mm(pixel, px_per_mm, cmin, top).without_small_loops(span_max);
    Ok(Scaled {
        contour,
        px_per_mm,
        top_y_px: top,
        x0_px: cmin,
        walls,
    })
}

/// A straight side wall fitted to contour points: `col = a + b (row - r0)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallLine {
    /// Column at row `r0`, px.
    pub a: f64,
    /// Lean, px of column per px of row.
    pub b: f64,
    /// Reference row (middle of the fitted rows), px.
    pub r0: f64,
    /// Rows of the wall's straight part (where the contour stays on the line).
    pub rows: [f64; 2],
    /// Outermost column of the line over `rows`: the wall's extreme point.
    pub extreme_col: f64,
    /// Number of fitted points and their RMS residual, px.
    pub points: usize,
    pub rms_px: f64,
}

impl WallLine {
    /// Column of the line at `row`.
    pub fn col(&self, row: f64) -> f64 {
        self.a + self.b * (row - self.r0)
    }
}

/// Fit both side walls of a world-CCW pixel contour whose top surface is row
/// `top` ([left, right]): the points whose outward normal is within 20 deg of
/// horizontal and whose row lies between 20 % and 70 % of the block height
/// below the top (the straight middle part: clear of the glue at the top,
/// of the rounded corners and of a shadow at the bottom) are fitted by least
/// squares, three times rejecting residuals above 3 x 1.4826 x their median
/// absolute residual (at least 0.25 px); a wall is straight if the line
/// keeps at least half of the candidates with an RMS residual of at most
/// 1 px. The straight part then extends up and down from the fitted rows
/// over the contour points of that side that lie within `max(3 rms, 0.15)`
/// px of the line, as long as consecutive ones are at most 3 rows apart. Hand-written (a few dozen lines of robust
/// regression; no crate needed). `None` if a wall has fewer than 10 points
/// or they span less than a tenth of the block height.
pub fn fit_walls(pixel: &PixelContour, top: f64) -> Option<[WallLine; 2]> {
    let p = &pixel.points;
    let n = p.len();
    if n < WALL_MIN_CONTOUR_POINTS {
        return None;
    }
    let bottom = p.iter().map(|q| q[1]).fold(f64::NEG_INFINITY, f64::max);
    let hgt = bottom - top;
    if hgt.is_nan() || hgt <= WALL_MIN_HEIGHT_PX {
        return None;
    }
    let cmid = 0.5
        * (p.iter().map(|q| q[0]).fold(f64::INFINITY, f64::min)
            + p.iter().map(|q| q[0]).fold(f64::NEG_INFINITY, f64::max));
    // Outward normal x component (world-CCW contour, image coordinates),
    // from the chord over +-WALL_CHORD_HALF vertices.
    let h = WALL_CHORD_HALF;
    let nx: Vec<f64> = (0..n)
        .map(|i| {
            let a = p[(i + n - h) % n];
            let b = p[(i + h) % n];
            let (tc, tr) = (b[0] - a[0], b[1] - a[1]);
            -tr / (tc * tc + tr * tr).sqrt().max(1e-12)
        })
        .collect();
    let side = |sign: f64| WallSide {
        p,
        nx: &nx,
        sign,
        cmid,
        top,
        hgt,
    };
    Some([side(-1.0).fit()?, side(1.0).fit()?])
}

/// Contours with fewer points have no walls to fit.
const WALL_MIN_CONTOUR_POINTS: usize = 20;
/// Blocks lower than this (px, top to bottom) have no walls to fit.
const WALL_MIN_HEIGHT_PX: f64 = 10.0;
/// Half-width of the chord that gives the contour's normal, vertices (over
/// the marching-squares staircase).
const WALL_CHORD_HALF: usize = 3;
/// Wall points have outward normals within this angle of horizontal, deg.
const WALL_MAX_NORMAL_TILT_DEG: f64 = 20.0;
/// The straight middle of a wall: rows from this fraction of the height
/// below the top ...
const WALL_ROWS_FROM: f64 = 0.2;
/// ... to this fraction (above the rounded bottom corners).
const WALL_ROWS_TO: f64 = 0.7;
/// Fewest points of a wall line fit.
const WALL_MIN_POINTS: usize = 10;
/// Reweighting passes of the robust line fit.
const WALL_FIT_PASSES: usize = 4;
/// Points further from the line than this many robust sigmas (1.4826 x the
/// median residual) are dropped in each pass ...
const WALL_OUTLIER_SIGMAS: f64 = 3.0;
/// ... but never closer than this, px (a clean wall fits to hundredths).
const WALL_OUTLIER_MIN_PX: f64 = 0.25;
/// A straight wall's fitted rows span at least this share of the height.
const WALL_MIN_SPAN: f64 = 0.1;
/// A straight wall's line fits its points to this RMS at most, px.
const WALL_MAX_RMS_PX: f64 = 1.0;
/// Points within this many RMS of the line (and [`WALL_ON_MIN_PX`]) are on
/// the straight part.
const WALL_ON_RMS: f64 = 3.0;
/// Smallest band of the straight part, px.
const WALL_ON_MIN_PX: f64 = 0.15;
/// The straight part grows from the fitted rows while gaps stay below this
/// many rows.
const WALL_MAX_GAP_ROWS: f64 = 3.0;
/// The tangent row is fitted to corner points that fall behind the line by
/// this range of px (below, noise; above, the corner's far part) ...
const CORNER_D_RANGE_PX: std::ops::RangeInclusive<f64> = 0.3..=3.0;
/// ... within this share of the height beyond the straight part.
const CORNER_REACH: f64 = 0.25;
/// Fewest corner points for the tangent fit.
const CORNER_MIN_POINTS: f64 = 5.0;

/// One side of the block for [`fit_walls`]: `sign` -1 left, +1 right.
struct WallSide<'a> {
    p: &'a [[f64; 2]],
    nx: &'a [f64],
    sign: f64,
    cmid: f64,
    top: f64,
    hgt: f64,
}

impl WallSide<'_> {
    fn side(&self, q: [f64; 2]) -> bool {
        (q[0] - self.cmid) * self.sign > 0.0
    }

    /// The wall line of this side, its straight part and its extreme column.
    fn fit(&self) -> Option<WallLine> {
        let (p, sign, hgt) = (self.p, self.sign, self.hgt);
        let cos20 = WALL_MAX_NORMAL_TILT_DEG.to_radians().cos();
        let (r_lo, r_hi) = (
            self.top + WALL_ROWS_FROM * hgt,
            self.top + WALL_ROWS_TO * hgt,
        );
        let pts: Vec<[f64; 2]> = (0..p.len())
            .filter(|&i| {
                self.side(p[i]) && self.nx[i] * sign > cos20 && p[i][1] >= r_lo && p[i][1] <= r_hi
            })
            .map(|i| p[i])
            .collect();
        if pts.len() < WALL_MIN_POINTS {
            return None;
        }
        let candidates = pts.len();
        let r0 = pts.iter().map(|q| q[1]).sum::<f64>() / pts.len() as f64;
        let (a, b, pts) = robust_line(pts, r0)?;
        let m = pts.len();
        let rms = (pts
            .iter()
            .map(|q| (q[0] - a - b * (q[1] - r0)).powi(2))
            .sum::<f64>()
            / m as f64)
            .sqrt();
        let (fr0, fr1) = pts
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |acc, q| {
                (acc.0.min(q[1]), acc.1.max(q[1]))
            });
        // Straight: the line keeps most candidates and fits them to a pixel
        // (a round side, e.g. a disc, does neither).
        if fr1 - fr0 < WALL_MIN_SPAN * hgt || 2 * m < candidates || rms > WALL_MAX_RMS_PX {
            return None;
        }
        let line = |r: f64| a + b * (r - r0);
        let (lo, hi) = self.straight_rows([a, b, r0], rms, [fr0, fr1]);
        let outer_low = (line(hi) - line(lo)) * sign >= 0.0;
        let (end, dirn) = if outer_low { (fr1, 1.0) } else { (fr0, -1.0) };
        let extreme_col = match self.tangent_row(&line, end, dirn) {
            Some(rt) => line(rt),
            None if sign < 0.0 => line(lo).min(line(hi)),
            None => line(lo).max(line(hi)),
        };
        Some(WallLine {
            a,
            b,
            r0,
            rows: [lo, hi],
            extreme_col,
            points: m,
            rms_px: rms,
        })
    }

    /// Straight part: rows of this side's points on the line `col = a + b
    /// (row - r0)`, grown from the fitted rows `[fr0, fr1]` while the gaps
    /// stay small.
    fn straight_rows(&self, [a, b, r0]: [f64; 3], rms: f64, [fr0, fr1]: [f64; 2]) -> (f64, f64) {
        let p = self.p;
        let tol = (WALL_ON_RMS * rms).max(WALL_ON_MIN_PX);
        let mut on: Vec<f64> = (0..p.len())
            .filter(|&i| self.side(p[i]) && (p[i][0] - a - b * (p[i][1] - r0)).abs() <= tol)
            .map(|i| p[i][1])
            .collect();
        on.sort_by(|x, y| x.partial_cmp(y).unwrap_or(std::cmp::Ordering::Equal));
        let (mut lo, mut hi) = (fr0, fr1);
        let start = on.partition_point(|&r| r < fr0);
        for k in (0..start).rev() {
            if lo - on[k] > WALL_MAX_GAP_ROWS {
                break;
            }
            lo = lo.min(on[k]);
        }
        for &r in on.iter().skip(on.partition_point(|&r| r <= fr1)) {
            if r - hi > WALL_MAX_GAP_ROWS {
                break;
            }
            hi = hi.max(r);
        }
        (lo, hi)
    }

    /// The row where the contour leaves the line at the outer end `end` of
    /// the straight part (`dirn` the direction away from it): beyond a
    /// tangent point a rounded corner of radius R falls behind the line by
    /// d = s^2 / (2 R) at a distance s, so sqrt(d) is linear in the row; a
    /// least-squares line through the points with d in
    /// [`CORNER_D_RANGE_PX`] gives the tangent row where it crosses zero
    /// (taking the end of the tolerance band instead would overshoot by
    /// sqrt(2 R tol) rows, a tenth of a px of column on a leaning wall).
    fn tangent_row(&self, line: &dyn Fn(f64) -> f64, end: f64, dirn: f64) -> Option<f64> {
        let (n_t, sx, sy, sxx, sxy, s_max) = self.p.iter().fold(
            (0.0, 0.0, 0.0, 0.0, 0.0, 0f64),
            |(n_t, sx, sy, sxx, sxy, s_max), q| {
                let s_i = (q[1] - end) * dirn;
                let d_i = (line(q[1]) - q[0]) * self.sign;
                if self.side(*q)
                    && s_i > 0.0
                    && s_i < CORNER_REACH * self.hgt
                    && CORNER_D_RANGE_PX.contains(&d_i)
                {
                    let y = d_i.sqrt();
                    (
                        n_t + 1.0,
                        sx + s_i,
                        sy + y,
                        sxx + s_i * s_i,
                        sxy + s_i * y,
                        s_max.max(s_i),
                    )
                } else {
                    (n_t, sx, sy, sxx, sxy, s_max)
                }
            },
        );
        if n_t < CORNER_MIN_POINTS {
            return None;
        }
        let den = n_t * sxx - sx * sx;
        let slope = if den.abs() > 1e-9 {
            (n_t * sxy - sx * sy) / den
        } else {
            0.0
        };
        let icpt = (sy - slope * sx) / n_t;
        let s_t = -icpt / slope;
        (slope > 0.0 && (0.0..=s_max).contains(&s_t)).then_some(end + dirn * s_t)
    }
}

/// Robust least-squares line `col = a + b (row - r0)` through `pts`:
/// [`WALL_FIT_PASSES`] passes, each dropping the points beyond
/// [`WALL_OUTLIER_SIGMAS`] robust sigmas. Returns `(a, b, kept points)`.
fn robust_line(mut pts: Vec<[f64; 2]>, r0: f64) -> Option<(f64, f64, Vec<[f64; 2]>)> {
    let (mut a, mut b) = (0.0, 0.0);
    for _ in 0..WALL_FIT_PASSES {
        let m = pts.len() as f64;
        let (mut sx, mut sy, mut sxx, mut sxy) = (0.0, 0.0, 0.0, 0.0);
        for q in &pts {
            let x = q[1] - r0;
            sx += x;
            sy += q[0];
            sxx += x * x;
            sxy += x * q[0];
        }
        let den = m * sxx - sx * sx;
        if den.abs() < 1e-9 {
            return None;
        }
        b = (m * sxy - sx * sy) / den;
        a = (sy - b * sx) / m;
        let mut res: Vec<f64> = pts
            .iter()
            .map(|q| (q[0] - a - b * (q[1] - r0)).abs())
            .collect();
        res.sort_by(|x, y| x.partial_cmp(y).unwrap_or(std::cmp::Ordering::Equal));
        let lim =
            (WALL_OUTLIER_SIGMAS * super::MAD_TO_SD * res[res.len() / 2]).max(WALL_OUTLIER_MIN_PX);
        let kept: Vec<[f64; 2]> = pts
            .iter()
            .copied()
            .filter(|q| (q[0] - a - b * (q[1] - r0)).abs() <= lim)
            .collect();
        if kept.len() < WALL_MIN_POINTS {
            return None;
        }
        pts = kept;
    }
    Some((a, b, pts))
}

/// Level a pixel contour whose top surface is the tilted line
/// `row = top_y + slope (col - top_col)`: rotate it about `(top_col, top_y)`
/// by `-atan(slope)` so that the top surface becomes the row `top_y`.
/// Section 2.5.2 assumes a camera level with the rig (the top surface is a
/// row); for a photo that is not, the block frame's x axis is the top
/// surface, so the contour is levelled before [`scale_to_mm`]. `slope = 0`
/// returns the contour unchanged.
pub fn level_contour(pixel: &PixelContour, top_y: f64, top_col: f64, slope: f64) -> PixelContour {
    if slope == 0.0 {
        return pixel.clone();
    }
    let n = (1.0 + slope * slope).sqrt();
    let (c, s) = (1.0 / n, -slope / n);
    PixelContour {
        points: pixel
            .points
            .iter()
            .map(|p| {
                let (dc, dr) = (p[0] - top_col, p[1] - top_y);
                [top_col + dc * c - dr * s, top_y + dc * s + dr * c]
            })
            .collect(),
    }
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

    /// Dense world-CCW outline: walls leaning outwards by `lean` px per px
    /// of row from row 50 (top) to the fillet row 230, bottom fillets of
    /// radius 20 px, bottom at row 250; `bulge` pushes the points outwards.
    fn leaning_block(bulge: &dyn Fn([f64; 2]) -> f64) -> (PixelContour, f64, f64) {
        let lean = 0.01;
        let (top, rf, rad) = (50.0, 230.0, 20.0);
        let left = |r: f64| 100.0 - lean * (r - top);
        let right = |r: f64| 700.0 + lean * (r - top);
        let mut pts = Vec::new();
        let mut r = top;
        while r < rf {
            pts.push([left(r), r]);
            r += 1.0;
        }
        let (cl, cr) = (left(rf) + rad, right(rf) - rad);
        for k in 0..=30 {
            let a = std::f64::consts::FRAC_PI_2 * k as f64 / 30.0;
            pts.push([cl - rad * a.cos(), rf + rad * a.sin()]);
        }
        let mut c = cl + 1.0;
        while c < cr {
            pts.push([c, rf + rad]);
            c += 1.0;
        }
        for k in 0..=30 {
            let a = std::f64::consts::FRAC_PI_2 * k as f64 / 30.0;
            pts.push([cr + rad * a.sin(), rf + rad * a.cos()]);
        }
        let mut r = rf - 1.0;
        while r > top {
            pts.push([right(r), r]);
            r -= 1.0;
        }
        let mut c = right(top);
        while c > left(top) + 1.0 {
            pts.push([c, top]);
            c -= 1.0;
        }
        let mid = 400.0;
        let pts = pts
            .into_iter()
            .map(|p| {
                let b = bulge(p);
                [p[0] + if p[0] < mid { -b } else { b }, p[1]]
            })
            .collect();
        (PixelContour { points: pts }, left(rf), right(rf))
    }

    #[test]
    fn wall_lines_give_the_extreme_points_despite_leaks_at_corners() {
        // Clean outline: the scale from the wall lines matches the extreme
        // points to a twentieth of a pixel.
        let (clean, l, r) = leaning_block(&|_| 0.0);
        assert!(clean.signed_area_world() > 0.0);
        let s = scale_to_mm(&clean, 30.0, Some(50.0)).unwrap();
        let w = s.walls.expect("walls fitted");
        assert!((w[0].b + 0.01).abs() < 1e-6 && (w[1].b - 0.01).abs() < 1e-6);
        assert!(
            (w[0].extreme_col - l).abs() < 0.05,
            "{} vs {l}",
            w[0].extreme_col
        );
        assert!(
            (w[1].extreme_col - r).abs() < 0.05,
            "{} vs {r}",
            w[1].extreme_col
        );
        assert!((s.px_per_mm - (r - l) / 30.0).abs() < 0.1 / 30.0);
        // A glue overhang at the top corners (8 px out over 6 rows) and a
        // shadow at the bottom (fillets pulled 5 px outwards): the extreme
        // points would be off by 13 px of span, the wall lines are not.
        let leak = |p: [f64; 2]| {
            if p[1] < 56.0 {
                8.0
            } else if p[1] > 236.0 && p[1] < 249.0 {
                5.0
            } else {
                0.0
            }
        };
        let (leaky, _, _) = leaning_block(&leak);
        let s2 = scale_to_mm(&leaky, 30.0, Some(50.0)).unwrap();
        assert!(
            (s2.px_per_mm - s.px_per_mm).abs() * 30.0 < 0.1,
            "span {} vs {}",
            s2.px_per_mm * 30.0,
            s.px_per_mm * 30.0
        );
        assert!((s2.x0_px - l).abs() < 0.1);
        let naive = leaky
            .points
            .iter()
            .map(|p| p[0])
            .fold(f64::NEG_INFINITY, f64::max)
            - leaky
                .points
                .iter()
                .map(|p| p[0])
                .fold(f64::INFINITY, f64::min);
        assert!(naive - (r - l) > 12.0, "{naive}");
        // No straight walls (a disc): the extreme points are used.
        let disc = PixelContour::new(
            (0..400)
                .map(|k| {
                    let t = k as f64 / 400.0 * std::f64::consts::TAU;
                    [200.0 + 90.0 * t.cos(), 200.0 - 90.0 * t.sin()]
                })
                .collect(),
        );
        let sd = scale_to_mm(&disc, 18.0, None).unwrap();
        assert!(sd.walls.is_none());
        assert!((sd.px_per_mm - 10.0).abs() < 1e-9);
    }

    #[test]
    fn a_tilted_top_is_levelled_about_its_pivot() {
        // The rectangle rotated by atan(0.02) about (400, 50): levelling with
        // that slope gives the rectangle back.
        let (sl, pc, pr) = (0.02f64, 400.0, 50.0);
        let a = sl.atan();
        let rot = PixelContour {
            points: rect_px()
                .points
                .iter()
                .map(|p| {
                    let (dc, dr) = (p[0] - pc, p[1] - pr);
                    [
                        pc + dc * a.cos() - dr * a.sin(),
                        pr + dc * a.sin() + dr * a.cos(),
                    ]
                })
                .collect(),
        };
        // The top edge now rises along row = 50 + 0.02 (col - 400).
        let l = level_contour(&rot, pr, pc, sl);
        for (q, p) in l.points.iter().zip(&rect_px().points) {
            assert!((q[0] - p[0]).abs() < 1e-9 && (q[1] - p[1]).abs() < 1e-9);
        }
        assert_eq!(level_contour(&rot, pr, pc, 0.0), rot);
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
