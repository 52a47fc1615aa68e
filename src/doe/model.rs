//! Response equations in coded units and the model file of docs/cli-and-files.md.
//!
//! `y = c0 + Σ ci·xi + Σ cij·xi·xj + Σ cii·xi²` (any product of distinct
//! factors is accepted, and pure quadratic terms `NAME^2`): a polynomial in
//! the coded factors, multilinear unless it has quadratic terms.

use super::factor::Factor;
pub use super::term::Term;
use super::word::Word;
use crate::config::ConfigError;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Raw model file as written on disk (docs/cli-and-files.md). Unknown keys are rejected.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelFile {
    pub factors: Vec<ModelFactor>,
    pub responses: Vec<ResponseEntry>,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelFactor {
    pub name: String,
    pub low: f64,
    pub high: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub unit: Option<String>,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ResponseEntry {
    pub name: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub unit: Option<String>,
    /// Term name (`"1"`, `"Young"`, `"Young*mu"`) → coefficient, coded units.
    pub terms: serde_json::Map<String, serde_json::Value>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub quality: Option<Quality>,
    /// How the fit was made (term selection, aliases, effects, plot data);
    /// informational, ignored by `invert`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fit: Option<serde_json::Value>,
}

/// Quality figures of a fitted response (docs/doe.md).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Quality {
    pub r2: Option<f64>,
    pub adj_r2: Option<f64>,
    /// In-sample mean |ŷ − y|/|y| (the study's figure).
    pub relative_prediction_error: Option<f64>,
    /// `{df, ss, sd}` of repeated runs (replicates, centre points).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pure_error: Option<super::noise::PureError>,
    /// `{df, ss, f, p}`: the lack-of-fit F-test against pure error.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lack_of_fit: Option<super::noise::LackOfFit>,
    /// Σ of squared leave-one-out residuals.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub press: Option<f64>,
    /// Mean |leave-one-out residual|/|y|: each run predicted without itself.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub prediction_error_loo: Option<f64>,
    /// The noise behind the coefficients' errors: `{source, sd, df}`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub noise: Option<super::noise::Noise>,
    /// Sampling covariance of the coefficients, s²·(XᵀX)⁻¹.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub covariance: Option<Covariance>,
}

/// A covariance matrix over named coefficients (`"1"` the intercept).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Covariance {
    pub terms: Vec<String>,
    /// Row-major, `terms.len()` × `terms.len()`.
    pub matrix: Vec<Vec<f64>>,
}

/// One validated response equation.
#[derive(Debug, Clone, PartialEq)]
pub struct Equation {
    pub name: String,
    pub unit: Option<String>,
    pub intercept: f64,
    /// Non-intercept terms → coefficient.
    pub terms: Vec<(Term, f64)>,
    /// What the fit knows about this equation's noise (nothing for a
    /// hand-written equation).
    pub noise: EquationNoise,
}

/// The noise of a fitted equation, from the model file's `quality`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct EquationNoise {
    /// Covariance of `[intercept, terms…]` in the equation's term order.
    pub covariance: Option<Vec<Vec<f64>>>,
    /// SD of one simulated response about the equation (`quality.noise.sd`,
    /// in the response's unit).
    pub sd: Option<f64>,
    /// Degrees of freedom of that SD (`quality.noise.df`); `None`: known.
    pub df: Option<usize>,
}

impl Equation {
    /// ŷ(x) at coded factors `x`.
    pub fn eval(&self, x: &[f64]) -> f64 {
        self.intercept + self.terms.iter().map(|(t, c)| c * t.value(x)).sum::<f64>()
    }

    /// ∂ŷ/∂x_i at `x` (coded units): Σ over terms containing i of c·∂term/∂x_i
    /// (Π_{j≠i} x_j for a product, 2·x_i for x_i²).
    pub fn gradient(&self, x: &[f64]) -> Vec<f64> {
        let mut g = vec![0.0; x.len()];
        for &(t, c) in &self.terms {
            for i in t.factors() {
                g[i] += c * t.derivative(i, x);
            }
        }
        g
    }

    /// Has the equation a pure quadratic term?
    pub fn is_quadratic(&self) -> bool {
        self.terms.iter().any(|(t, _)| matches!(t, Term::Square(_)))
    }

    /// Smallest and largest ŷ over the box `bounds` (coded). A multilinear
    /// polynomial is linear in each coordinate separately, so its extremes on
    /// a box are attained at vertices: evaluating the 2^k vertices is exact.
    /// With pure quadratic terms an extreme may lie inside: then a grid of
    /// [`QUADRATIC_GRID_LEVELS`] levels per factor (3 beyond 5 factors) is
    /// searched, which can miss an interior extreme by at most the
    /// equation's change over one grid cell.
    pub fn range_over_box(&self, bounds: &[(f64, f64)]) -> (f64, f64) {
        let k = bounds.len();
        let levels = if !self.is_quadratic() { 2 } else if k <= 5 { QUADRATIC_GRID_LEVELS } else { 3 };
        let mut x = vec![0.0; k];
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for v in 0..levels.pow(k as u32) {
            let mut rest = v;
            for (i, b) in bounds.iter().enumerate() {
                let level = rest % levels;
                rest /= levels;
                x[i] = b.0 + (b.1 - b.0) * level as f64 / (levels - 1) as f64;
            }
            let y = self.eval(&x);
            lo = lo.min(y);
            hi = hi.max(y);
        }
        (lo, hi)
    }
}

/// Levels per factor of [`Equation::range_over_box`]'s grid for quadratic equations.
pub const QUADRATIC_GRID_LEVELS: usize = 11;

/// A validated model: factors with their fitted ranges, and equations.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    pub factors: Vec<Factor>,
    pub units: Vec<Option<String>>,
    pub equations: Vec<Equation>,
}

impl Model {
    pub fn names(&self) -> Vec<String> {
        self.factors.iter().map(|f| f.name.clone()).collect()
    }

    pub fn equation(&self, name: &str) -> Option<&Equation> {
        self.equations.iter().find(|e| e.name == name)
    }

    /// Load and validate a model file.
    pub fn load(path: &Path) -> Result<Model, ConfigError> {
        let raw: ModelFile = crate::config::load_json(path)?;
        Model::from_file(path, &raw)
    }

    /// Validate a raw model file (`path` is for messages).
    pub fn from_file(path: &Path, raw: &ModelFile) -> Result<Model, ConfigError> {
        let mut factors = Vec::new();
        if raw.factors.is_empty() {
            return Err(ConfigError::invalid(path, "factors", "the model has no factors"));
        }
        for (i, f) in raw.factors.iter().enumerate() {
            let key = format!("factors[{i}]");
            super::factor::check_name(&f.name).map_err(|m| ConfigError::invalid(path, &key, m))?;
            let factor = Factor::new(&f.name, f.low, f.high)
                .ok_or_else(|| ConfigError::invalid(path, &key, format!("factor `{}`: need finite low < high, got {} .. {}", f.name, f.low, f.high)))?;
            if factors.iter().any(|g: &Factor| g.name == f.name) {
                return Err(ConfigError::invalid(path, key, format!("factor `{}` is listed twice", f.name)));
            }
            factors.push(factor);
        }
        if factors.len() > 20 {
            return Err(ConfigError::invalid(path, "factors", "at most 20 factors are supported"));
        }
        let names: Vec<String> = factors.iter().map(|f| f.name.clone()).collect();
        let mut equations = Vec::new();
        for (ri, r) in raw.responses.iter().enumerate() {
            let rkey = format!("responses[{ri}] ({})", r.name);
            if equations.iter().any(|e: &Equation| e.name == r.name) {
                return Err(ConfigError::invalid(path, rkey, "response listed twice"));
            }
            let key = crate::responses::ResponseKey::parse(&r.name)
                .ok_or_else(|| ConfigError::invalid(path, &rkey, format!("unknown response; accepted: {}", crate::responses::ResponseKey::accepted())))?;
            if let Some(u) = &r.unit
                && u != key.unit()
            {
                return Err(ConfigError::invalid(path, format!("{rkey}.unit"), format!("`{}` is reported in {}, not `{u}` (coefficients must be in that unit)", key, key.unit())));
            }
            let mut intercept = None;
            let mut terms: Vec<(Term, f64)> = Vec::new();
            for (tname, v) in &r.terms {
                let tkey = format!("{rkey}.terms.\"{tname}\"");
                let c = v.as_f64().filter(|c| c.is_finite()).ok_or_else(|| ConfigError::invalid(path, &tkey, format!("coefficient must be a finite number, got {v}")))?;
                if tname.trim() == "1" {
                    if intercept.replace(c).is_some() {
                        return Err(ConfigError::invalid(path, tkey, "intercept given twice"));
                    }
                    continue;
                }
                let w = parse_term(tname, &names).map_err(|m| ConfigError::invalid(path, &tkey, m))?;
                if terms.iter().any(|(u, _)| *u == w) {
                    return Err(ConfigError::invalid(path, tkey, format!("term `{}` given twice (A*B and B*A are the same term)", w.name(&names))));
                }
                terms.push((w, c));
            }
            let intercept = intercept.ok_or_else(|| ConfigError::invalid(path, format!("{rkey}.terms"), "the intercept `\"1\"` is missing"))?;
            let quality = r.quality.as_ref();
            let covariance = quality
                .and_then(|q| q.covariance.as_ref())
                .map(|c| ordered_covariance(c, &terms, &names))
                .transpose()
                .map_err(|m| ConfigError::invalid(path, format!("{rkey}.quality.covariance"), m))?;
            let sd = quality.and_then(|q| q.noise).map(|n| n.sd);
            let df = quality.and_then(|q| q.noise).map(|n| n.df).filter(|&d| d > 0);
            if let Some(sd) = sd
                && !(sd.is_finite() && sd >= 0.0)
            {
                return Err(ConfigError::invalid(path, format!("{rkey}.quality.noise.sd"), format!("must be a finite number ≥ 0, got {sd}")));
            }
            equations.push(Equation { name: r.name.clone(), unit: r.unit.clone(), intercept, terms, noise: EquationNoise { covariance, sd, df } });
        }
        if equations.is_empty() {
            return Err(ConfigError::invalid(path, "responses", "the model has no responses"));
        }
        Ok(Model { factors, units: raw.factors.iter().map(|f| f.unit.clone()).collect(), equations })
    }
}

/// A covariance over named coefficients reordered to `[intercept, terms…]`;
/// its names must be exactly `"1"` and the equation's terms, its matrix
/// square, finite and symmetric with a non-negative diagonal.
fn ordered_covariance(c: &Covariance, terms: &[(Term, f64)], names: &[String]) -> Result<Vec<Vec<f64>>, String> {
    let n = terms.len() + 1;
    if c.terms.len() != n || c.matrix.len() != n || c.matrix.iter().any(|r| r.len() != n) {
        return Err(format!("needs {n} terms (\"1\" and the equation's) and a {n} × {n} matrix, got {} terms and {} rows", c.terms.len(), c.matrix.len()));
    }
    let mut index = Vec::with_capacity(n);
    for t in &c.terms {
        let i = if t.trim() == "1" { Some(0) } else { parse_term(t, names).ok().and_then(|w| terms.iter().position(|(u, _)| *u == w)).map(|i| i + 1) };
        match i {
            Some(i) if !index.contains(&i) => index.push(i),
            _ => return Err(format!("term `{t}` is not one of the equation's terms, or is given twice")),
        }
    }
    let mut m = vec![vec![0.0; n]; n];
    for (a, row) in c.matrix.iter().enumerate() {
        for (b, &v) in row.iter().enumerate() {
            m[index[a]][index[b]] = v;
        }
    }
    for a in 0..n {
        if !(m[a][a].is_finite() && m[a][a] >= 0.0) || (0..n).any(|b| !m[a][b].is_finite() || (m[a][b] - m[b][a]).abs() > 1e-9 * (m[a][a] * m[b][b]).sqrt().max(1e-300)) {
            return Err("must be finite and symmetric with a non-negative diagonal".into());
        }
    }
    Ok(m)
}

/// Parse a term name: factor names joined by `*`, in any order, or one
/// factor name followed by `^2` (a pure quadratic term).
pub fn parse_term(term: &str, names: &[String]) -> Result<Term, String> {
    let factor = |part: &str| names.iter().position(|n| n == part).ok_or_else(|| format!("unknown factor `{part}` in term `{term}`; factors are: {}", names.join(", ")));
    if let Some((base, power)) = term.split_once('^') {
        return match power.trim() {
            "2" => Ok(Term::Square(factor(base.trim())?)),
            _ => Err(format!("term `{term}`: only pure quadratic powers `NAME^2` are supported")),
        };
    }
    let mut w = Word::IDENTITY;
    for part in term.split('*').map(str::trim) {
        let i = factor(part)?;
        if w.contains(i) {
            return Err(format!("factor `{part}` appears twice in term `{term}`"));
        }
        w = w.times(Word::factor(i));
    }
    Ok(Term::Product(w))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn eq() -> Equation {
        // y = 1 + 2 x0 − 3 x1 + 0.5 x0 x1
        Equation { name: "y".into(), unit: None, intercept: 1.0, terms: vec![(Word(1).into(), 2.0), (Word(2).into(), -3.0), (Word(3).into(), 0.5)], noise: EquationNoise::default() }
    }

    /// y = 1 + x0 − 2 x1²: ∂y/∂x1 = −4 x1; on [−1, 1]² the maximum 2 is at
    /// x1 = 0, inside the box, which the vertices alone would miss (they
    /// give 0); the grid has x1 = 0 as a level.
    #[test]
    fn quadratic_terms_parse_evaluate_and_range_inside_the_box() {
        let names = ["a".to_string(), "b".to_string()];
        assert_eq!(parse_term("b^2", &names).unwrap(), Term::Square(1));
        assert!(parse_term("b^3", &names).unwrap_err().contains("NAME^2"));
        assert!(parse_term("c^2", &names).unwrap_err().contains("unknown factor `c`"));
        let e = Equation { name: "y".into(), unit: None, intercept: 1.0, terms: vec![(Word(1).into(), 1.0), (Term::Square(1), -2.0)], noise: EquationNoise::default() };
        assert_eq!(e.eval(&[0.5, 0.5]), 1.0 + 0.5 - 0.5);
        assert_eq!(e.gradient(&[0.5, 0.5]), vec![1.0, -2.0]);
        assert_eq!(e.range_over_box(&[(-1.0, 1.0), (-1.0, 1.0)]), (-2.0, 2.0));
    }

    #[test]
    fn eval_and_gradient_by_hand() {
        let e = eq();
        assert_eq!(e.eval(&[0.5, -1.0]), 1.0 + 1.0 + 3.0 - 0.25);
        assert_eq!(e.gradient(&[0.5, -1.0]), vec![2.0 - 0.5, -3.0 + 0.25]);
    }

    #[test]
    fn vertex_range_matches_dense_scan() {
        let e = eq();
        let b = [(-1.0, 1.0), (-0.5, 2.0)];
        let (lo, hi) = e.range_over_box(&b);
        let (mut slo, mut shi) = (f64::INFINITY, f64::NEG_INFINITY);
        for i in 0..=100 {
            for j in 0..=100 {
                let y = e.eval(&[-1.0 + 0.02 * i as f64, -0.5 + 0.025 * j as f64]);
                slo = slo.min(y);
                shi = shi.max(y);
            }
        }
        assert!((lo - slo).abs() < 1e-12 && (hi - shi).abs() < 1e-12);
    }

    #[test]
    fn terms_in_either_order() {
        let names: Vec<String> = ["Young", "mu"].map(String::from).to_vec();
        assert_eq!(parse_term("mu*Young", &names).unwrap(), parse_term("Young*mu", &names).unwrap());
        assert!(parse_term("Young*nu", &names).unwrap_err().contains("unknown factor `nu`"));
    }
}
