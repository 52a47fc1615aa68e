//! Tables and SVG figures.

pub mod figures;
