//! `material.toml`: the rubber parameters, read with validation.
//!
//! Layout (the `[material.*]` nesting of `parameters.toml` is accepted too):
//!
//! ```toml
//! density_g_per_mm3 = 1.12e-3   # optional, g/mm^3, > 0
//!
//! [yeoh]                        # long-term (equilibrium) response, Table 1
//! c10 = 0.57935                 # MPa, > 0 (required)
//! c20 = -0.04953                # MPa, finite (default 0)
//! c30 = 0.02483                 # MPa, finite (default 0)
//! poisson = 0.49                # Eq. 19, in (-1, 0.5) (default 0.49)
//!
//! [maxwell]                     # optional; without it: purely hyperelastic
//! gamma = [0.02301, ...]        # gamma_k = E_k / E0, each > 0, sum < 1
//! tau_s = [8.01352e2, ...]      # s, > 0, strictly descending, same length
//! ```
//!
//! `maxwell.fit_frequency_hz` and `maxwell.fit_weights` (as in
//! `parameters.toml`) are accepted and ignored. Unknown keys in `[yeoh]`,
//! `[maxwell]` (and at the top level of the flat layout) are errors, so a
//! misspelt key is not silently replaced by its default.

use super::error::ConfigError;
use super::toml_doc::{key_line, parse_table, parse_toml};
use crate::error::Result;
use crate::material::{finite, positive, Material, ParamError, Prony, Viscoelastic, Yeoh};
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// Yeoh parameters as written in `[yeoh]` (long-term response).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct YeohParams {
    /// C10 in MPa.
    pub c10: f64,
    /// C20 in MPa.
    pub c20: f64,
    /// C30 in MPa.
    pub c30: f64,
    /// Poisson's ratio ν of Eq. 19.
    pub poisson: f64,
}

impl Default for YeohParams {
    /// Table 1 and ν = 0.49.
    fn default() -> Self {
        YeohParams {
            c10: crate::material::PAPER_C10,
            c20: crate::material::PAPER_C20,
            c30: crate::material::PAPER_C30,
            poisson: crate::material::PAPER_NU,
        }
    }
}

/// A validated material file.
#[derive(Debug, Clone, PartialEq)]
pub struct MaterialFile {
    /// File it was read from (empty for built values).
    pub path: PathBuf,
    /// `[yeoh]`.
    pub yeoh: YeohParams,
    /// `[maxwell]`, if present.
    pub maxwell: Option<Prony>,
    /// `density_g_per_mm3`, if present.
    pub density_g_per_mm3: Option<f64>,
}

impl MaterialFile {
    /// Validated material from values (no file).
    pub fn new(
        yeoh: YeohParams,
        maxwell: Option<Prony>,
        density_g_per_mm3: Option<f64>,
    ) -> std::result::Result<Self, ParamError> {
        let m = MaterialFile {
            path: PathBuf::new(),
            yeoh,
            maxwell,
            density_g_per_mm3,
        };
        m.validate()?;
        Ok(m)
    }

    /// The paper's rubber (Tables 1-2, ν = 0.49, density of Section 3.2).
    pub fn paper() -> Self {
        MaterialFile::new(YeohParams::default(), Some(Prony::paper()), Some(1.12e-3))
            .expect("paper values are valid")
    }

    fn validate(&self) -> std::result::Result<(), ParamError> {
        self.build_checked().map(|_| ())?;
        if let Some(d) = self.density_g_per_mm3 {
            positive("density_g_per_mm3", d)?;
        }
        Ok(())
    }

    /// Read and validate `path`.
    pub fn read(path: &Path) -> Result<Self> {
        let text = crate::io::read_text(path)?;
        Self::parse(&text, path)
    }

    /// Parse and validate TOML text; `path` names the file in errors.
    pub fn parse(text: &str, path: &Path) -> Result<Self> {
        let root = parse_table(text, path)?;
        let (raw, prefix) = if root.contains_key("material") {
            (parse_toml::<NestedToml>(text, path)?.material, "material.")
        } else {
            (parse_toml::<MaterialToml>(text, path)?, "")
        };
        let missing = |key: &str| ConfigError::MissingKey {
            file: path.to_path_buf(),
            key: format!("{prefix}{key}"),
        };
        let y = raw.yeoh.ok_or_else(|| missing("yeoh"))?;
        let yeoh = YeohParams {
            c10: y.c10.ok_or_else(|| missing("yeoh.c10"))?,
            c20: y.c20.unwrap_or(0.0),
            c30: y.c30.unwrap_or(0.0),
            poisson: y.poisson.unwrap_or(crate::material::PAPER_NU),
        };
        let wrap = |e: ParamError| {
            let key = format!("{prefix}{}", e.key);
            crate::Error::from(ConfigError::Value {
                file: path.to_path_buf(),
                line: key_line(text, &key),
                key,
                value: e.value,
                reason: format!("{}; fix the value in the material file", e.reason),
            })
        };
        let maxwell = match raw.maxwell {
            None => None,
            Some(m) => {
                let gamma = m.gamma.ok_or_else(|| missing("maxwell.gamma"))?;
                let tau = m.tau_s.ok_or_else(|| missing("maxwell.tau_s"))?;
                if gamma.is_empty() {
                    return Err(wrap(ParamError::new(
                        "maxwell.gamma",
                        "[]",
                        "is empty: give at least one branch or drop [maxwell]",
                    )));
                }
                Some(Prony::new(gamma, tau).map_err(wrap)?)
            }
        };
        let m = MaterialFile {
            path: path.to_path_buf(),
            yeoh,
            maxwell,
            density_g_per_mm3: raw.density_g_per_mm3,
        };
        m.validate().map_err(wrap)?;
        Ok(m)
    }

    fn build_checked(&self) -> std::result::Result<Box<dyn Material>, ParamError> {
        let y = &self.yeoh;
        finite("yeoh.c20", y.c20)?;
        finite("yeoh.c30", y.c30)?;
        Ok(match &self.maxwell {
            None => Box::new(Yeoh::from_poisson(y.c10, y.c20, y.c30, y.poisson, 1.0)?),
            Some(p) => Box::new(Viscoelastic::new(
                y.c10,
                y.c20,
                y.c30,
                y.poisson,
                p.clone(),
            )?),
        })
    }

    /// The Gauss-point law: [`Viscoelastic`] with `[maxwell]`, otherwise the
    /// hyperelastic long-term [`Yeoh`] with κ0 from Eq. 19 at γ∞ = 1.
    pub fn build(&self) -> Box<dyn Material> {
        self.build_checked().expect("validated at construction")
    }

    /// The material as `material.toml` text (flat layout). Numbers are
    /// written in Rust's shortest round-trip form, so `parse(to_toml())`
    /// gives back the same values.
    pub fn to_toml(&self) -> String {
        let mut s = String::new();
        if let Some(d) = self.density_g_per_mm3 {
            s += &format!("density_g_per_mm3 = {d:e}\n\n");
        }
        s += &yeoh_toml(&self.yeoh);
        if let Some(p) = &self.maxwell {
            s += "\n";
            s += &prony_toml(p);
        }
        s
    }
}

/// `[yeoh]` table text.
pub fn yeoh_toml(y: &YeohParams) -> String {
    format!(
        "[yeoh]\nc10 = {:?}\nc20 = {:?}\nc30 = {:?}\npoisson = {:?}\n",
        y.c10, y.c20, y.c30, y.poisson
    )
}

/// `[maxwell]` table text.
pub fn prony_toml(p: &Prony) -> String {
    let list = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{x:e}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    format!(
        "[maxwell]\ngamma = [{}]\ntau_s = [{}]\n",
        list(p.gamma()),
        list(p.tau())
    )
}

/// The material keys as written (flat layout, or under `[material]`).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct MaterialToml {
    yeoh: Option<YeohToml>,
    maxwell: Option<MaxwellToml>,
    density_g_per_mm3: Option<f64>,
}

/// The `[material.*]` nesting of `parameters.toml`: other tables are not
/// the material's and are left alone.
#[derive(Debug, Deserialize)]
struct NestedToml {
    material: MaterialToml,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct YeohToml {
    c10: Option<f64>,
    c20: Option<f64>,
    c30: Option<f64>,
    poisson: Option<f64>,
}

/// `[maxwell]`; `fit_frequency_hz` and `fit_weights` (the fit settings of
/// `parameters.toml`) are accepted and not used.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct MaxwellToml {
    gamma: Option<Vec<f64>>,
    tau_s: Option<Vec<f64>>,
    #[serde(rename = "fit_frequency_hz")]
    _fit_frequency_hz: Option<toml::Value>,
    #[serde(rename = "fit_weights")]
    _fit_weights: Option<toml::Value>,
}
