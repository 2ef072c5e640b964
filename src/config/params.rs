//! Stage parameter files (`--params FILE.toml`): the settings of the photo,
//! mesh, solver and wear stages, each table optional, every key optional
//! (a key left out keeps the stage's default; a command-line flag overrides
//! the file). Unknown tables and keys are errors naming the file and line.
//!
//! ```toml
//! [photo]                    # photo -> contour (Section 2.5.1)
//! method = "robust"          # "robust" or "paper"
//! blue_min = 0.85            # paper chain: minimal blue after inversion, 0..1
//! flood_tolerance = 0.01     # paper chain: flood-fill tolerance, 0..1
//! gaussian_sigma = 0.9       # paper chain: Gaussian sigma, px, > 0
//! contour_level = 0.9        # paper chain: marching-squares level, 0..1
//!
//! [mesh]                     # contour -> structured quad mesh
//! nx = 25                    # elements along the contact surface, 1..=2000
//! ny = 9                     # elements along each side, 1..=2000
//! smoothing_mm2 = 0.01       # B-spline smoothing budget, mm^2, > 0
//! min_scaled_jacobian = 0.2  # acceptance limit, (0, 1]
//!
//! [solver]                   # FE solver (Section 3.3.1)
//! friction = "bilinear:0.05" # bilinear:G_CRIT_MM (Eq. 45) or tanh:EPS_MM_S (Eq. 46)
//! penalty_mpa_per_mm = 1e4   # normal penalty of the augmented Lagrangian, > 0
//! gap_tol_mm = 1e-4          # admissible penetration, mm, > 0
//! tol_residual = 1e-8        # residual tolerance relative to the force scale, > 0
//! max_newton = 16            # Newton iterations per solve, >= 1
//! max_augmentations = 30     # Uzawa augmentations per increment, >= 1
//! min_increment = 1e-7       # smallest increment / step duration, (0, 1]
//! max_increment = 1.0        # largest increment / step duration, (0, 1]
//!
//! [wear]                     # wear law V̇ = k_w Ḋ^a_w (Eq. 42, Table 3)
//! k_w = 3.857e-4             # > 0
//! a_w = 1.0                  # > 0
//! basis = "block"            # whole-block quantities (Eq. 59)
//!
//! [[wear.extension]]         # optional, repeatable: V̇ = k_w Ḋ^a_w Π f_j(x_j)
//! covariate = "temperature_rise_c"  # a column of wear.csv / friction.csv, a test
//!                            # condition (pressure_mpa, velocity_mm_s), mu,
//!                            # frictional_power or sliding_distance_mm
//! form = "exponential"       # power | exponential | log_quadratic
//! x0 = 13.1                  # reference value, f(x0) = 1
//! b = 0.027                  # exponent / rate / linear term in ln(x/x0)
//! # c = -0.1                 # curvature in ln(x/x0), log_quadratic only
//! ```
//!
//! `treadwear loop` writes `wear_extended.toml` in this form; the `wear`
//! stage evaluates each factor at the test's condition
//! (`crate::pipeline::wear`).

use super::campaign::Doc;
use super::error::ConfigError;
use super::toml_doc::parse_toml;
use crate::error::Result;
use crate::fe::FrictionLaw;
use crate::mesh::MeshParams;
use crate::photo::{ContourParams, Method};
use serde::Deserialize;
use std::path::Path;

/// Most elements of a structured mesh along one direction (`nx` along the
/// contact surface, `ny` along each side), for `[mesh]` of a `--params`
/// file and `--nx` / `--ny` of every command: 2000 segments on a 30 mm block
/// are 15 µm elements, below the photo's 40 µm pixel; 2000 x 2000 quads are
/// 4e6 elements, far beyond what the wear test solves in a useful time (the
/// paper's mesh is 25 x 9).
pub const MAX_MESH_SEGMENTS: usize = 2000;

/// A parameter file: one optional table per stage.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StageParams {
    /// `[photo]`.
    #[serde(default)]
    pub photo: PhotoTable,
    /// `[mesh]`.
    #[serde(default)]
    pub mesh: MeshTable,
    /// `[solver]`.
    #[serde(default)]
    pub solver: SolverTable,
    /// `[wear]`.
    pub wear: Option<WearLawTable>,
}

/// Contour chain as written in `[photo] method`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum MethodName {
    /// The adaptive sub-pixel chain.
    Robust,
    /// The literal chain of Section 2.5.1.
    Paper,
}

/// `[photo]`: settings of the photo -> contour stage.
#[derive(Debug, Clone, Copy, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PhotoTable {
    pub method: Option<MethodName>,
    pub blue_min: Option<f32>,
    pub flood_tolerance: Option<f32>,
    pub gaussian_sigma: Option<f32>,
    pub contour_level: Option<f32>,
}

/// `[mesh]`: settings of the contour -> mesh stage.
#[derive(Debug, Clone, Copy, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeshTable {
    pub nx: Option<usize>,
    pub ny: Option<usize>,
    pub smoothing_mm2: Option<f64>,
    pub min_scaled_jacobian: Option<f64>,
}

/// `[solver]`: settings of the FE solver.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SolverTable {
    pub friction: Option<String>,
    pub penalty_mpa_per_mm: Option<f64>,
    pub gap_tol_mm: Option<f64>,
    pub tol_residual: Option<f64>,
    pub max_newton: Option<usize>,
    pub max_augmentations: Option<usize>,
    pub min_increment: Option<f64>,
    pub max_increment: Option<f64>,
}

/// What the quantities of the wear law refer to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum WearBasis {
    /// Whole-block quantities: Ḋ = μ p A v with A = length x width (Eq. 59).
    Block,
}

/// `[[wear.extension]]`: one factor f(x) on the law
/// ([`crate::wear::Extension`]).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExtensionTable {
    /// Covariate name.
    pub covariate: String,
    /// `power`, `exponential` or `log_quadratic`.
    pub form: String,
    /// Reference value x0.
    pub x0: f64,
    /// Parameter b.
    pub b: f64,
    /// Parameter c (log_quadratic only).
    pub c: Option<f64>,
}

impl ExtensionTable {
    fn extension_with(&self, form: crate::wear::Form) -> crate::wear::Extension {
        crate::wear::Extension {
            covariate: self.covariate.clone(),
            form,
            x0: self.x0,
            b: self.b,
            c: self.c.unwrap_or(0.0),
        }
    }

    /// The extension (validated when the file was read).
    pub fn extension(&self) -> crate::wear::Extension {
        crate::wear::Extension {
            covariate: self.covariate.clone(),
            form: crate::wear::Form::parse(&self.form).expect("validated when read"),
            x0: self.x0,
            b: self.b,
            c: self.c.unwrap_or(0.0),
        }
    }
}

/// `[wear]`: the wear law V̇ = k_w Ḋ^a_w (Eq. 42).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WearLawTable {
    /// k_w (> 0).
    pub k_w: f64,
    /// a_w (> 0; 1 for the linear law).
    pub a_w: f64,
    /// What Ḋ and V̇ refer to.
    pub basis: WearBasis,
    /// Factors on the law, `[[wear.extension]]` (none: the power law).
    #[serde(default)]
    pub extension: Vec<ExtensionTable>,
}

impl StageParams {
    /// Read and validate a parameter file.
    pub fn read(path: &Path) -> Result<StageParams> {
        let text = crate::io::read_text(path)?;
        Self::parse(&text, path)
    }

    /// Parse and validate parameter-file text; `file` names it in errors.
    pub fn parse(text: &str, file: &Path) -> Result<StageParams> {
        let p: StageParams = parse_toml(text, file)?;
        let doc = Doc { file, text };
        let unit = |key: &str, v: Option<f32>| -> Result<()> {
            match v {
                Some(x) if !(0.0..=1.0).contains(&x) => {
                    Err(doc.value(key, x, "must lie in [0, 1]").into())
                }
                _ => Ok(()),
            }
        };
        unit("photo.blue_min", p.photo.blue_min)?;
        unit("photo.flood_tolerance", p.photo.flood_tolerance)?;
        unit("photo.contour_level", p.photo.contour_level)?;
        let sigma = p.photo.gaussian_sigma.map(f64::from);
        doc.optional("photo.gaussian_sigma", sigma)?;
        for (key, v) in [("mesh.nx", p.mesh.nx), ("mesh.ny", p.mesh.ny)] {
            match v {
                Some(0) => return Err(doc.value(key, 0, "must be at least 1").into()),
                Some(n) if n > MAX_MESH_SEGMENTS => {
                    let reason = format!(
                        "more than {MAX_MESH_SEGMENTS} elements along one direction \
                         (the largest a mesh may have; the paper's mesh is 25 x 9): give 1..={MAX_MESH_SEGMENTS}"
                    );
                    return Err(doc.value(key, n, reason).into());
                }
                _ => {}
            }
        }
        doc.optional("mesh.smoothing_mm2", p.mesh.smoothing_mm2)?;
        if let Some(j) = p.mesh.min_scaled_jacobian {
            if !(j > 0.0 && j <= 1.0) {
                let e = doc.value("mesh.min_scaled_jacobian", j, "must lie in (0, 1]");
                return Err(e.into());
            }
        }
        p.solver.check(&doc)?;
        if let Some(w) = &p.wear {
            doc.positive("wear.k_w", w.k_w)?;
            doc.positive("wear.a_w", w.a_w)?;
            for (i, e) in w.extension.iter().enumerate() {
                let key = format!("wear.extension[{}]", i + 1);
                let Some(form) = crate::wear::Form::parse(&e.form) else {
                    let names: Vec<&str> =
                        crate::wear::Form::ALL.iter().map(|f| f.name()).collect();
                    return Err(doc
                        .value(
                            &format!("{key}.form"),
                            &e.form,
                            format!("must be one of {}", names.join(", ")),
                        )
                        .into());
                };
                if e.covariate.trim().is_empty() {
                    return Err(doc
                        .value(&format!("{key}.covariate"), "\"\"", "must name a covariate")
                        .into());
                }
                e.extension_with(form)
                    .check()
                    .map_err(|reason| doc.value(&key, &e.covariate, reason))?;
            }
        }
        Ok(p)
    }
}

/// Read the wear law of a parameter file (`treadwear fit wear --out DIR`
/// writes `DIR/wear.toml`; `treadwear wear --wear FILE.toml` reads it): the
/// whole file is validated as a [`StageParams`] file and must hold `[wear]`.
pub fn read_wear_law(path: &Path) -> Result<WearLawTable> {
    StageParams::read(path)?.wear.ok_or_else(|| {
        ConfigError::MissingKey {
            file: path.to_path_buf(),
            key: "[wear]".into(),
        }
        .into()
    })
}

impl WearLawTable {
    /// The `[wear]` table as TOML text that [`read_wear_law`] reads back
    /// exactly: the numbers are written in Rust's shortest round-trip form.
    pub fn to_toml(&self) -> String {
        let basis = match self.basis {
            WearBasis::Block => "block",
        };
        let mut s = format!(
            "[wear]              # wear law V̇ = k_w Ḋ^a_w (Eq. 42)\n\
             k_w = {:?}\n\
             a_w = {:?}\n\
             basis = \"{basis}\"     # whole-block quantities (Eq. 59-60)\n",
            self.k_w, self.a_w
        );
        for e in &self.extension {
            let form = crate::wear::Form::parse(&e.form).map_or("", |f| f.formula());
            s.push_str(&format!(
                "\n[[wear.extension]]  # V̇ times f(x) = {form}\ncovariate = \"{}\"\nform = \"{}\"\nx0 = {:?}\nb = {:?}\n",
                e.covariate, e.form, e.x0, e.b
            ));
            if let Some(c) = e.c {
                s.push_str(&format!("c = {c:?}\n"));
            }
        }
        s
    }
}

impl SolverTable {
    fn check(&self, doc: &Doc) -> Result<()> {
        if let Some(f) = &self.friction {
            parse_friction(f).map_err(|reason| doc.value("solver.friction", f, reason))?;
        }
        doc.optional("solver.penalty_mpa_per_mm", self.penalty_mpa_per_mm)?;
        doc.optional("solver.gap_tol_mm", self.gap_tol_mm)?;
        doc.optional("solver.tol_residual", self.tol_residual)?;
        for (key, v) in [
            ("solver.max_newton", self.max_newton),
            ("solver.max_augmentations", self.max_augmentations),
        ] {
            if v == Some(0) {
                return Err(doc.value(key, 0, "must be at least 1").into());
            }
        }
        for (key, v) in [
            ("solver.min_increment", self.min_increment),
            ("solver.max_increment", self.max_increment),
        ] {
            if let Some(x) = v {
                if !(x > 0.0 && x <= 1.0) {
                    return Err(doc.value(key, x, "must lie in (0, 1]").into());
                }
            }
        }
        Ok(())
    }

    /// Apply the keys that are set to the solver's parameters.
    pub fn apply(&self, p: &mut crate::fe::Params) {
        if let Some(f) = &self.friction {
            p.friction = parse_friction(f).expect("validated when read");
        }
        set(&mut p.penalty_mpa_per_mm, self.penalty_mpa_per_mm);
        set(&mut p.gap_tol_mm, self.gap_tol_mm);
        set(&mut p.tol_residual, self.tol_residual);
        set(&mut p.max_newton, self.max_newton);
        set(&mut p.max_augmentations, self.max_augmentations);
        set(&mut p.min_increment, self.min_increment);
        set(&mut p.max_increment, self.max_increment);
    }
}

impl PhotoTable {
    /// Apply the keys that are set to the contour stage's parameters.
    pub fn apply(&self, p: &mut ContourParams) {
        if let Some(m) = self.method {
            p.method = match m {
                MethodName::Robust => Method::Robust,
                MethodName::Paper => Method::Paper,
            };
        }
        set(&mut p.blue_min, self.blue_min);
        set(&mut p.flood_tolerance, self.flood_tolerance);
        set(&mut p.gaussian_sigma, self.gaussian_sigma);
        set(&mut p.contour_level, self.contour_level);
    }
}

impl MeshTable {
    /// Apply the keys that are set to the mesh stage's parameters.
    pub fn apply(&self, p: &mut MeshParams) {
        set(&mut p.seed.nx, self.nx);
        set(&mut p.seed.ny, self.ny);
        if self.smoothing_mm2.is_some() {
            p.smoothing.smoothing = self.smoothing_mm2;
        }
        set(
            &mut p.structured.quality.min_scaled_jacobian,
            self.min_scaled_jacobian,
        );
    }
}

fn set<T: Copy>(target: &mut T, v: Option<T>) {
    if let Some(v) = v {
        *target = v;
    }
}

/// Parse a friction regularisation `bilinear:G_CRIT_MM` (Eq. 45) or
/// `tanh:EPS_MM_S` (Eq. 46); the error says what is wrong.
pub fn parse_friction(s: &str) -> std::result::Result<FrictionLaw, String> {
    let expected = "expected bilinear:G_CRIT_MM or tanh:EPS_MM_S";
    let (k, v) = s.split_once(':').ok_or(expected)?;
    let x: f64 = v.parse().map_err(|_| "the parameter is not a number")?;
    if !(x > 0.0 && x.is_finite()) {
        return Err("the parameter must be positive".into());
    }
    match k {
        "bilinear" => Ok(FrictionLaw::Bilinear { g_crit_mm: x }),
        "tanh" => Ok(FrictionLaw::Tanh { eps_mm_s: x }),
        _ => Err(expected.into()),
    }
}
