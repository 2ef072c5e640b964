//! The holdout cases: the same kind of scene and truth as
//! [`super::bench_cases`], photographed with another camera set-up and
//! rendered by another imaging chain ([`super::imaging`]), so that a method
//! tuned to the standard renderer shows it.
//!
//! What differs from the standard cases (each case combines several):
//! resolution (33 and 48 px/mm, a 4:3 sensor), camera roll and the block off
//! centre, barrel distortion, a Gaussian or disc PSF in linear light instead
//! of a display-value Gaussian, sRGB or S-curve tone, a white-balance cast,
//! Bayer RGGB mosaic with bilinear demosaicing, shot + read noise, 4:2:0
//! JPEG, the lamp on the other side, a neutral grey or blue-green board, a
//! lighter/softer or darker/sharper shadow, a thicker glue line and a mount
//! of another grey. The truth is complete as for every case (both contours
//! in mm and px, px/mm, the transforms, worn area and mass loss); with
//! distortion the px truth is the distorted outline (see
//! [`super::optics::Lens`]). The set is deterministic and seeded; it is
//! rendered on demand (`treadwear samples --bench-cases --set holdout`),
//! not committed.

use super::imaging::{Imaging, ShadowLook};
use super::optics::{Psf, Tone};
use super::spec::{bench_cases, CaseSpec};
use crate::error::Error;

/// Which generated cases a benchmark uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CaseSet {
    /// `bench_cases()`: the standard renderer.
    #[default]
    Standard,
    /// `holdout_cases()`: another camera set-up and rendering.
    Holdout,
    /// Both, standard first.
    All,
}

impl std::str::FromStr for CaseSet {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self, Error> {
        match s {
            "standard" => Ok(CaseSet::Standard),
            "holdout" => Ok(CaseSet::Holdout),
            "all" => Ok(CaseSet::All),
            other => Err(Error::Argument {
                name: "--set".into(),
                value: other.into(),
                reason: "must be standard, holdout or all".into(),
            }),
        }
    }
}

impl std::fmt::Display for CaseSet {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            CaseSet::Standard => "standard",
            CaseSet::Holdout => "holdout",
            CaseSet::All => "all",
        })
    }
}

/// The cases of `set`.
pub fn cases(set: CaseSet) -> Vec<CaseSpec> {
    match set {
        CaseSet::Standard => bench_cases(),
        CaseSet::Holdout => holdout_cases(),
        CaseSet::All => bench_cases().into_iter().chain(holdout_cases()).collect(),
    }
}

/// The standard or holdout case called `name`, if any.
pub fn find_case(name: &str) -> Option<CaseSpec> {
    cases(CaseSet::All).into_iter().find(|c| c.name == name)
}

/// The camera of the holdout lab: sRGB output, a slight Gaussian PSF, a
/// Bayer sensor with 9000 e- full well and 5 e- read noise.
fn lab_camera() -> Imaging {
    Imaging {
        psf: Some(Psf::Gaussian { sigma_px: 0.8 }),
        tone: Tone::Srgb,
        bayer: true,
        full_well_e: 9000.0,
        read_noise_e: 5.0,
        ..Imaging::default()
    }
}

/// A holdout case at `px` px/mm with the camera change `shift`, `rot`,
/// `scale` and the standard chain's defocus and noise off.
fn holdout_case(name: &str, seed: u64, px: f64, shift: [f64; 2], rot: f64, scale: f64) -> CaseSpec {
    let mut c = CaseSpec::new(name, seed).with_camera_change(shift, rot, scale);
    c.px_per_mm = px;
    c.noise_sigma = 0.0;
    c.defocus_px = 0.0;
    c
}

/// The holdout cases (names `hx-...`), each with its own camera change
/// between the photos (shift of tens of px, rotation up to 1.5 deg, scale
/// 0.98..1.02, as the standard cases).
pub fn holdout_cases() -> Vec<CaseSpec> {
    let mut v = Vec::new();

    // neutral grey board, lamp on the left, sRGB Bayer camera at 33 px/mm
    let mut c = holdout_case("hx-grey-33", 201, 33.0, [27.3, -19.6], -0.9, 1.012);
    c.gradient = 0.35;
    c.vignetting = 0.25;
    c.imaging = Some(Imaging {
        psf: Some(Psf::Gaussian { sigma_px: 0.9 }),
        light_from_left: true,
        board_rgb: Some([0.40, 0.40, 0.39]),
        ..lab_camera()
    });
    v.push(c);

    // blue-green board, darker mount, defocus disc, S-curve, warm cast,
    // 4:3 sensor at 48 px/mm
    let mut c = holdout_case("hx-bluegreen-48", 202, 48.0, [-33.8, 22.1], 1.25, 0.987);
    c.image_size_px = Some([2400, 1800]);
    c.wear_depth_mm = 0.08;
    c.imaging = Some(Imaging {
        psf: Some(Psf::Disc { radius_px: 1.5 }),
        tone: Tone::SCurve { contrast: 2.5 },
        wb_gains: [1.08, 1.0, 0.86],
        full_well_e: 12000.0,
        read_noise_e: 4.0,
        board_rgb: Some([0.14, 0.38, 0.36]),
        mount_grey: Some(0.7),
        ..lab_camera()
    });
    v.push(c);

    // camera rolled by 2.5 deg, block off centre, barrel distortion,
    // 4:2:0 JPEG
    let mut c = holdout_case("hx-roll-40", 203, 40.0, [19.4, 31.2], -0.6, 1.018);
    c.jpeg_quality = Some(88);
    c.imaging = Some(Imaging {
        psf: Some(Psf::Gaussian { sigma_px: 1.1 }),
        distortion_k1: -0.004,
        chroma_420: true,
        roll_deg: -2.5,
        offset_px: [-90.0, 45.0],
        ..lab_camera()
    });
    v.push(c);

    // a light, soft shadow (55 % darker at the edge, fading over 3 mm)
    let mut c = holdout_case("hx-shadow-soft-33", 204, 33.0, [-24.6, -27.9], 1.45, 1.006);
    c.shadow = true;
    c.gradient = 0.25;
    c.imaging = Some(Imaging {
        light_from_left: true,
        shadow_look: Some(ShadowLook {
            depth: 0.55,
            fade_mm: 3.0,
            taper_mm: 1.6,
        }),
        ..lab_camera()
    });
    v.push(c);

    // a dark, sharp shadow (88 % darker, fading over 0.5 mm), S-curve,
    // disc PSF, board hue shifted
    let mut c = holdout_case("hx-shadow-hard-48", 205, 48.0, [41.7, 16.3], -1.2, 0.992);
    c.shadow = true;
    c.board_hue_deg = -15.0;
    c.imaging = Some(Imaging {
        psf: Some(Psf::Disc { radius_px: 1.2 }),
        tone: Tone::SCurve { contrast: 3.0 },
        shadow_look: Some(ShadowLook {
            depth: 0.88,
            fade_mm: 0.5,
            taper_mm: 0.5,
        }),
        ..lab_camera()
    });
    v.push(c);

    // a thick glue line squeezed out at the corners, a bright mount, stuck
    // particles, a cool cast, a noisier sensor and a slight roll
    let mut c = holdout_case("hx-glue-mount-40", 206, 40.0, [-15.2, 38.5], 0.5, 1.02);
    c.particles = 5;
    c.wear_depth_mm = 0.12;
    c.imaging = Some(Imaging {
        psf: Some(Psf::Gaussian { sigma_px: 0.7 }),
        wb_gains: [0.9, 1.0, 1.14],
        full_well_e: 6000.0,
        read_noise_e: 7.0,
        roll_deg: 1.2,
        glue_thickness_mm: Some(0.45),
        glue_overhang_mm: Some(0.9),
        mount_grey: Some(1.3),
        ..lab_camera()
    });
    v.push(c);

    // strong 4:2:0 JPEG (quality 75), stronger barrel distortion, a noisy
    // small-pixel sensor, grey board, vignetting
    let mut c = holdout_case("hx-jpeg420-33", 207, 33.0, [36.9, -12.4], -1.4, 0.983);
    c.jpeg_quality = Some(75);
    c.vignetting = 0.35;
    c.imaging = Some(Imaging {
        psf: Some(Psf::Gaussian { sigma_px: 1.3 }),
        distortion_k1: -0.006,
        full_well_e: 4000.0,
        read_noise_e: 8.0,
        chroma_420: true,
        roll_deg: 0.8,
        board_rgb: Some([0.36, 0.37, 0.37]),
        ..lab_camera()
    });
    v.push(c);
    v.push(combined_case());
    v
}

/// Everything together on a 4:3 sensor at 48 px/mm.
fn combined_case() -> CaseSpec {
    let mut c = holdout_case("hx-combined-48", 208, 48.0, [-44.3, -25.7], -1.35, 1.015);
    c.image_size_px = Some([2400, 1800]);
    c.wear_depth_mm = 0.14;
    c.gradient = 0.35;
    c.vignetting = 0.3;
    c.jpeg_quality = Some(90);
    c.particles = 3;
    c.shadow = true;
    c.imaging = Some(Imaging {
        psf: Some(Psf::Disc { radius_px: 1.6 }),
        distortion_k1: -0.003,
        tone: Tone::SCurve { contrast: 2.2 },
        wb_gains: [1.06, 1.0, 0.9],
        full_well_e: 8000.0,
        read_noise_e: 6.0,
        chroma_420: true,
        roll_deg: 2.0,
        offset_px: [60.0, -40.0],
        light_from_left: true,
        board_rgb: Some([0.16, 0.40, 0.37]),
        shadow_look: Some(ShadowLook {
            depth: 0.6,
            fade_mm: 1.0,
            taper_mm: 1.0,
        }),
        glue_thickness_mm: Some(0.35),
        mount_grey: Some(0.6),
        ..lab_camera()
    });
    c
}
