//! The noise of a fit: pure error from repeated runs, the lack-of-fit
//! F-test against it, leave-one-out (PRESS) prediction errors, and the
//! coefficients' standard errors (docs/doe.md#noise-pure-error-lack-of-fit-and-prediction-error).
//!
//! With n observations, design matrix X (n × p, intercept first), residuals
//! e = y − Xb and C = (XᵀX)⁻¹:
//! - pure error: SS_pe = Σ_g Σ_{i∈g} (y_i − ȳ_g)² over the groups g of runs
//!   at the same coded point, df_pe = Σ_g (n_g − 1), s_pe = √(SS_pe/df_pe);
//! - lack of fit: SS_lof = SS_res − SS_pe on df_lof = (n − p) − df_pe, F =
//!   (SS_lof/df_lof)/(SS_pe/df_pe), p = P(F(df_lof, df_pe) > F);
//! - leverage h_ii = x_iᵀ C x_i, leave-one-out residual e_i/(1 − h_ii), PRESS
//!   = Σ (e_i/(1 − h_ii))²;
//! - SE(b_j) = s·√C_jj, s = s_pe when pure error exists, else the residual SD.

use super::fit::Observation;
use serde::{Deserialize, Serialize};
use statrs::distribution::{ContinuousCDF, FisherSnedecor};

/// Scatter of repeated runs at the same design point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PureError {
    pub df: usize,
    pub ss: f64,
    pub sd: f64,
    /// Design points with more than one run.
    #[serde(default)]
    pub repeated_points: usize,
}

/// The F-test of the model's lack of fit against pure error.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LackOfFit {
    pub df: usize,
    pub ss: f64,
    /// `None` when the pure error is zero (repeats gave identical values).
    pub f: Option<f64>,
    pub p: Option<f64>,
}

/// Which scatter the standard errors rest on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NoiseSource {
    /// Repeated runs (replicates, centre points): the simulations' own noise.
    PureError,
    /// The fit's residuals: noise plus whatever the model misses.
    Residual,
}

/// The noise estimate a fit's standard errors and tests use.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Noise {
    pub source: NoiseSource,
    pub sd: f64,
    pub df: usize,
}

impl NoiseSource {
    /// "pure error" or "residuals", for tables.
    pub fn label(self) -> &'static str {
        match self {
            NoiseSource::PureError => "pure error",
            NoiseSource::Residual => "residuals",
        }
    }
}

impl Noise {
    /// "0.136 (pure error, 5)": SD, source, degrees of freedom.
    pub fn describe(&self) -> String {
        format!("{} ({}, {})", crate::util::sig(self.sd, 3), self.source.label(), self.df)
    }
}

/// The lack-of-fit verdict at 5 % in words, e.g. "p = 0.36: none beyond
/// the noise"; "no test (…)" without a test.
pub fn lack_of_fit_verdict(l: Option<&LackOfFit>) -> String {
    use crate::util::sig;
    match l {
        Some(l) => match l.p {
            Some(p) if p < 0.05 => format!("p = {}: the model misses more than the noise", sig(p, 2)),
            Some(p) => format!("p = {}: none beyond the noise", sig(p, 2)),
            None => "no test (identical repeats)".into(),
        },
        None => "no test (no repeats, or no df left)".into(),
    }
}

/// Runs at one coded point within this distance count as repeats.
const SAME_POINT: f64 = 1e-9;

/// Pure error of `obs`; `None` when no design point was run twice.
pub fn pure_error(obs: &[Observation]) -> Option<PureError> {
    let mut groups: Vec<Vec<f64>> = Vec::new();
    let mut keys: Vec<&[f64]> = Vec::new();
    for o in obs {
        match keys.iter().position(|k| k.iter().zip(&o.coded).all(|(a, b)| (a - b).abs() < SAME_POINT)) {
            Some(g) => groups[g].push(o.y),
            None => {
                keys.push(&o.coded);
                groups.push(vec![o.y]);
            }
        }
    }
    let repeated: Vec<&Vec<f64>> = groups.iter().filter(|g| g.len() > 1).collect();
    if repeated.is_empty() {
        return None;
    }
    let df: usize = repeated.iter().map(|g| g.len() - 1).sum();
    let ss: f64 = repeated
        .iter()
        .map(|g| {
            let m = g.iter().sum::<f64>() / g.len() as f64;
            g.iter().map(|y| (y - m).powi(2)).sum::<f64>()
        })
        .sum();
    Some(PureError { df, ss, sd: (ss / df as f64).sqrt(), repeated_points: repeated.len() })
}

/// Lack of fit of a model with residual sum of squares `ss_res` on `df_res`
/// degrees of freedom; `None` when the model leaves no degree of freedom
/// beyond pure error (it fits every distinct point's mean exactly).
pub fn lack_of_fit(ss_res: f64, df_res: usize, pe: &PureError) -> Option<LackOfFit> {
    let df = df_res.checked_sub(pe.df).filter(|&d| d > 0)?;
    let ss = (ss_res - pe.ss).max(0.0);
    let (f, p) = if pe.ss > 0.0 {
        let f = (ss / df as f64) / (pe.ss / pe.df as f64);
        let p = FisherSnedecor::new(df as f64, pe.df as f64).ok().map(|d| d.sf(f));
        (Some(f), p)
    } else {
        (None, None)
    };
    Some(LackOfFit { df, ss, f, p })
}

/// The noise to judge a fit by: pure error when repeats exist and scatter,
/// else the residual SD when the fit has residual degrees of freedom.
pub fn choose_noise(pe: Option<&PureError>, residual_sd: Option<f64>, df_res: usize) -> Option<Noise> {
    match pe {
        Some(pe) if pe.ss > 0.0 => Some(Noise { source: NoiseSource::PureError, sd: pe.sd, df: pe.df }),
        _ => residual_sd.map(|sd| Noise { source: NoiseSource::Residual, sd, df: df_res }),
    }
}

/// Leave-one-out figures of a least-squares fit.
#[derive(Debug, Clone, PartialEq)]
pub struct LeaveOneOut {
    /// Σ (e_i/(1 − h_ii))².
    pub press: f64,
    /// Mean over runs with y ≠ 0 of |e_i/(1 − h_ii)| / |y_i|.
    pub relative_error: Option<f64>,
}

/// Leverage below which a run does not determine its own fitted value.
const MAX_LEVERAGE: f64 = 1.0 - 1e-9;

/// Leave-one-out residuals from the design columns `cols`, C = (XᵀX)⁻¹ and
/// the residuals; `None` when some run has leverage 1 (leaving it out
/// leaves its coefficient undetermined).
pub fn leave_one_out(cols: &[Vec<f64>], c: &[Vec<f64>], y: &[f64], residuals: &[f64]) -> Option<LeaveOneOut> {
    let mut press = 0.0;
    let mut rel = Vec::new();
    for i in 0..y.len() {
        let x: Vec<f64> = cols.iter().map(|col| col[i]).collect();
        let h: f64 = (0..x.len()).map(|a| (0..x.len()).map(|b| x[a] * c[a][b] * x[b]).sum::<f64>()).sum();
        if h > MAX_LEVERAGE {
            return None;
        }
        let e = residuals[i] / (1.0 - h);
        press += e * e;
        if y[i] != 0.0 {
            rel.push((e / y[i]).abs());
        }
    }
    let relative_error = (!rel.is_empty()).then(|| rel.iter().sum::<f64>() / rel.len() as f64);
    Some(LeaveOneOut { press, relative_error })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(coded: &[f64], y: f64) -> Observation {
        Observation { run: 0, coded: coded.to_vec(), y }
    }

    /// By hand: points (−1) twice (1, 3) and (+1) three times (5, 6, 7), one
    /// centre (4): SS_pe = 2 + 2 = 4 on 1 + 2 = 3 df.
    #[test]
    fn pure_error_by_hand() {
        let obs = [at(&[-1.0], 1.0), at(&[1.0], 5.0), at(&[-1.0], 3.0), at(&[1.0], 6.0), at(&[1.0], 7.0), at(&[0.0], 4.0)];
        let pe = pure_error(&obs).unwrap();
        assert_eq!((pe.df, pe.repeated_points), (3, 2));
        assert!((pe.ss - 4.0).abs() < 1e-14 && (pe.sd - (4.0f64 / 3.0).sqrt()).abs() < 1e-14);
        assert!(pure_error(&obs[..2]).is_none());
    }

    /// SS_res 10 on 5 df, SS_pe 4 on 3 df: SS_lof 6 on 2 df, F = 3/(4/3)
    /// = 2.25; P(F(2, 3) > 2.25) = 0.2529822 (scipy 1.17.1, stats.f.sf).
    #[test]
    fn lack_of_fit_by_hand() {
        let pe = PureError { df: 3, ss: 4.0, sd: (4.0f64 / 3.0).sqrt(), repeated_points: 2 };
        let l = lack_of_fit(10.0, 5, &pe).unwrap();
        assert_eq!(l.df, 2);
        assert!((l.ss - 6.0).abs() < 1e-14 && (l.f.unwrap() - 2.25).abs() < 1e-14);
        assert!((l.p.unwrap() - 0.252_982_2).abs() < 1e-6, "{:?}", l.p);
        assert!(lack_of_fit(4.0, 3, &pe).is_none(), "no df left for lack of fit");
        let exact = PureError { ss: 0.0, sd: 0.0, ..pe };
        assert_eq!(lack_of_fit(10.0, 5, &exact).unwrap().f, None);
        assert_eq!(choose_noise(Some(&exact), Some(0.5), 5).unwrap().source, NoiseSource::Residual);
    }

    /// The mean of n values (X = column of ones): h = 1/n, the
    /// leave-one-out residual of y_i is y_i − mean of the others.
    #[test]
    fn leave_one_out_of_a_mean() {
        let y = [1.0, 2.0, 6.0];
        let cols = vec![vec![1.0; 3]];
        let c = vec![vec![1.0 / 3.0]];
        let r: Vec<f64> = y.iter().map(|v| v - 3.0).collect();
        let l = leave_one_out(&cols, &c, &y, &r).unwrap();
        let others = [4.0, 3.5, 1.5];
        let want: f64 = y.iter().zip(others).map(|(v, o)| (v - o).powi(2)).sum();
        assert!((l.press - want).abs() < 1e-12, "{} vs {want}", l.press);
        let rel = (3.0 / 1.0 + 1.5 / 2.0 + 4.5 / 6.0) / 3.0;
        assert!((l.relative_error.unwrap() - rel).abs() < 1e-12);
    }
}
