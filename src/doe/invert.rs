//! Inversion of response equations: the coded factors whose predictions best
//! match a target powder (docs/doe.md#inversion).
//!
//! Objective `f(x) = Σ_r w_r ((ŷ_r(x) − t_r)/t_r)²` over a box of coded
//! bounds. Each ŷ_r is multilinear, so f is a polynomial of degree ≤ 2k that
//! is not convex. Search: every vertex of the box (k ≤ 10) plus a seeded
//! Latin-hypercube set, the best distinct starts polished by a projected
//! Levenberg–Marquardt iteration on the residuals
//! `r_r = √w_r (ŷ_r − t_r)/t_r`. The result does not hinge on one lucky start.

use super::model::{Equation, Model};
use rand::seq::SliceRandom;
use rayon::prelude::*;
use rand::{Rng, SeedableRng};

/// One response in the objective.
#[derive(Debug, Clone, PartialEq)]
pub struct Target {
    pub response: String,
    pub value: f64,
    pub weight: f64,
}

/// Why an inversion cannot run.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum InvertError {
    #[error("no responses to match: the model has {model:?}, the target has {target:?}")]
    NothingToMatch { model: Vec<String>, target: Vec<String> },
    #[error("response `{0}`: the model has no equation for it")]
    UnknownResponse(String),
    #[error("response `{0}`: target 0 cannot enter a relative objective ((ŷ − t)/t)")]
    ZeroTarget(String),
    #[error("response `{0}`: weight must be a finite number ≥ 0, got {1}")]
    BadWeight(String, f64),
    #[error("bounds: expected {want} coded (low, high) pairs with low ≤ high, got {got:?}")]
    BadBounds { want: usize, got: Vec<(f64, f64)> },
}

/// Search settings.
#[derive(Debug, Clone)]
pub struct InvertOptions {
    /// Latin-hypercube starts in addition to the box vertices.
    pub random_starts: usize,
    /// Starts polished by the local method (best objective first).
    pub polished: usize,
    pub seed: u64,
    /// Starts tried before the vertices and the sample (e.g. a nearby optimum).
    pub starts: Vec<Vec<f64>>,
}

impl Default for InvertOptions {
    fn default() -> Self {
        InvertOptions { random_starts: 256, polished: 12, seed: 1, starts: Vec::new() }
    }
}

/// The optimum and everything reported about it.
#[derive(Debug, Clone, PartialEq)]
pub struct Inversion {
    pub coded: Vec<f64>,
    pub objective: f64,
    /// Per target (in the order given): ŷ at the optimum.
    pub predicted: Vec<f64>,
    /// (ŷ − t)/t per target.
    pub relative_deviation: Vec<f64>,
    /// ∂ŷ_r/∂x_i at the optimum, coded units: `jacobian[r][i]`.
    pub jacobian: Vec<Vec<f64>>,
    /// Smallest and largest ŷ_r reachable within the bounds, per target.
    pub reachable: Vec<(f64, f64)>,
    /// Targets outside their reachable range.
    pub out_of_reach: Vec<String>,
    /// Factors whose optimum lies outside the fitted range [−1, 1].
    pub outside_fitted_range: Vec<String>,
    pub starts_evaluated: usize,
    pub starts_polished: usize,
}

struct Problem<'a> {
    eqs: Vec<&'a Equation>,
    targets: &'a [Target],
}

impl Problem<'_> {
    fn residuals(&self, x: &[f64]) -> Vec<f64> {
        self.eqs.iter().zip(self.targets).map(|(e, t)| t.weight.sqrt() * (e.eval(x) - t.value) / t.value).collect()
    }

    fn objective(&self, x: &[f64]) -> f64 {
        self.residuals(x).iter().map(|r| r * r).sum()
    }

    fn jacobian(&self, x: &[f64]) -> Vec<Vec<f64>> {
        self.eqs.iter().zip(self.targets).map(|(e, t)| e.gradient(x).into_iter().map(|g| t.weight.sqrt() * g / t.value).collect()).collect()
    }
}

/// Minimise the objective of `targets` within coded `bounds`.
pub fn invert(model: &Model, targets: &[Target], bounds: &[(f64, f64)], opts: &InvertOptions) -> Result<Inversion, InvertError> {
    let k = model.factors.len();
    if bounds.len() != k || bounds.iter().any(|(l, h)| !(l.is_finite() && h.is_finite() && l <= h)) {
        return Err(InvertError::BadBounds { want: k, got: bounds.to_vec() });
    }
    if targets.is_empty() {
        return Err(InvertError::NothingToMatch { model: model.equations.iter().map(|e| e.name.clone()).collect(), target: Vec::new() });
    }
    let mut eqs = Vec::new();
    for t in targets {
        eqs.push(model.equation(&t.response).ok_or_else(|| InvertError::UnknownResponse(t.response.clone()))?);
        if t.value == 0.0 || !t.value.is_finite() {
            return Err(InvertError::ZeroTarget(t.response.clone()));
        }
        if !(t.weight.is_finite() && t.weight >= 0.0) {
            return Err(InvertError::BadWeight(t.response.clone(), t.weight));
        }
    }
    let problem = Problem { eqs, targets };

    let starts = start_points(bounds, opts);
    let mut scored: Vec<(f64, Vec<f64>)> = starts.iter().map(|x| (problem.objective(x), x.clone())).collect();
    scored.sort_by(|a, b| a.0.total_cmp(&b.0));
    // The best starts are polished in parallel; the optimum is the first
    // best in start order, so the result does not depend on the threads.
    let polished: Vec<(f64, Vec<f64>)> = scored
        .par_iter()
        .take(opts.polished.max(1))
        .map(|(_, x0)| {
            let x = polish(&problem, x0, bounds);
            (problem.objective(&x), x)
        })
        .collect();
    let n_polished = polished.len();
    let best = polished.into_iter().reduce(|best, c| if c.0 < best.0 { c } else { best });
    let (objective, coded) = best.expect("at least one start");
    let predicted: Vec<f64> = problem.eqs.iter().map(|e| e.eval(&coded)).collect();
    let reachable: Vec<(f64, f64)> = problem.eqs.iter().map(|e| e.range_over_box(bounds)).collect();
    Ok(Inversion {
        relative_deviation: predicted.iter().zip(targets).map(|(p, t)| (p - t.value) / t.value).collect(),
        jacobian: problem.eqs.iter().map(|e| e.gradient(&coded)).collect(),
        out_of_reach: targets.iter().zip(&reachable).filter(|(t, (lo, hi))| t.value < *lo || t.value > *hi).map(|(t, _)| t.response.clone()).collect(),
        outside_fitted_range: model.factors.iter().zip(&coded).filter(|(_, x)| x.abs() > 1.0 + 1e-9).map(|(f, _)| f.name.clone()).collect(),
        predicted,
        reachable,
        objective,
        coded,
        starts_evaluated: starts.len(),
        starts_polished: n_polished,
    })
}

/// Box vertices (for k ≤ 10), the box centre, and a Latin-hypercube sample.
fn start_points(bounds: &[(f64, f64)], opts: &InvertOptions) -> Vec<Vec<f64>> {
    let k = bounds.len();
    let mut pts: Vec<Vec<f64>> = opts.starts.iter().filter(|x| x.len() == k).map(|x| x.iter().zip(bounds).map(|(v, (l, h))| v.clamp(*l, *h)).collect()).collect();
    pts.push(bounds.iter().map(|(l, h)| 0.5 * (l + h)).collect());
    if k <= 10 {
        for v in 0..(1u64 << k) {
            pts.push(bounds.iter().enumerate().map(|(i, b)| if v & (1 << i) != 0 { b.1 } else { b.0 }).collect());
        }
    }
    let n = opts.random_starts;
    if n > 0 {
        let mut rng = rand_pcg::Pcg64::seed_from_u64(opts.seed);
        let mut strata: Vec<Vec<usize>> = (0..k).map(|_| (0..n).collect()).collect();
        strata.iter_mut().for_each(|s| s.shuffle(&mut rng));
        for j in 0..n {
            let point = bounds.iter().zip(&strata).map(|((l, h), s)| l + (h - l) * (s[j] as f64 + rng.random::<f64>()) / n as f64);
            pts.push(point.collect());
        }
    }
    pts
}

/// Projected Levenberg–Marquardt from `x0`: coordinates at a bound whose
/// gradient points outward are held; steps are clamped into the box and
/// accepted only when they lower the objective.
fn polish(p: &Problem, x0: &[f64], bounds: &[(f64, f64)]) -> Vec<f64> {
    let k = x0.len();
    let mut x = x0.to_vec();
    let mut f = p.objective(&x);
    let mut lambda = 1e-3;
    for _ in 0..500 {
        let r = p.residuals(&x);
        let j = p.jacobian(&x);
        let g: Vec<f64> = (0..k).map(|i| j.iter().zip(&r).map(|(row, ri)| row[i] * ri).sum()).collect();
        let free: Vec<usize> = (0..k)
            .filter(|&i| {
                let at_low = x[i] <= bounds[i].0 + 1e-12 && g[i] > 0.0;
                let at_high = x[i] >= bounds[i].1 - 1e-12 && g[i] < 0.0;
                !(at_low || at_high) && bounds[i].1 > bounds[i].0
            })
            .collect();
        let gnorm: f64 = free.iter().map(|&i| g[i] * g[i]).sum::<f64>().sqrt();
        if free.is_empty() || gnorm < 1e-15 || f < 1e-30 {
            break;
        }
        // Normal equations on the free coordinates: (JᵀJ + λ·(diag + ε)) d = −g.
        let m = free.len();
        let mut a = vec![vec![0.0; m]; m];
        for (ai, &i) in free.iter().enumerate() {
            for (bi, &l) in free.iter().enumerate() {
                a[ai][bi] = j.iter().map(|row| row[i] * row[l]).sum();
            }
        }
        let rhs: Vec<f64> = free.iter().map(|&i| -g[i]).collect();
        let mut improved = false;
        for _ in 0..30 {
            let mut sys = a.clone();
            for (ai, row) in sys.iter_mut().enumerate() {
                row[ai] += lambda * (row[ai] + 1e-9);
            }
            let Some(d) = super::linalg::solve(&sys, &rhs) else {
                lambda *= 10.0;
                continue;
            };
            let mut xn = x.clone();
            for (ai, &i) in free.iter().enumerate() {
                xn[i] = (x[i] + d[ai]).clamp(bounds[i].0, bounds[i].1);
            }
            let fn_ = p.objective(&xn);
            if fn_ < f {
                let done = f - fn_ <= 1e-15 * (1.0 + f);
                x = xn;
                f = fn_;
                lambda = (lambda / 3.0).max(1e-12);
                improved = !done;
                break;
            }
            lambda *= 4.0;
            if lambda > 1e12 {
                break;
            }
        }
        if !improved {
            break;
        }
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::doe::{Factor, Word};

    fn model() -> Model {
        // Four responses of four factors, linear part dominant (injective on the box).
        let eq = |name: &str, c0: f64, lin: [f64; 4], ab: f64| Equation {
            name: name.into(),
            unit: None,
            intercept: c0,
            terms: (0..4).map(|i| (Word::factor(i).into(), lin[i])).chain([(Word(0b11).into(), ab)]).collect(),
            noise: Default::default(),
        };
        Model {
            factors: (0..4).map(|i| Factor::new(format!("x{i}"), 0.0, 1.0).unwrap()).collect(),
            units: vec![None; 4],
            equations: vec![
                eq("a", 5.0, [1.0, 0.2, 0.1, 0.0], 0.1),
                eq("b", 4.0, [0.1, 1.0, 0.0, 0.2], -0.1),
                eq("c", 6.0, [0.0, 0.1, 1.0, 0.3], 0.05),
                eq("d", 3.0, [0.2, 0.0, 0.1, 1.0], 0.0),
            ],
        }
    }

    #[test]
    fn recovers_known_parameters() {
        let m = model();
        let truth = [0.3, -0.7, 0.55, -0.1];
        let targets: Vec<Target> = m.equations.iter().map(|e| Target { response: e.name.clone(), value: e.eval(&truth), weight: 1.0 }).collect();
        let inv = invert(&m, &targets, &[(-1.0, 1.0); 4], &InvertOptions::default()).unwrap();
        for (x, t) in inv.coded.iter().zip(truth) {
            assert!((x - t).abs() < 1e-8, "{:?} vs {truth:?}", inv.coded);
        }
        assert!(inv.objective < 1e-20);
        assert!(inv.out_of_reach.is_empty() && inv.outside_fitted_range.is_empty());
    }

    #[test]
    fn unreachable_target_is_flagged_and_bound_respected() {
        let m = model();
        let targets = vec![Target { response: "a".into(), value: 100.0, weight: 1.0 }];
        let inv = invert(&m, &targets, &[(-1.0, 1.0); 4], &InvertOptions::default()).unwrap();
        assert_eq!(inv.out_of_reach, vec!["a"]);
        assert!(inv.coded.iter().all(|x| x.abs() <= 1.0));
        let (_, hi) = inv.reachable[0];
        assert!((inv.predicted[0] - hi).abs() < 1e-9, "the best is the top of the reachable range");
        // Widened bounds let it extrapolate and say so.
        let inv = invert(&m, &targets, &[(-1.0, 3.0); 4], &InvertOptions::default()).unwrap();
        assert!(!inv.outside_fitted_range.is_empty());
    }

    #[test]
    fn bad_targets_are_refused() {
        let m = model();
        let zero = vec![Target { response: "a".into(), value: 0.0, weight: 1.0 }];
        assert_eq!(invert(&m, &zero, &[(-1.0, 1.0); 4], &InvertOptions::default()).unwrap_err(), InvertError::ZeroTarget("a".into()));
        let unknown = vec![Target { response: "z".into(), value: 1.0, weight: 1.0 }];
        assert!(matches!(invert(&m, &unknown, &[(-1.0, 1.0); 4], &InvertOptions::default()), Err(InvertError::UnknownResponse(_))));
    }
}
