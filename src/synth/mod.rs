//! Synthetic photos and lab data with known ground truth.
//!
//! There are no real lab photos in this project, so every accuracy figure of
//! the photo stages is measured against scenes rendered here: a black rubber
//! block glued under an aluminium mount in front of a dark yellowish board
//! (the paper's Fig. 9a), photographed after pre-conditioning and after a
//! wear test, with the camera moved in between (Section 2.5.1). The truth
//! (outlines in mm and px, transforms, worn area and mass loss) is exact
//! because the outlines are analytic (see [`shape`]).
//!
//! - [`spec`]: what a case is ([`CaseSpec`]) and the benchmark cases.
//! - [`shape`]: analytic pre-conditioned and worn outlines, stuck particles.
//! - [`scene`]: board, ruler, print, marks, mount and glue in scene mm.
//! - [`raster`]: exact area coverage (anti-aliasing) of the outline.
//! - [`nuisance`]: defocus, sensor noise, JPEG.
//! - [`shading`]: the light each pixel receives from the scene, shared by
//!   both imaging chains.
//! - [`render`]: both photos and the [`Truth`]; the standard imaging chain.
//! - [`imaging`], [`optics`], [`sensor`]: a second, physically different
//!   imaging chain (linear light, PSF, lens distortion, tone curve, Bayer
//!   sensor, 4:2:0 JPEG) for the [`holdout`] cases.
//! - [`experiment`]: the synthetic experiment with a known answer: the after
//!   photo drawn from the project's own wear simulation with a declared law.
//! - [`campaign`]: friction and wear characteristics, material file and
//!   validation tests of a sample campaign (`docs/formats.md`).
//! - [`effects`]: campaign-level data with one hidden effect, its truth
//!   only in `truth.json` (issue 13, item 6).
//!
//! The random draws come from the crate's generator, [`crate::rng::Rng`].

pub mod campaign;
pub mod effects;
pub mod experiment;
pub mod holdout;
pub mod imaging;
pub mod noise;
pub mod nuisance;
pub mod optics;
pub mod raster;
pub mod render;
pub mod scene;
pub mod sensor;
pub mod shading;
pub mod shape;
pub mod spec;
pub mod transform;
pub mod truth;

pub use holdout::{cases, find_case, holdout_cases, CaseSet};
pub use imaging::Imaging;
pub use render::{render_pair, render_pair_with_after, SynthPair};
pub use spec::{bench_case, bench_cases, CaseSpec, FIELD_MM};
pub use transform::Mat3;
pub use truth::Truth;
