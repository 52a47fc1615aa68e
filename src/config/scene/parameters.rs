//! The scene parameters a study may vary (`[factors]`) or fix (`[fixed]`),
//! and a fidelity benchmark may turn (`--knob`): one table that holds each
//! parameter's name, aliases, unit, meaning, accepted values, the scene key
//! it sets, how to read and write it and, for a cohesion parameter, the
//! models that use it and its LIGGGHTS property
//! (`docs/contact-law.md#keywords-and-properties`).
//!
//! Nothing else spells these names: [`super::Scene::set_parameter`],
//! validation, the deck's property lines and the units in model files all
//! read this table.

use super::Scene;
use super::cohesion::{CohesionModel, PropertyKind};

/// Values a parameter accepts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Accepts {
    /// > 0.
    Positive,
    /// ≥ 0.
    NonNegative,
    /// In (0, 1] (restitution).
    OpenClosedUnit,
    /// In [0, 1].
    ClosedUnit,
    /// In (−1, 0.5) (Poisson's ratio).
    Poisson,
    /// Greater than 0 and at most this bound: beyond it no material (or no
    /// run) is meant, and a typo such as `1e30` is caught before it reaches
    /// LIGGGHTS.
    PositiveUpTo(f64),
    /// In [low, high].
    Between(f64, f64),
}

impl Accepts {
    /// Does `v` (finite) lie in the accepted set?
    pub fn contains(self, v: f64) -> bool {
        v.is_finite()
            && match self {
                Accepts::Positive => v > 0.0,
                Accepts::NonNegative => v >= 0.0,
                Accepts::OpenClosedUnit => v > 0.0 && v <= 1.0,
                Accepts::ClosedUnit => (0.0..=1.0).contains(&v),
                Accepts::Poisson => v > -1.0 && v < 0.5,
                Accepts::PositiveUpTo(m) => v > 0.0 && v <= m,
                Accepts::Between(lo, hi) => (lo..=hi).contains(&v),
            }
    }

    /// What is accepted, for messages.
    pub fn describe(self) -> String {
        match self {
            Accepts::Positive => "a positive number".into(),
            Accepts::NonNegative => "a non-negative number".into(),
            Accepts::OpenClosedUnit => "in (0, 1]".into(),
            Accepts::ClosedUnit => "in [0, 1]".into(),
            Accepts::Poisson => "in (-1, 0.5)".into(),
            Accepts::PositiveUpTo(m) => format!("a positive number up to {}", show(m)),
            Accepts::Between(lo, hi) => format!("in [{}, {}]", show(lo), show(hi)),
        }
    }
}

/// A value for a message: plain when moderate, in exponent form when very
/// large or small (`1e308`, not 309 digits).
pub fn show(v: f64) -> String {
    if v != 0.0 && v.is_finite() && !(1e-4..1e7).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// What a cohesion parameter is to the models and to LIGGGHTS.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CohesionUse {
    /// The models that use it.
    pub models: &'static [CohesionModel],
    /// LIGGGHTS `fix property/global` name, e.g. `cohesionEnergyDensity`.
    pub property: &'static str,
    pub kind: PropertyKind,
    /// Value when the scene omits it; `None` = required.
    pub default: Option<f64>,
}

/// One scene parameter.
#[derive(Debug, Clone, Copy)]
pub struct Parameter {
    /// Canonical name, e.g. `young_pa`.
    pub name: &'static str,
    /// Other names a study may use (the study's short names, e.g. `Young`).
    pub aliases: &'static [&'static str],
    pub unit: &'static str,
    pub meaning: &'static str,
    /// The scene-file key it is checked under, e.g. `material.young_pa`.
    pub key: &'static str,
    pub accepts: Accepts,
    /// For a cohesion parameter: its models and LIGGGHTS property.
    pub cohesion: Option<CohesionUse>,
    /// The value as the scene has it (`None`: an unset optional value).
    pub get: fn(&Scene) -> Option<f64>,
    /// Set the value (already checked to be finite).
    pub set: fn(&mut Scene, f64),
}

impl Parameter {
    /// The value the scene runs with: as set, else the default.
    pub fn value(&self, scene: &Scene) -> Option<f64> {
        (self.get)(scene).or(self.cohesion.and_then(|c| c.default))
    }

    /// Is it used with cohesion model `model`? (Non-cohesion parameters always are.)
    pub fn used_by(&self, model: CohesionModel) -> bool {
        self.cohesion.is_none_or(|c| c.models.contains(&model))
    }

    /// Does `name` name this parameter (canonical name or alias)?
    pub fn is_named(&self, name: &str) -> bool {
        self.name == name || self.aliases.contains(&name)
    }
}

use CohesionModel::{Hsf, Hvdw, Sjkr2, Sjkr3, SjkrHys};
use PropertyKind::{Peratomtypepair, Scalar};

const fn cohesion(models: &'static [CohesionModel], property: &'static str, kind: PropertyKind, default: Option<f64>) -> Option<CohesionUse> {
    Some(CohesionUse { models, property, kind, default })
}

/// Every parameter. Cohesion parameters appear in the order of the deck's
/// property lines.
pub const PARAMETERS: &[Parameter] = &[
    Parameter {
        name: "young_pa",
        aliases: &["Young", "young", "E"],
        unit: "Pa",
        meaning: "particle Young's modulus",
        key: "material.young_pa",
        // LIGGGHTS 3.8 refuses E < 5e6 Pa in SI units (a stress case found it at run time).
        accepts: Accepts::Between(5e6, 1.2e12),
        cohesion: None,
        get: |s| Some(s.material.young_pa),
        set: |s, v| s.material.young_pa = v,
    },
    Parameter {
        name: "diameter_m",
        aliases: &["dia", "diameter", "d"],
        unit: "m",
        meaning: "nominal particle diameter",
        key: "material.diameter_m",
        accepts: Accepts::PositiveUpTo(1e-2),
        cohesion: None,
        get: |s| Some(s.material.diameter_m),
        set: |s, v| s.material.diameter_m = v,
    },
    Parameter {
        name: "friction",
        aliases: &["mu"],
        unit: "-",
        meaning: "particle-particle friction",
        key: "material.friction",
        accepts: Accepts::NonNegative,
        cohesion: None,
        get: |s| Some(s.material.friction),
        set: |s, v| s.material.friction = v,
    },
    Parameter {
        name: "rolling_friction",
        aliases: &["mu_r"],
        unit: "-",
        meaning: "particle-particle rolling friction (0: off)",
        key: "material.rolling_friction",
        accepts: Accepts::NonNegative,
        cohesion: None,
        get: |s| Some(s.material.rolling_friction),
        set: |s, v| s.material.rolling_friction = v,
    },
    Parameter {
        name: "restitution",
        aliases: &["e"],
        unit: "-",
        meaning: "particle-particle restitution",
        key: "material.restitution",
        accepts: Accepts::OpenClosedUnit,
        cohesion: None,
        get: |s| Some(s.material.restitution),
        set: |s, v| s.material.restitution = v,
    },
    Parameter {
        name: "poisson",
        aliases: &[],
        unit: "-",
        meaning: "particle Poisson's ratio",
        key: "material.poisson",
        accepts: Accepts::Poisson,
        cohesion: None,
        get: |s| Some(s.material.poisson),
        set: |s, v| s.material.poisson = v,
    },
    Parameter {
        name: "density_kg_m3",
        aliases: &[],
        unit: "kg/m3",
        meaning: "particle density",
        key: "material.density_kg_m3",
        accepts: Accepts::PositiveUpTo(2.3e4),
        cohesion: None,
        get: |s| Some(s.material.density_kg_m3),
        set: |s, v| s.material.density_kg_m3 = v,
    },
    Parameter {
        name: "wall_friction",
        aliases: &["mu_w", "wall_mu"],
        unit: "-",
        meaning: "particle-wall friction",
        key: "wall.friction",
        accepts: Accepts::NonNegative,
        cohesion: None,
        get: |s| Some(s.wall_friction()),
        set: |s, v| s.wall.friction = Some(v),
    },
    Parameter {
        name: "wall_rolling_friction",
        aliases: &["mu_rw"],
        unit: "-",
        meaning: "particle-wall rolling friction",
        key: "wall.rolling_friction",
        accepts: Accepts::NonNegative,
        cohesion: None,
        get: |s| Some(s.wall_rolling_friction()),
        set: |s, v| s.wall.rolling_friction = Some(v),
    },
    Parameter {
        name: "wall_restitution",
        aliases: &[],
        unit: "-",
        meaning: "particle-wall restitution",
        key: "wall.restitution",
        accepts: Accepts::OpenClosedUnit,
        cohesion: None,
        get: |s| Some(s.wall_restitution()),
        set: |s, v| s.wall.restitution = Some(v),
    },
    Parameter {
        name: "wall_young_pa",
        aliases: &[],
        unit: "Pa",
        meaning: "wall Young's modulus",
        key: "wall.young_pa",
        // LIGGGHTS 3.8 refuses E < 5e6 Pa in SI units (a stress case found it at run time).
        accepts: Accepts::Between(5e6, 1.2e12),
        cohesion: None,
        get: |s| Some(s.wall_young_pa()),
        set: |s, v| s.wall.young_pa = Some(v),
    },
    Parameter {
        name: "wall_poisson",
        aliases: &[],
        unit: "-",
        meaning: "wall Poisson's ratio",
        key: "wall.poisson",
        accepts: Accepts::Poisson,
        cohesion: None,
        get: |s| Some(s.wall_poisson()),
        set: |s, v| s.wall.poisson = Some(v),
    },
    Parameter {
        name: "cohesion_energy_density",
        aliases: &["cohE"],
        unit: "J/m3",
        meaning: "cohE of sjkr2/sjkr3/sjkr_hys",
        key: "cohesion.cohesion_energy_density",
        accepts: Accepts::NonNegative,
        cohesion: cohesion(&[Sjkr2, Sjkr3, SjkrHys], "cohesionEnergyDensity", Peratomtypepair, None),
        get: |s| s.cohesion.cohesion_energy_density,
        set: |s, v| s.cohesion.cohesion_energy_density = Some(v),
    },
    Parameter {
        name: "bond_number",
        aliases: &["Bo", "Bo_i"],
        unit: "-",
        meaning: "Bo of sjkr3/sjkr_hys/hvdw (at D_max), Bo_i of hsf",
        key: "cohesion.bond_number",
        accepts: Accepts::NonNegative,
        cohesion: cohesion(&[Sjkr3, SjkrHys, Hvdw, Hsf], "initialBondNumber", Peratomtypepair, None),
        get: |s| s.cohesion.bond_number,
        set: |s, v| s.cohesion.bond_number = Some(v),
    },
    Parameter {
        name: "hysteresis_factor",
        aliases: &["k_hys"],
        unit: "-",
        meaning: "k_hys of sjkr_hys",
        key: "cohesion.hysteresis_factor",
        accepts: Accepts::ClosedUnit,
        cohesion: cohesion(&[SjkrHys], "hysteresisFactor", Peratomtypepair, None),
        get: |s| s.cohesion.hysteresis_factor,
        set: |s, v| s.cohesion.hysteresis_factor = Some(v),
    },
    Parameter {
        name: "distance_coefficient",
        aliases: &["dfc", "k"],
        unit: "1/N",
        meaning: "k of hvdw",
        key: "cohesion.distance_coefficient",
        accepts: Accepts::NonNegative,
        cohesion: cohesion(&[Hvdw], "distanceCoefficient", Peratomtypepair, None),
        get: |s| s.cohesion.distance_coefficient,
        set: |s, v| s.cohesion.distance_coefficient = Some(v),
    },
    Parameter {
        name: "maximum_distance_m",
        aliases: &[],
        unit: "m",
        meaning: "D_max of hvdw",
        key: "cohesion.maximum_distance_m",
        accepts: Accepts::Positive,
        cohesion: cohesion(&[Hvdw], "maximumDistance", Scalar, Some(10e-9)),
        get: |s| s.cohesion.maximum_distance_m,
        set: |s, v| s.cohesion.maximum_distance_m = Some(v),
    },
    Parameter {
        name: "minimum_distance_m",
        aliases: &[],
        unit: "m",
        meaning: "D_min of hvdw",
        key: "cohesion.minimum_distance_m",
        accepts: Accepts::Positive,
        cohesion: cohesion(&[Hvdw], "minimumDistance", Scalar, Some(4e-9)),
        get: |s| s.cohesion.minimum_distance_m,
        set: |s, v| s.cohesion.minimum_distance_m = Some(v),
    },
    Parameter {
        name: "max_bond_number",
        aliases: &["Bo_max"],
        unit: "-",
        meaning: "Bo_max of hsf",
        key: "cohesion.max_bond_number",
        accepts: Accepts::NonNegative,
        cohesion: cohesion(&[Hsf], "maximumBondNumber", Peratomtypepair, None),
        get: |s| s.cohesion.max_bond_number,
        set: |s, v| s.cohesion.max_bond_number = Some(v),
    },
    Parameter {
        name: "pre_shear_pa",
        aliases: &[],
        unit: "Pa",
        meaning: "pre-shear normal stress",
        key: "shear.pre_shear_pa",
        accepts: Accepts::PositiveUpTo(1e7),
        cohesion: None,
        get: |s| Some(s.shear.pre_shear_pa),
        set: |s, v| s.shear.pre_shear_pa = v,
    },
    Parameter {
        name: "tip_speed_m_s",
        aliases: &[],
        unit: "m/s",
        meaning: "blade-tip speed of shear and wall-friction tests",
        key: "shear.tip_speed_m_s",
        accepts: Accepts::Positive,
        cohesion: None,
        get: |s| Some(s.shear.tip_speed_m_s),
        set: |s, v| {
            s.shear.tip_speed_m_s = v;
            s.wallfric.tip_speed_m_s = v;
        },
    },
    Parameter {
        name: "dt_fraction",
        aliases: &[],
        unit: "-",
        meaning: "time step / Rayleigh time",
        key: "numerics.dt_fraction",
        accepts: Accepts::Positive,
        cohesion: None,
        get: |s| Some(s.numerics.dt_fraction),
        set: |s, v| s.numerics.dt_fraction = v,
    },
    Parameter {
        name: "particles",
        aliases: &[],
        unit: "-",
        meaning: "target particle count (rounded)",
        key: "numerics.particles",
        accepts: Accepts::Between(100.0, 1e8),
        cohesion: None,
        get: |s| Some(s.numerics.target_particles() as f64),
        set: |s, v| s.numerics.particles = Some(v.round() as usize),
    },
    Parameter {
        name: "conditioning_cycles",
        aliases: &[],
        unit: "-",
        meaning: "FT4 conditioning cycles before the tests (0: none; rounded)",
        key: "conditioning.cycles",
        accepts: Accepts::Between(0.0, 100.0),
        cohesion: None,
        get: |s| Some(s.conditioning.cycles as f64),
        set: |s, v| s.conditioning.cycles = v.round() as usize,
    },
    Parameter {
        name: "conditioning_tip_speed_m_s",
        aliases: &[],
        unit: "m/s",
        meaning: "blade-tip speed of the conditioning cycle",
        key: "conditioning.tip_speed_m_s",
        accepts: Accepts::Positive,
        cohesion: None,
        get: |s| Some(s.conditioning.tip_speed_m_s),
        set: |s, v| s.conditioning.tip_speed_m_s = v,
    },
    Parameter {
        name: "wallfric_min_travel_d",
        aliases: &[],
        unit: "-",
        meaning: "rim travel before the first wall-friction step may read steady [particle diameters] (0: off)",
        key: "wallfric.min_travel_d",
        accepts: Accepts::NonNegative,
        cohesion: None,
        get: |s| Some(s.wallfric.min_travel_d),
        set: |s, v| s.wallfric.min_travel_d = v,
    },
    Parameter {
        name: "settle_ke_fraction",
        aliases: &[],
        unit: "-",
        meaning: "fill settled below this kinetic energy per particle / (m̄ g d)",
        key: "numerics.settle_ke_fraction",
        accepts: Accepts::Positive,
        cohesion: None,
        get: |s| Some(s.numerics.settle_ke_fraction),
        set: |s, v| s.numerics.settle_ke_fraction = v,
    },
];

/// The parameter `name` names (canonical name or alias).
pub fn find(name: &str) -> Option<&'static Parameter> {
    PARAMETERS.iter().find(|p| p.is_named(name))
}

/// Every canonical name, for messages.
pub fn names() -> String {
    PARAMETERS.iter().map(|p| p.name).collect::<Vec<_>>().join(", ")
}

/// Unit of a scene parameter or one of its aliases (`mu` → `-`, `Young` → `Pa`).
pub fn parameter_unit(name: &str) -> Option<&'static str> {
    find(name).map(|p| p.unit)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    #[test]
    fn names_and_aliases_are_unique() {
        let mut all: Vec<&str> = PARAMETERS.iter().flat_map(|p| std::iter::once(p.name).chain(p.aliases.iter().copied())).collect();
        let n = all.len();
        all.sort();
        all.dedup();
        assert_eq!(all.len(), n, "a name or alias appears twice");
    }

    /// Every parameter reads back what it wrote, through its own getter,
    /// on a scene whose model uses it.
    #[test]
    fn every_setter_writes_what_its_getter_reads() {
        for p in PARAMETERS {
            let model = CohesionModel::ALL.into_iter().find(|m| p.used_by(*m)).unwrap();
            let mut s = Scene::parse(Path::new("s.toml"), &format!("[cohesion]\nmodel = \"{}\"\n", model.as_str()))
                .or_else(|_| Scene::parse(Path::new("s.toml"), ""))
                .unwrap();
            s.cohesion.model = model;
            let v = match p.name {
                "particles" => 4321.0,
                "conditioning_cycles" => 3.0,
                _ => 0.4375,
            };
            (p.set)(&mut s, v);
            assert_eq!((p.get)(&s), Some(v), "{}", p.name);
        }
        assert_eq!(parameter_unit("Young"), Some("Pa"));
        assert_eq!(parameter_unit("young_pa"), Some("Pa"));
        assert_eq!(parameter_unit("colour"), None);
    }

    #[test]
    fn accepted_sets_by_hand() {
        assert!(Accepts::OpenClosedUnit.contains(1.0) && !Accepts::OpenClosedUnit.contains(0.0));
        assert!(Accepts::ClosedUnit.contains(0.0) && !Accepts::ClosedUnit.contains(1.01));
        assert!(Accepts::Poisson.contains(-0.5) && !Accepts::Poisson.contains(0.5));
        assert!(!Accepts::Positive.contains(0.0) && Accepts::NonNegative.contains(0.0));
        assert!(!Accepts::NonNegative.contains(f64::NAN) && !Accepts::Positive.contains(f64::INFINITY));
        assert!(Accepts::Between(100.0, 1e8).contains(100.0) && !Accepts::Between(100.0, 1e8).contains(99.0));
        assert!(Accepts::PositiveUpTo(1e-2).contains(1e-2) && !Accepts::PositiveUpTo(1e-2).contains(0.0) && !Accepts::PositiveUpTo(1e-2).contains(0.011));
        assert_eq!(Accepts::Between(100.0, 1e8).describe(), "in [100, 1e8]");
    }
}
