//! Files <-> stages for `treadwear photos` and `treadwear align`.
//!
//! [`measure_pair`] is the photo-pair chain on values (contours of both
//! photos, alignment, the after contour in the before frame, scaling to mm,
//! wear); [`photos_command`] and [`align_command`] read a test folder
//! (docs/formats.md) or two photos and write the results through a staged
//! [`OutDir`].

use crate::compare::{
    photo_wear, same_block, PhotoWear, PhotoWearParams, SameBlock, SAME_BLOCK_MAX_LENGTH_DIFF_MM,
    SAME_BLOCK_MAX_UPPER_RMS_MM,
};
use crate::config::{defaults, CampaignFile, TestCase};
use crate::error::{Error, Result};
use crate::geometry::Contour;
use crate::io::OutDir;
use crate::io::{png_bytes, read_photo};
use crate::photo::align::{self, AlignParams, Alignment, Exclusion};
use crate::photo::{contour_from_photo, ContourParams, PixelContour, Scaled};
use image::{GrayImage, Rgb, RgbImage};
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Settings of the photo-pair chain.
#[derive(Debug, Clone)]
pub struct PairParams {
    /// Alignment.
    pub align: AlignParams,
    /// Contour stage for the before photo.
    pub contour_before: ContourParams,
    /// Contour stage for the after photo.
    pub contour_after: ContourParams,
    /// Wear from the two contours.
    pub wear: PhotoWearParams,
    /// Measured block length that scales the before contour, mm.
    pub length_mm: f64,
}

/// Wall time of the chain's parts, s (`align_cpu_s`: CPU time of the
/// calling thread during the alignment, Linux only).
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct PairTiming {
    pub contour_s: f64,
    pub align_s: f64,
    pub align_cpu_s: Option<f64>,
    pub wear_s: f64,
}

/// Result of [`measure_pair`].
#[derive(Debug, Clone)]
pub struct PairResult {
    pub alignment: Alignment,
    /// Before contour, before photo px.
    pub before_px: PixelContour,
    /// After contour, after photo px.
    pub after_px: PixelContour,
    /// After contour mapped into the before photo, px.
    pub after_in_before_px: PixelContour,
    /// Both contours in the before photo's mm frame.
    pub before_mm: Contour,
    pub after_mm: Contour,
    /// Scaling of the before photo (px per mm, origin, scale source),
    /// which also scales the after contour.
    pub scale: Scaled,
    /// Wear.
    pub wear: PhotoWear,
    /// The after contour against the before contour away from the wear.
    pub same_block: SameBlock,
    /// Grey photos (for the debug image).
    pub gray: [GrayImage; 2],
    pub timing: PairTiming,
}

/// On-CPU time of the calling thread, s, from `/proc/thread-self/schedstat`
/// (Linux; `None` elsewhere).
pub fn thread_cpu_s() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: f64 = s.split_whitespace().next()?.parse().ok()?;
    Some(ns * 1e-9)
}

/// Block rectangle of a contour output, as an alignment exclusion.
fn bbox_rect(b: [u32; 4]) -> [f64; 4] {
    [
        b[0] as f64,
        b[1] as f64,
        b[2] as f64 + 1.0,
        b[3] as f64 + 1.0,
    ]
}

/// Align a photo pair with the block excluded; the block is found by the
/// contour stage. Returns the alignment, the grey photos and the time of the
/// alignment alone.
pub fn align_pair(
    before: &RgbImage,
    after: &RgbImage,
    exclude: &Exclusion,
    params: &AlignParams,
) -> Result<(Alignment, [GrayImage; 2], f64, Option<f64>)> {
    let c0 = thread_cpu_s();
    let t0 = Instant::now();
    let gb = align::to_gray(before);
    let ga = align::to_gray(after);
    let (mut t, mut walls) = (Instant::now(), Vec::new());
    let mut al = align::align_steps(&gb, &ga, exclude, params, &mut |name| {
        walls.push((name, t.elapsed().as_secs_f64()));
        t = Instant::now();
    })?;
    al.stage_wall_s = walls;
    let wall = t0.elapsed().as_secs_f64();
    let cpu = c0.zip(thread_cpu_s()).map(|(a, b)| b - a);
    Ok((al, [gb, ga], wall, cpu))
}

/// The photo-pair chain (Section 2.5.1 and 3.3.2): contour of each photo,
/// alignment on the scene around the block, the after contour mapped into
/// the before photo, both scaled with the before photo's scale and origin,
/// and the wear between them.
pub fn measure_pair(before: &RgbImage, after: &RgbImage, p: &PairParams) -> Result<PairResult> {
    crate::photo::plausible::check_length(p.length_mm).map_err(|reason| Error::Argument {
        name: "block_length_mm".into(),
        value: p.length_mm.to_string(),
        reason,
    })?;
    let t0 = Instant::now();
    let cb = contour_from_photo(before, &p.contour_before)
        .map_err(|e| Error::context("before photo", e))?;
    let ca = contour_from_photo(after, &p.contour_after)
        .map_err(|e| Error::context("after photo", e))?;
    // The before photo in its own frame: it defines the frame of the pair,
    // so it must show the block upright (the after photo is checked
    // through the alignment below).
    let own = crate::photo::contour_in_mm(&cb, p.length_mm)
        .map_err(|e| Error::context("before photo", e))?;
    crate::photo::plausible::check_block(&own.contour, own.px_per_mm)
        .map_err(|reason| Error::stage("before photo", reason))?;
    let contour_s = t0.elapsed().as_secs_f64();
    let ex = Exclusion {
        before: vec![bbox_rect(cb.block_mask_bbox)],
        after: vec![bbox_rect(ca.block_mask_bbox)],
    };
    let (al, gray, align_s, align_cpu_s) = align_pair(before, after, &ex, &p.align)?;
    let m = &al.before_to_after.m;
    let turn = m[1][0].atan2(m[0][0]).to_degrees();
    if turn.abs() > MAX_AFTER_TURN_DEG {
        return Err(Error::stage(
            "after photo",
            format!(
                "the after photo is turned by {turn:.1} degrees against the before photo (limit {MAX_AFTER_TURN_DEG} degrees): \
                 it is upside down, and its contour is closed along the worn face instead of the glued top; \
                 rotate it by 180 degrees"
            ),
        ));
    }
    let t1 = Instant::now();
    let pair = align::pair_in_mm(&al, &cb, &ca, p.length_mm)?;
    for (name, c) in [
        ("before photo", &pair.before_mm),
        ("after photo", &pair.after_mm),
    ] {
        crate::photo::plausible::check_block(c, pair.scale.px_per_mm)
            .map_err(|reason| Error::stage(name, reason))?;
    }
    let wear = photo_wear(&pair.before_mm, &pair.after_mm, &p.wear)?;
    let same = same_block(&pair.before_mm, &pair.after_mm);
    if std::env::var_os("TREADWEAR_DEBUG_SAME").is_some() {
        eprintln!(
            "same-block: length diff {:.4} mm, upper RMS {:.4} mm ({} points)",
            same.length_diff_mm, same.upper_rms_mm, same.upper_points
        );
    }
    if same.length_diff_mm > SAME_BLOCK_MAX_LENGTH_DIFF_MM
        || same.upper_rms_mm.is_nan()
        || same.upper_rms_mm > SAME_BLOCK_MAX_UPPER_RMS_MM
    {
        return Err(Error::stage(
            "photos",
            format!(
                "the before and after photos do not show the same block: after alignment the blocks differ in length by {:.3} mm (limit {SAME_BLOCK_MAX_LENGTH_DIFF_MM} mm) and their upper halves, which wear does not reach, by {:.3} mm RMS (limit {SAME_BLOCK_MAX_UPPER_RMS_MM} mm); check that before.png and after.png are of one block",
                same.length_diff_mm, same.upper_rms_mm
            ),
        ));
    }
    Ok(PairResult {
        same_block: same,
        alignment: al,
        before_px: cb.pixel,
        after_px: ca.pixel,
        after_in_before_px: pair.after_in_before_px,
        before_mm: pair.before_mm,
        after_mm: pair.after_mm,
        scale: pair.scale,
        wear,
        gray,
        timing: PairTiming {
            contour_s,
            align_s,
            align_cpu_s,
            wear_s: t1.elapsed().as_secs_f64(),
        },
    })
}

/// A test folder's inputs.
#[derive(Debug, Clone)]
pub struct TestInputs {
    pub dir: PathBuf,
    pub before: PathBuf,
    pub after: PathBuf,
    pub pressure_mpa: f64,
    pub velocity_mm_s: f64,
    pub runs: u32,
    pub length_mm: f64,
    pub width_mm: f64,
    pub density_g_per_mm3: f64,
    pub top_y_px: Option<[f64; 2]>,
    pub seed_px: Option<[f64; 2]>,
    /// Final weighed cumulative mass loss from `mass.csv`, mg.
    pub weighed_mass_loss_mg: Option<f64>,
    /// `[block] length_mm` and `height_mm` of `campaign.toml`, if given.
    pub campaign_length_mm: Option<f64>,
    pub campaign_height_mm: Option<f64>,
    /// Where a value came from when it was not in the folder.
    pub notes: Vec<String>,
}

/// Read a test folder (docs/formats.md) for the photo chain: `test.toml`, both
/// photos, `mass.csv` if present, and the block keys of `campaign.toml` two
/// levels up if present (else the paper's block, with a note).
pub fn read_test_folder(dir: &Path) -> Result<TestInputs> {
    let t = TestCase::read(dir)?;
    let mut notes = Vec::new();
    let camp_dir = dir.parent().and_then(|p| p.parent());
    let block = match camp_dir.filter(|d| d.join("campaign.toml").is_file()) {
        Some(d) => CampaignFile::read_block(d)?,
        None => {
            notes.push("no campaign.toml two levels up: block width and density are the paper's (20 mm, 1.12e-3 g/mm^3)".into());
            None
        }
    };
    let has_block = block.is_some();
    let block = block.unwrap_or_default();
    let campaign_height_mm = match camp_dir.filter(|d| d.join("campaign.toml").is_file()) {
        Some(d) => campaign_block_height(&d.join("campaign.toml"))?,
        None => None,
    };
    let campaign_length_mm = block.length_mm;
    let mut pick = |key: &str, v: Option<f64>, default: f64| -> f64 {
        v.unwrap_or_else(|| {
            if has_block {
                notes.push(format!(
                    "campaign.toml has no [block] {key}: using {default}"
                ));
            }
            default
        })
    };
    let width = pick("width_mm", block.width_mm, defaults::BLOCK.width_mm);
    let density = pick(
        "density_g_per_mm3",
        block.density_g_per_mm3,
        defaults::BLOCK.density_g_per_mm3,
    );
    let length = match (t.photo.block_length_mm, block.length_mm) {
        (Some(l), _) | (None, Some(l)) => l,
        (None, None) => {
            notes.push(
                "no block length in test.toml [photo] or campaign.toml: using the paper's 30 mm"
                    .into(),
            );
            defaults::BLOCK.length_mm
        }
    };
    Ok(TestInputs {
        dir: dir.to_path_buf(),
        before: t.require_photo("before")?,
        after: t.require_photo("after")?,
        pressure_mpa: t.pressure_mpa,
        velocity_mm_s: t.velocity_mm_s,
        runs: t.runs,
        length_mm: length,
        width_mm: width,
        density_g_per_mm3: density,
        top_y_px: t.photo.top_y_px,
        seed_px: t.photo.seed_px,
        weighed_mass_loss_mg: t.mass.as_ref().and_then(|m| m.final_mass_loss_mg()),
        campaign_length_mm,
        campaign_height_mm,
        notes,
    })
}

/// `[block] height_mm` of a `campaign.toml` (already validated by
/// [`CampaignFile::read_block`]), if given.
fn campaign_block_height(file: &Path) -> Result<Option<f64>> {
    let text = crate::io::read_text(file)?;
    let table: toml::Table =
        toml::from_str(&text).map_err(|e| Error::config(file, e.to_string()))?;
    Ok(table
        .get("block")
        .and_then(|b| b.get("height_mm"))
        .and_then(|v| v.as_float().or_else(|| v.as_integer().map(|i| i as f64)))
        .filter(|h| h.is_finite() && *h > 0.0))
}

/// Largest turn of the after photo against the before photo, degrees.
/// The after photo's contour is closed along the top line the contour
/// stage finds in that photo: turned by 90 degrees that line is a side
/// wall, which the alignment turns back beside the block (the wear in the
/// bottom band is unchanged), but turned by more than 135 degrees it is the
/// worn face, cut off as if it were the glued top (-39.6 % mass loss on the
/// sample pair).
pub const MAX_AFTER_TURN_DEG: f64 = 135.0;

/// Largest relative difference between `test.toml`'s `[photo]
/// block_length_mm` (which scales the photos) and `campaign.toml`'s
/// `[block] length_mm` before a warning: a block is measured to 0.1 mm of
/// its 30 mm (0.3 %); 2 % is 0.6 mm, more than any measuring error, so one
/// of the two values is wrong. The photo's value is used.
pub const LENGTH_MISMATCH_WARN: f64 = 0.02;

/// Largest |h(x)| of the photo wear profile below which the photo-derived
/// wear is indistinguishable from none (mm): 0.005 mm is an eighth of a
/// pixel at the samples' 25 px/mm, below the sub-pixel contour's noise
/// (docs/photo.md); the bundled pairs wear 0.2-0.4 mm. Below it (the after
/// photo a copy of the before photo, or a test without wear) the 0 mg is
/// reported with a warning.
pub const MIN_PHOTO_WEAR_MM: f64 = 0.005;

/// Checks of a measured pair against the campaign's block: an error when
/// the before block's height is off ([`crate::photo::plausible::check_height`]),
/// warnings (returned) where the result is still usable (a block length
/// that differs from the campaign's, a wear profile below
/// [`MIN_PHOTO_WEAR_MM`]).
fn campaign_checks(t: &TestInputs, r: &PairResult) -> Result<Vec<String>> {
    let mut warnings = Vec::new();
    if let Some(h) = t.campaign_height_mm {
        let b = r.before_mm.bbox();
        crate::photo::plausible::check_height(b[3] - b[1], h)
            .map_err(|reason| Error::stage(t.before.display().to_string(), reason))?;
    }
    if let Some(l) = t.campaign_length_mm {
        let dev = (t.length_mm - l) / l;
        if dev.abs() > LENGTH_MISMATCH_WARN {
            warnings.push(format!(
                "test.toml [photo] block_length_mm = {} differs from campaign.toml [block] length_mm = {l} by {:+.1} % \
                 (warning above {:.0} %): the photos are scaled with {} mm; correct the wrong one",
                t.length_mm,
                100.0 * dev,
                100.0 * LENGTH_MISMATCH_WARN,
                t.length_mm
            ));
        }
    }
    let max_h = r
        .wear
        .profile
        .wear_mm
        .iter()
        .fold(0.0f64, |m, h| m.max(h.abs()));
    if max_h < MIN_PHOTO_WEAR_MM {
        warnings.push(format!(
            "the wear profile's largest |h| is {max_h:.4} mm, below {MIN_PHOTO_WEAR_MM} mm: \
             the photo-derived wear ({:.2} mg) is indistinguishable from none; \
             check that {} is the photo after the wear test and not a copy of {}",
            r.wear.mass_loss_mg,
            t.after.display(),
            t.before.display()
        ));
    }
    Ok(warnings)
}

/// JSON of an alignment (`photos.json` key `alignment`, `alignment.json`).
#[derive(Debug, Clone, Serialize)]
pub struct AlignmentJson {
    /// 3x3 row-major similarity mapping *undistorted* before-photo pixel
    /// (column, row) to undistorted after-photo pixel. The photo pixel map is
    /// `x_after = D(S(U(x_before)))` with `D(p) = c + (p - c)(1 + k1 |p - c|^2 / R^2)`,
    /// `U = D^-1`, `k1 = distortion_k1`, `c = distortion_centre_px`,
    /// `R = distortion_radius_px`; with `distortion_k1 = 0` it is the pixel
    /// map itself.
    pub before_to_after: [f64; 9],
    /// `none` or `radial` (the lens model asked for).
    pub lens_model: &'static str,
    /// k1 of the pixel map (0 when not estimated or not determined).
    pub distortion_k1: f64,
    /// The joint fit's k1 and its standard error (null when no fit ran).
    pub distortion_k1_estimate: Option<f64>,
    pub distortion_k1_se: Option<f64>,
    /// Centre of distortion (the image centre) and normalising radius (half
    /// the diagonal), px.
    pub distortion_centre_px: [f64; 2],
    pub distortion_radius_px: f64,
    /// What the lens fit decided.
    pub lens_note: Option<String>,
    pub scale: f64,
    /// Rotation in the pixel frame (from the column axis towards the row
    /// axis, i.e. clockwise on screen), degrees.
    pub rotation_deg: f64,
    pub tx_px: f64,
    pub ty_px: f64,
    pub inliers: usize,
    /// RMS residual of the final fit's correspondences, px.
    pub residual_px: f64,
    pub matches: usize,
    pub keypoints: [usize; 2],
    pub refined_points: usize,
    pub backend: &'static str,
    pub wall_s: f64,
}

impl AlignmentJson {
    pub fn new(al: &Alignment, wall_s: f64) -> Self {
        let t = &al.before_to_after;
        AlignmentJson {
            before_to_after: t.matrix3(),
            lens_model: al.lens.mode.name(),
            distortion_k1: al.lens.lens.k1,
            distortion_k1_estimate: al
                .lens
                .k1_estimate
                .is_finite()
                .then_some(al.lens.k1_estimate),
            distortion_k1_se: al.lens.k1_se.is_finite().then_some(al.lens.k1_se),
            distortion_centre_px: al.lens.lens.centre_px,
            distortion_radius_px: al.lens.lens.radius_px,
            lens_note: al.lens.note.clone(),
            scale: t.scale(),
            rotation_deg: t.rotation_deg(),
            tx_px: t.m[0][2],
            ty_px: t.m[1][2],
            inliers: al.inliers,
            residual_px: al.residual_px,
            matches: al.matches,
            keypoints: al.keypoints,
            refined_points: al.refined,
            backend: al.backend.name(),
            wall_s,
        }
    }
}

/// CSV text of a contour, header `x_mm,y_mm`.
pub fn contour_csv(c: &Contour) -> String {
    crate::io::write_contour_csv(c, Some(6))
}

/// CSV text of the wear profile, header `x_mm,wear_mm`.
pub fn profile_csv(w: &PhotoWear) -> String {
    let mut s = String::from("x_mm,wear_mm\n");
    for (x, h) in w.profile.x_mm.iter().zip(&w.profile.wear_mm) {
        s.push_str(&format!("{x:.6},{h:.6}\n"));
    }
    s
}

/// The before photo (downsampled to at most `max_width` px) with the before
/// contour (green) and the aligned after contour (magenta).
pub fn overlay_image(
    before: &RgbImage,
    before_px: &PixelContour,
    after_in_before_px: &PixelContour,
    max_width: u32,
) -> RgbImage {
    use imageproc::drawing::draw_line_segment_mut;
    let f = before.width().div_ceil(max_width.max(64)).max(1);
    let mut img = if f > 1 {
        image::imageops::thumbnail(before, before.width() / f, before.height() / f)
    } else {
        before.clone()
    };
    let sx = img.width() as f64 / before.width() as f64;
    let sy = img.height() as f64 / before.height() as f64;
    for (c, col) in [
        (before_px, Rgb([0, 230, 0])),
        (after_in_before_px, Rgb([255, 0, 255])),
    ] {
        let n = c.points.len();
        for i in 0..n {
            let p = c.points[i];
            let q = c.points[(i + 1) % n];
            let a = (
                ((p[0] + 0.5) * sx - 0.5) as f32,
                ((p[1] + 0.5) * sy - 0.5) as f32,
            );
            let b = (
                ((q[0] + 0.5) * sx - 0.5) as f32,
                ((q[1] + 0.5) * sy - 0.5) as f32,
            );
            draw_line_segment_mut(&mut img, a, b, col);
        }
    }
    img
}

/// `photos.json`.
#[derive(Debug, Clone, Serialize)]
pub struct PhotosJson {
    /// Photo-derived mass loss (Section 3.3.2), mg.
    pub mass_loss_mg: f64,
    /// Signed worn area of the bottom band, mm^2.
    pub area_mm2: f64,
    /// Parts of the symmetric difference: removed and added material, mm^2.
    pub worn_area_mm2: f64,
    pub added_area_mm2: f64,
    pub alignment: AlignmentJson,
    pub px_per_mm: f64,
    pub block_length_mm: f64,
    pub width_mm: f64,
    pub density_g_per_mm3: f64,
    pub pressure_mpa: f64,
    pub velocity_mm_s: f64,
    pub runs: u32,
    /// Final weighed cumulative mass loss of `mass.csv`, mg, if present.
    pub weighed_mass_loss_mg: Option<f64>,
    /// (photo - weighed) / weighed, %.
    pub photo_vs_weighed_percent: Option<f64>,
    pub timing: PairTiming,
    pub notes: Vec<String>,
    /// Plausibility warnings: the result is usable, but a value looks wrong
    /// (also printed on stderr).
    pub warnings: Vec<String>,
}

/// Settings of the commands.
#[derive(Debug, Clone, Default)]
pub struct CommandParams {
    pub align: AlignParams,
    pub contour: ContourParams,
    pub wear: PhotoWearParams,
}

/// The pair parameters [`photos_command`] uses on a test folder: `params`
/// with the folder's photo hints (top rows, seed), block length, width and
/// density.
pub fn pair_params(t: &TestInputs, params: &CommandParams) -> PairParams {
    let mut cb = params.contour.clone();
    let mut ca = params.contour.clone();
    if let Some(ty) = t.top_y_px {
        cb.top_y_px = Some(ty[0]);
        ca.top_y_px = Some(ty[1]);
    }
    if let Some(s) = t.seed_px {
        cb.seed_px = Some(s);
        ca.seed_px = Some(s);
    }
    let wear = PhotoWearParams {
        width_mm: t.width_mm,
        density_g_per_mm3: t.density_g_per_mm3,
        ..params.wear.clone()
    };
    PairParams {
        align: params.align.clone(),
        contour_before: cb,
        contour_after: ca,
        wear,
        length_mm: t.length_mm,
    }
}

/// `treadwear photos TESTDIR --out DIR`: writes `photos.json`,
/// `before_contour.csv`, `after_contour.csv` (both in the before photo's mm
/// frame), `wear_profile.csv`, `matches.png` (Fig. 10), `overlay.png` and
/// `after_warped.png` (the after photo in the before frame).
pub fn photos_command(
    dir: &Path,
    out: &Path,
    params: &CommandParams,
) -> Result<(PhotosJson, PairResult)> {
    let t = read_test_folder(dir)?;
    let before = read_photo(&t.before)?;
    let after = read_photo(&t.after)?;
    let r = measure_pair(&before, &after, &pair_params(&t, params)).map_err(|e| {
        Error::context(
            format!("{} and {}", t.before.display(), t.after.display()),
            e,
        )
    })?;
    let warnings = campaign_checks(&t, &r)?;
    for w in &warnings {
        eprintln!("warning: {}: {w}", t.dir.display());
    }
    let mut notes = t.notes.clone();
    let w = &r.wear;
    if w.area_mm2 <= 0.0 || w.added_area_mm2 > 0.05 * w.area_mm2.abs() {
        notes.push(format!(
            "the after contour lies below the before bottom over {:.3} mm^2 (signed worn area {:.3} mm^2): \
             stuck material or a shadow in the after contour, or a wrong pair; check overlay.png",
            w.added_area_mm2, w.area_mm2
        ));
    }
    let o = OutDir::new(out)?;
    o.write("before_contour.csv", contour_csv(&r.before_mm))?;
    o.write("after_contour.csv", contour_csv(&r.after_mm))?;
    o.write("wear_profile.csv", profile_csv(&r.wear))?;
    o.write(
        "matches.png",
        png_bytes(
            &align::match_image(&r.gray[0], &r.gray[1], &r.alignment, 2400),
            false,
        )?,
    )?;
    o.write(
        "overlay.png",
        png_bytes(
            &overlay_image(&before, &r.before_px, &r.after_in_before_px, 2000),
            false,
        )?,
    )?;
    let warped = align::warp::warp_rgb_pair(
        &after,
        &r.alignment.pair_map(),
        before.width(),
        before.height(),
    );
    o.write("after_warped.png", png_bytes(&warped, false)?)?;
    let json = PhotosJson {
        mass_loss_mg: r.wear.mass_loss_mg,
        area_mm2: r.wear.area_mm2,
        worn_area_mm2: r.wear.worn_area_mm2,
        added_area_mm2: r.wear.added_area_mm2,
        alignment: AlignmentJson::new(&r.alignment, r.timing.align_s),
        px_per_mm: r.scale.px_per_mm,
        block_length_mm: t.length_mm,
        width_mm: t.width_mm,
        density_g_per_mm3: t.density_g_per_mm3,
        pressure_mpa: t.pressure_mpa,
        velocity_mm_s: t.velocity_mm_s,
        runs: t.runs,
        weighed_mass_loss_mg: t.weighed_mass_loss_mg,
        photo_vs_weighed_percent: t
            .weighed_mass_loss_mg
            .filter(|w| *w > 0.0)
            .map(|w| 100.0 * (r.wear.mass_loss_mg - w) / w),
        timing: r.timing,
        notes,
        warnings,
    };
    o.write_json("photos.json", &json)?;
    o.commit()?;
    Ok((json, r))
}

/// `treadwear align BEFORE AFTER --out DIR`: writes `alignment.json`,
/// `after_warped.png` and `matches.png`. The block is excluded where the
/// contour stage finds it; if it finds none, the whole photo is used (noted
/// in `alignment.json`).
pub fn align_command(
    before_path: &Path,
    after_path: &Path,
    out: &Path,
    params: &CommandParams,
) -> Result<AlignmentJson> {
    let before = read_photo(before_path)?;
    let after = read_photo(after_path)?;
    let mut notes = Vec::new();
    let mut ex = Exclusion::default();
    for (img, list, name) in [
        (&before, &mut ex.before, "before"),
        (&after, &mut ex.after, "after"),
    ] {
        match contour_from_photo(img, &params.contour) {
            Ok(c) => list.push(bbox_rect(c.block_mask_bbox)),
            Err(e) => notes.push(format!(
                "{name}: no block found ({e}); keypoints of the whole photo are used"
            )),
        }
    }
    let (al, gray, wall, _) = align_pair(&before, &after, &ex, &params.align).map_err(|e| {
        Error::context(
            format!("{} and {}", before_path.display(), after_path.display()),
            e,
        )
    })?;
    let o = OutDir::new(out)?;
    let warped =
        align::warp::warp_rgb_pair(&after, &al.pair_map(), before.width(), before.height());
    o.write("after_warped.png", png_bytes(&warped, false)?)?;
    o.write(
        "matches.png",
        png_bytes(&align::match_image(&gray[0], &gray[1], &al, 2400), false)?,
    )?;
    let json = AlignmentJson::new(&al, wall);
    #[derive(Serialize)]
    struct WithNotes<'a> {
        #[serde(flatten)]
        alignment: &'a AlignmentJson,
        notes: Vec<String>,
    }
    o.write_json(
        "alignment.json",
        &WithNotes {
            alignment: &json,
            notes,
        },
    )?;
    o.commit()?;
    Ok(json)
}
