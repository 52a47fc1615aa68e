//! ft4cal — calibrate DEM contact models for cohesive powders against the
//! FT4 powder rheometer.
//!
//! Data flow (see `README.md`): a study file becomes a two-level design
//! ([`doe::design`]); every design point is simulated by an engine (LIGGGHTS
//! or the native [`dem`]); the time series of each stage become responses
//! ([`responses`]); the results table is fitted ([`doe::fit`]) and the fitted
//! response equations are inverted for a target powder ([`doe::invert`]).
//!
//! SI units inside; names carry their unit (`stress_pa`, `diameter_m`).
//! Reports convert once, at the edge.

// `!(x > 0.0)` is how this crate refuses NaN along with non-positive values.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod calibrate;
pub mod config;
pub mod deck;
pub mod dem;
pub mod doe;
pub mod engine;
pub mod export;
pub mod ft4;
pub mod parse;
pub mod pipeline;
pub mod progress;
pub mod plan;
pub mod report;
pub mod responses;
pub mod sweep;
pub mod util;
