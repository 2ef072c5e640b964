//! Smoothing B-spline of a closed contour (Section 2.5.2: "the data points are
//! smoothed by B-splines ... balanced between avoiding sharp asperities to
//! ensure proper meshing and preserving the original contour").
//!
//! # Method
//!
//! A closed, parametric, cubic, periodic B-spline `S(t) = sum_j c_j B_j(t)`,
//! `t in [0, 1)`, fitted to the contour points `p_k` at their chord-length
//! parameters `t_k` (as Dierckx 1982, ref. [29] of the paper, and scipy's
//! `splprep(per=1, s=...)`). The smoothing condition is Dierckx's: the
//! residual sum of squares meets a budget `s`,
//!
//! ```text
//!   RSS = sum_k |p_k - S(t_k)|^2 = s ,
//! ```
//!
//! but instead of Dierckx's knot insertion the spline is a **P-spline**
//! (Eilers & Marx 1996): many uniform periodic knots (one per
//! `points_per_knot` data points) and a cyclic second-difference penalty,
//!
//! ```text
//!   min_c  sum_k |p_k - S(t_k)|^2 + lambda * sum_j |c_{j-1} - 2 c_j + c_{j+1}|^2 ,
//!   (B^T B + lambda D^T D) c = B^T p ,
//! ```
//!
//! with `lambda` found by bisection on `log lambda` so that `RSS(lambda) = s`
//! (RSS grows monotonically with `lambda`). Why this instead of knot
//! insertion: the normal matrix is a fixed cyclic band (half-bandwidth 3), so
//! every trial `lambda` is one sparse Cholesky solve (`faer`), the 1-D search
//! is robust (monotone), and the result does not depend on where knots were
//! inserted. The `splines` crate only interpolates.
//!
//! A single global `lambda` rounds real sharp corners (the glued top
//! corners) as much as it smooths the noise on straight sides. So the fit is
//! repeated (`adaptive_passes`, default 2) with a locally weighted penalty
//! `sum_j w_j |Delta^2 c_j|^2`, `w_j = 1 / (1 + b_j / (4 sigma^2))`, where `b_j`
//! is the mean squared residual of the data near control point `j`: where
//! the residual is at the noise level `w_j ~ 0.8`, at a corner that the fit
//! cuts off `w_j << 1`; `lambda` is searched again so that the budget `s` is
//! still met exactly (the smoothing moves from the corners to the sides).
//!
//! **Glued top.** The top of a block contour is the glued surface, the line
//! y = 0 by the project's convention (Section 2.5.2: its vertical location is
//! user-defined, Fig. 11a; the contour stage closes the contour along it),
//! with sharp corners where the sides meet it; the FE load is p times its
//! length (Section 3.3.1) and its nodes are fixed there. A periodic cubic
//! rounds those corners (by ~0.02-0.06 mm on noisy contours), so the fit
//! constrains them instead (`glued_top`, default on, when the contour has
//! such a run, see [`find_glued_top`]): the parametrisation starts at the
//! top-right corner (knot 0) and the top-left corner is moved onto the knot
//! `kb` nearest its chord-length parameter; the control points of the top
//! spans (`c_0 ..= c_{kb+2}`) have `y` fixed on the top line; and the three
//! control points around each corner knot are one unknown point,
//! `c_k = c_{k+1} = c_{k+2} = P`, so the curve passes through `P` with a
//! corner, the spans on both sides being straight (the uniform-knot
//! equivalent of a triple knot; [`BSpline::sharp_corners`]). The second
//! differences that straddle a corner get no penalty. The corner `P` is
//! then the intersection of the fitted side with the top line, and every
//! point of the spline between the corners lies on the top line exactly.
//! The constrained normal equations are two sparse SPD systems, for x (with
//! the merged corner unknowns) and for y (top values eliminated). A top line
//! that is straight but not level (a photo taken with a tilted camera, closed
//! along the tilted line) is handled in the frame where it is level: the
//! fit is invariant under rotation, so the points are rotated, fitted and
//! the control points rotated back (equal points stay equal: the corners
//! stay sharp).
//!
//! Default budget: `s = m sigma^2` (m points) with the noise level `sigma`
//! estimated from the data (median of the normal components of second
//! differences, `sigma = MAD / 0.6745 / sqrt(6)`, at least
//! `sigma_floor_mm`), i.e. the spline removes scatter at the noise level and
//! asperities much narrower than a few points, and keeps everything larger.
//! A user value (`--smoothing S`, mm^2) replaces `s`.
//!
//! Deviation from the data is reported as the distance of every data point
//! from the spline curve (closest-point projection), max and RMS.

use super::{Contour, GeometryError};
use faer::prelude::Solve;
use faer::sparse::linalg::solvers::{Llt, SymbolicLlt};
use faer::sparse::{SparseColMat, Triplet};
use faer::{Mat, Side};
use std::sync::OnceLock;

/// Parameters of the smoothing fit.
#[derive(Debug, Clone, PartialEq)]
pub struct SmoothingParams {
    /// Smoothing budget `s` in mm^2 (residual sum of squares); `None` = `m sigma^2`.
    pub smoothing: Option<f64>,
    /// Noise level sigma in mm; `None` = estimated from the data.
    pub sigma_mm: Option<f64>,
    /// Lower bound for the estimated sigma, mm (0.1 px at 50 px/mm).
    pub sigma_floor_mm: f64,
    /// Data points per knot span (uniform knots).
    pub points_per_knot: f64,
    /// Upper bound on the number of knot spans.
    pub max_knots: usize,
    /// Refits with a locally relaxed penalty at systematic misfit (corners).
    pub adaptive_passes: usize,
    /// Fit the glued top (a straight horizontal run of contour points, see
    /// the module doc) as an exact line with sharp corners.
    pub glued_top: bool,
}

impl Default for SmoothingParams {
    fn default() -> Self {
        SmoothingParams {
            smoothing: None,
            sigma_mm: None,
            sigma_floor_mm: 0.0002,
            points_per_knot: 2.0,
            max_knots: 4000,
            adaptive_passes: 2,
            glued_top: true,
        }
    }
}

/// A closed uniform periodic cubic B-spline curve in mm, parameter `t in [0, 1)`
/// (any real `t` is taken modulo 1). Counter-clockwise when built from a CCW contour.
#[derive(Debug, Clone, PartialEq)]
pub struct BSpline {
    coef: Vec<[f64; 2]>,
    /// Cumulative arc length at the span starts, `arc[n]` = total length.
    arc: Vec<f64>,
    /// Parameters of the sharp corners (knots `k / n` with the triple
    /// control point `c_k = c_{k+1} = c_{k+2}`), ascending.
    sharp: Vec<f64>,
}

/// Result of [`fit_smoothing_spline`].
#[derive(Debug, Clone)]
pub struct SplineFit {
    pub spline: BSpline,
    /// Penalty weight found by the search.
    pub lambda: f64,
    /// Smoothing budget used, mm^2.
    pub smoothing: f64,
    /// Noise level behind the default budget, mm.
    pub sigma_mm: f64,
    /// Residual sum of squares at the data parameters, mm^2.
    pub rss: f64,
    /// Max distance of a data point from the spline curve, mm.
    pub max_dev_mm: f64,
    /// RMS distance of the data points from the spline curve, mm.
    pub rms_dev_mm: f64,
    /// Number of knot spans (= control points).
    pub knots: usize,
    /// Chord-length parameters of the (deduplicated) data points.
    pub params: Vec<f64>,
}

const GL5: [(f64, f64); 5] = [
    (0.0, 0.568_888_888_888_888_9),
    (-0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (-0.906_179_845_938_664, 0.236_926_885_056_189_08),
    (0.906_179_845_938_664, 0.236_926_885_056_189_08),
];

/// Uniform cubic B-spline weights of the 4 control points of a span at local `u`.
fn weights(u: f64) -> [f64; 4] {
    let v = 1.0 - u;
    [
        v * v * v / 6.0,
        (3.0 * u * u * u - 6.0 * u * u + 4.0) / 6.0,
        (-3.0 * u * u * u + 3.0 * u * u + 3.0 * u + 1.0) / 6.0,
        u * u * u / 6.0,
    ]
}

fn dweights(u: f64) -> [f64; 4] {
    let v = 1.0 - u;
    [
        -0.5 * v * v,
        1.5 * u * u - 2.0 * u,
        -1.5 * u * u + u + 0.5,
        0.5 * u * u,
    ]
}

fn d2weights(u: f64) -> [f64; 4] {
    [1.0 - u, 3.0 * u - 2.0, 1.0 - 3.0 * u, u]
}

impl BSpline {
    /// Build from control points (at least 4) and tabulate arc length.
    pub fn from_control_points(coef: Vec<[f64; 2]>) -> Self {
        assert!(
            coef.len() >= 4,
            "a periodic cubic B-spline needs >= 4 control points"
        );
        let n = coef.len();
        let sharp = (0..n)
            .filter(|&k| coef[k] == coef[(k + 1) % n] && coef[k] == coef[(k + 2) % n])
            .filter(|&k| coef[(k + n - 1) % n] != coef[k])
            .map(|k| k as f64 / n as f64)
            .collect();
        let mut s = BSpline {
            coef,
            arc: vec![0.0; n + 1],
            sharp,
        };
        for i in 0..n {
            let a = i as f64 / n as f64;
            let len = s.speed_integral(a, a + 1.0 / n as f64);
            s.arc[i + 1] = s.arc[i] + len;
        }
        s
    }

    /// Control points.
    pub fn control_points(&self) -> &[[f64; 2]] {
        &self.coef
    }

    /// Parameters (in [0, 1)) of the sharp corners: knots `k / n` where three
    /// consecutive control points coincide, `c_k = c_{k+1} = c_{k+2} = P`.
    /// There `S(k / n) = P` and the two spans that meet at `P` are straight
    /// segments towards `c_{k-1}` and `c_{k+3}`, so the curve has a corner
    /// at `P` (the uniform-knot form of a triple knot). The glued-top fit
    /// (module doc) puts one at each end of the top line.
    pub fn sharp_corners(&self) -> &[f64] {
        &self.sharp
    }

    /// Number of knot spans.
    pub fn spans(&self) -> usize {
        self.coef.len()
    }

    fn span(&self, t: f64) -> (usize, f64) {
        let n = self.coef.len();
        let x = t.rem_euclid(1.0) * n as f64;
        let i = (x.floor() as usize).min(n - 1);
        (i, (x - i as f64).clamp(0.0, 1.0))
    }

    fn combine(&self, i: usize, w: [f64; 4], scale: f64) -> [f64; 2] {
        let n = self.coef.len();
        let mut p = [0.0; 2];
        for (r, wr) in w.iter().enumerate() {
            let c = self.coef[(i + r) % n];
            p[0] += wr * c[0];
            p[1] += wr * c[1];
        }
        [p[0] * scale, p[1] * scale]
    }

    /// Point `S(t)`.
    pub fn eval(&self, t: f64) -> [f64; 2] {
        let (i, u) = self.span(t);
        self.combine(i, weights(u), 1.0)
    }

    /// First derivative `dS/dt`.
    pub fn deriv(&self, t: f64) -> [f64; 2] {
        let (i, u) = self.span(t);
        self.combine(i, dweights(u), self.coef.len() as f64)
    }

    /// Second derivative `d2S/dt2`.
    pub fn deriv2(&self, t: f64) -> [f64; 2] {
        let (i, u) = self.span(t);
        let n = self.coef.len() as f64;
        self.combine(i, d2weights(u), n * n)
    }

    /// Signed curvature at `t` (positive where a CCW curve turns left), 1/mm.
    pub fn curvature(&self, t: f64) -> f64 {
        let d = self.deriv(t);
        let dd = self.deriv2(t);
        (d[0] * dd[1] - d[1] * dd[0]) / (d[0] * d[0] + d[1] * d[1]).powf(1.5)
    }

    fn speed(&self, t: f64) -> f64 {
        let d = self.deriv(t);
        d[0].hypot(d[1])
    }

    /// Integral of |S'| over [a, b] within (at most) one span: 5-point Gauss.
    fn speed_integral(&self, a: f64, b: f64) -> f64 {
        let h = 0.5 * (b - a);
        let mid = 0.5 * (a + b);
        GL5.iter()
            .map(|(x, w)| w * self.speed(mid + h * x))
            .sum::<f64>()
            * h
    }

    /// Total arc length, mm.
    pub fn length(&self) -> f64 {
        self.arc[self.coef.len()]
    }

    /// Arc length from `t = 0` to `t` (unwrapped: `t = 1.5` gives length + half).
    pub fn arc_at(&self, t: f64) -> f64 {
        let turns = t.floor();
        let (i, u) = self.span(t);
        let n = self.coef.len() as f64;
        let a = i as f64 / n;
        turns * self.length() + self.arc[i] + self.speed_integral(a, a + u / n)
    }

    /// Parameter (unwrapped, like [`BSpline::arc_at`]) at arc length `s`.
    pub fn param_at_arc(&self, s: f64) -> f64 {
        let len = self.length();
        let turns = (s / len).floor();
        let r = s - turns * len;
        let n = self.coef.len();
        // Span containing r.
        let i = match self.arc.binary_search_by(|v| v.total_cmp(&r)) {
            Ok(k) => k.min(n - 1),
            Err(k) => k.saturating_sub(1).min(n - 1),
        };
        let (lo, hi) = (i as f64 / n as f64, (i + 1) as f64 / n as f64);
        let (mut a, mut b) = (lo, hi);
        let mut t = lo + (r - self.arc[i]) / (self.arc[i + 1] - self.arc[i]).max(1e-300) / n as f64;
        for _ in 0..50 {
            let f = self.arc[i] + self.speed_integral(lo, t) - r;
            if f.abs() < 1e-13 * len.max(1.0) {
                break;
            }
            if f > 0.0 {
                b = t;
            } else {
                a = t;
            }
            let mut tn = t - f / self.speed(t).max(1e-300);
            if !(tn > a && tn < b) {
                tn = 0.5 * (a + b);
            }
            t = tn;
        }
        turns + t
    }

    /// Area enclosed by the curve (Green's theorem, exact: the integrand
    /// `(x y' - y x') / 2` is a degree-5 polynomial per span, 5-point Gauss is exact
    /// up to degree 9). Positive for counter-clockwise.
    pub fn signed_area(&self) -> f64 {
        self.green_integral(0.0, 1.0)
    }

    /// `integral_a^b (x y' - y x') / 2 dt` for `a <= b` (unwrapped parameters).
    /// The signed area between the curve piece and its chord is this minus
    /// `(x_a y_b - x_b y_a) / 2`.
    pub fn green_integral(&self, a: f64, b: f64) -> f64 {
        let n = self.coef.len() as f64;
        let mut total = 0.0;
        let mut lo = a;
        while lo < b {
            let mut span_end = ((lo * n).floor() + 1.0) / n;
            if span_end <= lo {
                span_end += 1.0 / n;
            }
            let hi = span_end.min(b);
            let h = 0.5 * (hi - lo);
            let mid = 0.5 * (hi + lo);
            for (x, w) in GL5 {
                let t = mid + h * x;
                let p = self.eval(t);
                let d = self.deriv(t);
                total += w * h * 0.5 * (p[0] * d[1] - p[1] * d[0]);
            }
            lo = hi;
        }
        total
    }

    /// Equally spaced parameter samples, `k` points.
    pub fn sample(&self, k: usize) -> Vec<[f64; 2]> {
        (0..k).map(|i| self.eval(i as f64 / k as f64)).collect()
    }

    /// Closest point on the curve to `p` by Newton iterations on
    /// `(S(t) - p) . S'(t) = 0` from the parameter `hint`; returns the
    /// (unwrapped, near `hint`) parameter and the distance. Steps are limited
    /// to one knot span, so the result is the local closest point.
    pub fn project_from(&self, p: [f64; 2], hint: f64) -> (f64, f64) {
        self.project_steps(p, hint, 30)
    }

    /// [`BSpline::project_from`] with at most `steps` Newton steps (an
    /// iterative smoother that projects the same node every sweep from its
    /// last parameter needs only a few).
    pub fn project_steps(&self, p: [f64; 2], hint: f64, steps: usize) -> (f64, f64) {
        let h = 1.0 / self.coef.len() as f64;
        let mut t = hint;
        for _ in 0..steps {
            let s = self.eval(t);
            let d = self.deriv(t);
            let dd = self.deriv2(t);
            let r = [s[0] - p[0], s[1] - p[1]];
            let f = r[0] * d[0] + r[1] * d[1];
            let fp = d[0] * d[0] + d[1] * d[1] + r[0] * dd[0] + r[1] * dd[1];
            let step = if fp > 0.0 {
                (f / fp).clamp(-h, h)
            } else {
                // Away from a minimum: move downhill by one span fraction.
                0.25 * h * f.signum()
            };
            t -= step;
            if step.abs() < 1e-13 {
                break;
            }
        }
        let s = self.eval(t);
        (t, (s[0] - p[0]).hypot(s[1] - p[1]))
    }

    /// Global closest point to `p`: coarse search over 1 sample per span,
    /// then [`BSpline::project_from`]. Returns `(t in [0,1), distance)`.
    pub fn closest(&self, p: [f64; 2]) -> (f64, f64) {
        let k = self.coef.len();
        let mut best = (0.0, f64::INFINITY);
        for i in 0..k {
            let t = i as f64 / k as f64;
            let s = self.eval(t);
            let d = (s[0] - p[0]).hypot(s[1] - p[1]);
            if d < best.1 {
                best = (t, d);
            }
        }
        let (t, d) = self.project_from(p, best.0);
        if d <= best.1 {
            (t.rem_euclid(1.0), d)
        } else {
            best
        }
    }

    /// Axis-aligned bounding box `[xmin, ymin, xmax, ymax]` of the curve
    /// (from 2 samples per span; the spans are a few data spacings long, so
    /// this is within round-off of the extremes for block contours).
    pub fn bbox(&self) -> [f64; 4] {
        Contour {
            points: self.sample(2 * self.coef.len()),
        }
        .bbox()
    }
}

/// Chord-length parameters of closed polyline points, in [0, 1).
pub fn chord_length_params(pts: &[[f64; 2]]) -> Vec<f64> {
    let m = pts.len();
    let mut t = Vec::with_capacity(m);
    let mut acc = 0.0;
    for k in 0..m {
        t.push(acc);
        let q = pts[(k + 1) % m];
        acc += (q[0] - pts[k][0]).hypot(q[1] - pts[k][1]);
    }
    t.iter().map(|v| v / acc).collect()
}

/// Noise level of a densely sampled closed contour: robust scale of the
/// normal components of the second differences `p_{k-1} - 2 p_k + p_{k+1}`
/// (variance `6 sigma^2` for independent normal scatter sigma; the normal is
/// taken from the chord `p_{k+2} - p_{k-2}`), so
/// `sigma = median(|r_k|) / 0.6745 / sqrt(6)`. Corners are outliers and do not
/// move the median; exactly collinear triples (noise-free straight pieces such
/// as a user-set top line) are left out.
pub fn estimate_noise(pts: &[[f64; 2]]) -> f64 {
    let m = pts.len();
    if m < 5 {
        return 0.0;
    }
    let mut r: Vec<f64> = (0..m)
        .filter_map(|k| {
            let a = pts[(k + m - 1) % m];
            let b = pts[k];
            let c = pts[(k + 1) % m];
            // Tangent over a wider baseline (k-2 .. k+2): less tilted by the scatter.
            let (aa, cc) = (pts[(k + m - 2) % m], pts[(k + 2) % m]);
            let tx = cc[0] - aa[0];
            let ty = cc[1] - aa[1];
            let l = tx.hypot(ty);
            if l == 0.0 {
                return None;
            }
            let d = [a[0] - 2.0 * b[0] + c[0], a[1] - 2.0 * b[1] + c[1]];
            Some(((d[0] * ty - d[1] * tx) / l).abs())
        })
        // Exactly straight runs (a user-set top line) carry no noise information.
        .filter(|r| *r > 1e-12)
        .collect();
    if r.is_empty() {
        return 0.0;
    }
    let mid = r.len() / 2;
    let (_, med, _) = r.select_nth_unstable_by(mid, |a, b| a.total_cmp(b));
    *med / 0.6745 / 6f64.sqrt()
}

/// The glued-top constraint of the fit (module doc): the top-right corner
/// is knot 0, the top-left corner knot `kb`; control points `0 ..= kb + 2`
/// have `y = y`, and `c_0 = c_1 = c_2`, `c_kb = c_kb+1 = c_kb+2`.
#[derive(Debug, Clone, Copy)]
struct GluedTop {
    kb: usize,
    y: f64,
}

/// Unknowns of the constrained fit: x and y unknown index per control point
/// (`None` = y fixed at the top line).
struct Unknowns {
    x: Vec<usize>,
    nx: usize,
    y: Vec<Option<usize>>,
    ny: usize,
}

impl Unknowns {
    fn new(n: usize, top: &GluedTop) -> Self {
        let mut x = vec![0usize; n];
        let mut nx = 2;
        for (j, v) in x.iter_mut().enumerate() {
            *v = if j <= 2 {
                0
            } else if (top.kb..=top.kb + 2).contains(&j) {
                1
            } else {
                nx += 1;
                nx - 1
            };
        }
        let mut y = vec![None; n];
        let mut ny = 0;
        for (j, v) in y.iter_mut().enumerate() {
            if j > top.kb + 2 {
                *v = Some(ny);
                ny += 1;
            }
        }
        Unknowns { x, nx, y, ny }
    }
}

struct Design {
    n: usize,
    /// (span, weights) per data point.
    rows: Vec<(usize, [f64; 4])>,
    /// B^T B as a cyclic band: `btb[j][o]` = A[j][(j + o - 3) mod n].
    btb: Vec<[f64; 7]>,
    rhs: Mat<f64>,
    symbolic: OnceLock<SymbolicLlt<usize>>,
    /// Glued-top constraint, its unknowns and the symbolic factorisations of
    /// the x and y systems.
    top: Option<(GluedTop, Unknowns)>,
    symbolic_xy: [OnceLock<SymbolicLlt<usize>>; 2],
}

impl Design {
    fn new(pts: &[[f64; 2]], t: &[f64], n: usize, top: Option<GluedTop>) -> Self {
        let mut rows = Vec::with_capacity(pts.len());
        let mut btb = vec![[0.0; 7]; n];
        let mut rhs = Mat::<f64>::zeros(n, 2);
        for (p, &tk) in pts.iter().zip(t) {
            let x = tk * n as f64;
            let i = (x.floor() as usize).min(n - 1);
            let w = weights(x - i as f64);
            for r in 0..4 {
                let a = (i + r) % n;
                rhs[(a, 0)] += w[r] * p[0];
                rhs[(a, 1)] += w[r] * p[1];
                for q in 0..4 {
                    // offset of column (i+q) relative to row (i+r): q - r in -3..3
                    btb[a][q + 3 - r] += w[r] * w[q];
                }
            }
            rows.push((i, w));
        }
        Design {
            n,
            rows,
            btb,
            rhs,
            symbolic: OnceLock::new(),
            top: top.map(|g| (g, Unknowns::new(n, &g))),
            symbolic_xy: [OnceLock::new(), OnceLock::new()],
        }
    }

    /// Solve the penalised normal equations for `lambda`.
    /// Solve the penalised normal equations for `lambda` and the penalty
    /// weights `w` (one per second difference `c_{j-1} - 2 c_j + c_{j+1}`).
    fn solve(&self, lambda: f64, w: &[f64]) -> Result<Vec<[f64; 2]>, GeometryError> {
        let n = self.n;
        let mut band = self.btb.clone();
        // D^T W D for cyclic second differences.
        let v = [1.0, -2.0, 1.0];
        for (j, wj) in w.iter().enumerate() {
            for a in 0..3 {
                let row = (j + n + a - 1) % n;
                for b in 0..3 {
                    // column (j + b - 1) relative to row (j + a - 1): offset b - a
                    band[row][3 + b - a] += lambda * wj * v[a] * v[b];
                }
            }
        }
        if let Some((top, unk)) = &self.top {
            return self.solve_glued(&band, top, unk, lambda);
        }
        // Fixed pattern (all 7 band entries) so the symbolic factorisation is reused.
        let mut trip = Vec::with_capacity(7 * n);
        for (j, row) in band.iter().enumerate() {
            for (o, v) in row.iter().enumerate() {
                let col = (j + n + o - 3) % n;
                trip.push(Triplet::new(j, col, *v));
            }
        }
        let fail = |why: String| {
            GeometryError::Param {
            name: "smoothing",
            value: format!("lambda = {lambda:e}"),
            reason: format!("the normal equations of the spline fit are singular ({why}); use more contour points"),
        }
        };
        let a = SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &trip)
            .map_err(|e| fail(format!("{e:?}")))?;
        let symbolic = match self.symbolic.get() {
            Some(s) => s.clone(),
            None => {
                let s = SymbolicLlt::try_new(a.symbolic(), Side::Lower)
                    .map_err(|e| fail(format!("{e:?}")))?;
                let _ = self.symbolic.set(s.clone());
                s
            }
        };
        let llt = Llt::try_new_with_symbolic(symbolic, a.as_ref(), Side::Lower)
            .map_err(|e| fail(format!("{e:?}")))?;
        let x = llt.solve(&self.rhs);
        Ok((0..n).map(|j| [x[(j, 0)], x[(j, 1)]]).collect())
    }

    /// The normal equations under the glued-top constraint: with `c = T z + f`
    /// (T merges the corner triples, f holds the fixed top y), the x and y
    /// systems `T^T A T z = T^T (B^T p - A f)` are separate sparse SPD systems.
    fn solve_glued(
        &self,
        band: &[[f64; 7]],
        top: &GluedTop,
        unk: &Unknowns,
        lambda: f64,
    ) -> Result<Vec<[f64; 2]>, GeometryError> {
        let n = self.n;
        let fail = |why: String| {
            GeometryError::Param {
            name: "smoothing",
            value: format!("lambda = {lambda:e}"),
            reason: format!(
                "the normal equations of the glued-top spline fit are singular ({why}); use more contour points"
            ),
        }
        };
        let mut tx = Vec::with_capacity(7 * n);
        let mut ty = Vec::with_capacity(7 * n);
        let mut rx = Mat::<f64>::zeros(unk.nx, 1);
        let mut ry = Mat::<f64>::zeros(unk.ny, 1);
        for (r, row) in band.iter().enumerate() {
            rx[(unk.x[r], 0)] += self.rhs[(r, 0)];
            if let Some(a) = unk.y[r] {
                ry[(a, 0)] += self.rhs[(r, 1)];
            }
            for (o, v) in row.iter().enumerate() {
                let c = (r + n + o - 3) % n;
                tx.push(Triplet::new(unk.x[r], unk.x[c], *v));
                if let Some(a) = unk.y[r] {
                    match unk.y[c] {
                        Some(b) => ty.push(Triplet::new(a, b, *v)),
                        None => ry[(a, 0)] -= v * top.y,
                    }
                }
            }
        }
        let mut sol = Vec::with_capacity(2);
        for (k, (m, trip, rhs)) in [(unk.nx, tx, rx), (unk.ny, ty, ry)].into_iter().enumerate() {
            let a = SparseColMat::<usize, f64>::try_new_from_triplets(m, m, &trip)
                .map_err(|e| fail(format!("{e:?}")))?;
            let symbolic = match self.symbolic_xy[k].get() {
                Some(s) => s.clone(),
                None => {
                    let s = SymbolicLlt::try_new(a.symbolic(), Side::Lower)
                        .map_err(|e| fail(format!("{e:?}")))?;
                    let _ = self.symbolic_xy[k].set(s.clone());
                    s
                }
            };
            let llt = Llt::try_new_with_symbolic(symbolic, a.as_ref(), Side::Lower)
                .map_err(|e| fail(format!("{e:?}")))?;
            sol.push(llt.solve(&rhs));
        }
        Ok((0..n)
            .map(|j| {
                [
                    sol[0][(unk.x[j], 0)],
                    unk.y[j].map_or(top.y, |a| sol[1][(a, 0)]),
                ]
            })
            .collect())
    }

    /// Mean squared residual of the data in spans `j-2 ..= j+2`, per control point `j`
    /// (the second difference centred at `j` acts on spans `j-2 .. j+1`).
    fn local_misfit(&self, pts: &[[f64; 2]], coef: &[[f64; 2]]) -> Vec<f64> {
        let n = self.n;
        let mut sum = vec![0.0; n];
        let mut cnt = vec![0usize; n];
        for ((i, w), p) in self.rows.iter().zip(pts) {
            let mut s = [0.0; 2];
            for r in 0..4 {
                let c = coef[(i + r) % n];
                s[0] += w[r] * c[0];
                s[1] += w[r] * c[1];
            }
            sum[*i] += (s[0] - p[0]).powi(2) + (s[1] - p[1]).powi(2);
            cnt[*i] += 1;
        }
        // Span i carries control points i..i+3; the difference centred at j
        // uses c_{j-1..j+1}, touched by spans j-4 ..= j+1.
        (0..n)
            .map(|j| {
                let (mut a, mut k) = (0.0, 0usize);
                for d in 0..6 {
                    let i = (j + 2 * n - 4 + d) % n;
                    a += sum[i];
                    k += cnt[i];
                }
                if k > 0 {
                    a / k as f64
                } else {
                    0.0
                }
            })
            .collect()
    }

    fn rss(&self, pts: &[[f64; 2]], coef: &[[f64; 2]]) -> f64 {
        let n = self.n;
        self.rows
            .iter()
            .zip(pts)
            .map(|((i, w), p)| {
                let mut s = [0.0; 2];
                for r in 0..4 {
                    let c = coef[(i + r) % n];
                    s[0] += w[r] * c[0];
                    s[1] += w[r] * c[1];
                }
                (s[0] - p[0]).powi(2) + (s[1] - p[1]).powi(2)
            })
            .sum()
    }
}

/// Bisection on log10(lambda) (lambda relative to the data weight per span)
/// for `RSS(lambda) = s`; returns (coefficients, RSS, log10 lambda / scale).
fn search_lambda(
    design: &Design,
    pts: &[[f64; 2]],
    w: &[f64],
    s: f64,
    scale: f64,
) -> Result<(Vec<[f64; 2]>, f64, f64), GeometryError> {
    let (mut lo, mut hi) = (-10.0_f64, 12.0_f64);
    let eval = |lg: f64| -> Result<(Vec<[f64; 2]>, f64), GeometryError> {
        let coef = design.solve(scale * 10f64.powf(lg), w)?;
        let rss = design.rss(pts, &coef);
        Ok((coef, rss))
    };
    let mut best = eval(lo)?;
    let mut best_lg = lo;
    if best.1 < s {
        let top = eval(hi)?;
        if top.1 <= s {
            best = top;
            best_lg = hi;
        } else {
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                let r = eval(mid)?;
                if r.1 <= s {
                    lo = mid;
                    best = r;
                    best_lg = mid;
                } else {
                    hi = mid;
                }
                if (s - best.1).abs() <= 2e-4 * s || hi - lo < 1e-6 {
                    break;
                }
            }
        }
    }
    Ok((best.0, best.1, best_lg))
}

/// Split every segment longer than twice the median segment length into
/// pieces of about the median length. A photo contour closes along the top
/// surface with one long straight segment (the glued face is a pixel row, not
/// traced point by point); without points there the periodic fit, with one
/// knot span per `points_per_knot` points, would have long unsupported spans
/// that bulge under the second-difference penalty.
fn densify(pts: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let m = pts.len();
    if m < 3 {
        return pts.to_vec();
    }
    let len = |i: usize| {
        let (p, q) = (pts[i], pts[(i + 1) % m]);
        ((q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2)).sqrt()
    };
    let mut lens: Vec<f64> = (0..m).map(len).collect();
    let seg: Vec<f64> = lens.clone();
    lens.sort_by(f64::total_cmp);
    let median = lens[m / 2];
    if median.is_nan() || median <= 0.0 {
        return pts.to_vec();
    }
    let mut out = Vec::with_capacity(m);
    for i in 0..m {
        let (p, q) = (pts[i], pts[(i + 1) % m]);
        out.push(p);
        if seg[i] > 2.0 * median {
            let k = (seg[i] / median).round() as usize;
            for j in 1..k {
                let a = j as f64 / k as f64;
                out.push([p[0] + a * (q[0] - p[0]), p[1] + a * (q[1] - p[1])]);
            }
        }
    }
    out
}

/// Parametric position (in spans from the corner) at arc length `a` from a
/// sharp corner of a uniform cubic B-spline whose straight control polygon
/// starts with the triple point: with `c_0 = c_1 = c_2 = P`, `c_{2+i} = P - i delta e`
/// the curve is `P - delta tau^3 / 6 e` on the first span, `P - delta (1 + 3v +
/// 3v^2 - v^3) / 6 e` (`v = tau - 1`) on the second and `P - delta (tau - 1) e`
/// from the third on: the corner compresses the first two spans into one
/// span length `delta`. Inverse of that arc-length profile.
fn corner_tau(a: f64, delta: f64) -> f64 {
    let x = a / delta;
    if x >= 1.0 {
        return x + 1.0;
    }
    if x <= 1.0 / 6.0 {
        return (6.0 * x).cbrt();
    }
    // Second span: 1 + 3v + 3v^2 - v^3 = 6x, increasing on [0, 1].
    let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
    for _ in 0..60 {
        let v = 0.5 * (lo + hi);
        if 1.0 + 3.0 * v + 3.0 * v * v - v * v * v < 6.0 * x {
            lo = v;
        } else {
            hi = v;
        }
    }
    1.0 + 0.5 * (lo + hi)
}

/// Parameters (in spans, `0 ..= spans`) of points at cumulative arc lengths
/// `a` (`0 ..= len`) along a piece between two sharp corners that is `spans`
/// knot spans long: the corner profile of [`corner_tau`] at both ends,
/// uniform in between.
fn between_corners(a: f64, len: f64, spans: usize) -> f64 {
    let delta = len / (spans as f64 - 2.0);
    if a <= 0.5 * len {
        corner_tau(a, delta)
    } else {
        spans as f64 - corner_tau(len - a, delta)
    }
}

/// Points rotated by `angle` (rad, counter-clockwise) about the origin.
fn rotate(pts: &[[f64; 2]], angle: f64) -> Vec<[f64; 2]> {
    let (sn, cs) = angle.sin_cos();
    pts.iter()
        .map(|p| [cs * p[0] - sn * p[1], sn * p[0] + cs * p[1]])
        .collect()
}

/// Rotation (rad) that makes a straight but tilted top line level: the
/// longest run of consecutive collinear segments (within 1e-9 of the
/// contour's size, after densifying) that is traversed within 10 degrees of
/// -x, lies in the top 5 % of the height and is at least a quarter of the
/// width long. 0 when there is none or it is level already.
fn top_line_tilt(pts: &[[f64; 2]]) -> f64 {
    let m = pts.len();
    if m < 8 {
        return 0.0;
    }
    let b = Contour {
        points: pts.to_vec(),
    }
    .bbox();
    let (w, h) = (b[2] - b[0], b[3] - b[1]);
    let tol = 1e-9 * (w + h);
    let mut best: Option<([f64; 2], f64)> = None;
    let mut k = 0;
    while k < m {
        let a = pts[k];
        let q = pts[(k + 1) % m];
        let len0 = (q[0] - a[0]).hypot(q[1] - a[1]);
        if len0 == 0.0 {
            k += 1;
            continue;
        }
        let d = [(q[0] - a[0]) / len0, (q[1] - a[1]) / len0];
        // Extend while the next points stay on the line and move forward.
        let mut j = k + 1;
        let mut along = len0;
        while j < k + m - 1 {
            let r = pts[(j + 1) % m];
            let v = [r[0] - a[0], r[1] - a[1]];
            let off = (v[0] * d[1] - v[1] * d[0]).abs();
            let s = v[0] * d[0] + v[1] * d[1];
            if off > tol || s <= along {
                break;
            }
            along = s;
            j += 1;
        }
        let high = a[1].min(pts[j % m][1]) >= b[3] - 0.05 * h;
        if high
            && d[0] < -(10f64.to_radians().cos())
            && along >= 0.25 * w
            && best.is_none_or(|(_, l)| along > l)
        {
            best = Some((d, along));
        }
        k = j;
    }
    match best {
        Some((d, _)) if d[1] != 0.0 => {
            // Rotate d onto (-1, 0).
            let ang = d[1].atan2(d[0]);
            std::f64::consts::PI.copysign(ang) - ang
        }
        _ => 0.0,
    }
}

/// The glued top of a block contour (module doc): the run of consecutive
/// points on one horizontal line (within 1e-9 of the contour's size) that
/// spans the largest x-extent, traversed in -x (the top of a counter-clockwise
/// block), within 5 % of its height from the highest point, with both ends
/// within 5 % of the width from the contour's x extremes. Returns its first (top-right corner)
/// and last (top-left corner) point index; `None` if there is no such run
/// (an ellipse, a contour with a noisy top).
fn find_glued_top(pts: &[[f64; 2]]) -> Option<(usize, usize)> {
    let m = pts.len();
    if m < 8 {
        return None;
    }
    let b = Contour {
        points: pts.to_vec(),
    }
    .bbox();
    let (w, h) = (b[2] - b[0], b[3] - b[1]);
    let tol = 1e-9 * (w + h);
    let flat = |k: usize| (pts[(k + 1) % m][1] - pts[k][1]).abs() <= tol;
    // Start scanning after a segment that is not horizontal.
    let start = (0..m).find(|&k| !flat(k))? + 1;
    let mut best: Option<(usize, usize, f64)> = None;
    let mut k = 0;
    while k < m {
        let i = (start + k) % m;
        if !flat(i) {
            k += 1;
            continue;
        }
        let mut len = 0;
        while k + len < m && flat((start + k + len) % m) {
            len += 1;
        }
        let last = (i + len) % m;
        let extent = pts[i][0] - pts[last][0];
        if best.is_none_or(|(_, _, e)| extent > e) {
            best = Some((i, last, extent));
        }
        k += len;
    }
    let (first, last, extent) = best?;
    // The run must be the whole top: its ends are the top corners, near the
    // contour's x extremes (sides lean a few tenths of a mm at most). A
    // contour whose top is only partly on the line (a photo whose top row
    // was not level) keeps the unconstrained fit.
    let ends = (b[2] - pts[first][0]).max(pts[last][0] - b[0]);
    (extent >= 0.25 * w && ends <= 0.05 * w && pts[first][1] >= b[3] - 0.05 * h)
        .then_some((first, last))
}

/// Fit the smoothing spline to a closed contour (see the module doc).
/// Errors: invalid or too small contour, self-intersection, bad parameters.
pub fn fit_smoothing_spline(
    contour: &Contour,
    params: &SmoothingParams,
) -> Result<SplineFit, GeometryError> {
    contour.validate()?;
    if params.points_per_knot.is_nan() || params.points_per_knot < 1.0 {
        return Err(GeometryError::Param {
            name: "points_per_knot",
            value: params.points_per_knot.to_string(),
            reason: "must be >= 1".into(),
        });
    }
    if let Some(s) = params.smoothing {
        if !(s >= 0.0 && s.is_finite()) {
            return Err(GeometryError::Param {
                name: "smoothing",
                value: s.to_string(),
                reason:
                    "the smoothing budget (residual sum of squares, mm^2) must be finite and >= 0"
                        .into(),
            });
        }
    }
    let mut c = Contour::new(densify(&contour.deduplicated().points));
    // A top line that is straight but not level (an after photo in its own,
    // rotated frame): fit in the frame where it is level (the P-spline fit is
    // invariant under rotation), rotate the control points back.
    let tilt = if params.glued_top {
        top_line_tilt(&c.points)
    } else {
        0.0
    };
    if tilt != 0.0 {
        c.points = rotate(&c.points, tilt);
    }
    let top_run = if params.glued_top {
        find_glued_top(&c.points)
    } else {
        None
    };
    if let Some((first, _)) = top_run {
        // Start the parametrisation at the top-right corner (knot 0).
        c.points.rotate_left(first);
    }
    let pts = &c.points;
    let m = pts.len();
    let mut t = chord_length_params(pts);
    let n =
        ((m as f64 / params.points_per_knot).round() as usize).clamp(8, params.max_knots.max(8));
    // Glued top: the top-left corner point goes to the knot nearest its
    // chord-length parameter, so both corners sit on knots, and the points of
    // the top and of the rest get the parameters that a straight piece ending
    // in two sharp corners has (`between_corners`): the triple point
    // compresses the two spans next to a corner into one span length, and
    // chord-length parameters there would ask for tangential positions the
    // curve cannot give and pull the corner along the top.
    let glued = top_run.and_then(|(first, last)| {
        let e = (last + m - first) % m;
        let te = t[e];
        let kb = (te * n as f64).round() as usize;
        if kb < 4 || kb + 6 > n || te <= 0.0 || te >= 1.0 {
            return None;
        }
        let tb = kb as f64 / n as f64;
        let nf = n as f64;
        for (k, tk) in t.iter_mut().enumerate() {
            *tk = if k <= e {
                between_corners(*tk, te, kb) / nf
            } else {
                tb + between_corners(*tk - te, 1.0 - te, n - kb) / nf
            };
        }
        Some(GluedTop { kb, y: pts[0][1] })
    });
    let sigma = params
        .sigma_mm
        .unwrap_or_else(|| estimate_noise(pts).max(params.sigma_floor_mm));
    let s = params.smoothing.unwrap_or(m as f64 * sigma * sigma);
    let design = Design::new(pts, &t, n, glued);
    let scale = m as f64 / n as f64;
    // No penalty across a sharp corner: the second differences centred on
    // the first and last control point of each corner triple would pull the
    // straight pieces into the corner.
    let mask = |w: &mut [f64]| {
        if let Some(g) = glued {
            for k in [0, g.kb] {
                for d in 0..3 {
                    w[(k + d) % n] = 0.0;
                }
            }
        }
    };
    let mut w = vec![1.0; n];
    mask(&mut w);
    let mut result = search_lambda(&design, pts, &w, s, scale)?;

    // Locally relaxed penalty (see the module doc): where the residuals are
    // systematically above the noise (a sharp corner rounded off), the
    // penalty weight drops, then lambda is searched again for the budget.
    let sigma2 = if params.smoothing.is_some() {
        s / m as f64
    } else {
        sigma * sigma
    };
    for _ in 0..params.adaptive_passes {
        if sigma2 <= 0.0 {
            break;
        }
        let misfit = design.local_misfit(pts, &result.0);
        for (wj, b) in w.iter_mut().zip(&misfit) {
            *wj = 1.0 / (1.0 + b / (4.0 * sigma2));
        }
        mask(&mut w);
        result = search_lambda(&design, pts, &w, s, scale)?;
    }
    let (coef, rss, best_lg) = result;
    let mut spline = BSpline::from_control_points(coef);
    let mut max_dev: f64 = 0.0;
    let mut sum2 = 0.0;
    for (p, &tk) in pts.iter().zip(&t) {
        let (_, d) = spline.project_from(*p, tk);
        max_dev = max_dev.max(d);
        sum2 += d * d;
    }
    if tilt != 0.0 {
        // Equal control points stay equal, so the sharp corners are kept.
        spline = BSpline::from_control_points(rotate(spline.control_points(), -tilt));
    }
    Ok(SplineFit {
        spline,
        lambda: scale * 10f64.powf(best_lg),
        smoothing: s,
        sigma_mm: sigma,
        rss,
        max_dev_mm: max_dev,
        rms_dev_mm: (sum2 / m as f64).sqrt(),
        knots: n,
        params: t,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn circle(r: f64, m: usize) -> Contour {
        Contour::new(
            (0..m)
                .map(|k| {
                    let a = std::f64::consts::TAU * k as f64 / m as f64;
                    [r * a.cos(), r * a.sin()]
                })
                .collect(),
        )
    }

    /// A block outline traced densely on three sides and closed along the top
    /// by a single 30 mm segment (as a photo contour is): the fitted region
    /// must stay the block: area within 0.1 %, top exactly on y = 0 with
    /// sharp corners at (0, 0) and (30, 0) (glued-top fit; without densifying,
    /// the unsupported top span bulged by several mm).
    #[test]
    fn sparse_straight_side_does_not_bulge() {
        let (l, h, d) = (30.0, 11.0, 0.025);
        let mut pts = vec![[0.0, 0.0]];
        let n_side = (h / d) as usize;
        let n_bot = (l / d) as usize;
        for k in 1..=n_side {
            pts.push([0.0, -(k as f64) * d]);
        }
        for k in 1..=n_bot {
            pts.push([k as f64 * d, -h]);
        }
        for k in 1..n_side {
            pts.push([l, -h + k as f64 * d]);
        }
        pts.push([l, 0.0]);
        let fit = fit_smoothing_spline(&Contour::new(pts), &SmoothingParams::default()).unwrap();
        let area = fit.spline.signed_area().abs();
        assert!((area - l * h).abs() / (l * h) < 1e-3, "area {area}");
        let b = fit.spline.bbox();
        assert!(
            b[3].abs() < 1e-12,
            "top of the fitted region at y = {}",
            b[3]
        );
        let corners: Vec<[f64; 2]> = fit
            .spline
            .sharp_corners()
            .iter()
            .map(|&t| fit.spline.eval(t))
            .collect();
        assert_eq!(corners.len(), 2, "{corners:?}");
        for (c, x) in corners.iter().zip([l, 0.0]) {
            assert!(c[1] == 0.0 && (c[0] - x).abs() < 1e-4, "{corners:?}");
        }
    }

    /// Goal: the glued-top fit (module doc) of a noisy block has its top on
    /// y = 0 exactly between two sharp corners, and each corner is where the
    /// fitted side meets the top line: within one noise sigma of the true
    /// corner, where the unconstrained periodic fit rounds the corner off by
    /// several sigma; the same for the block tilted by 0.8 degrees (top on
    /// the tilted line to 1e-12 mm); a top level over part of its length only
    /// and a circle get no glued top. Sketch: 30 x 11 mm rectangle with the sides leaning
    /// 1 degree outwards, 40 points per mm, normal scatter 0.005 mm on the
    /// sides and the bottom, the top exact (as the contour stage closes it).
    #[test]
    fn glued_top_is_exact_with_sharp_corners_on_the_sides() {
        let (l, h, d, sigma) = (30.0, 11.0, 0.025, 0.005);
        let lean = 1f64.to_radians().tan();
        let mut rng = crate::rng::Rng::from_state(12345);
        let mut normal = || {
            let mut u = || rng.uniform() + 1e-12;
            let (a, b) = (u(), u());
            (-2.0 * a.ln()).sqrt() * (std::f64::consts::TAU * b).cos()
        };
        let mut pts = Vec::new();
        let n_side = (h / d) as usize;
        let n_bot = (l / d) as usize;
        for k in 0..n_side {
            let y = -(k as f64) * d;
            let e = if k == 0 { 0.0 } else { sigma * normal() };
            pts.push([lean * y + e, y]);
        }
        let (x0, x1) = (-lean * h, l + lean * h);
        for k in 0..n_bot {
            let x = x0 + (x1 - x0) * k as f64 / n_bot as f64;
            pts.push([x, -h + sigma * normal()]);
        }
        for k in 0..n_side {
            let y = -h + k as f64 * d;
            pts.push([l - lean * y + sigma * normal(), y]);
        }
        for k in 0..n_bot {
            pts.push([l - l * k as f64 / n_bot as f64, 0.0]);
        }
        let c = Contour::new(pts);
        let fit = fit_smoothing_spline(&c, &SmoothingParams::default()).unwrap();
        let sp = &fit.spline;
        let tc = sp.sharp_corners().to_vec();
        assert_eq!(tc.len(), 2, "{tc:?}");
        let (ca, cb) = (sp.eval(tc[0]), sp.eval(tc[1]));
        // Top-right then top-left corner, both on y = 0, near the true corners.
        assert!(ca[1] == 0.0 && cb[1] == 0.0, "{ca:?} {cb:?}");
        eprintln!("corners {ca:?} {cb:?}");
        assert!((ca[0] - l).abs() < sigma, "top-right corner {ca:?}");
        assert!(cb[0].abs() < sigma, "top-left corner {cb:?}");
        // The whole top between them is on the line.
        for k in 1..200 {
            let t = tc[0] + (tc[1] - tc[0]) * k as f64 / 200.0;
            assert!(sp.eval(t)[1] == 0.0, "top at t = {t}: {:?}", sp.eval(t));
        }
        // The budget is still met, and the rest of the curve follows the data.
        assert!(
            (fit.rss - fit.smoothing).abs() < 1e-3 * fit.smoothing,
            "{fit:?}"
        );
        assert!(fit.rms_dev_mm < 1.2 * sigma, "{}", fit.rms_dev_mm);
        // Without the constraint the corner is rounded off below the top.
        let free = fit_smoothing_spline(
            &c,
            &SmoothingParams {
                glued_top: false,
                ..SmoothingParams::default()
            },
        )
        .unwrap();
        assert!(free.spline.sharp_corners().is_empty());
        let (t, _) = free.spline.closest([l, 0.0]);
        let p = free.spline.eval(t);
        let miss = (p[0] - l).hypot(p[1]);
        assert!(miss > 3.0 * sigma, "unconstrained corner miss {miss}");
        // A top that is on the line over part of its length only (a photo
        // whose top row was not level: the last 6 mm drop to y = -0.2) is not
        // taken as the glued top.
        let mut stepped: Vec<[f64; 2]> = c
            .points
            .iter()
            .copied()
            .filter(|p| !(p[0] > 29.0 && p[1] < 0.0 && p[1] > -0.3))
            .collect();
        for p in stepped.iter_mut() {
            if p[1] == 0.0 && p[0] > 24.0 {
                p[1] = -0.2 * (p[0] - 24.0) / 6.0;
            }
        }
        let part =
            fit_smoothing_spline(&Contour::new(stepped), &SmoothingParams::default()).unwrap();
        assert!(part.spline.sharp_corners().is_empty());
        // The same block photographed 0.8 degrees tilted (a contour closed
        // along the tilted top line): the fit in the level frame, rotated
        // back, has its top on the tilted line and its corners at the
        // rotated corners.
        let tilt = 0.8f64.to_radians();
        let tilted = Contour::new(rotate(&c.points, tilt));
        let tf = fit_smoothing_spline(&tilted, &SmoothingParams::default()).unwrap();
        let ts = &tf.spline;
        let tc2 = ts.sharp_corners().to_vec();
        assert_eq!(tc2.len(), 2, "{tc2:?}");
        let want = rotate(&[[l, 0.0], [0.0, 0.0]], tilt);
        for (t, w) in tc2.iter().zip(&want) {
            let p = ts.eval(*t);
            assert!((p[0] - w[0]).hypot(p[1] - w[1]) < sigma, "{p:?} vs {w:?}");
        }
        let (sn, cs) = tilt.sin_cos();
        for k in 0..=200 {
            let t = tc2[0] + (tc2[1] - tc2[0]) * k as f64 / 200.0;
            let p = ts.eval(t);
            // Distance from the tilted top line through the origin.
            let off = (-sn * p[0] + cs * p[1]).abs();
            assert!(off < 1e-12, "tilted top at t = {t}: {p:?}, {off}");
        }
        // A circle has no glued top.
        let circ = fit_smoothing_spline(&circle(3.0, 300), &SmoothingParams::default()).unwrap();
        assert!(circ.spline.sharp_corners().is_empty());
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let fit = fit_smoothing_spline(&circle(3.0, 200), &SmoothingParams::default()).unwrap();
        let s = &fit.spline;
        let h = 1e-6;
        for &t in &[0.013, 0.25, 0.5001, 0.97] {
            let (a, b) = (s.eval(t - h), s.eval(t + h));
            let d = s.deriv(t);
            let fd = [(b[0] - a[0]) / (2.0 * h), (b[1] - a[1]) / (2.0 * h)];
            assert!(
                (d[0] - fd[0]).abs() < 1e-5 * d[0].hypot(d[1]),
                "{d:?} {fd:?}"
            );
            let (da, db) = (s.deriv(t - h), s.deriv(t + h));
            let dd = s.deriv2(t);
            let fdd = (db[1] - da[1]) / (2.0 * h);
            assert!(
                (dd[1] - fdd).abs() < 1e-4 * dd[0].hypot(dd[1]),
                "{dd:?} {fdd}"
            );
        }
    }

    #[test]
    fn arc_length_round_trip_and_circle_figures() {
        // Exact points on a circle, (almost) no smoothing: the spline is the circle.
        let p = SmoothingParams {
            smoothing: Some(1e-10),
            ..SmoothingParams::default()
        };
        let fit = fit_smoothing_spline(&circle(3.0, 400), &p).unwrap();
        assert!(fit.max_dev_mm < 1e-5, "{}", fit.max_dev_mm);
        let s = &fit.spline;
        let tau = std::f64::consts::TAU;
        assert!((s.length() - tau * 3.0).abs() < 1e-4, "{}", s.length());
        assert!(
            (s.signed_area() - 0.5 * tau * 9.0).abs() < 1e-4,
            "{}",
            s.signed_area()
        );
        for &arc in &[0.0, 1.0, 7.5, 18.0, 20.0] {
            let t = s.param_at_arc(arc);
            assert!((s.arc_at(t) - arc).abs() < 1e-9, "{arc} {t}");
        }
        let (t, d) = s.closest([6.0, 0.0]);
        assert!((d - 3.0).abs() < 1e-3, "{d}");
        let p = s.eval(t);
        assert!(p[0] > 2.99, "{p:?}");
        assert!((s.curvature(0.3) - 1.0 / 3.0).abs() < 1e-3);
    }
}
