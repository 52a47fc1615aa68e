//! Cohesion model and its parameters (`[cohesion]`).
//!
//! Which model uses which parameter, and under which LIGGGHTS property name,
//! is one table: [`super::parameters::PARAMETERS`]
//! (`docs/contact-law.md#keywords-and-properties`).

use super::parameters::{PARAMETERS, Parameter};
use serde::{Deserialize, Serialize};

/// Cohesion models (`docs/contact-law.md#model-table`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum CohesionModel {
    /// No cohesion.
    #[default]
    None,
    /// LIGGGHTS built-in `sjkr2`: F = cohE·A.
    Sjkr2,
    /// Plugin `sjkr3`: F = cohE·A + Bo·W.
    Sjkr3,
    /// Plugin `sjkr_hys`: area hysteresis.
    SjkrHys,
    /// Plugin `hvdw`: history van der Waals.
    Hvdw,
    /// Plugin `hsf`: history saturating force.
    Hsf,
}

impl CohesionModel {
    /// Every model.
    pub const ALL: [CohesionModel; 6] = [
        CohesionModel::None,
        CohesionModel::Sjkr2,
        CohesionModel::Sjkr3,
        CohesionModel::SjkrHys,
        CohesionModel::Hvdw,
        CohesionModel::Hsf,
    ];

    /// Name in scene files (= the LIGGGHTS `cohesion` keyword, `none` = off).
    pub fn as_str(self) -> &'static str {
        match self {
            CohesionModel::None => "none",
            CohesionModel::Sjkr2 => "sjkr2",
            CohesionModel::Sjkr3 => "sjkr3",
            CohesionModel::SjkrHys => "sjkr_hys",
            CohesionModel::Hvdw => "hvdw",
            CohesionModel::Hsf => "hsf",
        }
    }

    /// The LIGGGHTS `cohesion` keyword, `None` for no cohesion.
    pub fn keyword(self) -> Option<&'static str> {
        match self {
            CohesionModel::None => None,
            m => Some(m.as_str()),
        }
    }

    /// Does the model live in the ft4cal plugin (needs `liggghts-ft4`)?
    pub fn is_plugin(self) -> bool {
        !matches!(self, CohesionModel::None | CohesionModel::Sjkr2)
    }

    /// The model's parameters, in table order (the order of the deck's
    /// `fix property/global` lines).
    pub fn parameters(self) -> impl Iterator<Item = &'static Parameter> {
        PARAMETERS.iter().filter(move |p| p.cohesion.is_some_and(|c| c.models.contains(&self)))
    }

    /// Names of the model's parameters, for messages.
    pub fn parameter_names(self) -> String {
        self.parameters().map(|p| p.name).collect::<Vec<_>>().join(", ")
    }
}

/// How a cohesion parameter is handed to LIGGGHTS (`fix property/global`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum PropertyKind {
    /// One value per pair of atom types (`peratomtypepair`).
    Peratomtypepair,
    /// One value (`scalar`).
    Scalar,
}

/// Cohesion model and its parameters. Only the parameters of the chosen
/// model may be given (see [`CohesionModel::parameters`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Cohesion {
    pub model: CohesionModel,
    /// Cohesion energy density cohE [J/m³] (sjkr2, sjkr3, sjkr_hys).
    pub cohesion_energy_density: Option<f64>,
    /// Granular Bond number Bo (sjkr3, sjkr_hys; hvdw at D_max; hsf Bo_i) [-].
    pub bond_number: Option<f64>,
    /// k_hys of sjkr_hys [-], in [0, 1].
    pub hysteresis_factor: Option<f64>,
    /// k of hvdw [1/N].
    pub distance_coefficient: Option<f64>,
    /// D_max of hvdw [m] (default 10 nm).
    pub maximum_distance_m: Option<f64>,
    /// D_min of hvdw [m] (default 4 nm).
    pub minimum_distance_m: Option<f64>,
    /// Bo_max of hsf [-].
    pub max_bond_number: Option<f64>,
    /// LIGGGHTS `tangential_reduce on`: the cohesion force is taken off the
    /// normal force that enters the Coulomb limit of the tangential force
    /// (default off, as LIGGGHTS) **\[decision\]**.
    pub tangential_reduce: bool,
    /// Cohesion acts while the vessel fills and settles (default, the
    /// physical choice). `false` fills and settles without cohesion and
    /// switches it on for the conditioning and the tests, as a
    /// study that inserts a cohesionless bed would (sjkr2 and sjkr3 only:
    /// their contacts carry no cohesion history to restart from).
    pub during_fill: bool,
}

impl Default for Cohesion {
    fn default() -> Self {
        Cohesion {
            model: CohesionModel::None,
            cohesion_energy_density: None,
            bond_number: None,
            hysteresis_factor: None,
            distance_coefficient: None,
            maximum_distance_m: None,
            minimum_distance_m: None,
            max_bond_number: None,
            tangential_reduce: false,
            during_fill: true,
        }
    }
}
