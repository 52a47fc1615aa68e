//! Tables, SVG figures and the HTML report.

pub mod figures;
pub mod html;
pub mod plan_figure;
pub mod run_figures;
