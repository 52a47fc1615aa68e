//! Fitting a whole sweep directory: every response column of
//! `results.csv` fitted ([`super::fit::fit_response`]), the model file
//! written (`docs/cli-and-files.md#model-file`) with main-effects and
//! half-normal figures beside it, and the fits as text or CSV.

use super::fit::{FitError, FitOptions, ResponseFit, Selection, fit_response};
use super::model::{ModelFactor, ModelFile, Quality, ResponseEntry, parse_term};
use super::results::{ResultsError, SweepResults, read_sweep_dir};
use crate::report::figures::{self, FigureError};
use crate::responses::ResponseKey;
use crate::util::sig;
use serde_json::{Map, Value, json};
use std::path::{Path, PathBuf};

/// What to fit.
#[derive(Debug, Clone)]
pub struct FitRequest {
    /// Model terms fixed by name (`Young`, `Young*mu`; `1` is always in);
    /// `None`: main effects and two-factor interactions with `selection`.
    pub terms: Option<Vec<String>>,
    pub selection: Selection,
    /// Significance level of Lenth's test and of the curvature test, in (0, 1).
    pub alpha: f64,
}

impl Default for FitRequest {
    fn default() -> Self {
        FitRequest { terms: None, selection: Selection::Auto, alpha: 0.05 }
    }
}

/// Why a sweep could not be fitted.
#[derive(Debug, thiserror::Error)]
pub enum FitSweepError {
    #[error(transparent)]
    Results(#[from] ResultsError),
    #[error("--terms: {0}")]
    Terms(String),
    #[error("alpha {0}: must lie strictly between 0 and 1")]
    Alpha(f64),
    #[error("fitting {response}: {source}")]
    Fit { response: ResponseKey, source: FitError },
    #[error("{}: no response has any usable run", .0.display())]
    Nothing(PathBuf),
    #[error("writing {}: {source}", path.display())]
    Write { path: PathBuf, source: std::io::Error },
    #[error(transparent)]
    Figure(#[from] FigureError),
}

/// The fits of a sweep and the model file they make.
#[derive(Debug, Clone)]
pub struct SweepFit {
    pub model: ModelFile,
    pub fits: Vec<ResponseFit>,
    /// The runs used, left out, and partly used (see [`SweepResults`]).
    pub results: SweepResults,
}

/// Fit every response of the sweep in `dir`.
pub fn fit_sweep(dir: &Path, req: &FitRequest) -> Result<SweepFit, FitSweepError> {
    if !(req.alpha > 0.0 && req.alpha < 1.0) {
        return Err(FitSweepError::Alpha(req.alpha));
    }
    let res = read_sweep_dir(dir)?;
    let names: Vec<String> = res.factors.iter().map(|f| f.name.clone()).collect();
    let terms = req
        .terms
        .as_ref()
        .map(|t| t.iter().filter(|s| s.trim() != "1").map(|s| parse_term(s.trim(), &names)).collect::<Result<Vec<_>, _>>())
        .transpose()
        .map_err(FitSweepError::Terms)?;
    let opts = FitOptions { terms, selection: req.selection, alpha: req.alpha };
    let fits = res
        .responses
        .iter()
        .map(|(key, obs)| fit_response(key.as_str(), &res.factors, obs, &opts).map_err(|source| FitSweepError::Fit { response: *key, source }))
        .collect::<Result<Vec<_>, _>>()?;
    if fits.is_empty() {
        return Err(FitSweepError::Nothing(dir.to_path_buf()));
    }
    let model = ModelFile {
        factors: res
            .factors
            .iter()
            .map(|f| ModelFactor { name: f.name.clone(), low: f.low, high: f.high, unit: crate::config::scene::parameter_unit(&f.name).map(str::to_string) })
            .collect(),
        responses: fits.iter().map(|f| entry(f, &res)).collect(),
    };
    Ok(SweepFit { model, fits, results: res })
}

impl SweepFit {
    /// Write the model file to `out` (atomically) and its figures beside it
    /// (`<stem>.<response>.main-effects.svg`, `….half-normal.svg`, each only
    /// where it has data); returns the figures' paths.
    pub fn write(&self, out: &Path) -> Result<Vec<PathBuf>, FitSweepError> {
        let json = serde_json::to_string_pretty(&self.model).expect("model serializes");
        crate::util::write_atomic(out, json.as_bytes()).map_err(|source| FitSweepError::Write { path: out.to_path_buf(), source })?;
        let mut figs = Vec::new();
        for f in &self.fits {
            let unit = ResponseKey::parse(&f.name).map_or("", |k| k.unit());
            // No factor with finished runs at both levels (failures took
            // them): nothing to draw.
            if !f.main_effects.is_empty() {
                let me = figure_path(out, &f.name, "main-effects");
                figures::main_effects(&me, f, unit)?;
                figs.push(me);
            }
            if !f.effects.is_empty() {
                let hn = figure_path(out, &f.name, "half-normal");
                figures::half_normal(&hn, f)?;
                figs.push(hn);
            }
        }
        Ok(figs)
    }

    /// The fits as one CSV table: `response,term,coefficient`, one row per
    /// term (`1` the intercept), then one row per quality figure with the
    /// figure's name as the term (`r2`, `adj_r2`,
    /// `relative_prediction_error`, `prediction_error_loo`, `press`,
    /// `pure_error_sd`, `lack_of_fit_p`; empty where undefined). A fourth
    /// column holds each coefficient's standard error.
    pub fn to_csv(&self) -> String {
        let mut w = csv::Writer::from_writer(Vec::new());
        let cell = |v: Option<f64>| v.map_or(String::new(), |v| v.to_string());
        let row = |w: &mut csv::Writer<Vec<u8>>, r: &str, t: &str, v: Option<f64>, se: Option<f64>| {
            w.write_record([r, t, &cell(v), &cell(se)]).expect("in-memory CSV");
        };
        w.write_record(["response", "term", "coefficient", "standard_error"]).expect("in-memory CSV");
        for f in &self.fits {
            let se = |t: &str| f.standard_errors.as_ref().and_then(|e| e.terms.get(t).copied());
            row(&mut w, &f.name, "1", Some(f.intercept), se("1"));
            for (n, (_, c)) in f.term_names.iter().zip(&f.terms) {
                row(&mut w, &f.name, n, Some(*c), se(n));
            }
            row(&mut w, &f.name, "r2", Some(f.r2), None);
            row(&mut w, &f.name, "adj_r2", f.adj_r2, None);
            row(&mut w, &f.name, "relative_prediction_error", f.relative_prediction_error, None);
            row(&mut w, &f.name, "prediction_error_loo", f.prediction_error_loo, None);
            row(&mut w, &f.name, "press", f.press, None);
            row(&mut w, &f.name, "pure_error_sd", f.pure_error.as_ref().map(|p| p.sd), None);
            row(&mut w, &f.name, "lack_of_fit_p", f.lack_of_fit.as_ref().and_then(|l| l.p), None);
        }
        String::from_utf8(w.into_inner().expect("in-memory CSV")).expect("CSV of UTF-8 strings")
    }
}

pub(crate) fn figure_path(model: &Path, response: &str, kind: &str) -> PathBuf {
    let stem = model.file_stem().map_or("model".into(), |s| s.to_string_lossy().into_owned());
    model.with_file_name(format!("{stem}.{response}.{kind}.svg"))
}

/// The model file's entry of one fit: its terms, quality and how it was
/// made (`fit`: selection, aliases, effects, plot data, runs left out).
fn entry(f: &ResponseFit, res: &SweepResults) -> ResponseEntry {
    let mut terms = Map::new();
    terms.insert("1".into(), Value::from(f.intercept));
    for (name, (_, c)) in f.term_names.iter().zip(&f.terms) {
        terms.insert(name.clone(), Value::from(*c));
    }
    let missing: Vec<usize> = res.missing.iter().filter(|(k, _)| k.as_str() == f.name).map(|(_, r)| *r).collect();
    let mut details = serde_json::to_value(f).unwrap_or(Value::Null);
    if let Value::Object(m) = &mut details {
        for k in ["name", "intercept", "term_names", "r2", "adj_r2", "relative_prediction_error", "pure_error", "lack_of_fit", "press", "prediction_error_loo", "covariance"] {
            m.remove(k);
        }
        m.insert("excluded_runs".into(), json!(res.excluded.iter().map(|(r, _)| r).collect::<Vec<_>>()));
        m.insert("partly_used_runs".into(), json!(res.partial.iter().map(|(r, _)| r).collect::<Vec<_>>()));
        m.insert("runs_without_this_response".into(), json!(missing));
    }
    ResponseEntry {
        name: f.name.clone(),
        unit: ResponseKey::parse(&f.name).map(|k| k.unit().to_string()),
        terms,
        quality: Some(Quality {
            r2: Some(f.r2),
            adj_r2: f.adj_r2,
            relative_prediction_error: f.relative_prediction_error,
            pure_error: f.pure_error.clone(),
            lack_of_fit: f.lack_of_fit.clone(),
            press: f.press,
            prediction_error_loo: f.prediction_error_loo,
            noise: f.standard_errors.as_ref().map(|e| e.noise),
            covariance: f.covariance.clone(),
        }),
        fit: Some(details),
    }
}

/// One fit as text: the equation, how its terms were chosen, aliases and
/// dropped terms, quality figures and the centre-point curvature.
pub fn summary(f: &ResponseFit) -> String {
    let mut s = format!("\n{} = {}", f.name, sig(f.intercept, 4));
    for (n, (_, c)) in f.term_names.iter().zip(&f.terms) {
        s += &format!(" {} {}·{n}", if *c < 0.0 { "-" } else { "+" }, sig(c.abs(), 4));
    }
    s += &format!("\n  terms: {}\n", f.selection);
    if let Some(e) = &f.standard_errors {
        let source = e.noise.source.label();
        let list: Vec<String> = e.terms.iter().map(|(t, v)| format!("{t} {}", sig(*v, 3))).collect();
        s += &format!("  standard errors (from {source}, s = {} on {} df): {}\n", sig(e.noise.sd, 4), e.noise.df, list.join(", "));
    }
    for g in &f.aliases {
        s += &format!("  aliased: {} = {}\n", g.term, g.aliases.join(" = "));
    }
    for t in &f.inestimable {
        s += &format!("  dropped: {t}\n");
    }
    let opt = |v: Option<f64>| v.map_or("n/a".to_string(), |x| sig(x, 4));
    s += &format!(
        "  runs {}, R² {}, adj. R² {}, relative prediction error {}\n",
        f.runs_used.len(),
        sig(if f.r2.abs() < 1e-12 { 0.0 } else { f.r2 }, 4),
        opt(f.adj_r2),
        opt(f.relative_prediction_error)
    );
    if let Some(l) = &f.lack_of_fit {
        let verdict = match l.p {
            Some(p) if p < 0.05 => format!("p = {}: the model misses more than the noise", sig(p, 3)),
            Some(p) => format!("p = {}: no lack of fit beyond the noise", sig(p, 3)),
            None => "no test: the repeats gave identical values (same seed?)".to_string(),
        };
        s += &format!("  lack of fit: SS {} on {} df, F {} ({verdict})\n", sig(l.ss, 4), l.df, opt(l.f));
    }
    if f.press.is_some() {
        s += &format!("  leave-one-out: PRESS {}, relative prediction error {}\n", opt(f.press), opt(f.prediction_error_loo));
    }
    if let Some(c) = &f.curvature {
        let verdict = match c.significant {
            Some(true) => ", significant: the linear+interaction model misses curvature",
            Some(false) => ", not significant",
            None => ", no residual d.o.f. to test it",
        };
        s += &format!(
            "  curvature: centre {} vs factorial {} (difference {}{verdict})\n",
            sig(c.center_mean, 4),
            sig(c.factorial_mean, 4),
            sig(c.difference, 3)
        );
    }
    s
}
