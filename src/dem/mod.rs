//! The native DEM: a mirror of the LIGGGHTS 3.8 contact laws used by ft4cal
//! (`model hertz tangential history` plus the cohesion models of docs/contact-law.md#cohesion-models)
//! and of `fix nve/sphere` integration.
//!
//! Layout:
//! - [`vec3`]: the small 3-vector type every formula is written in.
//! - [`particles`]: particle state as a struct of arrays.
//! - [`material`]: materials and the effective pair coefficients (E*, G*, β, μ).
//! - [`model`]: the contact laws, one small type per law: [`model::hertz`],
//!   [`model::tangential_history`] and one file per cohesion model under
//!   [`model::cohesion`]. The cohesion model is a type parameter
//!   ([`model::cohesion::Cohesion`]), so a scene without cohesion compiles
//!   the cohesion code out.
//! - [`contact`]: contact geometry, one file per pair kind (sphere–sphere,
//!   sphere–plane, sphere–cylinder, sphere–triangle), and the per-contact
//!   force evaluation in LIGGGHTS' order surface → normal → cohesion →
//!   tangential.
//! - [`walls`]: primitive walls and triangle meshes with their per-contact history.
//! - [`integrate`]: velocity Verlet as `fix nve/sphere`.
//! - [`system`]: particles + walls + laws + one time step in LIGGGHTS' order.
//! - [`crosscheck`]: scripted scenarios run in both engines and compared step by step.
//!
//! SI units throughout.

pub mod contact;
pub mod crosscheck;
pub mod integrate;
pub mod material;
pub mod mesh;
pub mod mesh_bins;
pub mod model;
pub mod neighbor;
pub mod pair_blocks;
pub mod particles;
#[cfg(test)]
mod physics_tests;
pub mod scene;
pub mod system;
pub mod team;
pub mod vec3;
pub mod walls;

pub use system::System;
pub use vec3::Vec3;

/// Errors of the native DEM: invalid physical input.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum DemError {
    /// A physical parameter is out of its admissible range.
    #[error("invalid {what} = {value}: {accepted}")]
    InvalidParameter {
        /// Which parameter (with its unit).
        what: &'static str,
        /// The value given.
        value: f64,
        /// What would be accepted.
        accepted: &'static str,
    },
    /// A particle index does not exist.
    #[error("particle index {index} out of range (the system has {count} particles)")]
    NoSuchParticle { index: usize, count: usize },
}

/// Check that `value` is finite and `> 0`.
pub(crate) fn positive(what: &'static str, value: f64) -> Result<f64, DemError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(DemError::InvalidParameter {
            what,
            value,
            accepted: "a finite number > 0",
        })
    }
}

/// Check that `value` is finite and `>= 0`.
pub(crate) fn non_negative(what: &'static str, value: f64) -> Result<f64, DemError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(DemError::InvalidParameter {
            what,
            value,
            accepted: "a finite number >= 0",
        })
    }
}
