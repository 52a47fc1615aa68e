//! The one integration-test binary: real files, real processes.

mod helpers;
mod crosscheck;
mod plugins;
