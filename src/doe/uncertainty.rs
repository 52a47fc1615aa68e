//! How uncertain a calibrated parameter set is (docs/doe.md#parameter-uncertainty).
//!
//! This is a parametric bootstrap of the inversion. Each draw d = 1 … D does
//! four things:
//! - it draws every matched equation's noise scale: σ_d² = s²·ν/χ²_ν when
//!   the fit's s rests on ν degrees of freedom (the posterior of σ² under
//!   the Jeffreys prior p(σ) ∝ 1/σ: an s from few repeats is itself
//!   uncertain), else σ_d = s;
//! - it draws the coefficients b_d ~ N(b, (σ_d/s)²·Σ), from the fit's
//!   covariance Σ = s²(XᵀX)⁻¹, as b + (σ_d/s)·L z with L Lᵀ = Σ;
//! - it shifts every target by ε_d ~ N(0, σ_d²): σ is one simulated
//!   response's scatter (pure error or residual SD; or `--noise KEY=SD`,
//!   taken as known and not rescaled). The target is treated as one simulation's worth of
//!   evidence; give `--noise KEY=0` for a target known more precisely;
//! - it inverts again, from the nominal optimum and a few fresh starts.
//!
//! Per parameter it reports the median and the central `level` interval
//! (type-7 quantiles) of the draws' optima. It also reports the parameters'
//! Pearson correlation across the draws, and the fraction of draws whose
//! optimum lies on a bound. Every draw is seeded from (seed, d), so the
//! result does not depend on the thread count.

use super::invert::{InvertOptions, Target, invert};
use super::model::Model;
use indexmap::IndexMap;
use rand::SeedableRng;
use rand_distr::{ChiSquared, Distribution, StandardNormal};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Settings of the bootstrap.
#[derive(Debug, Clone)]
pub struct UncertaintyOptions {
    pub draws: usize,
    /// Central probability of the reported interval, in (0, 1).
    pub level: f64,
    pub seed: u64,
    /// Response SDs given by the user (`--noise KEY=SD`), in the response's
    /// unit; they replace the model file's.
    pub noise: Vec<(String, f64)>,
}

impl Default for UncertaintyOptions {
    fn default() -> Self {
        UncertaintyOptions { draws: 400, level: 0.90, seed: 1, noise: Vec::new() }
    }
}

/// Median and interval of one parameter, physical units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Interval {
    pub median: f64,
    pub low: f64,
    pub high: f64,
}

/// The `uncertainty` object of the inversion JSON.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Uncertainty {
    /// What was drawn, in words.
    pub method: String,
    pub draws: usize,
    pub level: f64,
    pub parameters: IndexMap<String, Interval>,
    /// Pearson correlation of the parameters across the draws (`null` for
    /// a parameter that did not vary, e.g. pinned to a bound).
    pub correlation: IndexMap<String, IndexMap<String, Option<f64>>>,
    /// Fraction of draws whose optimum has some parameter on a bound.
    pub on_bounds: f64,
    /// Targets that do not determine a parameter, parameters that trade off.
    pub cautions: Vec<String>,
    /// Every draw's optimum, physical units, factor order (for the figure;
    /// not in the JSON).
    #[serde(skip)]
    pub samples: Vec<Vec<f64>>,
}

/// Why no interval can be computed.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum UncertaintyError {
    #[error(
        "no interval can be computed: the model carries no noise for {0:?} (no `quality.covariance` or `quality.noise`, as in a hand-written model); fit it from a sweep, or give --noise KEY=SD"
    )]
    NoNoise(Vec<String>),
    #[error("--noise {0}: not a matched response")]
    UnknownNoise(String),
    #[error("response `{0}`: its covariance is not positive semi-definite")]
    BadCovariance(String),
    #[error("level {0}: must lie strictly between 0 and 1")]
    Level(f64),
    #[error("draws {0}: give at least 20")]
    Draws(usize),
}

/// An interval spanning more than this share of a parameter's search range
/// counts as "not determined by the targets".
const UNDETERMINED_SHARE: f64 = 0.8;
/// |r| above this: two parameters trade off.
const TRADE_OFF: f64 = 0.9;

/// Draw, re-invert and summarise around the optimum `nominal` (coded).
pub fn bootstrap(model: &Model, targets: &[Target], bounds: &[(f64, f64)], nominal: &[f64], opts: &UncertaintyOptions) -> Result<Uncertainty, UncertaintyError> {
    if !(opts.level > 0.0 && opts.level < 1.0) {
        return Err(UncertaintyError::Level(opts.level));
    }
    if opts.draws < 20 {
        return Err(UncertaintyError::Draws(opts.draws));
    }
    if let Some((k, _)) = opts.noise.iter().find(|(k, _)| !targets.iter().any(|t| &t.response == k)) {
        return Err(UncertaintyError::UnknownNoise(k.clone()));
    }
    // Per target: the Cholesky factor of its covariance and its response SD.
    let mut sources = Vec::new();
    for t in targets {
        let e = model.equation(&t.response).expect("targets were matched to equations");
        let chol = match &e.noise.covariance {
            Some(c) => Some(super::linalg::cholesky(c).ok_or_else(|| UncertaintyError::BadCovariance(t.response.clone()))?),
            None => None,
        };
        let given = opts.noise.iter().rev().find(|(k, _)| k == &t.response).map(|(_, s)| *s);
        // The covariance rests on the fit's s (on df degrees of freedom)
        // whatever SD the user gives for the target shift; a given SD is
        // taken as known.
        sources.push(Source { chol, sd: given.or(e.noise.sd), df: e.noise.df, sd_known: given.is_some() });
    }
    if sources.iter().all(|s| s.chol.is_none() && s.sd.is_none_or(|s| s == 0.0)) {
        return Err(UncertaintyError::NoNoise(targets.iter().map(|t| t.response.clone()).collect()));
    }
    let optima: Vec<Vec<f64>> = (0..opts.draws)
        .into_par_iter()
        .filter_map(|d| {
            let mut rng = rand_pcg::Pcg64::seed_from_u64(opts.seed.wrapping_mul(0x9E37_79B9_7F4A_7C15).wrapping_add(d as u64));
            let mut m = model.clone();
            let mut shifted = targets.to_vec();
            for ((t, src), st) in targets.iter().zip(&sources).zip(shifted.iter_mut()) {
                let e = m.equations.iter_mut().find(|e| e.name == t.response).expect("matched");
                let scale = match src.df.and_then(|df| ChiSquared::new(df as f64).ok()) {
                    Some(chi) => (src.df.unwrap_or(1) as f64 / chi.sample(&mut rng).max(1e-300)).sqrt(),
                    None => 1.0,
                };
                let mut z = || -> f64 { StandardNormal.sample(&mut rng) };
                if let Some(l) = &src.chol {
                    let zs: Vec<f64> = (0..l.len()).map(|_| scale * z()).collect();
                    let delta: Vec<f64> = l.iter().map(|row| row.iter().zip(&zs).map(|(a, b)| a * b).sum()).collect();
                    e.intercept += delta[0];
                    for ((_, c), dc) in e.terms.iter_mut().zip(&delta[1..]) {
                        *c += dc;
                    }
                }
                if let Some(sd) = src.sd {
                    st.value += if src.sd_known { 1.0 } else { scale } * sd * z();
                }
            }
            let inv_opts = InvertOptions { random_starts: 16, polished: 3, seed: opts.seed.wrapping_add(d as u64), starts: vec![nominal.to_vec()] };
            invert(&m, &shifted, bounds, &inv_opts).ok().map(|i| i.coded)
        })
        .collect();
    Ok(summarise(model, targets, &sources, bounds, &optima, opts))
}

/// One target's noise: the Cholesky factor of its equation's covariance,
/// one response's SD and the degrees of freedom of that SD.
struct Source {
    chol: Option<Vec<Vec<f64>>>,
    sd: Option<f64>,
    df: Option<usize>,
    /// `sd` was given by the user (`--noise`): not rescaled by the σ² draw.
    sd_known: bool,
}

fn summarise(model: &Model, targets: &[Target], sources: &[Source], bounds: &[(f64, f64)], optima: &[Vec<f64>], opts: &UncertaintyOptions) -> Uncertainty {
    let names = model.names();
    let k = names.len();
    let columns: Vec<Vec<f64>> = (0..k).map(|i| optima.iter().map(|x| x[i]).collect()).collect();
    let tail = (1.0 - opts.level) / 2.0;
    let mut parameters = IndexMap::new();
    let mut cautions = Vec::new();
    for (i, f) in model.factors.iter().enumerate() {
        let mut v = columns[i].clone();
        v.sort_by(|a, b| a.total_cmp(b));
        let (lo, med, hi) = (quantile(&v, tail), quantile(&v, 0.5), quantile(&v, 1.0 - tail));
        let width = bounds[i].1 - bounds[i].0;
        if width > 0.0 && hi - lo > UNDETERMINED_SHARE * width {
            cautions.push(format!(
                "`{}`: the {:.0} % interval spans {:.0} % of its search range: the targets do not determine it",
                f.name,
                100.0 * opts.level,
                100.0 * (hi - lo) / width
            ));
        }
        parameters.insert(f.name.clone(), Interval { median: f.physical(med), low: f.physical(lo), high: f.physical(hi) });
    }
    let mut correlation: IndexMap<String, IndexMap<String, Option<f64>>> = IndexMap::new();
    for i in 0..k {
        let row = (0..k).map(|j| (names[j].clone(), pearson(&columns[i], &columns[j]))).collect();
        correlation.insert(names[i].clone(), row);
    }
    for i in 0..k {
        for j in i + 1..k {
            if let Some(r) = correlation[&names[i]][&names[j]]
                && r.abs() > TRADE_OFF
            {
                cautions.push(format!("`{}` and `{}` trade off (r = {r:.2} across the draws): the targets fix a combination of them, not each", names[i], names[j]));
            }
        }
    }
    let on = |x: &Vec<f64>| x.iter().zip(bounds).any(|(v, (l, h))| h > l && (*v <= l + 1e-6 || *v >= h - 1e-6));
    let on_bounds = optima.iter().filter(|x| on(x)).count() as f64 / optima.len().max(1) as f64;
    let coef: Vec<&str> = targets.iter().zip(sources).filter(|(_, s)| s.chol.is_some()).map(|(t, _)| t.response.as_str()).collect();
    let resp: Vec<&str> = targets.iter().zip(sources).filter(|(_, s)| s.sd.is_some_and(|s| s > 0.0)).map(|(t, _)| t.response.as_str()).collect();
    let exact: Vec<&str> = targets.iter().zip(sources).filter(|(_, s)| s.chol.is_none() && s.sd.is_none()).map(|(t, _)| t.response.as_str()).collect();
    if !exact.is_empty() {
        cautions.push(format!(
            "{} carr{} no noise (no covariance, no `--noise`) and {} held exact: the intervals are too narrow by what {} would add",
            exact.join(", "),
            if exact.len() == 1 { "ies" } else { "y" },
            if exact.len() == 1 { "is" } else { "are" },
            if exact.len() == 1 { "it" } else { "they" }
        ));
    }
    let mut method = String::from("parametric bootstrap, each draw re-inverted (noise scale σ² ~ s²·ν/χ²_ν where the fit estimated s on ν df):");
    if !coef.is_empty() {
        method += &format!(" coefficients ~ N(fit, covariance) for {}", coef.join(", "));
    }
    if !resp.is_empty() {
        method += &format!("{} targets shifted by the response noise of {}", if coef.is_empty() { "" } else { ";" }, resp.join(", "));
    }
    let samples = optima.iter().map(|x| model.factors.iter().zip(x).map(|(f, v)| f.physical(*v)).collect()).collect();
    Uncertainty { method, draws: optima.len(), level: opts.level, parameters, correlation, on_bounds, cautions, samples }
}

/// Type-7 quantile of sorted `v` (linear between order statistics).
fn quantile(v: &[f64], p: f64) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    let h = (v.len() - 1) as f64 * p;
    let (i, frac) = (h.floor() as usize, h - h.floor());
    if i + 1 < v.len() { v[i] + frac * (v[i + 1] - v[i]) } else { v[i] }
}

/// Pearson correlation; `None` when either series is constant.
fn pearson(a: &[f64], b: &[f64]) -> Option<f64> {
    let n = a.len() as f64;
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        sab += (x - ma) * (y - mb);
        saa += (x - ma) * (x - ma);
        sbb += (y - mb) * (y - mb);
    }
    let scale = 1e-24 * n;
    (saa > scale && sbb > scale).then(|| (sab / (saa * sbb).sqrt()).clamp(-1.0, 1.0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::doe::fit::{FitOptions, Observation, fit_response};
    use crate::doe::model::{Covariance, EquationNoise, parse_term};
    use crate::doe::Design;

    /// Coverage on the published no-cohesion model. Each of 100 trials:
    /// - simulate the model plus Gaussian noise on a 2^4 × 2 + 3 design;
    /// - fit it with the published terms, so the model is right;
    /// - take as targets one simulation at the true parameters x* (the
    ///   model's value there plus the same noise), invert, and draw 200
    ///   times.
    ///
    /// Each parameter's 90 % interval must cover x* in ≥ 85 of 100 trials
    /// (the bar; the binomial SD at 90 % is 3 trials). Parameters
    /// the targets hardly determine are covered more often: their intervals
    /// run into the bounds.
    #[test]
    fn intervals_cover_the_true_parameters_at_their_nominal_rate() {
        let truth = Model::load(&std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/data/published-model.json")).unwrap();
        let names = truth.names();
        let sd = [0.05, 0.015, 0.02, 0.15];
        let x_true = [0.3, -0.4, 0.2, 0.5];
        let design = Design::new(truth.factors.clone(), &[], 3).unwrap().replicated(2, 1).unwrap();
        let bounds = [(-1.0, 1.0); 4];
        let trials: u64 = std::env::var("FT4CAL_COVERAGE_TRIALS").ok().and_then(|v| v.parse().ok()).unwrap_or(100);
        let mut covered = [0usize; 4];
        for trial in 0..trials {
            let mut rng = rand_pcg::Pcg64::seed_from_u64(1000 + trial);
            let mut fitted = truth.clone();
            for (e, s) in fitted.equations.iter_mut().zip(sd) {
                let obs: Vec<Observation> = design
                    .runs()
                    .into_iter()
                    .map(|r| {
                        let noise: f64 = StandardNormal.sample(&mut rng);
                        Observation { run: r.run, y: e.eval(&r.coded) + s * noise, coded: r.coded }
                    })
                    .collect();
                let terms: Vec<crate::doe::Term> = e.terms.iter().map(|(w, _)| *w).collect();
                let fit = fit_response(&e.name, &truth.factors, &obs, &FitOptions { terms: Some(terms), ..Default::default() }).unwrap();
                let cov: &Covariance = fit.covariance.as_ref().unwrap();
                e.intercept = fit.intercept;
                e.terms = fit.terms.clone();
                // The fit's covariance in the equation's order ("1", then its terms).
                let order: Vec<usize> = std::iter::once(0)
                    .chain(e.terms.iter().map(|(w, _)| 1 + fit.term_names.iter().position(|n| parse_term(n, &names).unwrap() == *w).unwrap()))
                    .collect();
                let m = order.iter().map(|&a| order.iter().map(|&b| cov.matrix[a][b]).collect()).collect();
                let noise = fit.standard_errors.as_ref().map(|x| x.noise);
                e.noise = EquationNoise { covariance: Some(m), sd: noise.map(|n| n.sd), df: noise.map(|n| n.df) };
            }
            let targets: Vec<Target> = truth
                .equations
                .iter()
                .zip(sd)
                .map(|(e, s)| {
                    let noise: f64 = StandardNormal.sample(&mut rng);
                    Target { response: e.name.clone(), value: e.eval(&x_true) + s * noise, weight: 1.0 }
                })
                .collect();
            let nominal = invert(&fitted, &targets, &bounds, &InvertOptions::default()).unwrap().coded;
            let u = bootstrap(&fitted, &targets, &bounds, &nominal, &UncertaintyOptions { draws: 200, seed: trial, ..Default::default() }).unwrap();
            for (i, f) in truth.factors.iter().enumerate() {
                let iv = &u.parameters[&f.name];
                covered[i] += (iv.low <= f.physical(x_true[i]) && f.physical(x_true[i]) <= iv.high) as usize;
            }
        }
        eprintln!("90 % intervals covered the true parameters in {covered:?} of {trials} trials");
        assert!(covered.iter().all(|&c| c as f64 >= 0.85 * trials as f64), "{covered:?} of {trials}");
    }

    #[test]
    fn quantiles_and_correlation_by_hand() {
        let v = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert_eq!((quantile(&v, 0.0), quantile(&v, 0.5), quantile(&v, 1.0)), (1.0, 3.0, 5.0));
        // h = 4·0.05 = 0.2: 1 + 0.2·(2 − 1).
        assert!((quantile(&v, 0.05) - 1.2).abs() < 1e-15);
        assert!((pearson(&v, &[2.0, 4.0, 6.0, 8.0, 10.0]).unwrap() - 1.0).abs() < 1e-15);
        assert!((pearson(&v, &[5.0, 4.0, 3.0, 2.0, 1.0]).unwrap() + 1.0).abs() < 1e-15);
        assert_eq!(pearson(&v, &[1.0; 5]), None);
    }
}
