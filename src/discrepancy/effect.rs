//! The forms an effect may take: a factor f(x) of one covariate x that
//! multiplies the wear law of Eq. 42,
//!   V̇ = k_w Ḋ^a_w f(x),
//! written about a reference x0 (so that f(x0) = 1 and k_w keeps its meaning
//! at x0); in log space each form is linear in its parameters:
//!
//! | form | f(x) | ln f | needs |
//! |---|---|---|---|
//! | power | (x/x0)^b | b ln(x/x0) | x > 0, x0 = geometric mean |
//! | exponential | exp(b (x - x0)) | b (x - x0) | x0 = mean |
//! | log-quadratic | exp(c ln²(x/x0) + b ln(x/x0)) | c ln² + b ln | x > 0, x0 = geometric mean |
//!
//! The log-quadratic form is a bump (c < 0) or a bowl (c > 0) in ln x: a
//! curvature of the law that the power law cannot follow. It equals
//! x^b' exp(c ln² x) up to a constant that k_w takes.

/// The form of an effect.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Form {
    /// (x/x0)^b.
    Power,
    /// exp(b (x - x0)).
    Exponential,
    /// exp(c ln²(x/x0) + b ln(x/x0)).
    LogQuadratic,
}

impl Form {
    /// All forms, in the order they are tried.
    pub const ALL: [Form; 3] = [Form::Power, Form::Exponential, Form::LogQuadratic];

    /// Machine name (`loop.json`, TOML).
    pub fn name(self) -> &'static str {
        match self {
            Form::Power => "power",
            Form::Exponential => "exponential",
            Form::LogQuadratic => "log_quadratic",
        }
    }

    /// The factor as a formula in x, x0, b, c.
    pub fn formula(self) -> &'static str {
        match self {
            Form::Power => "(x/x0)^b",
            Form::Exponential => "exp(b (x - x0))",
            Form::LogQuadratic => "exp(c ln²(x/x0) + b ln(x/x0))",
        }
    }

    /// Whether the form takes the logarithm of x (x must be > 0).
    pub fn needs_positive(self) -> bool {
        !matches!(self, Form::Exponential)
    }

    /// The reference x0 for `values`: the geometric mean for the log forms,
    /// the mean for the exponential.
    pub fn reference(self, values: &[f64]) -> f64 {
        let n = values.len() as f64;
        if self.needs_positive() {
            (values.iter().map(|x| x.ln()).sum::<f64>() / n).exp()
        } else {
            values.iter().sum::<f64>() / n
        }
    }

    /// The columns of ln f in log space, one per parameter (b, then c),
    /// evaluated at `values`.
    pub fn columns(self, x0: f64, values: &[f64]) -> Vec<Vec<f64>> {
        let ln: Vec<f64> = values.iter().map(|x| (x / x0).ln()).collect();
        match self {
            Form::Power => vec![ln],
            Form::Exponential => vec![values.iter().map(|x| x - x0).collect()],
            Form::LogQuadratic => {
                let sq = ln.iter().map(|u| u * u).collect();
                vec![ln, sq]
            }
        }
    }

    /// Parameter names, in the order of [`Form::columns`].
    pub fn param_names(self) -> &'static [&'static str] {
        match self {
            Form::Power | Form::Exponential => &["b"],
            Form::LogQuadratic => &["b", "c"],
        }
    }
}

/// A candidate covariate: a recorded column of wear.csv (by its header
/// name), a test condition or a derived quantity, one value per condition.
#[derive(Debug, Clone, PartialEq)]
pub struct Covariate {
    /// Name (the column header, `pressure_mpa`, `velocity_mm_s`, `mu`,
    /// `frictional_power`).
    pub name: String,
    /// What it is: `recorded`, `condition` or `derived (μ p v)`.
    pub kind: String,
    /// Values, one per condition.
    pub values: Vec<f64>,
}

/// A fitted effect: V̇ = k_w Ḋ^a_w f(x) with f of [`Form`].
#[derive(Debug, Clone, PartialEq)]
pub struct Effect {
    /// The covariate's name.
    pub covariate: String,
    /// The form.
    pub form: Form,
    /// The reference value x0 (f(x0) = 1).
    pub x0: f64,
    /// Parameter b (exponent, rate or linear term in ln(x/x0)).
    pub b: f64,
    /// Parameter c (curvature in ln(x/x0)); 0 for power and exponential.
    pub c: f64,
}

impl Effect {
    /// ln f(x).
    pub fn ln_factor(&self, x: f64) -> f64 {
        match self.form {
            Form::Power => self.b * (x / self.x0).ln(),
            Form::Exponential => self.b * (x - self.x0),
            Form::LogQuadratic => {
                let u = (x / self.x0).ln();
                self.c * u * u + self.b * u
            }
        }
    }

    /// f(x), the factor that multiplies the wear law of Eq. 42.
    pub fn factor(&self, x: f64) -> f64 {
        self.ln_factor(x).exp()
    }

    /// The effect's parameters by name (x0, b and, for the log-quadratic
    /// form, c).
    pub fn params(&self) -> Vec<(&'static str, f64)> {
        let mut p = vec![("x0", self.x0), ("b", self.b)];
        if self.form == Form::LogQuadratic {
            p.push(("c", self.c));
        }
        p
    }

    /// A short description, e.g. `temperature_rise_c: exp(b (x - x0)), b = 0.027, x0 = 13.1`.
    pub fn describe(&self) -> String {
        let p: Vec<String> = self
            .params()
            .iter()
            .map(|(k, v)| format!("{k} = {}", sig(*v)))
            .collect();
        format!(
            "{}: {}, {}",
            self.covariate,
            self.form.formula(),
            p.join(", ")
        )
    }
}

/// Four significant digits.
pub(crate) fn sig(v: f64) -> String {
    if v == 0.0 || (1e-3..1e5).contains(&v.abs()) {
        let d = (3 - v.abs().log10().floor() as i32).clamp(0, 8) as usize;
        format!("{v:.d$}")
    } else {
        format!("{v:.3e}")
    }
}
