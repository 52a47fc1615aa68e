//! Tables and SVG figures.
