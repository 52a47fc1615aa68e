//! Cross-check of the native DEM against LIGGGHTS (filled in below).
