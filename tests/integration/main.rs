//! The one integration-test binary: real files, real processes.

mod helpers;
mod parse;
mod pipeline;
