//! Tables and SVG figures.

pub mod figures;
pub mod run_figures;
