//! The error type of response extraction.

/// Why a response could not be derived from the series given.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ResponseError {
    /// Two inputs that must be parallel have different lengths.
    #[error("{what}: lengths differ ({left} vs {right}); give one value per sample")]
    LengthMismatch { what: String, left: usize, right: usize },
    /// Too few samples or points for the computation.
    #[error("{what}: needs at least {needed} points, got {got}")]
    TooFewPoints { what: String, needed: usize, got: usize },
    /// A NaN or infinite input value.
    #[error("{what}: non-finite value {value} at index {index}")]
    NonFinite { what: String, index: usize, value: f64 },
    /// A parameter outside its accepted range.
    #[error("{what}: {message}")]
    InvalidParameter { what: String, message: String },
    /// A column the computation needs is not in the stage series.
    #[error("stage `{stage}` has no column `{name}`; available columns: {available}")]
    MissingColumn {
        stage: String,
        name: String,
        available: String,
    },
    /// No window of the series satisfies the steadiness criterion.
    #[error(
        "no steady window in {what}: over the last {window_s:.4e} s ({samples} samples) the trend changes by {relative_drift:.3} of the reference (window mean or given scale; accepted ≤ {}); run the stage longer (`numerics.max_windows`) or relax the criterion (`numerics.steady_tolerance` and `steady_windows`; the compression's `compress.creep_tolerance`){hint}",
        crate::util::sig(*.max_relative_drift, 3)
    )]
    NoSteadyWindow {
        what: String,
        window_s: f64,
        samples: usize,
        relative_drift: f64,
        max_relative_drift: f64,
        /// What the stage that asked adds (empty: nothing), e.g.
        /// [`ResponseError::on_the_pre_shear`].
        hint: &'static str,
    },
    /// The series has no peak that passes the peak criterion.
    #[error("no yield point in {what}: {reason}")]
    NoPeak { what: String, reason: String },
    /// A fit is degenerate (e.g. all x equal).
    #[error("{what}: degenerate fit: {reason}")]
    DegenerateFit { what: String, reason: String },
    /// The Mohr construction has no solution for these inputs.
    #[error("Mohr analysis: {reason}")]
    NoMohrCircle { reason: String },
}

impl ResponseError {
    /// The error with `hint` added to a missing steady window (what the
    /// stage that asks knows of why); any other error is unchanged.
    fn with_hint(self, hint: &'static str) -> ResponseError {
        match self {
            ResponseError::NoSteadyWindow { what, window_s, samples, relative_drift, max_relative_drift, .. } => {
                ResponseError::NoSteadyWindow { what, window_s, samples, relative_drift, max_relative_drift, hint }
            }
            other => other,
        }
    }

    /// The error as the pre-shear reports it: a missing steady window
    /// says why a small bed may never pass.
    pub fn on_the_pre_shear(self) -> ResponseError {
        self.with_hint(": on a bed of a few hundred particles τ wanders by more than the tolerance (docs/ft4-procedures.md#pre-shear)")
    }

    /// The error as a compression step reports it: a missing steady window
    /// says that a loose bed may still be collapsing under the piston.
    pub fn on_the_compression(self) -> ResponseError {
        self.with_hint(": a loose bed may still be collapsing under the piston, which moves at most at its quasi-static speed; `numerics.loading_travel_fraction` gives each step the windows of that travel over a fraction of the vessel height, up to 1 (docs/ft4-procedures.md#windows-and-hold-loops)")
    }
}

#[cfg(test)]
mod tests {
    use super::ResponseError;

    fn no_steady(what: &str, limit: f64) -> ResponseError {
        ResponseError::NoSteadyWindow { what: what.into(), window_s: 6.8e-3, samples: 100, relative_drift: 0.173, max_relative_drift: limit, hint: "" }
    }

    /// The limit in 3 significant digits (a derived limit used to print as
    /// 0.049999999999999996); the small-bed hint where the pre-shear asks, the
    /// collapsing-bed hint where the compression asks, nothing elsewhere.
    #[test]
    fn the_no_steady_window_message_rounds_its_limit_and_hints_where_the_stage_knows_why() {
        let pre = no_steady("stage `shear_pre:preshear` column `shear_stress_pa`", 0.049999999999999996).on_the_pre_shear().to_string();
        assert!(pre.contains("accepted ≤ 0.05)") && pre.contains("numerics.max_windows") && pre.contains("a few hundred particles"), "{pre}");
        let creep = no_steady("stage `compress:500Pa` column `head_z_m`", 1e-4).on_the_compression().to_string();
        assert!(creep.contains("accepted ≤ 0.0001)") && !creep.contains("a few hundred particles") && creep.contains("loading_travel_fraction"), "{creep}");
        assert!(!no_steady("x", 1e-4).to_string().contains("loading_travel_fraction"));
        let other = ResponseError::NoPeak { what: "x".into(), reason: "r".into() };
        assert_eq!(other.clone().on_the_compression().to_string(), other.to_string());
    }
}
