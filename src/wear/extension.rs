//! Wear-law extensions: a factor f(x) of one covariate x that multiplies
//! the wear law of Eq. 42,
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

/// The covariate of the run history: the cumulative abrasive distance
/// (mm). At campaign level it is the distance over which a condition's mass
/// loss was weighed (wear.csv `sliding_distance_mm`); in a wear test it grows
/// run by run ([`history_run_factors`]).
pub const SLIDING_DISTANCE: &str = "sliding_distance_mm";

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

    /// The form of a machine name ([`Form::name`]).
    pub fn parse(name: &str) -> Option<Form> {
        Form::ALL.into_iter().find(|f| f.name() == name)
    }

    /// Parameter names, in the order of [`Form::columns`].
    pub fn param_names(self) -> &'static [&'static str] {
        match self {
            Form::Power | Form::Exponential => &["b"],
            Form::LogQuadratic => &["b", "c"],
        }
    }
}

/// One extension of the law: V̇ = k_w Ḋ^a_w f(x) with f of [`Form`]
/// (`[[wear.extension]]` of a `[wear]` file; the effects the discrepancy
/// loop selects, `crate::discrepancy::Effect`).
#[derive(Debug, Clone, PartialEq)]
pub struct Extension {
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

impl Extension {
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

impl Extension {
    /// Check the parameters: x0, b, c finite, x0 > 0 for the forms that take
    /// ln x, c = 0 unless the form is log-quadratic. The reason on failure.
    pub fn check(&self) -> Result<(), String> {
        for (k, v) in [("x0", self.x0), ("b", self.b), ("c", self.c)] {
            if !v.is_finite() {
                return Err(format!("{k} = {v} must be a finite number"));
            }
        }
        if self.form.needs_positive() && self.x0 <= 0.0 {
            return Err(format!(
                "x0 = {} must be > 0 for the form {} (it takes ln(x/x0))",
                self.x0,
                self.form.name()
            ));
        }
        if self.form != Form::LogQuadratic && self.c != 0.0 {
            return Err(format!(
                "c = {} is a parameter of the form log_quadratic only, not of {}",
                self.c,
                self.form.name()
            ));
        }
        Ok(())
    }

    /// f(x) at a value of the covariate, or why it cannot be evaluated
    /// (x ≤ 0 for a form that takes ln x, or a factor that is not finite).
    pub fn factor_at(&self, x: f64) -> Result<f64, String> {
        if !x.is_finite() || (self.form.needs_positive() && x <= 0.0) {
            return Err(format!(
                "{} = {x} cannot be used in {} (needs a finite value{})",
                self.covariate,
                self.form.formula(),
                if self.form.needs_positive() {
                    " > 0"
                } else {
                    ""
                }
            ));
        }
        let f = self.factor(x);
        if f.is_finite() && f > 0.0 {
            Ok(f)
        } else {
            Err(format!(
                "f({} = {x}) = {f} is not a finite positive factor",
                self.covariate
            ))
        }
    }
}

/// The factor of each run of a wear test on k_w from extensions of the run
/// history ([`SLIDING_DISTANCE`]).
///
/// At campaign level f(L) multiplies the *mean* wear rate over the distance
/// L over which the mass loss was weighed, i.e. the cumulative volume is
/// V(L) = V_base(L) f(L) with V_base ∝ L. A test sliding `track_mm` per run
/// has s_i = i · track_mm after run i, so run i gets the factor
///
///   g_i = (s_i f(s_i) - s_{i-1} f(s_{i-1})) / (s_i - s_{i-1}),  s_0 f(s_0) = 0,
///
/// and the simulated cumulative mass after run i is the baseline's times
/// f(s_i), exactly, whatever the form (for a baseline whose rate is
/// constant over the runs; the FE rate changes a little as the block
/// wears). Several history extensions multiply. An error when a g_i is not
/// finite and > 0 (the cumulative wear would decrease).
pub fn history_run_factors(
    extensions: &[&Extension],
    track_mm: f64,
    runs: usize,
) -> Result<Vec<f64>, String> {
    let cum = |i: usize| -> Result<f64, String> {
        if i == 0 {
            return Ok(0.0);
        }
        let s = i as f64 * track_mm;
        let mut f = 1.0;
        for e in extensions {
            f *= e.factor_at(s)?;
        }
        Ok(s * f)
    };
    let mut g = Vec::with_capacity(runs);
    let mut prev = 0.0;
    for i in 1..=runs {
        let c = cum(i)?;
        let gi = (c - prev) / track_mm;
        if !(gi.is_finite() && gi > 0.0) {
            return Err(format!(
                "the history factor of run {i} is {gi}: the cumulative wear of the extension would not increase over the run"
            ));
        }
        g.push(gi);
        prev = c;
    }
    Ok(g)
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
