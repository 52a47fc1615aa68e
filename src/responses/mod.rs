//! Responses: turning stage time series into the FT4 numbers (engine-independent).

pub mod keys;
pub use keys::ResponseKey;
