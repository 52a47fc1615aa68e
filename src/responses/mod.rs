//! Responses: turning stage time series into the FT4 numbers
//! (engine-independent: nothing here knows which engine ran).
//!
//! # What an engine hands over
//!
//! One [`StageSeries`] per stage: named, equally long columns, one row per
//! output sample, SI units in the names ([`series::columns`]):
//!
//! | column | meaning |
//! |---|---|
//! | `time_s` | simulated time \[s\] (required by every extraction) |
//! | `normal_stress_pa` | σ = \|F_z\|/(πR²) on the head/piston/disc \[Pa\] ([`normal_stress_from_force_pa`]) |
//! | `shear_stress_pa` | τ = 3\|T_z\|/(2πR³) from the head torque \[Pa\] ([`shear_stress_from_torque_pa`]) |
//! | `head_z_m` | height of the head/piston underside \[m\] |
//! | `kinetic_energy_j`, `head_omega_rad_s`, `atoms`, `step` | diagnostics |
//!
//! Stages: `preshear` (held at σ_pre, rotating), `yield_k` (one per σ_k,
//! from the pre-shear restart, rotating until τ peaks or levels off), one per compression
//! hold, one per wall-friction σ. Engines should drop the first sample of
//! every run (LIGGGHTS mesh forces of the set-up step are wrong) before
//! building the series.
//!
//! # How each response is derived
//!
//! * `pre_shear_stress` \[kPa\]: mean τ of the steady trailing window of the
//!   `preshear` stage ([`steady_state`], window and drift criterion in the
//!   result; error when the stage never became steady), with batch-means
//!   errors of the mean and of the drift that hold for correlated noise.
//! * yield points: per `yield_k` stage, the largest window mean of τ once
//!   a peak (a drop) or a plateau (no rise for several windows) confirms it
//!   ([`detect_yield`]; the yield deck stops on the same rule and the same
//!   window means; "no yield point" is an error, never invented), and the
//!   mean σ of that window.
//! * `yield_slope` \[-\], `yield_intercept` \[kPa\]: least-squares line through
//!   the yield points ([`yield_locus`], R² and standard errors).
//! * Mohr analysis from the locus and (σ_pre, τ_pre): MPS, UYS, ffc, angles,
//!   cohesion ([`mohr_analysis`], construction in its doc).
//! * `compressibility` \[%\]: piston travel from the initial bed top over the
//!   initial bed height at each hold's steady piston height
//!   ([`compressibility_curve`]); the response is the top-stress value.
//! * `wall_friction_angle` \[°\]: atan(slope) of the τ–σ line through the
//!   steady wall stages ([`wall_friction`]).
//! * Every held stage gets a set-point check ([`set_point_check`]: achieved
//!   mean σ versus target, warning above 5 %), and every run should state
//!   its inertial number ([`inertial_number`]).
//!
//! [`extract`] chains these for whole tests from stage series
//! ([`shear_test`], [`compress_test`], [`wall_friction_test`]), each with a
//! `responses()` method giving `(ResponseKey, value in reporting units)`.

pub mod bed;
pub mod compress;
pub mod error;
pub mod extract;
pub mod keys;
pub mod locus;
pub mod mohr;
pub mod series;
pub mod setpoint;
pub mod stats;
pub mod steady;
pub mod stress;
pub mod wall;
pub mod yield_rule;

pub use bed::{Bed, bed};
pub use compress::{
    CompressibilityCurve, CompressibilityPoint, CompressionStep, DEFAULT_TOP_STRESS_PA, compressibility_curve,
};
pub use error::ResponseError;
pub use extract::{
    CompressTest, ExtractOptions, MissingYieldPoint, PreShearReading, ReadingWindow, ShearTest, SteadyStage, WallFrictionTest, YieldStage, compress_test,
    shear_test,
    steady_stage, wall_friction_test, yield_stage,
};
pub use keys::ResponseKey;
pub use locus::{YieldLocus, YieldPoint, yield_locus};
pub use mohr::{MohrAnalysis, MohrCircle, MohrConstruction, mohr_analysis, mohr_analysis_on_locus};
pub use series::StageSeries;
pub use setpoint::{DEFAULT_SET_POINT_TOLERANCE, SetPointCheck, set_point_check};
pub use stats::{LineFit, batch_means_se, fit_line, mean, std_dev};
pub use steady::{DriftReference, SteadyCriterion, SteadyState, SteadyWindow, steady_state, steady_state_kept};
pub use stress::{
    DEFAULT_SHEAR_BAND_DIAMETERS, QUASI_STATIC_INERTIAL_NUMBER, inertial_number, inertial_number_of_compression, inertial_number_of_rotation, max_speed_m_s,
    normal_stress_from_force_pa, normal_stress_series_pa, shear_band_width_m, shear_rate_from_tip_speed,
    LINEAR_TORQUE_FACTOR, UNIFORM_TORQUE_FACTOR, shear_stress_from_torque_pa, shear_stress_from_torque_with, shear_stress_series_pa,
};
pub use wall::{WallFriction, wall_friction};
pub use yield_rule::{PlateauRule, YieldDetection, YieldKind, YieldRule, YieldWatch, detect_yield, window_means};

#[cfg(test)]
mod testutil;
