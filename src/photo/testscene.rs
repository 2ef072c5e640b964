//! A small synthetic side photo with known geometry, for the unit and CLI
//! tests of this stage. Deterministic: same parameters, same image.
//!
//! The project's full generator with ground truth is `crate::synth`; this
//! one is kept apart on purpose, because it is a different tool. `synth`
//! renders a physical scene in mm through a camera (board, ruler, mount,
//! glue, an analytic worn outline, megapixel photos with their truth); the
//! tests here need a 360 x 220 px picture in pixel coordinates whose block
//! the test sets directly (side columns, top and bottom rows, corner radius,
//! particle columns, shadow strength) and queries exactly ([`Scene::in_block`],
//! [`Scene::distance_to_outline`]), rendered in milliseconds. And the photo
//! stage, the most upstream one, must not depend on `synth`, which builds on
//! the stages downstream of it (`geometry`). Its noise comes from the
//! crate's generator, [`crate::rng::Rng`].

use super::GrayF32;
use image::RgbImage;

/// Scene parameters; lengths in px, pixel `(c, r)` centred at `(c, r)`.
#[derive(Debug, Clone)]
pub struct Scene {
    pub width: u32,
    pub height: u32,
    /// Block: left and right side, top (glued) surface and bottom rows.
    pub x0: f64,
    pub x1: f64,
    pub top: f64,
    pub bottom: f64,
    /// Radius of the two bottom corners.
    pub corner_radius: f64,
    /// Thickness of the light glue layer above the block.
    pub glue: f64,
    /// Particles stuck to the bottom: (centre column, radius); centred on the bottom line.
    pub particles: Vec<(f64, f64)>,
    /// Strength of a dark shadow right under the block (0 = none).
    pub shadow: f64,
    /// Horizontal lighting gradient: brightness factor from left to right edge.
    pub light: [f64; 2],
    /// Standard deviation of additive sensor noise (grey levels 0..1).
    pub noise: f64,
    /// Defocus: Gaussian blur sigma in px.
    pub blur: f32,
    /// Board colour (RGB 0..1) before lighting.
    pub board: [f64; 3],
}

impl Default for Scene {
    fn default() -> Self {
        Scene {
            width: 360,
            height: 220,
            x0: 60.3,
            x1: 299.6,
            top: 42.5,
            bottom: 162.7,
            corner_radius: 12.0,
            glue: 3.0,
            particles: vec![],
            shadow: 0.0,
            light: [0.8, 1.15],
            noise: 0.015,
            blur: 0.8,
            board: [0.47, 0.40, 0.20],
        }
    }
}

impl Scene {
    /// Is `(x, y)` inside the block (rounded bottom corners, square top)?
    pub fn in_block(&self, x: f64, y: f64) -> bool {
        if x < self.x0 || x > self.x1 || y < self.top || y > self.bottom {
            return false;
        }
        let rho = self.corner_radius;
        let cy = self.bottom - rho;
        if y > cy {
            for cx in [self.x0 + rho, self.x1 - rho] {
                let outside_band =
                    (cx == self.x0 + rho && x < cx) || (cx == self.x1 - rho && x > cx);
                if outside_band && (x - cx).powi(2) + (y - cy).powi(2) > rho * rho {
                    return false;
                }
            }
        }
        true
    }

    /// Distance of `(x, y)` to the block outline (bottom, corners and walls).
    pub fn distance_to_outline(&self, x: f64, y: f64) -> f64 {
        let rho = self.corner_radius;
        let cy = self.bottom - rho;
        let (cl, cr) = (self.x0 + rho, self.x1 - rho);
        if y > cy && x < cl {
            return (((x - cl).powi(2) + (y - cy).powi(2)).sqrt() - rho).abs();
        }
        if y > cy && x > cr {
            return (((x - cr).powi(2) + (y - cy).powi(2)).sqrt() - rho).abs();
        }
        let d_bottom = (y - self.bottom).abs();
        let d_walls = (x - self.x0).abs().min((x - self.x1).abs());
        let d_top = (y - self.top).abs();
        d_bottom.min(d_walls).min(d_top)
    }

    fn color(&self, x: f64, y: f64) -> [f64; 3] {
        let t = (x / self.width as f64).clamp(0.0, 1.0);
        let light = self.light[0] + (self.light[1] - self.light[0]) * t;
        let in_particle = self
            .particles
            .iter()
            .any(|&(pc, pr)| (x - pc).powi(2) + (y - self.bottom).powi(2) < pr * pr);
        let base = if self.in_block(x, y) || in_particle {
            [0.06, 0.06, 0.065]
        } else if y < self.top
            && y >= self.top - self.glue
            && x > self.x0 - 15.0
            && x < self.x1 + 15.0
        {
            [0.86, 0.84, 0.76]
        } else if y < self.top - self.glue && x > self.x0 - 20.0 && x < self.x1 + 20.0 {
            [0.55, 0.55, 0.57]
        } else {
            // Board with a little texture and a dark print mark far from the block.
            let tex = 0.04 * (x * 0.71).sin() * (y * 0.93).sin();
            let mark = (x - 20.0).abs() < 1.5 && y > 120.0;
            let mut c = self.board;
            for v in c.iter_mut() {
                *v = if mark { 0.08 } else { *v * (1.0 + tex) };
            }
            if self.shadow > 0.0 && y > self.bottom && x > self.x0 && x < self.x1 {
                let s = 1.0 - self.shadow * (-(y - self.bottom) / 6.0).exp();
                for v in c.iter_mut() {
                    *v *= s;
                }
            }
            c
        };
        [base[0] * light, base[1] * light, base[2] * light]
    }

    /// Render with 4 x 4 supersampling, blur, noise and 8-bit quantisation.
    pub fn render(&self) -> RgbImage {
        let (w, h) = (self.width, self.height);
        let mut ch: Vec<GrayF32> = (0..3).map(|_| GrayF32::new(w, h)).collect();
        let ss = 4;
        for r in 0..h {
            for c in 0..w {
                let mut acc = [0.0; 3];
                for j in 0..ss {
                    for i in 0..ss {
                        let x = c as f64 - 0.5 + (i as f64 + 0.5) / ss as f64;
                        let y = r as f64 - 0.5 + (j as f64 + 0.5) / ss as f64;
                        let col = self.color(x, y);
                        for k in 0..3 {
                            acc[k] += col[k];
                        }
                    }
                }
                for k in 0..3 {
                    ch[k].put_pixel(c, r, image::Luma([(acc[k] / (ss * ss) as f64) as f32]));
                }
            }
        }
        if self.blur > 0.0 {
            for c in ch.iter_mut() {
                *c = super::gaussian(c, self.blur);
            }
        }
        let mut rng = crate::rng::Rng::from_state(0x9E37_79B9_7F4A_7C15);
        let mut uniform = move || rng.uniform();
        let mut img = RgbImage::new(w, h);
        for r in 0..h {
            for c in 0..w {
                let mut px = [0u8; 3];
                for k in 0..3 {
                    // Sum of 4 uniforms: near-Gaussian noise of the given sigma.
                    let n = (uniform() + uniform() + uniform() + uniform() - 2.0) * (3.0f64).sqrt();
                    let v = ch[k].get_pixel(c, r)[0] as f64 + self.noise * n;
                    px[k] = (v.clamp(0.0, 1.0) * 255.0).round() as u8;
                }
                img.put_pixel(c, r, image::Rgb(px));
            }
        }
        img
    }
}
