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

use super::error::{finite, positive, ParamError};
use super::law::Material;
use super::maxwell::{Prony, Viscoelastic};
use super::yeoh::Yeoh;
use crate::error::{Error, Result};
use std::path::{Path, PathBuf};
use toml::Value;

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
            c10: super::yeoh::PAPER_C10,
            c20: super::yeoh::PAPER_C20,
            c30: super::yeoh::PAPER_C30,
            poisson: super::yeoh::PAPER_NU,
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
        let config = |reason: String| Error::Config {
            file: path.to_path_buf(),
            reason,
        };
        let root: toml::Table = text
            .parse()
            .map_err(|e: toml::de::Error| config(e.to_string()))?;
        let (table, prefix) = match root.get("material") {
            Some(Value::Table(t)) => (t.clone(), "material."),
            Some(_) => return Err(config("`material` must be a table".into())),
            None => (root.clone(), ""),
        };
        let wrap = |e: ParamError| {
            config(format!(
                "{}: {}",
                ParamError {
                    key: format!("{prefix}{}", e.key),
                    ..e.clone()
                },
                "fix the value in the material file"
            ))
        };
        let allowed_top = ["yeoh", "maxwell", "density_g_per_mm3", "file"];
        for k in table.keys() {
            if !allowed_top.contains(&k.as_str()) {
                return Err(config(format!(
                    "unknown key `{prefix}{k}` (expected yeoh, maxwell, density_g_per_mm3)"
                )));
            }
        }
        let yeoh_t = match table.get("yeoh") {
            Some(Value::Table(t)) => t,
            Some(_) => return Err(config(format!("`{prefix}yeoh` must be a table"))),
            None => return Err(config(format!("missing table [{prefix}yeoh]"))),
        };
        check_keys(
            yeoh_t,
            &["c10", "c20", "c30", "poisson"],
            &format!("{prefix}yeoh"),
        )
        .map_err(config)?;
        let num = |t: &toml::Table, key: &str, default: Option<f64>, full: String| -> Result<f64> {
            match t.get(key) {
                Some(Value::Float(v)) => Ok(*v),
                Some(Value::Integer(v)) => Ok(*v as f64),
                Some(v) => Err(config(format!("`{full}` = {v}: must be a number"))),
                None => default.ok_or_else(|| config(format!("missing key `{full}`"))),
            }
        };
        let yeoh = YeohParams {
            c10: num(yeoh_t, "c10", None, format!("{prefix}yeoh.c10"))?,
            c20: num(yeoh_t, "c20", Some(0.0), format!("{prefix}yeoh.c20"))?,
            c30: num(yeoh_t, "c30", Some(0.0), format!("{prefix}yeoh.c30"))?,
            poisson: num(
                yeoh_t,
                "poisson",
                Some(0.49),
                format!("{prefix}yeoh.poisson"),
            )?,
        };
        let maxwell = match table.get("maxwell") {
            None => None,
            Some(Value::Table(t)) => {
                check_keys(
                    t,
                    &["gamma", "tau_s", "fit_frequency_hz", "fit_weights"],
                    &format!("{prefix}maxwell"),
                )
                .map_err(config)?;
                let arr = |key: &str| -> Result<Vec<f64>> {
                    let full = format!("{prefix}maxwell.{key}");
                    match t.get(key) {
                        Some(Value::Array(a)) => a
                            .iter()
                            .enumerate()
                            .map(|(i, v)| match v {
                                Value::Float(x) => Ok(*x),
                                Value::Integer(x) => Ok(*x as f64),
                                _ => Err(config(format!("`{full}[{i}]` = {v}: must be a number"))),
                            })
                            .collect(),
                        Some(v) => Err(config(format!(
                            "`{full}` = {v}: must be an array of numbers"
                        ))),
                        None => Err(config(format!("missing key `{full}`"))),
                    }
                };
                let gamma = arr("gamma")?;
                let tau = arr("tau_s")?;
                if gamma.is_empty() {
                    return Err(config(format!(
                        "`{prefix}maxwell.gamma` is empty: give at least one branch or drop [maxwell]"
                    )));
                }
                Some(Prony::new(gamma, tau).map_err(wrap)?)
            }
            Some(_) => return Err(config(format!("`{prefix}maxwell` must be a table"))),
        };
        let density_g_per_mm3 = match table.get("density_g_per_mm3") {
            None => None,
            Some(_) => Some(num(
                &table,
                "density_g_per_mm3",
                None,
                format!("{prefix}density_g_per_mm3"),
            )?),
        };
        let mut m = MaterialFile {
            path: path.to_path_buf(),
            yeoh,
            maxwell,
            density_g_per_mm3,
        };
        m.validate().map_err(wrap)?;
        m.path = path.to_path_buf();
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

fn check_keys(t: &toml::Table, allowed: &[&str], table: &str) -> std::result::Result<(), String> {
    for k in t.keys() {
        if !allowed.contains(&k.as_str()) {
            return Err(format!(
                "unknown key `{table}.{k}` (expected one of: {})",
                allowed.join(", ")
            ));
        }
    }
    Ok(())
}
