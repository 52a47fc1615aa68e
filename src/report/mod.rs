//! Tables and SVG figures.

pub mod figures;
pub mod plan_figure;
pub mod run_figures;
