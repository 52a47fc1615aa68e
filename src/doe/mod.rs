//! Two-level designs of experiments, response-equation fits and their inversion.
//!
//! Coded units everywhere in this module: `x = (v - c) / h` with
//! `c = (high + low)/2`, `h = (high - low)/2`, so low = −1, high = +1 and the
//! centre point is 0 (`docs/units.md#coded-doe-units`).

pub mod design;
pub mod design_file;
pub mod factor;
pub mod fit;
pub mod fit_sweep;
pub mod invert;
pub mod inversion;
pub mod lenth;
pub mod linalg;
pub mod model;
pub mod noise;
pub mod results;
pub mod standard;
pub mod term;
pub mod uncertainty;
pub mod word;

pub use design::{Design, DesignError, Run};
pub use factor::Factor;
pub use term::Term;
pub use word::Word;
