//! Two-level designs, response-equation fits and their inversion.
