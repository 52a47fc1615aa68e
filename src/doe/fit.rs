//! Least-squares fits of response equations in coded units, with aliasing
//! worked out before solving and term selection for saturated designs.
//!
//! Model: `y = c0 + Σ ci·xi + Σ_{i<j} cij·xi·xj` (or the terms the user
//! fixes). Before solving, candidate term columns are compared over the runs
//! actually present: columns equal up to sign are *aliased* and merged into
//! one term named after its first member; columns that are linear
//! combinations of earlier ones (e.g. after a failed run) are *inestimable*
//! and dropped. The remaining matrix has full column rank, so the QR solve
//! never produces NaN or large cancelling coefficients.

use super::factor::Factor;
use super::lenth::{Lenth, lenth};
use super::linalg;
use super::noise::{self, LackOfFit, Noise, NoiseSource, PureError};
use super::term::Term;
use super::word::Word;
use serde::Serialize;

/// Fewest effects for which Lenth's test is used in term selection.
pub const MIN_LENTH_EFFECTS: usize = 7;

/// One observed run of one response.
#[derive(Debug, Clone, PartialEq)]
pub struct Observation {
    pub run: usize,
    pub coded: Vec<f64>,
    pub y: f64,
}

impl Observation {
    /// All factors at 0 (a centre point)?
    pub fn is_center(&self) -> bool {
        self.coded.iter().all(|x| x.abs() < 1e-9)
    }

    /// All factors at ±1 (a factorial run)?
    pub fn is_factorial(&self) -> bool {
        self.coded.iter().all(|x| (x.abs() - 1.0).abs() < 1e-9)
    }

    /// Neither factorial nor centre: an axial run (or any other point off
    /// the two levels).
    pub fn is_axial(&self) -> bool {
        !self.is_factorial() && !self.is_center()
    }
}

/// How terms are chosen when the user does not fix them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Selection {
    /// Lenth's test when the full model leaves fewer than 3 residual degrees
    /// of freedom, else every estimable term.
    Auto,
    /// Always Lenth's test on the factorial effects.
    Lenth,
    /// Every estimable main effect and two-factor interaction.
    All,
}

#[derive(Debug, Clone)]
pub struct FitOptions {
    /// Fixed model terms (non-intercept); `None` = main effects + 2FI with
    /// selection, and the pure quadratic terms when axial runs exist.
    pub terms: Option<Vec<Term>>,
    pub selection: Selection,
    /// Significance level of Lenth's test and of the curvature test.
    pub alpha: f64,
}

impl Default for FitOptions {
    fn default() -> Self {
        FitOptions { terms: None, selection: Selection::Auto, alpha: 0.05 }
    }
}

/// Why a response could not be fitted.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum FitError {
    #[error("response `{0}`: no usable runs")]
    NoData(String),
    #[error("response `{name}`: observation of run {run} has {got} coded values, the design has {want} factors")]
    Shape { name: String, run: usize, got: usize, want: usize },
    #[error("response `{name}`: value of run {run} is not finite ({y})")]
    NotFinite { name: String, run: usize, y: f64 },
}

/// A term merged with the terms it cannot be told apart from.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AliasGroup {
    pub term: String,
    /// Aliased terms with the sign relating them (`-` = negated column).
    pub aliases: Vec<String>,
}

/// Centre-point curvature: mean of centre runs minus mean of factorial runs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Curvature {
    pub center_mean: f64,
    pub factorial_mean: f64,
    pub difference: f64,
    /// Standard error of the difference, s·√(1/n_f + 1/n_c), from pure
    /// error when it exists, else the fit's residual scatter (`None`
    /// without either).
    pub standard_error: Option<f64>,
    /// Which scatter `standard_error` rests on.
    pub noise_source: Option<NoiseSource>,
    /// |difference| > t(1−α/2; df)·standard_error.
    pub significant: Option<bool>,
}

/// Standard errors of the fitted coefficients.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CoefficientErrors {
    /// The scatter s they rest on (SE_j = s·√((XᵀX)⁻¹)_jj).
    pub noise: Noise,
    /// Term name (`"1"` the intercept) → standard error, model order.
    pub terms: indexmap::IndexMap<String, f64>,
}

/// Mean response at −1, 0 and +1 of one factor (main-effects plot data).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MainEffect {
    pub factor: String,
    pub low: f64,
    pub center: Option<f64>,
    pub high: f64,
}

/// Mean response at the four corners of a factor pair (interaction plot data).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Interaction {
    pub factors: [String; 2],
    /// `[[a−b−, a−b+], [a+b−, a+b+]]`.
    pub means: [[f64; 2]; 2],
}

/// Estimated effect (2 × coefficient) of a candidate term on the factorial runs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Effect {
    pub term: String,
    pub effect: f64,
    pub active: Option<bool>,
}

/// The fit of one response.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ResponseFit {
    pub name: String,
    pub intercept: f64,
    /// Kept terms and coefficients (coded units), model order.
    #[serde(skip)]
    pub terms: Vec<(Term, f64)>,
    pub term_names: Vec<String>,
    pub selection: String,
    pub aliases: Vec<AliasGroup>,
    pub inestimable: Vec<String>,
    pub effects: Vec<Effect>,
    pub lenth: Option<Lenth>,
    pub runs_used: Vec<usize>,
    pub r2: f64,
    pub adj_r2: Option<f64>,
    pub relative_prediction_error: Option<f64>,
    pub residual_sd: Option<f64>,
    /// Repeated runs' scatter, when any design point was run twice.
    pub pure_error: Option<PureError>,
    /// The model's lack of fit against pure error.
    pub lack_of_fit: Option<LackOfFit>,
    /// Σ of squared leave-one-out residuals.
    pub press: Option<f64>,
    /// Mean |leave-one-out residual| / |y|: the in-sample
    /// `relative_prediction_error` with each run predicted without itself.
    pub prediction_error_loo: Option<f64>,
    pub standard_errors: Option<CoefficientErrors>,
    /// Sampling covariance of the coefficients (`"1"` first, then
    /// `term_names`): s²·(XᵀX)⁻¹ with s from `standard_errors.noise`.
    pub covariance: Option<super::model::Covariance>,
    pub curvature: Option<Curvature>,
    pub main_effects: Vec<MainEffect>,
    pub interactions: Vec<Interaction>,
}

/// Fit one response `name` to `obs` over `factors`.
pub fn fit_response(name: &str, factors: &[Factor], obs: &[Observation], opts: &FitOptions) -> Result<ResponseFit, FitError> {
    let names: Vec<String> = factors.iter().map(|f| f.name.clone()).collect();
    check_observations(name, factors.len(), obs)?;
    let has_axial = obs.iter().any(Observation::is_axial);
    let (candidates, squares): (Vec<Word>, Vec<usize>) = match &opts.terms {
        Some(t) => (t.iter().filter_map(|t| t.word()).collect(), t.iter().filter_map(|t| if let Term::Square(i) = t { Some(*i) } else { None }).collect()),
        None => (main_effects_and_interactions(factors.len()), if has_axial { (0..factors.len()).collect() } else { Vec::new() }),
    };
    // Terms are judged on the factorial runs alone: centre runs carry only
    // the intercept, so a term constant on the surviving factorial runs
    // (after failures) would be "estimated" from the centre points, which
    // measure curvature, not that effect.
    let fact: Vec<Observation> = obs.iter().filter(|o| o.is_factorial()).cloned().collect();
    let Terms { estimable, aliases, mut inestimable } = estimable_terms(&candidates, &fact, &names);
    let factorial_terms: Vec<Term> = estimable.iter().map(|&w| Term::from(w)).collect();
    let effects_fit = if independent(&fact, &factorial_terms) { least_squares(&fact, &factorial_terms) } else { None };
    let effect_values: Vec<f64> = effects_fit.as_ref().map(|c| c[1..].iter().map(|b| 2.0 * b).collect()).unwrap_or_default();
    let lenth_result = if effect_values.len() == estimable.len() { lenth(&effect_values, opts.alpha) } else { None };
    let full_df = obs.len() as isize - 1 - estimable.len() as isize - squares.len() as isize;
    let (kept, mut selection) = select_terms(&estimable, lenth_result.as_ref(), full_df, opts);
    let mut kept: Vec<Term> = kept.into_iter().map(Term::from).collect();
    if !squares.is_empty() {
        let (with_squares, note) = quadratic_terms(obs, &kept, &squares, has_axial, opts, &names, &mut inestimable);
        kept = with_squares;
        selection = format!("{selection}; {note}");
    }

    // 4. Final least squares on the kept, full-rank terms.
    let coef = least_squares(obs, &kept).ok_or_else(|| FitError::NoData(name.into()))?;
    let predict = |o: &Observation| coef[0] + kept.iter().zip(&coef[1..]).map(|(t, c)| c * t.value(&o.coded)).sum::<f64>();
    let n = obs.len() as f64;
    let mean = obs.iter().map(|o| o.y).sum::<f64>() / n;
    let ss_tot: f64 = obs.iter().map(|o| (o.y - mean).powi(2)).sum();
    let ss_res: f64 = obs.iter().map(|o| (o.y - predict(o)).powi(2)).sum();
    let r2 = if ss_tot > 0.0 { 1.0 - ss_res / ss_tot } else { 1.0 };
    // Residual degrees of freedom n − p (0 when saturated or short).
    let df_res = obs.len().saturating_sub(kept.len() + 1);
    let df = df_res as f64;
    let adj_r2 = (df > 0.0 && ss_tot > 0.0).then(|| 1.0 - (ss_res / df) / (ss_tot / (n - 1.0)));
    let residual_sd = (df > 0.0).then(|| (ss_res / df).sqrt());
    let nonzero: Vec<f64> = obs.iter().filter(|o| o.y != 0.0).map(|o| ((predict(o) - o.y) / o.y).abs()).collect();
    let relative_prediction_error = (!nonzero.is_empty()).then(|| nonzero.iter().sum::<f64>() / nonzero.len() as f64);

    // Noise: pure error, lack of fit, leave-one-out and standard errors.
    let cols = design_columns(obs, &kept);
    let c = linalg::inverse(&linalg::gram(&cols));
    let ys: Vec<f64> = obs.iter().map(|o| o.y).collect();
    let residuals: Vec<f64> = obs.iter().map(|o| o.y - predict(o)).collect();
    let loo = c.as_ref().and_then(|c| noise::leave_one_out(&cols, c, &ys, &residuals));
    let pure_error = noise::pure_error(obs);
    let lack_of_fit = pure_error.as_ref().and_then(|pe| noise::lack_of_fit(ss_res, df_res, pe));
    let noise_estimate = noise::choose_noise(pure_error.as_ref(), residual_sd, df_res);
    let all_names: Vec<String> = std::iter::once("1".to_string()).chain(kept.iter().map(|w| w.name(&names))).collect();
    let covariance = c.as_ref().zip(noise_estimate).map(|(c, n)| super::model::Covariance {
        terms: all_names.clone(),
        matrix: c.iter().map(|r| r.iter().map(|v| v * n.sd * n.sd).collect()).collect(),
    });
    // SE_j = √Cov_jj.
    let standard_errors = covariance.as_ref().zip(noise_estimate).map(|(cov, n)| CoefficientErrors {
        noise: n,
        terms: all_names.iter().cloned().zip((0..all_names.len()).map(|j| cov.matrix[j][j].max(0.0).sqrt())).collect(),
    });

    let effects = estimable
        .iter()
        .zip(effect_values.iter().copied().chain(std::iter::repeat(f64::NAN)))
        .enumerate()
        .map(|(i, (w, e))| Effect { term: w.name(&names), effect: e, active: lenth_result.as_ref().map(|l| l.active[i]) })
        .filter(|e| e.effect.is_finite())
        .collect();

    Ok(ResponseFit {
        name: name.into(),
        intercept: coef[0],
        terms: kept.iter().copied().zip(coef[1..].iter().copied()).collect(),
        term_names: kept.iter().map(|w| w.name(&names)).collect(),
        selection,
        aliases,
        inestimable,
        effects,
        lenth: lenth_result,
        runs_used: obs.iter().map(|o| o.run).collect(),
        r2,
        adj_r2,
        relative_prediction_error,
        residual_sd,
        pure_error,
        lack_of_fit,
        press: loo.as_ref().map(|l| l.press),
        prediction_error_loo: loo.and_then(|l| l.relative_error),
        standard_errors,
        covariance,
        curvature: curvature(obs, noise_estimate, opts.alpha),
        main_effects: main_effects(&names, obs),
        interactions: interactions(&names, obs),
    })
}

/// Every observation has one coded value per factor and a finite response.
fn check_observations(name: &str, k: usize, obs: &[Observation]) -> Result<(), FitError> {
    if obs.is_empty() {
        return Err(FitError::NoData(name.into()));
    }
    for o in obs {
        if o.coded.len() != k {
            return Err(FitError::Shape { name: name.into(), run: o.run, got: o.coded.len(), want: k });
        }
        if !o.y.is_finite() {
            return Err(FitError::NotFinite { name: name.into(), run: o.run, y: o.y });
        }
    }
    Ok(())
}

/// Add the pure quadratic terms x_i² (i in `squares`) to `kept`: each one
/// that is estimable on all runs (independent of the intercept and the
/// terms before it), and, unless the user fixed them, significant: |b/SE| >
/// t(1 − α/2; df) in the model with every estimable square, SE from the
/// noise (pure error when it exists, else the residuals; every estimable
/// square is kept when there is neither). Without axial runs every x_i² is
/// the same column (1 on factorial runs, 0 at the centre): refused.
fn quadratic_terms(obs: &[Observation], kept: &[Term], squares: &[usize], has_axial: bool, opts: &FitOptions, names: &[String], inestimable: &mut Vec<String>) -> (Vec<Term>, String) {
    let mut terms = kept.to_vec();
    if !has_axial {
        inestimable.extend(squares.iter().map(|&i| format!("{} (no axial runs: on factorial and centre runs every square is the same column, the centre-point curvature; add `design --axial`)", Term::Square(i).name(names))));
        return (terms, "no quadratic terms (no axial runs)".into());
    }
    for &i in squares {
        let mut trial = terms.clone();
        trial.push(Term::Square(i));
        if independent(obs, &trial) && obs.len() > trial.len() {
            terms = trial;
        } else {
            inestimable.push(format!("{} (not separable from the other terms on the runs present)", Term::Square(i).name(names)));
        }
    }
    if opts.terms.is_some() {
        return (terms, "quadratic terms fixed by the user".into());
    }
    let Some(coef) = least_squares(obs, &terms) else { return (kept.to_vec(), "no quadratic terms (too few runs)".into()) };
    let cols = design_columns(obs, &terms);
    let residual: f64 = obs.iter().map(|o| o.y - coef[0] - terms.iter().zip(&coef[1..]).map(|(t, c)| c * t.value(&o.coded)).sum::<f64>()).map(|e| e * e).sum();
    let df_res = obs.len().saturating_sub(terms.len() + 1);
    let residual_sd = (df_res > 0).then(|| (residual / df_res as f64).sqrt());
    let (Some(n), Some(c)) = (noise::choose_noise(noise::pure_error(obs).as_ref(), residual_sd, df_res), linalg::inverse(&linalg::gram(&cols))) else {
        return (terms, "every estimable quadratic term (no noise estimate to test them)".into());
    };
    use statrs::distribution::{ContinuousCDF, StudentsT};
    let Some(t_crit) = StudentsT::new(0.0, 1.0, n.df as f64).ok().map(|t| t.inverse_cdf(1.0 - opts.alpha / 2.0)) else {
        return (terms, "every estimable quadratic term (no noise estimate to test them)".into());
    };
    let mut out = kept.to_vec();
    let mut verdicts = Vec::new();
    for (j, t) in terms.iter().enumerate().skip(kept.len()) {
        let se = n.sd * c[j + 1][j + 1].max(0.0).sqrt();
        let ratio = coef[j + 1].abs() / se;
        verdicts.push(format!("{} t = {}", t.name(names), crate::util::sig(ratio, 3)));
        if ratio > t_crit {
            out.push(*t);
        }
    }
    let source = match n.source {
        NoiseSource::PureError => "pure error",
        NoiseSource::Residual => "residual",
    };
    let note = format!("quadratic terms kept when |t| > {} (t(1 - alpha/2; {} df, {source})): {}", crate::util::sig(t_crit, 4), n.df, verdicts.join(", "));
    (out, note)
}

/// The k main effects, then every two-factor interaction (i < j).
fn main_effects_and_interactions(k: usize) -> Vec<Word> {
    let mut c: Vec<Word> = (0..k).map(Word::factor).collect();
    for i in 0..k {
        for j in i + 1..k {
            c.push(Word::factor(i).times(Word::factor(j)));
        }
    }
    c
}

/// Candidate terms after aliasing and rank: the estimable ones, the alias
/// groups merged into them, and the terms dropped with the reason.
struct Terms {
    estimable: Vec<Word>,
    aliases: Vec<AliasGroup>,
    inestimable: Vec<String>,
}

/// Aliasing first: columns equal up to sign over the runs present are
/// merged into one term named after the first; columns equal to ±1 are the
/// intercept's. Then rank: a column that is a linear combination of the
/// intercept and earlier terms is dropped.
fn estimable_terms(candidates: &[Word], obs: &[Observation], names: &[String]) -> Terms {
    let column = |w: Word| -> Vec<f64> { obs.iter().map(|o| w.sign(&o.coded)).collect() };
    let ones = vec![1.0; obs.len()];
    let mut reps: Vec<(Word, Vec<f64>)> = Vec::new();
    let mut aliases: Vec<AliasGroup> = Vec::new();
    let mut inestimable: Vec<String> = Vec::new();
    for &w in candidates {
        let col = column(w);
        if same_up_to_sign(&col, &ones).is_some() {
            inestimable.push(format!("{} (constant on the factorial runs present: aliased with the intercept; centre points would measure curvature, not this effect)", w.name(names)));
            continue;
        }
        match reps.iter().position(|(_, c)| same_up_to_sign(&col, c).is_some()) {
            Some(r) => {
                let sign = if same_up_to_sign(&col, &reps[r].1) == Some(true) { "" } else { "-" };
                let rep = reps[r].0.name(names);
                match aliases.iter_mut().find(|a| a.term == rep) {
                    Some(g) => g.aliases.push(format!("{sign}{}", w.name(names))),
                    None => aliases.push(AliasGroup { term: rep, aliases: vec![format!("{sign}{}", w.name(names))] }),
                }
            }
            None => reps.push((w, col)),
        }
    }
    let cols: Vec<Vec<f64>> = reps.iter().map(|(_, c)| c.clone()).collect();
    let mut estimable = Vec::new();
    for ((w, _), keep) in reps.iter().zip(linalg::independent_columns(&[ones], &cols, RANK_TOLERANCE)) {
        if keep {
            estimable.push(*w);
        } else {
            inestimable.push(format!("{} (linear combination of earlier terms on the factorial runs present)", w.name(names)));
        }
    }
    Terms { estimable, aliases, inestimable }
}

/// Term selection: the user's terms, every estimable term, or the effects
/// Lenth's test finds active (with the main effects of active interactions
/// kept), with a note saying which.
fn select_terms(estimable: &[Word], lenth_result: Option<&Lenth>, full_df: isize, opts: &FitOptions) -> (Vec<Word>, String) {
    // Lenth's test has no power below ~7 effects (with 3, t(0.975; 1) = 12.7
    // rejects everything): then every estimable term is kept.
    let enough = estimable.len() >= MIN_LENTH_EFFECTS;
    if opts.terms.is_some() {
        return (estimable.to_vec(), "terms fixed by the user".to_string());
    }
    let use_lenth = match opts.selection {
        Selection::All => false,
        Selection::Lenth => true,
        Selection::Auto => full_df < 3,
    };
    if !use_lenth {
        return (estimable.to_vec(), format!("all estimable terms ({full_df} residual degrees of freedom)"));
    }
    if !enough {
        let why = if opts.selection == Selection::Lenth {
            format!("all estimable terms: Lenth's test needs at least {MIN_LENTH_EFFECTS} effects, this design has {}", estimable.len())
        } else {
            format!("all estimable terms ({full_df} residual degrees of freedom)")
        };
        return (estimable.to_vec(), why);
    }
    let Some(l) = lenth_result else {
        return (estimable.to_vec(), "all estimable terms (too few factorial effects for Lenth's test)".to_string());
    };
    let mut keep: Vec<Word> = estimable.iter().zip(&l.active).filter(|(_, a)| **a).map(|(w, _)| *w).collect();
    // Hierarchy: a kept interaction keeps its main effects.
    for w in keep.clone() {
        for i in w.factors() {
            let m = Word::factor(i);
            if w.len() > 1 && !keep.contains(&m) && estimable.contains(&m) {
                keep.push(m);
            }
        }
    }
    keep.sort_by_key(|w| estimable.iter().position(|e| e == w));
    let note = format!(
        "Lenth: PSE = {}, ME = {} at alpha = {} ({} of {} effects active; parents of active interactions kept)",
        crate::util::sig(l.pse, 4),
        crate::util::sig(l.margin_of_error, 4),
        l.alpha,
        l.active.iter().filter(|a| **a).count(),
        l.active.len()
    );
    (keep, note)
}

/// Relative singular-value cut-off below which a term column counts as a
/// combination of the others (the columns are ±1, 0: exact dependence
/// leaves singular values at rounding level, ~1e-15).
const RANK_TOLERANCE: f64 = 1e-8;

/// `Some(true)` if a == b, `Some(false)` if a == −b, elementwise within 1e-9.
fn same_up_to_sign(a: &[f64], b: &[f64]) -> Option<bool> {
    let close = |s: f64| a.iter().zip(b).all(|(x, y)| (x - s * y).abs() < 1e-9);
    if close(1.0) {
        Some(true)
    } else if close(-1.0) {
        Some(false)
    } else {
        None
    }
}

/// Are the intercept and the columns of `terms` linearly independent on
/// the runs `rows`?
fn independent(rows: &[Observation], terms: &[Term]) -> bool {
    let cols = design_columns(rows, terms);
    linalg::rank(&cols, RANK_TOLERANCE) == cols.len()
}

/// The intercept column and one column per term over `rows`.
fn design_columns(rows: &[Observation], terms: &[Term]) -> Vec<Vec<f64>> {
    std::iter::once(vec![1.0; rows.len()]).chain(terms.iter().map(|t| rows.iter().map(|o| t.value(&o.coded)).collect())).collect()
}

/// Least squares `[c0, c(terms)…]` by Householder QR; `None` with fewer
/// observations than coefficients. The caller guarantees full rank.
fn least_squares(obs: &[Observation], terms: &[Term]) -> Option<Vec<f64>> {
    let y: Vec<f64> = obs.iter().map(|o| o.y).collect();
    linalg::least_squares(&design_columns(obs, terms), &y)
}

fn mean_of(obs: &[Observation], pick: impl Fn(&Observation) -> bool) -> Option<f64> {
    let v: Vec<f64> = obs.iter().filter(|o| pick(o)).map(|o| o.y).collect();
    (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
}

/// Centre mean minus factorial mean, tested with t(1 − α/2; df) on the
/// noise (pure error when there is any, else the residuals).
fn curvature(obs: &[Observation], noise: Option<Noise>, alpha: f64) -> Option<Curvature> {
    let nc = obs.iter().filter(|o| o.is_center()).count() as f64;
    let nf = obs.iter().filter(|o| o.is_factorial()).count() as f64;
    let center_mean = mean_of(obs, Observation::is_center)?;
    let factorial_mean = mean_of(obs, Observation::is_factorial)?;
    let difference = center_mean - factorial_mean;
    let standard_error = noise.map(|n| n.sd * (1.0 / nf + 1.0 / nc).sqrt());
    let significant = noise.zip(standard_error).and_then(|(n, se)| {
        use statrs::distribution::{ContinuousCDF, StudentsT};
        let t = StudentsT::new(0.0, 1.0, n.df as f64).ok()?.inverse_cdf(1.0 - alpha / 2.0);
        Some(difference.abs() > t * se)
    });
    Some(Curvature { center_mean, factorial_mean, difference, standard_error, noise_source: noise.map(|n| n.source), significant })
}

fn main_effects(names: &[String], obs: &[Observation]) -> Vec<MainEffect> {
    names
        .iter()
        .enumerate()
        .filter_map(|(i, n)| {
            Some(MainEffect {
                factor: n.clone(),
                low: mean_of(obs, |o| o.is_factorial() && o.coded[i] < 0.0)?,
                center: mean_of(obs, Observation::is_center),
                high: mean_of(obs, |o| o.is_factorial() && o.coded[i] > 0.0)?,
            })
        })
        .collect()
}

fn interactions(names: &[String], obs: &[Observation]) -> Vec<Interaction> {
    let mut out = Vec::new();
    for i in 0..names.len() {
        for j in i + 1..names.len() {
            let m = |si: f64, sj: f64| mean_of(obs, |o| o.is_factorial() && o.coded[i] * si > 0.0 && o.coded[j] * sj > 0.0);
            if let (Some(a), Some(b), Some(c), Some(d)) = (m(-1.0, -1.0), m(-1.0, 1.0), m(1.0, -1.0), m(1.0, 1.0)) {
                out.push(Interaction { factors: [names[i].clone(), names[j].clone()], means: [[a, b], [c, d]] });
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::doe::Design;
    use rand::{Rng, SeedableRng};

    fn terms(words: &[Word]) -> Vec<Term> {
        words.iter().map(|&w| Term::from(w)).collect()
    }

    fn factors(k: usize) -> Vec<Factor> {
        (0..k).map(|i| Factor::new(format!("x{i}"), -1.0, 1.0).unwrap()).collect()
    }

    fn observe(d: &Design, mut f: impl FnMut(&[f64]) -> f64) -> Vec<Observation> {
        d.runs().into_iter().map(|r| Observation { run: r.run, y: f(&r.coded), coded: r.coded }).collect()
    }

    fn truth(x: &[f64]) -> f64 {
        1.61 + 0.3 * x[0] - 0.2 * x[1] + 0.05 * x[2] + 0.1 * x[0] * x[1] - 0.07 * x[1] * x[3]
    }

    fn coef(f: &ResponseFit, name: &str) -> f64 {
        f.term_names.iter().position(|t| t == name).map_or(0.0, |i| f.terms[i].1)
    }

    #[test]
    fn recovers_exact_coefficients_without_noise() {
        let d = Design::new(factors(4), &[], 1).unwrap();
        let fit = fit_response("y", &d.factors, &observe(&d, truth), &FitOptions { selection: Selection::All, ..Default::default() }).unwrap();
        assert!((fit.intercept - 1.61).abs() < 1e-12);
        assert!((coef(&fit, "x0") - 0.3).abs() < 1e-12);
        assert!((coef(&fit, "x1*x3") + 0.07).abs() < 1e-12);
        assert!(coef(&fit, "x2*x3").abs() < 1e-12);
        assert!((fit.r2 - 1.0).abs() < 1e-12);
    }

    /// y = 3 + x0 − 2 x1 + 0.5 x0x1 + 1.5 x0² − 0.7 x1² on a rotatable
    /// central composite design (2², one centre point, α = √2): the fixed
    /// quadratic model recovers every coefficient to rounding.
    #[test]
    fn central_composite_recovers_a_quadratic_exactly() {
        let d = Design::new(factors(2), &[], 1).unwrap().with_axial(2f64.sqrt()).unwrap();
        let y = |x: &[f64]| 3.0 + x[0] - 2.0 * x[1] + 0.5 * x[0] * x[1] + 1.5 * x[0] * x[0] - 0.7 * x[1] * x[1];
        let fixed = vec![Word(1).into(), Word(2).into(), Word(3).into(), Term::Square(0), Term::Square(1)];
        let fit = fit_response("y", &d.factors, &observe(&d, y), &FitOptions { terms: Some(fixed), ..Default::default() }).unwrap();
        assert_eq!(fit.term_names, ["x0", "x1", "x0*x1", "x0^2", "x1^2"]);
        for (name, want) in [("x0", 1.0), ("x1", -2.0), ("x0*x1", 0.5), ("x0^2", 1.5), ("x1^2", -0.7)] {
            assert!((coef(&fit, name) - want).abs() < 1e-12, "{name}: {}", coef(&fit, name));
        }
        assert!((fit.intercept - 3.0).abs() < 1e-12);
        // Without --terms the squares are offered: both kept (no noise).
        let auto = fit_response("y", &d.factors, &observe(&d, y), &FitOptions::default()).unwrap();
        assert!(auto.term_names.contains(&"x0^2".to_string()) && auto.term_names.contains(&"x1^2".to_string()), "{:?} {}", auto.term_names, auto.selection);
    }

    /// Replicated CCD (2 replicates, 3 centre points, α = √2) with noise SD
    /// 0.02: a real square (2.0 on x0²) has t ≈ 2/0.01 ≫ t(0.975; df) and is
    /// kept; a null one (x1²) has |t| below it and is dropped, judged on
    /// pure error.
    #[test]
    fn quadratic_terms_are_selected_on_pure_error() {
        let d = Design::new(factors(2), &[], 3).unwrap().replicated(2, 1).unwrap().with_axial(2f64.sqrt()).unwrap();
        let mut rng = rand_pcg::Pcg64::seed_from_u64(11);
        let obs = observe(&d, |x| 1.0 + 0.5 * x[0] + 2.0 * x[0] * x[0] + 0.02 * (rng.random::<f64>() - 0.5) * 12f64.sqrt());
        let fit = fit_response("y", &d.factors, &obs, &FitOptions::default()).unwrap();
        assert!(fit.term_names.contains(&"x0^2".to_string()), "{:?}: {}", fit.term_names, fit.selection);
        assert!(!fit.term_names.contains(&"x1^2".to_string()), "{:?}: {}", fit.term_names, fit.selection);
        assert!(fit.selection.contains("pure error"), "{}", fit.selection);
        assert!((coef(&fit, "x0^2") - 2.0).abs() < 0.05, "{}", coef(&fit, "x0^2"));
    }

    #[test]
    fn squares_without_axial_runs_are_refused() {
        let d = Design::new(factors(2), &[], 2).unwrap();
        let obs = observe(&d, |x| x[0] * x[0] + x[1]);
        let opts = FitOptions { terms: Some(vec![Word(2).into(), Term::Square(0)]), ..Default::default() };
        let fit = fit_response("y", &d.factors, &obs, &opts).unwrap();
        assert_eq!(fit.term_names, ["x1"]);
        assert!(fit.inestimable.iter().any(|t| t.starts_with("x0^2 (no axial runs")), "{:?}", fit.inestimable);
    }

    #[test]
    fn recovers_coefficients_within_noise_bound() {
        // σ = 0.01 on 16 + 4 runs: a coefficient of an orthogonal ±1 column
        // has standard error σ/√16 = 0.0025 (centre runs add nothing to it);
        // 4 standard errors = 0.01 bounds all 11 at ~1 − 11·6e-5.
        let d = Design::new(factors(4), &[], 4).unwrap();
        let mut rng = rand_pcg::Pcg64::seed_from_u64(7);
        let obs = observe(&d, |x| truth(x) + 0.01 * (rng.random::<f64>() - 0.5) * 12f64.sqrt());
        let fit = fit_response("y", &d.factors, &obs, &FitOptions { selection: Selection::All, ..Default::default() }).unwrap();
        for (name, want) in [("x0", 0.3), ("x1", -0.2), ("x2", 0.05), ("x3", 0.0), ("x0*x1", 0.1), ("x1*x3", -0.07), ("x0*x2", 0.0)] {
            assert!((coef(&fit, name) - want).abs() < 0.01, "{name}: {} vs {want}", coef(&fit, name));
        }
        assert!(fit.residual_sd.unwrap() < 0.02);
    }

    #[test]
    fn aliased_terms_are_merged_not_solved() {
        // 2^(5-1), E = ABCD: 2FIs are aliased with 3FIs only, but a 2^(4-1)
        // with D = ABC aliases AB with CD, which the fit must merge.
        let d = Design::new(factors(4), &["D=ABC".into()], 0).unwrap();
        let obs = observe(&d, |x| 2.0 + x[0] + 0.5 * x[0] * x[1]);
        let fit = fit_response("y", &d.factors, &obs, &FitOptions { selection: Selection::All, ..Default::default() }).unwrap();
        let g = fit.aliases.iter().find(|a| a.term == "x0*x1").expect("AB alias group");
        assert_eq!(g.aliases, vec!["x2*x3"]);
        assert!(!fit.term_names.contains(&"x2*x3".to_string()));
        assert!((coef(&fit, "x0*x1") - 0.5).abs() < 1e-12);
        assert!(fit.terms.iter().all(|(_, c)| c.is_finite() && c.abs() < 10.0));
    }

    /// 2³ with every x0 = −1 run failed and two centre runs: over all runs
    /// x0 looks estimable (the centres separate it from the intercept), but
    /// on the four factorial runs left it is constant, so its "estimate"
    /// would be centre-point curvature. It is refused with that reason; x1
    /// is still fitted.
    #[test]
    fn terms_constant_on_the_factorial_runs_are_refused() {
        let d = Design::new(factors(3), &[], 2).unwrap();
        let obs: Vec<Observation> = observe(&d, |x| 1.0 + 0.5 * x[0] - x[1] + 0.3 * x[0] * x[0])
            .into_iter()
            .filter(|o| !(o.is_factorial() && o.coded[0] < 0.0))
            .collect();
        let opts = FitOptions { terms: Some(terms(&[Word::factor(0), Word::factor(1)])), selection: Selection::All, ..Default::default() };
        let fit = fit_response("y", &d.factors, &obs, &opts).unwrap();
        assert_eq!(fit.term_names, vec!["x1"]);
        assert!(fit.inestimable.iter().any(|t| t.starts_with("x0 (constant on the factorial runs present") && t.contains("curvature")), "{:?}", fit.inestimable);
        assert!((coef(&fit, "x1") + 1.0).abs() < 1e-12);
        let words = [Word::factor(0), Word::factor(1)];
        let fact: Vec<Observation> = obs.iter().filter(|o| o.is_factorial()).cloned().collect();
        let t = terms(&words);
        assert!(!independent(&fact, &t) && independent(&obs, &t));
    }

    /// 2³ × 2 replicates + 2 centre points, y = 1 + x0 + d where the
    /// deviations d are ±δ_p on the two replicates of point p and ±0.05 on
    /// the centres. By hand: each pair contributes 2δ² to SS_pe (df 1), so
    /// SS_pe = 2Σδ² + 2·0.05² on 9 df; the main-effects model fits every
    /// pair's mean and the centre mean exactly (the pair means are 1 + x0,
    /// the centre mean 1), so SS_res = SS_pe and the lack of fit, on
    /// 18 − 4 − 9 = 5 df, is 0. The columns are orthogonal: SE(c0) =
    /// s_pe/√18, SE(c_i) = s_pe/√16 (centre rows are 0 in them).
    #[test]
    fn replicated_design_gives_pure_error_lack_of_fit_and_standard_errors() {
        let d = Design::new(factors(3), &[], 2).unwrap().replicated(2, 1).unwrap();
        let delta = [0.01, 0.02, 0.03, 0.04, 0.05, 0.06, 0.07, 0.08];
        let obs: Vec<Observation> = d
            .runs()
            .into_iter()
            .map(|r| {
                let dev = if r.center { 0.05 } else { delta[(r.run - 1) % 8] };
                let sign = if r.replicate == 1 { 1.0 } else { -1.0 };
                Observation { run: r.run, y: 1.0 + r.coded[0] + sign * dev, coded: r.coded }
            })
            .collect();
        let opts = FitOptions { terms: Some(terms(&[Word::factor(0), Word::factor(1), Word::factor(2)])), ..Default::default() };
        let fit = fit_response("y", &d.factors, &obs, &opts).unwrap();
        let ss_pe = 2.0 * delta.iter().map(|x| x * x).sum::<f64>() + 2.0 * 0.05 * 0.05;
        let pe = fit.pure_error.as_ref().unwrap();
        assert_eq!((pe.df, pe.repeated_points), (9, 9));
        assert!((pe.ss - ss_pe).abs() < 1e-14, "{} vs {ss_pe}", pe.ss);
        let lof = fit.lack_of_fit.as_ref().unwrap();
        assert_eq!(lof.df, 5);
        assert!(lof.ss < 1e-14 && lof.f.unwrap() < 1e-10 && lof.p.unwrap() > 0.999_999, "{lof:?}");
        let e = fit.standard_errors.as_ref().unwrap();
        assert_eq!((e.noise.source, e.noise.df), (NoiseSource::PureError, 9));
        let s = (ss_pe / 9.0).sqrt();
        assert!((e.terms["1"] - s / 18f64.sqrt()).abs() < 1e-14 && (e.terms["x2"] - s / 4.0).abs() < 1e-14, "{e:?}");
        let cov = fit.covariance.as_ref().unwrap();
        assert_eq!(cov.terms, ["1", "x0", "x1", "x2"]);
        assert!((cov.matrix[1][1] - s * s / 16.0).abs() < 1e-15 && cov.matrix[1][2].abs() < 1e-15);
        assert_eq!(fit.curvature.as_ref().unwrap().noise_source, Some(NoiseSource::PureError));
        // PRESS ≥ the residual sum of squares (each run predicted without itself).
        assert!(fit.press.unwrap() > ss_pe && fit.prediction_error_loo.unwrap() > fit.relative_prediction_error.unwrap());
    }

    #[test]
    fn missing_run_makes_terms_inestimable_instead_of_nan() {
        let d = Design::new(factors(3), &[], 0).unwrap();
        let mut obs = observe(&d, |x| 1.0 + x[0] - x[1]);
        obs.truncate(6); // two runs failed: 6 runs cannot carry 6 terms + intercept
        let fit = fit_response("y", &d.factors, &obs, &FitOptions { selection: Selection::All, ..Default::default() }).unwrap();
        assert!(!fit.inestimable.is_empty(), "{fit:?}");
        assert!(fit.terms.iter().all(|(_, c)| c.is_finite() && c.abs() < 10.0));
        assert!((coef(&fit, "x0") - 1.0).abs() < 1e-9);
    }

    #[test]
    fn curvature_is_detected_on_a_quadratic_response() {
        let d = Design::new(factors(3), &[], 3).unwrap();
        let mut rng = rand_pcg::Pcg64::seed_from_u64(3);
        let obs = observe(&d, |x| 1.0 + x[0] - 0.8 * x[1] * x[1] + 0.01 * (rng.random::<f64>() - 0.5));
        let fit = fit_response("y", &d.factors, &obs, &FitOptions { terms: Some(terms(&[Word(1), Word(2), Word(4)])), ..Default::default() }).unwrap();
        let c = fit.curvature.unwrap();
        assert!((c.difference - 0.8).abs() < 0.02, "{c:?}");
        assert_eq!(c.significant, Some(true));
        // Without curvature the same test stays quiet.
        let obs = observe(&d, |x| 1.0 + x[0] + 0.01 * (rng.random::<f64>() - 0.5));
        let fit = fit_response("y", &d.factors, &obs, &FitOptions { terms: Some(terms(&[Word(1), Word(2), Word(4)])), ..Default::default() }).unwrap();
        assert_eq!(fit.curvature.unwrap().significant, Some(false));
    }

    #[test]
    fn lenth_selects_the_active_terms_of_a_saturated_design() {
        // 2^(5-1): 16 runs for 15 main + 2FI terms, saturated. Normal noise
        // σ = 0.02 gives each effect a standard error 2σ/√16 = 0.01; the true
        // effects are 6–8 of those. Lenth at α = 0.05 (ME ≈ 2.57·PSE, PSE
        // ≈ 1–1.3 standard errors) puts the cut near 3 standard errors, so each
        // true term is missed with probability ≲ P(Z > 3) ≈ 0.001: bound
        // detection ≥ 0.95. Of the 1 200 inactive calls about α are false
        // positives; those of one draw share a PSE, so their spread is wider
        // than binomial: bound 0.10.
        let d = Design::new(factors(5), &["E=ABCD".into()], 0).unwrap();
        let (mut found, mut false_positive) = ([0usize; 3], 0usize);
        let draws = 100;
        for seed in 0..draws {
            let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
            let mut normal = || {
                let (u1, u2): (f64, f64) = (rng.random::<f64>().max(1e-300), rng.random());
                (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
            };
            let obs = observe(&d, |x| 3.0 + 0.04 * x[0] - 0.035 * x[2] + 0.03 * x[0] * x[2] + 0.02 * normal());
            let fit = fit_response("y", &d.factors, &obs, &FitOptions::default()).unwrap();
            assert!(fit.selection.starts_with("Lenth"), "{}", fit.selection);
            let active: Vec<&str> = fit.effects.iter().filter(|e| e.active == Some(true)).map(|e| e.term.as_str()).collect();
            for (n, t) in ["x0", "x2", "x0*x2"].iter().enumerate() {
                found[n] += active.contains(t) as usize;
            }
            false_positive += active.iter().filter(|t| !["x0", "x2", "x0*x2"].contains(t)).count();
        }
        for (n, f) in found.iter().enumerate() {
            assert!(*f as f64 / draws as f64 >= 0.95, "term {n} found in {f}/{draws} draws");
        }
        let rate = false_positive as f64 / (12 * draws) as f64;
        eprintln!("Lenth: found {found:?} of {draws}, false-positive rate {rate}");
        assert!(rate <= 0.10, "false-positive rate {rate}");
    }

    #[test]
    fn lenth_is_not_used_on_too_few_effects() {
        // 2^2 + 1: three effects; Lenth would need |effect| > 12.7·1.5·median.
        let d = Design::new(factors(2), &[], 1).unwrap();
        let obs = observe(&d, |x| 1.0 + 0.3 * x[0] + 0.1 * x[1] + 0.02 * x[0] * x[1]);
        let fit = fit_response("y", &d.factors, &obs, &FitOptions { selection: Selection::Lenth, ..Default::default() }).unwrap();
        assert!(fit.selection.contains("needs at least 7 effects"), "{}", fit.selection);
        assert_eq!(fit.term_names, vec!["x0", "x1", "x0*x1"]);
    }

    #[test]
    fn main_effect_means_by_hand() {
        let d = Design::new(factors(2), &[], 1).unwrap();
        let obs = observe(&d, |x| 10.0 + 2.0 * x[0] + x[1]);
        let fit = fit_response("y", &d.factors, &obs, &FitOptions::default()).unwrap();
        assert_eq!(fit.main_effects[0], MainEffect { factor: "x0".into(), low: 8.0, center: Some(10.0), high: 12.0 });
        assert_eq!(fit.interactions[0].means, [[7.0, 9.0], [11.0, 13.0]]);
    }
}
