//! The scene in millimetres: board, ruler, print, marks, aluminium mount,
//! glue and the rubber's appearance.
//!
//! As in the paper's Fig. 9a the block hangs, glued under a grey aluminium
//! mount, in front of a dark yellowish board. The board carries what gives
//! an alignment good keypoints all around the block: a ruler with mm ticks
//! and digits, lines of print-like strokes, scattered marks (crosses, dots,
//! rings, scratches) and a fibrous texture. Everything is a signed-distance
//! shape painted with analytic anti-aliasing, coverage =
//! clamp(1/2 - d / pixel_size), i.e. a one-pixel linear ramp across each
//! edge, so a feature renders the same (up to resampling) through any
//! camera. Marks keep 1 mm clear of the block so that nothing dark touches
//! its outline except the deliberate stuck particles.

use super::noise::{fbm, Octave};
use super::shape::BlockShapes;
use super::spec::CaseSpec;
use crate::rng::Rng;

/// A signed-distance primitive, mm.
#[derive(Debug, Clone, Copy)]
enum Sdf {
    Disc {
        c: [f64; 2],
        r: f64,
    },
    Capsule {
        a: [f64; 2],
        b: [f64; 2],
        hw: f64,
    },
    Ring {
        c: [f64; 2],
        r: f64,
        hw: f64,
    },
    Rect {
        c: [f64; 2],
        h: [f64; 2],
        round: f64,
    },
}

impl Sdf {
    #[inline]
    fn dist(&self, x: f64, y: f64) -> f64 {
        match *self {
            Sdf::Disc { c, r } => ((x - c[0]).powi(2) + (y - c[1]).powi(2)).sqrt() - r,
            Sdf::Ring { c, r, hw } => {
                (((x - c[0]).powi(2) + (y - c[1]).powi(2)).sqrt() - r).abs() - hw
            }
            Sdf::Capsule { a, b, hw } => {
                let (px, py) = (x - a[0], y - a[1]);
                let (bx, by) = (b[0] - a[0], b[1] - a[1]);
                let t = ((px * bx + py * by) / (bx * bx + by * by)).clamp(0.0, 1.0);
                ((px - t * bx).powi(2) + (py - t * by).powi(2)).sqrt() - hw
            }
            Sdf::Rect { c, h, round } => {
                let qx = (x - c[0]).abs() - (h[0] - round);
                let qy = (y - c[1]).abs() - (h[1] - round);
                let out = (qx.max(0.0).powi(2) + qy.max(0.0).powi(2)).sqrt();
                out + qx.max(qy).min(0.0) - round
            }
        }
    }

    fn bbox(&self) -> [f64; 4] {
        match *self {
            Sdf::Disc { c, r } => [c[0] - r, c[1] - r, c[0] + r, c[1] + r],
            Sdf::Ring { c, r, hw } => {
                let e = r + hw;
                [c[0] - e, c[1] - e, c[0] + e, c[1] + e]
            }
            Sdf::Capsule { a, b, hw } => [
                a[0].min(b[0]) - hw,
                a[1].min(b[1]) - hw,
                a[0].max(b[0]) + hw,
                a[1].max(b[1]) + hw,
            ],
            Sdf::Rect { c, h, .. } => [c[0] - h[0], c[1] - h[1], c[0] + h[0], c[1] + h[1]],
        }
    }
}

/// How a feature is coloured.
#[derive(Debug, Clone, Copy)]
enum Paint {
    Flat([f32; 3]),
    Aluminium(f32),
    Glue,
}

#[derive(Debug, Clone, Copy)]
struct Feature {
    sdf: Sdf,
    paint: Paint,
    alpha: f32,
}

/// Features with a uniform grid for lookup (1 mm cells), composited in
/// insertion order.
#[derive(Debug, Clone)]
struct Layer {
    feats: Vec<Feature>,
    x0: f64,
    y0: f64,
    nx: usize,
    ny: usize,
    start: Vec<u32>,
    items: Vec<u32>,
}

const GRID_MIN: [f64; 2] = [-70.0, -70.0];
const GRID_MAX: [f64; 2] = [100.0, 70.0];
const CELL_MM: f64 = 1.0;
/// Margin added to feature boxes in the grid: above the largest pixel size.
const GRID_MARGIN_MM: f64 = 0.25;

impl Layer {
    fn new(feats: Vec<Feature>) -> Layer {
        let nx = ((GRID_MAX[0] - GRID_MIN[0]) / CELL_MM) as usize;
        let ny = ((GRID_MAX[1] - GRID_MIN[1]) / CELL_MM) as usize;
        let cells = |f: &Feature| {
            let b = f.sdf.bbox();
            let cx = |x: f64| (((x - GRID_MIN[0]) / CELL_MM).floor().max(0.0) as usize).min(nx - 1);
            let cy = |y: f64| (((y - GRID_MIN[1]) / CELL_MM).floor().max(0.0) as usize).min(ny - 1);
            (
                cx(b[0] - GRID_MARGIN_MM),
                cx(b[2] + GRID_MARGIN_MM),
                cy(b[1] - GRID_MARGIN_MM),
                cy(b[3] + GRID_MARGIN_MM),
            )
        };
        let mut count = vec![0u32; nx * ny + 1];
        for f in &feats {
            let (a, b, c, d) = cells(f);
            for j in c..=d {
                for i in a..=b {
                    count[j * nx + i + 1] += 1;
                }
            }
        }
        for k in 1..count.len() {
            count[k] += count[k - 1];
        }
        let start = count.clone();
        let mut fill = count;
        let mut items = vec![0u32; *start.last().unwrap() as usize];
        for (idx, f) in feats.iter().enumerate() {
            let (a, b, c, d) = cells(f);
            for j in c..=d {
                for i in a..=b {
                    let k = j * nx + i;
                    items[fill[k] as usize] = idx as u32;
                    fill[k] += 1;
                }
            }
        }
        Layer {
            feats,
            x0: GRID_MIN[0],
            y0: GRID_MIN[1],
            nx,
            ny,
            start,
            items,
        }
    }

    #[inline]
    fn composite(&self, scene: &Scene, col: &mut [f32; 3], x: f64, y: f64, fw: f64) {
        let i = super::noise::floor_i64((x - self.x0) / CELL_MM);
        let j = super::noise::floor_i64((y - self.y0) / CELL_MM);
        if i < 0 || j < 0 || i >= self.nx as i64 || j >= self.ny as i64 {
            return;
        }
        let k = j as usize * self.nx + i as usize;
        for &idx in &self.items[self.start[k] as usize..self.start[k + 1] as usize] {
            let f = &self.feats[idx as usize];
            let d = f.sdf.dist(x, y);
            if d >= 0.5 * fw {
                continue;
            }
            let cov = ((0.5 - d / fw).min(1.0) as f32) * f.alpha;
            let c = scene.paint(&f.paint, x, y, fw);
            for ch in 0..3 {
                col[ch] += (c[ch] - col[ch]) * cov;
            }
        }
    }
}

/// Rotate an RGB colour about the grey axis by `deg` (hue rotation that
/// keeps the luma of a grey unchanged).
fn hue_rotate(c: [f32; 3], deg: f64) -> [f32; 3] {
    let (s, k) = deg.to_radians().sin_cos();
    let (s, k) = (s as f32, k as f32);
    let t = 1.0 / 3.0;
    let q = (1.0f32 / 3.0).sqrt();
    let m = [
        [
            k + (1.0 - k) * t,
            t * (1.0 - k) - q * s,
            t * (1.0 - k) + q * s,
        ],
        [
            t * (1.0 - k) + q * s,
            k + t * (1.0 - k),
            t * (1.0 - k) - q * s,
        ],
        [
            t * (1.0 - k) - q * s,
            t * (1.0 - k) + q * s,
            k + t * (1.0 - k),
        ],
    ];
    let mut o = [0.0; 3];
    for i in 0..3 {
        o[i] = (m[i][0] * c[0] + m[i][1] * c[1] + m[i][2] * c[2]).clamp(0.0, 1.0);
    }
    o
}

/// The procedural scene of one case (shared by both photos).
#[derive(Debug, Clone)]
pub struct Scene {
    board_rgb: [f32; 3],
    alu_rgb: [f32; 3],
    board_oct: Vec<Octave>,
    board_tint: Vec<Octave>,
    alu_oct: Vec<Octave>,
    glue_oct: Vec<Octave>,
    rubber_oct: Vec<Octave>,
    sheen_oct: Vec<Octave>,
    sheen_y: f64,
    board: Layer,
    top: Layer,
}

const INK: [f32; 3] = [0.07, 0.06, 0.05];

/// A feature of one flat colour `c` and opacity `a`.
fn flat(c: [f32; 3], a: f32, sdf: Sdf) -> Feature {
    Feature {
        sdf,
        paint: Paint::Flat(c),
        alpha: a,
    }
}

/// A horizontal line from `x0` to `x1` at height `y`, half-width `hw`.
fn hline(c: [f32; 3], a: f32, x0: f64, x1: f64, y: f64, hw: f64) -> Feature {
    flat(
        c,
        a,
        Sdf::Capsule {
            a: [x0, y],
            b: [x1, y],
            hw,
        },
    )
}

/// The box around the block that board features keep clear of
/// (1 mm around the block of length `l` and height `hgt`).
struct KeepOut([f64; 4]);

impl KeepOut {
    fn new(l: f64, hgt: f64) -> KeepOut {
        KeepOut([-1.0, -hgt - 1.0, l + 1.0, 1.0])
    }

    fn clear(&self, f: &Feature) -> bool {
        let (b, k) = (f.sdf.bbox(), self.0);
        b[2] < k[0] || b[0] > k[2] || b[3] < k[1] || b[1] > k[3]
    }
}

/// Marks scattered over the board: crosses, dots, rings, scratches and
/// L-shaped corners.
fn board_marks(rng: &mut Rng, keep: &KeepOut, board: &mut Vec<Feature>) {
    let area = (GRID_MAX[0] - GRID_MIN[0] - 40.0) * (GRID_MAX[1] - GRID_MIN[1] - 40.0);
    let n_marks = (area / 7.0) as usize;
    for _ in 0..n_marks {
        let c = [
            rng.range(GRID_MIN[0] + 20.0, GRID_MAX[0] - 20.0),
            rng.range(GRID_MIN[1] + 20.0, GRID_MAX[1] - 20.0),
        ];
        let dark = rng.uniform() < 0.8;
        let shade = if dark {
            let v = rng.range(0.05, 0.25) as f32;
            [v * 1.1, v, v * 0.7]
        } else {
            let v = rng.range(0.7, 0.9) as f32;
            [v, v * 0.93, v * 0.7]
        };
        let alpha = rng.range(0.45, 0.95) as f32;
        let kind = rng.below(5);
        let size = rng.range(0.25, 0.9);
        let hw = rng.range(0.035, 0.09);
        let ang = rng.range(0.0, std::f64::consts::PI);
        let (sn, cs) = ang.sin_cos();
        let mut fs = Vec::new();
        match kind {
            0 => {
                fs.push(Sdf::Capsule {
                    a: [c[0] - size * cs, c[1] - size * sn],
                    b: [c[0] + size * cs, c[1] + size * sn],
                    hw,
                });
                fs.push(Sdf::Capsule {
                    a: [c[0] + size * sn, c[1] - size * cs],
                    b: [c[0] - size * sn, c[1] + size * cs],
                    hw,
                });
            }
            1 => fs.push(Sdf::Disc { c, r: size * 0.3 }),
            2 => fs.push(Sdf::Ring {
                c,
                r: size * 0.5,
                hw: hw * 0.8,
            }),
            3 => {
                let l2 = size * rng.range(1.0, 2.5);
                fs.push(Sdf::Capsule {
                    a: [c[0] - l2 * cs, c[1] - l2 * sn],
                    b: [c[0] + l2 * cs, c[1] + l2 * sn],
                    hw: hw * 0.6,
                });
            }
            _ => {
                // an L-shaped corner mark
                let e = [c[0] + size * cs, c[1] + size * sn];
                fs.push(Sdf::Capsule { a: c, b: e, hw });
                fs.push(Sdf::Capsule {
                    a: c,
                    b: [c[0] - size * 0.7 * sn, c[1] + size * 0.7 * cs],
                    hw,
                });
            }
        }
        for sdf in fs {
            let f = flat(shade, alpha, sdf);
            if keep.clear(&f) {
                board.push(f);
            }
        }
    }
}

/// Lines of print-like strokes ("text") in blocks around the block of
/// length `l`.
fn print_lines(rng: &mut Rng, l: f64, keep: &KeepOut, board: &mut Vec<Feature>) {
    let text_blocks = [
        [-14.0, -14.0, -2.5, -1.0],
        [l + 2.5, -14.0, l + 14.0, -1.0],
        [-14.0, 8.5, l + 14.0, 16.0],
        [-2.0, -15.2, l + 2.0, -13.4],
        [-14.0, -27.0, l + 14.0, -23.0],
    ];
    for tb in text_blocks {
        let line_h = rng.range(1.1, 1.6);
        let glyph_w = line_h * 0.55;
        let mut y = tb[3] - line_h;
        while y > tb[1] {
            let mut x = tb[0] + rng.range(0.0, 1.5);
            while x < tb[2] - glyph_w {
                let letters = 2 + rng.below(6);
                for _ in 0..letters {
                    if x > tb[2] - glyph_w {
                        break;
                    }
                    let gh = line_h * 0.6;
                    let hw = 0.05;
                    let strokes = 1 + rng.below(3);
                    for _ in 0..strokes {
                        let p = |r: &mut Rng| {
                            [
                                x + glyph_w * 0.8 * r.below(3) as f64 / 2.0,
                                y + gh * r.below(3) as f64 / 2.0,
                            ]
                        };
                        let a = p(rng);
                        let mut b = p(rng);
                        if a == b {
                            b[1] += gh * 0.5;
                        }
                        let f = flat([0.2, 0.14, 0.07], 0.85, Sdf::Capsule { a, b, hw });
                        if keep.clear(&f) {
                            board.push(f);
                        }
                    }
                    x += glyph_w;
                }
                x += glyph_w * rng.range(0.8, 1.6);
            }
            y -= line_h * 1.35;
        }
    }
}

/// The ruler under the block of length `l`: cream strip, mm ticks, digits
/// every 10 mm, at a random sub-mm offset and a random zero.
fn ruler(rng: &mut Rng, l: f64, board: &mut Vec<Feature>) {
    let (ry0, ry1) = (-21.8, -16.4);
    let (rx0, rx1) = (-16.0, l + 16.0);
    board.push(flat(
        [0.80, 0.75, 0.58],
        1.0,
        Sdf::Rect {
            c: [0.5 * (rx0 + rx1), 0.5 * (ry0 + ry1)],
            h: [0.5 * (rx1 - rx0), 0.5 * (ry1 - ry0)],
            round: 0.15,
        },
    ));
    board.push(hline(
        [0.35, 0.31, 0.22],
        0.8,
        rx0 + 0.2,
        rx1 - 0.2,
        ry1 - 0.05,
        0.04,
    ));
    let offset = rng.range(0.0, 1.0);
    let zero = rng.below(10) as i64;
    let mut k = (rx0 + 0.5).ceil() as i64;
    let zero = k - zero;
    while (k as f64) + offset < rx1 - 0.5 {
        let x = k as f64 + offset;
        let n = k - zero;
        let len = if n.rem_euclid(10) == 0 {
            2.0
        } else if n.rem_euclid(5) == 0 {
            1.4
        } else {
            0.9
        };
        board.push(flat(
            INK,
            0.95,
            Sdf::Capsule {
                a: [x, ry1 - 0.15],
                b: [x, ry1 - 0.15 - len],
                hw: 0.045,
            },
        ));
        if n.rem_euclid(10) == 0 {
            let label = (n / 10).to_string();
            let dw = 0.75;
            let x0 = x - 0.5 * dw * label.len() as f64 + 0.1;
            for (i, ch) in label.chars().enumerate() {
                seven_segment(
                    board,
                    ch.to_digit(10).unwrap() as usize,
                    [x0 + i as f64 * dw, ry1 - 2.6],
                    0.55,
                    1.2,
                );
            }
        }
        k += 1;
    }
}

/// The mount over the block of length `l`: aluminium plate wider than the
/// block, a narrower stem, a chamfer, a highlight, a groove, two screws and
/// scratches.
fn mount(rng: &mut Rng, l: f64) -> Vec<Feature> {
    let mut top: Vec<Feature> = Vec::new();
    let alu = |shade: f32, sdf: Sdf| Feature {
        sdf,
        paint: Paint::Aluminium(shade),
        alpha: 1.0,
    };
    let (m0, m1, mt) = (-6.0, l + 6.0, 7.2);
    top.push(alu(
        0.92,
        Sdf::Rect {
            c: [0.5 * l, 40.0],
            h: [9.0, 40.0 - mt + 0.5],
            round: 0.3,
        },
    ));
    top.push(alu(
        1.0,
        Sdf::Rect {
            c: [0.5 * (m0 + m1), 0.5 * (0.04 + mt)],
            h: [0.5 * (m1 - m0), 0.5 * (mt - 0.04)],
            round: 0.45,
        },
    ));
    top.push(flat(
        [0.38, 0.39, 0.41],
        0.75,
        Sdf::Rect {
            c: [0.5 * (m0 + m1), 0.26],
            h: [0.5 * (m1 - m0) - 0.3, 0.2],
            round: 0.05,
        },
    ));
    top.push(hline(
        [0.88, 0.89, 0.9],
        0.6,
        m0 + 0.5,
        m1 - 0.5,
        0.62,
        0.05,
    ));
    top.push(hline([0.3, 0.3, 0.32], 0.8, m0 + 0.4, m1 - 0.4, 5.3, 0.08));
    for sx in [m0 + 3.0, m1 - 3.0] {
        let c = [sx, 3.0];
        top.push(flat([0.33, 0.33, 0.35], 1.0, Sdf::Disc { c, r: 1.1 }));
        top.push(flat([0.52, 0.52, 0.54], 1.0, Sdf::Disc { c, r: 0.85 }));
        let a = rng.range(0.0, std::f64::consts::PI);
        let (sn, cs) = a.sin_cos();
        top.push(flat(
            [0.12, 0.12, 0.13],
            1.0,
            Sdf::Capsule {
                a: [c[0] - 0.7 * cs, c[1] - 0.7 * sn],
                b: [c[0] + 0.7 * cs, c[1] + 0.7 * sn],
                hw: 0.12,
            },
        ));
    }
    for _ in 0..14 {
        let a = [rng.range(m0 + 0.5, m1 - 0.5), rng.range(1.0, mt - 0.5)];
        let ang = rng.range(-0.3, 0.3);
        let len = rng.range(0.5, 3.0);
        top.push(flat(
            [0.3, 0.31, 0.33],
            rng.range(0.3, 0.6) as f32,
            Sdf::Capsule {
                a,
                b: [a[0] + len * ang.cos(), a[1] + len * ang.sin()],
                hw: 0.03,
            },
        ));
    }
    top
}

/// The glue line from 0.06 mm below the top surface up into the mount,
/// squeezed out beyond the top corners.
fn glue(spec: &CaseSpec, shapes: &BlockShapes) -> Feature {
    let [tl, tr] = shapes.before.top_corners;
    let im = spec.imaging.as_ref();
    let (glue_y, glue_hh) = match im.and_then(|i| i.glue_thickness_mm) {
        Some(t) => (-0.06 + 0.5 * t, 0.5 * t),
        None => (0.05, 0.11),
    };
    let overhang = im.and_then(|i| i.glue_overhang_mm).unwrap_or(0.3);
    Feature {
        sdf: Sdf::Rect {
            c: [0.5 * (tl[0] + tr[0]), glue_y],
            h: [0.5 * (tr[0] - tl[0]) + overhang, glue_hh],
            round: 0.06,
        },
        paint: Paint::Glue,
        alpha: 1.0,
    }
}

impl Scene {
    /// Build the scene of `spec` around `shapes`.
    pub fn new(spec: &CaseSpec, shapes: &BlockShapes) -> Scene {
        let seed = spec.seed;
        let l = spec.block_length_mm;
        let hgt = spec.block_height_mm;
        let mut rng = Rng::derive(seed, 3);
        let s = |k: u64| seed.wrapping_mul(0x9E37_79B9).wrapping_add(k);
        let keep = KeepOut::new(l, hgt);
        let mut board: Vec<Feature> = Vec::new();
        board_marks(&mut rng, &keep, &mut board);
        print_lines(&mut rng, l, &keep, &mut board);
        ruler(&mut rng, l, &mut board);
        let mut top = mount(&mut rng, l);
        top.push(glue(spec, shapes));
        let im = spec.imaging.as_ref();
        let base = im
            .and_then(|i| i.board_rgb)
            .unwrap_or([0.56f32, 0.45, 0.20]);
        let alu_rgb = match im.and_then(|i| i.mount_grey) {
            Some(g) => [0.60 * g as f32, 0.61 * g as f32, 0.63 * g as f32],
            None => [0.60, 0.61, 0.63],
        };
        Scene {
            board_rgb: hue_rotate(base, spec.board_hue_deg),
            alu_rgb,
            board_oct: vec![
                Octave::iso(2.7, 0.07, s(1)),
                Octave::iso(0.75, 0.06, s(2)),
                Octave::iso(0.2, 0.05, s(3)),
                Octave::iso(0.08, 0.04, s(4)),
                Octave {
                    sx_mm: 0.6,
                    sy_mm: 0.12,
                    amp: 0.04,
                    seed: s(5),
                },
            ],
            board_tint: vec![Octave::iso(1.8, 0.05, s(6))],
            alu_oct: vec![
                Octave {
                    sx_mm: 4.0,
                    sy_mm: 0.12,
                    amp: 0.05,
                    seed: s(7),
                },
                Octave {
                    sx_mm: 1.2,
                    sy_mm: 0.05,
                    amp: 0.03,
                    seed: s(8),
                },
                Octave::iso(1.5, 0.03, s(9)),
            ],
            glue_oct: vec![
                Octave::iso(0.5, 0.05, s(10)),
                Octave::iso(0.12, 0.04, s(11)),
            ],
            rubber_oct: vec![Octave::iso(0.4, 0.08, s(12)), Octave::iso(0.09, 0.1, s(13))],
            sheen_oct: vec![Octave::iso(3.0, 0.3, s(14))],
            sheen_y: -0.3 * hgt,
            board: Layer::new(board),
            top: Layer::new(top),
        }
    }

    #[inline]
    fn paint(&self, p: &Paint, x: f64, y: f64, fw: f64) -> [f32; 3] {
        match *p {
            Paint::Flat(c) => c,
            Paint::Aluminium(k) => {
                let t = k * (1.0 + fbm(&self.alu_oct, x, y, fw));
                let a = self.alu_rgb;
                [a[0] * t, a[1] * t, a[2] * t]
            }
            Paint::Glue => {
                let t = 1.0 + fbm(&self.glue_oct, x, y, fw);
                [0.76 * t, 0.72 * t, 0.60 * t]
            }
        }
    }

    /// Colour of everything behind and around the block at scene point
    /// (x, y) mm; `fw` is the pixel size in mm; `shade` is applied to the
    /// board (and what is painted on it) before the mount and glue are
    /// composited: the block's shadow falls on the board only.
    #[inline]
    pub fn background(
        &self,
        x: f64,
        y: f64,
        fw: f64,
        shade: impl Fn([f32; 3]) -> [f32; 3],
    ) -> [f32; 3] {
        let t = 1.0 + fbm(&self.board_oct, x, y, fw);
        let tint = fbm(&self.board_tint, x, y, fw);
        let b = self.board_rgb;
        let mut col = [b[0] * t * (1.0 + tint), b[1] * t, b[2] * t * (1.0 - tint)];
        self.board.composite(self, &mut col, x, y, fw);
        col = shade(col);
        self.top.composite(self, &mut col, x, y, fw);
        col
    }

    /// Colour of the black rubber at (x, y): dark grey with a fine grain and
    /// a soft specular sheen band (carbon-black filled rubber is not black
    /// in a photo: it reflects ~5-15 % and shows a diffuse highlight).
    #[inline]
    pub fn rubber(&self, x: f64, y: f64, fw: f64) -> [f32; 3] {
        let t = 1.0 + fbm(&self.rubber_oct, x, y, fw);
        let dy = ((y - self.sheen_y) / 2.5) as f32;
        let sheen = 0.05 * (-dy * dy).exp() * (1.0 + fbm(&self.sheen_oct, x, y, fw));
        [0.125 * t + sheen, 0.12 * t + sheen, 0.115 * t + sheen]
    }
}

/// Push a seven-segment digit (top-left corner `p`, width `w`, height `h`).
fn seven_segment(out: &mut Vec<Feature>, digit: usize, p: [f64; 2], w: f64, h: f64) {
    // segments a b c d e f g
    const SEG: [[bool; 7]; 10] = [
        [true, true, true, true, true, true, false],
        [false, true, true, false, false, false, false],
        [true, true, false, true, true, false, true],
        [true, true, true, true, false, false, true],
        [false, true, true, false, false, true, true],
        [true, false, true, true, false, true, true],
        [true, false, true, true, true, true, true],
        [true, true, true, false, false, false, false],
        [true, true, true, true, true, true, true],
        [true, true, true, true, false, true, true],
    ];
    let (x0, x1) = (p[0], p[0] + w);
    let (y0, y1, y2) = (p[1], p[1] - 0.5 * h, p[1] - h);
    let segs = [
        ([x0, y0], [x1, y0]),
        ([x1, y0], [x1, y1]),
        ([x1, y1], [x1, y2]),
        ([x0, y2], [x1, y2]),
        ([x0, y1], [x0, y2]),
        ([x0, y0], [x0, y1]),
        ([x0, y1], [x1, y1]),
    ];
    for (on, (a, b)) in SEG[digit].iter().zip(segs) {
        if *on {
            out.push(Feature {
                sdf: Sdf::Capsule { a, b, hw: 0.06 },
                paint: Paint::Flat(INK),
                alpha: 0.95,
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sdf_signs_and_hue_rotation() {
        let r = Sdf::Rect {
            c: [1.0, 2.0],
            h: [2.0, 1.0],
            round: 0.2,
        };
        assert!((r.dist(1.0, 2.0) + 1.0).abs() < 1e-12);
        assert!((r.dist(4.0, 2.0) - 1.0).abs() < 1e-12);
        let c = Sdf::Capsule {
            a: [0.0, 0.0],
            b: [2.0, 0.0],
            hw: 0.1,
        };
        assert!((c.dist(1.0, 0.5) - 0.4).abs() < 1e-12);
        let g = hue_rotate([0.4, 0.4, 0.4], 77.0);
        assert!(g.iter().all(|v| (v - 0.4).abs() < 1e-5));
        let y = hue_rotate([0.56, 0.45, 0.2], 120.0);
        assert!(y[1] > y[0] && y[1] > y[2], "{y:?}");
    }
}
