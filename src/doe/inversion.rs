//! An inversion as the user asks for it and as it is reported
//! (`docs/cli-and-files.md#inversion-json`, `docs/doe.md#inversion`): which
//! targets of a material enter the objective with which weights, the
//! search bounds, and the report of the optimum — parameters, predictions,
//! reach, sensitivities, cautions from the fits behind it.

use super::factor::Factor;
use super::invert::{InvertError, InvertOptions, Inversion, Target, invert};
use super::linalg;
use super::model::{Model, ModelFile};
use super::uncertainty::{Uncertainty, UncertaintyError, UncertaintyOptions, bootstrap};
use crate::config::targets::Material;
use crate::responses::ResponseKey;
use crate::util::sig;
use indexmap::IndexMap;
use serde::{Deserialize, Serialize};
use serde_json::Value;

/// `KEY=W`: the weight of one response in the objective.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Weight {
    pub key: ResponseKey,
    pub weight: f64,
}

impl std::str::FromStr for Weight {
    type Err = String;

    fn from_str(s: &str) -> Result<Weight, String> {
        let (key, weight) = key_value(s, "KEY=W, e.g. compressibility=2", "a weight")?;
        Ok(Weight { key, weight })
    }
}

/// `KEY=SD`: the scatter of one simulated response, in the response's unit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NoiseSd {
    pub key: ResponseKey,
    pub sd: f64,
}

impl std::str::FromStr for NoiseSd {
    type Err = String;

    fn from_str(s: &str) -> Result<NoiseSd, String> {
        let (key, sd) = key_value(s, "KEY=SD, e.g. pre_shear_stress=0.05 (in the response's unit)", "an SD")?;
        Ok(NoiseSd { key, sd })
    }
}

/// `KEY=V` with a response key and a finite V ≥ 0 (`what` names V).
pub fn key_value(s: &str, expected: &str, what: &str) -> Result<(ResponseKey, f64), String> {
    let (k, v) = s.split_once('=').ok_or_else(|| format!("`{s}`: expected {expected}"))?;
    let key: ResponseKey = k.parse()?;
    let value: f64 = v.trim().parse().map_err(|_| format!("`{s}`: `{v}` is not a number"))?;
    if !(value.is_finite() && value >= 0.0) {
        return Err(format!("`{s}`: {what} must be a finite number ≥ 0"));
    }
    Ok((key, value))
}

/// Widest extrapolation a bound may reach, in coded units.
pub const MAX_CODED: f64 = 3.0;

/// What to invert for.
#[derive(Debug, Clone)]
pub struct InvertRequest {
    /// Responses in the objective; `None`: every response both the model
    /// and the material have (a zero target is left out, with a warning).
    pub responses: Option<Vec<ResponseKey>>,
    pub weights: Vec<Weight>,
    /// Search bounds in physical units; unnamed factors keep their fitted range.
    pub bounds: Vec<Factor>,
    /// Seed of the multi-start points and of the uncertainty draws.
    pub seed: u64,
    /// The bootstrap of the optimum's uncertainty; `None` skips it.
    pub uncertainty: Option<UncertaintyOptions>,
}

impl Default for InvertRequest {
    fn default() -> Self {
        InvertRequest { responses: None, weights: Vec::new(), bounds: Vec::new(), seed: 1, uncertainty: Some(UncertaintyOptions::default()) }
    }
}

/// Why an inversion was refused.
#[derive(Debug, thiserror::Error)]
pub enum InversionError {
    #[error("--responses: {0}")]
    Responses(String),
    #[error("--weight {0}")]
    Weight(String),
    #[error("--bound {0}")]
    Bound(String),
    #[error("{0}")]
    Nothing(String),
    #[error(transparent)]
    Invert(#[from] InvertError),
    #[error(transparent)]
    Uncertainty(UncertaintyError),
}

/// The search that found the optimum.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Search {
    pub starts_evaluated: usize,
    pub starts_polished: usize,
    pub seconds: f64,
}

/// The inversion's report; its JSON is the `invert --format json` document.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct InversionReport {
    pub material: String,
    pub coded: IndexMap<String, f64>,
    pub physical: IndexMap<String, f64>,
    pub predicted: IndexMap<String, f64>,
    pub target: IndexMap<String, f64>,
    pub relative_deviation: IndexMap<String, f64>,
    pub objective: f64,
    pub outside_fitted_range: Vec<String>,
    /// Smallest and largest prediction within the bounds, per response.
    pub reachable: IndexMap<String, [f64; 2]>,
    pub out_of_reach: Vec<String>,
    pub weights: IndexMap<String, f64>,
    pub bounds_coded: IndexMap<String, [f64; 2]>,
    /// ∂ŷ/∂x per response and factor, coded units.
    pub jacobian_coded: IndexMap<String, IndexMap<String, f64>>,
    /// ∂ŷ/∂v per response and factor, per physical unit of the factor.
    pub jacobian_physical: IndexMap<String, IndexMap<String, f64>>,
    /// Directions inside the bounds the optimum can move along without
    /// changing any prediction to first order.
    pub free_directions: usize,
    pub search: Search,
    /// Warnings about the fits behind the matched responses.
    pub fit_cautions: Vec<String>,
    /// Confidence region of the optimum (docs/doe.md#parameter-uncertainty);
    /// `null` when the model carries no noise or it was not asked for.
    #[serde(default)]
    pub uncertainty: Option<Uncertainty>,
}

/// Invert `model` (read from `raw`) for `material`; also returns the
/// warnings about left-out targets.
pub fn run(raw: &ModelFile, model: &Model, material: &Material, req: &InvertRequest) -> Result<(InversionReport, Vec<String>), InversionError> {
    let (chosen, mut warnings) = choose_targets(req, model, material)?;
    let bounds = coded_bounds(req, model)?;
    let t0 = std::time::Instant::now();
    let inv = invert(model, &chosen, &bounds, &InvertOptions { seed: req.seed, ..Default::default() })?;
    let search = Search { starts_evaluated: inv.starts_evaluated, starts_polished: inv.starts_polished, seconds: t0.elapsed().as_secs_f64() };
    let fit_cautions = fit_cautions(raw, &chosen);
    warnings.extend(fit_cautions.iter().cloned());
    let mut rep = report(&material.name, model, &chosen, &bounds, &inv, search, fit_cautions);
    if let Some(u) = &req.uncertainty {
        let u = UncertaintyOptions { seed: req.seed, ..u.clone() };
        match bootstrap(model, &chosen, &bounds, &inv.coded, &u) {
            Ok(x) => {
                warnings.extend(x.cautions.iter().cloned());
                rep.uncertainty = Some(x);
            }
            Err(e @ UncertaintyError::NoNoise(_)) => warnings.push(e.to_string()),
            Err(e) => return Err(InversionError::Uncertainty(e)),
        }
    }
    Ok((rep, warnings))
}

/// The targets of the objective, in the material's key order (or the
/// order of `--responses`), with their weights.
fn choose_targets(req: &InvertRequest, model: &Model, material: &Material) -> Result<(Vec<Target>, Vec<String>), InversionError> {
    let in_model = |k: ResponseKey| model.equation(k.as_str()).is_some();
    let mut warnings = Vec::new();
    let keys: Vec<ResponseKey> = match &req.responses {
        Some(list) => {
            let mut uniq: Vec<ResponseKey> = Vec::new();
            for &k in list {
                if !in_model(k) {
                    return Err(InversionError::Responses(format!("the model has no equation for `{k}`")));
                }
                match material.values.get(&k) {
                    None => return Err(InversionError::Responses(format!("material \"{}\" has no target for `{k}`", material.name))),
                    Some(v) if *v == 0.0 => {
                        return Err(InversionError::Responses(format!(
                            "the target of `{k}` is 0, which a relative objective ((ŷ − t)/t) cannot use; leave `{k}` out of --responses"
                        )));
                    }
                    Some(_) => {}
                }
                if !uniq.contains(&k) {
                    uniq.push(k);
                }
            }
            uniq
        }
        None => {
            let mut keys = Vec::new();
            for (&k, &v) in material.values.iter().filter(|(k, _)| in_model(**k)) {
                if v == 0.0 {
                    warnings.push(format!("`{k}` is left out: its target is 0 and the objective is relative ((ŷ − t)/t)"));
                } else {
                    keys.push(k);
                }
            }
            keys
        }
    };
    if keys.is_empty() {
        return Err(InversionError::Nothing(format!(
            "nothing to match: the model has {:?} and material \"{}\" has {:?}",
            model.equations.iter().map(|e| &e.name).collect::<Vec<_>>(),
            material.name,
            material.values.keys().map(|k| k.as_str()).collect::<Vec<_>>()
        )));
    }
    let weight = |k: ResponseKey| req.weights.iter().rev().find(|w| w.key == k).map_or(1.0, |w| w.weight);
    if let Some(w) = req.weights.iter().find(|w| !keys.contains(&w.key)) {
        let matched: Vec<&str> = keys.iter().map(|k| k.as_str()).collect();
        return Err(InversionError::Weight(format!("{}: `{}` is not among the matched responses ({})", w.key, w.key, matched.join(", "))));
    }
    if keys.iter().all(|k| weight(*k) == 0.0) {
        return Err(InversionError::Weight("every matched response has weight 0, so any parameters would do; give at least one a positive weight".into()));
    }
    let targets = keys.iter().map(|&k| Target { response: k.as_str().to_string(), value: material.values[&k], weight: weight(k) }).collect();
    Ok((targets, warnings))
}

/// Coded search bounds: [−1, 1] per factor unless `--bound` widens or
/// narrows it, at most ±[`MAX_CODED`], never through zero for a factor
/// fitted on positive values.
fn coded_bounds(req: &InvertRequest, model: &Model) -> Result<Vec<(f64, f64)>, InversionError> {
    let mut b = vec![(-1.0, 1.0); model.factors.len()];
    for bound in &req.bounds {
        let (name, lo, hi) = (&bound.name, bound.low, bound.high);
        let spec = format!("{name}={lo}:{hi}");
        let i = model
            .factors
            .iter()
            .position(|f| &f.name == name)
            .ok_or_else(|| InversionError::Bound(format!("{spec}: unknown factor `{name}`; factors: {}", model.names().join(", "))))?;
        let f = &model.factors[i];
        let (cl, ch) = (f.coded(lo), f.coded(hi));
        if cl < -MAX_CODED || ch > MAX_CODED {
            return Err(InversionError::Bound(format!(
                "{spec}: reaches coded {cl:.2} … {ch:.2}; at most ±{MAX_CODED} (the fitted range {} … {} plus its width on each side) — a response equation says nothing that far out",
                sig(f.low, 4),
                sig(f.high, 4)
            )));
        }
        if f.low > 0.0 && lo <= 0.0 {
            return Err(InversionError::Bound(format!(
                "{spec}: `{name}` was fitted on positive values ({} … {}); a bound at or below 0 admits unphysical parameters",
                sig(f.low, 4),
                sig(f.high, 4)
            )));
        }
        b[i] = (cl, ch);
    }
    Ok(b)
}

/// Warnings about the fits behind the matched responses, from the `fit`
/// details that `ft4cal fit` writes into the model file (a hand-written model
/// has none): an equation resting on aliased effects or without residual
/// degrees of freedom predicts poorly away from its runs.
fn fit_cautions(raw: &ModelFile, chosen: &[Target]) -> Vec<String> {
    let mut out = Vec::new();
    for r in raw.responses.iter().filter(|r| chosen.iter().any(|t| t.response == r.name)) {
        let Some(fit) = &r.fit else { continue };
        let runs = fit["runs_used"].as_array().map_or(0, |a| a.len());
        let terms = r.terms.len();
        let aliased: Vec<String> = fit["aliases"]
            .as_array()
            .into_iter()
            .flatten()
            .map(|g| {
                let members: Vec<&str> = g["aliases"].as_array().into_iter().flatten().filter_map(Value::as_str).collect();
                format!("{} = {}", g["term"].as_str().unwrap_or("?"), members.join(" = "))
            })
            .collect();
        if runs <= terms {
            out.push(format!("`{}` was fitted on {runs} run(s) for {terms} coefficient(s): no residual degrees of freedom, so its prediction cannot be checked", r.name));
        }
        if !aliased.is_empty() {
            out.push(format!("`{}` has aliased effects ({}): its coefficients are confounded", r.name, aliased.join("; ")));
        }
    }
    out
}

/// Directions in which the optimum can move without changing any
/// prediction to first order: factors strictly inside their bounds, minus
/// the rank of the Jacobian restricted to them.
fn free_directions(inv: &Inversion, bounds: &[(f64, f64)]) -> usize {
    let interior: Vec<usize> = (0..inv.coded.len()).filter(|&i| inv.coded[i] > bounds[i].0 + 1e-9 && inv.coded[i] < bounds[i].1 - 1e-9).collect();
    let cols: Vec<Vec<f64>> = interior.iter().map(|&i| inv.jacobian.iter().map(|row| row[i]).collect()).collect();
    interior.len() - linalg::rank(&cols, 1e-9)
}

fn report(material: &str, model: &Model, chosen: &[Target], bounds: &[(f64, f64)], inv: &Inversion, search: Search, fit_cautions: Vec<String>) -> InversionReport {
    let names = model.names();
    let per_target = |v: &[f64]| -> IndexMap<String, f64> { chosen.iter().map(|t| t.response.clone()).zip(v.iter().copied()).collect() };
    let jacobian = |per_unit: bool| -> IndexMap<String, IndexMap<String, f64>> {
        chosen
            .iter()
            .zip(&inv.jacobian)
            .map(|(t, row)| {
                let r = names.iter().cloned().zip(row.iter().zip(&model.factors).map(|(g, f)| if per_unit { g / f.half_range() } else { *g }));
                (t.response.clone(), r.collect())
            })
            .collect()
    };
    InversionReport {
        material: material.to_string(),
        coded: names.iter().cloned().zip(inv.coded.iter().copied()).collect(),
        physical: model.factors.iter().zip(&inv.coded).map(|(f, &x)| (f.name.clone(), f.physical(x))).collect(),
        predicted: per_target(&inv.predicted),
        target: per_target(&chosen.iter().map(|t| t.value).collect::<Vec<_>>()),
        relative_deviation: per_target(&inv.relative_deviation),
        objective: inv.objective,
        outside_fitted_range: inv.outside_fitted_range.clone(),
        reachable: chosen.iter().zip(&inv.reachable).map(|(t, &(lo, hi))| (t.response.clone(), [lo, hi])).collect(),
        out_of_reach: inv.out_of_reach.clone(),
        weights: per_target(&chosen.iter().map(|t| t.weight).collect::<Vec<_>>()),
        bounds_coded: names.iter().cloned().zip(bounds.iter().map(|&(l, h)| [l, h])).collect(),
        jacobian_coded: jacobian(false),
        jacobian_physical: jacobian(true),
        free_directions: free_directions(inv, bounds),
        search,
        fit_cautions,
        uncertainty: None,
    }
}

impl InversionReport {
    /// The report as text: parameters (flagged outside the fitted range),
    /// responses against targets with their reach, local sensitivities.
    pub fn to_text(&self, model: &Model) -> String {
        let mut s = format!("optimum for \"{}\" (objective {}):\n", self.material, sig(self.objective, 4));
        for (f, unit) in model.factors.iter().zip(&model.units) {
            let x = self.coded.get(&f.name).copied().unwrap_or(f64::NAN);
            let flag = if x.abs() > 1.0 + 1e-9 { "  OUTSIDE fitted range" } else { "" };
            let u = unit.as_deref().map_or(String::new(), |u| format!(" {u}"));
            s += &format!("  {:<14} {:>14}  (coded {:+.4}){flag}\n", f.name, format!("{}{u}", sig(f.physical(x), 5)), x);
        }
        if self.free_directions > 0 {
            s += &format!(
                "  note: {} response(s) constrain {} factor(s); {} direction(s) inside the bounds are left free at the optimum, so this is one of many equally good parameter sets\n",
                self.target.len(),
                model.factors.len(),
                self.free_directions
            );
        }
        if let Some(u) = &self.uncertainty {
            s += &format!("\n  {:.0} % intervals from {} draws ({}):\n", 100.0 * u.level, u.draws, u.method);
            for (name, i) in &u.parameters {
                s += &format!("  {:<14} median {:>12}   [{:>12}, {:>12}]\n", name, sig(i.median, 4), sig(i.low, 4), sig(i.high, 4));
            }
            s += &format!("  draws with a parameter on a bound: {:.0} %\n", 100.0 * u.on_bounds);
            for c in &u.cautions {
                s += &format!("  caution: {c}\n");
            }
        }
        s += &format!("\n  {:<28} {:>10} {:>10} {:>9}  {:>22}\n", "response [unit]", "target", "predicted", "rel.dev", "reachable in bounds");
        for (key, t) in &self.target {
            let [lo, hi] = self.reachable[key];
            let reach = if self.out_of_reach.contains(key) { "  OUT OF REACH" } else { "" };
            let unit = ResponseKey::parse(key).map_or("", |k| k.unit());
            s += &format!(
                "  {:<28} {:>10} {:>10} {:>8.2}%  [{:>9}, {:>9}]{reach}\n",
                format!("{key} [{unit}]"),
                sig(*t, 4),
                sig(self.predicted[key], 4),
                100.0 * self.relative_deviation[key],
                sig(lo, 4),
                sig(hi, 4)
            );
        }
        s += "\n  local sensitivity dŷ/dx (coded units):\n";
        s += &format!("  {:<28}", "");
        for n in model.names() {
            s += &format!(" {n:>10}");
        }
        s += "\n";
        for (key, row) in &self.jacobian_coded {
            s += &format!("  {key:<28}");
            for g in row.values() {
                s += &format!(" {:>10}", sig(*g, 3));
            }
            s += "\n";
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights_parse_and_bad_ones_say_what_is_accepted() {
        let w: Weight = "compressibility=2".parse().unwrap();
        assert_eq!((w.key, w.weight), (ResponseKey::Compressibility, 2.0));
        for (bad, says) in [("compressibility", "KEY=W"), ("tau0=1", "unknown response `tau0`"), ("yield_slope=x", "not a number"), ("yield_slope=-1", "≥ 0")] {
            let e = bad.parse::<Weight>().unwrap_err();
            assert!(e.contains(says), "{bad}: {e}");
        }
    }
}
