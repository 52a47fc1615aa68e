//! Targets file (TOML): FT4 measurements of real powders, one `[[material]]`
//! table each, values in the canonical units of docs/cli-and-files.md.

use super::{load_toml, ConfigError};
use crate::responses::ResponseKey;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::Path;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct TargetsFile {
    material: Vec<MaterialEntry>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct MaterialEntry {
    name: String,
    /// [kPa]
    pre_shear_stress: Option<f64>,
    /// [-]
    yield_slope: Option<f64>,
    /// [kPa]
    yield_intercept: Option<f64>,
    /// [%]
    compressibility: Option<f64>,
    /// [deg]
    wall_friction_angle: Option<f64>,
    /// [kg/m³]
    bulk_density: Option<f64>,
}

/// One target powder: measured responses by canonical key.
#[derive(Debug, Clone, PartialEq)]
pub struct Material {
    pub name: String,
    pub values: BTreeMap<ResponseKey, f64>,
}

/// A validated targets file.
#[derive(Debug, Clone, PartialEq)]
pub struct Targets {
    pub materials: Vec<Material>,
}

impl Targets {
    pub fn load(path: &Path) -> Result<Targets, ConfigError> {
        let raw: TargetsFile = load_toml(path)?;
        let mut materials: Vec<Material> = Vec::new();
        for (i, m) in raw.material.into_iter().enumerate() {
            let key = format!("material[{i}] ({})", m.name);
            if materials.iter().any(|x| x.name == m.name) {
                return Err(ConfigError::invalid(path, key, "material name given twice"));
            }
            let pairs = [
                (ResponseKey::PreShearStress, m.pre_shear_stress),
                (ResponseKey::YieldSlope, m.yield_slope),
                (ResponseKey::YieldIntercept, m.yield_intercept),
                (ResponseKey::Compressibility, m.compressibility),
                (ResponseKey::WallFrictionAngle, m.wall_friction_angle),
                (ResponseKey::BulkDensity, m.bulk_density),
            ];
            let mut values = BTreeMap::new();
            for (k, v) in pairs {
                if let Some(v) = v {
                    k.check_measured(v).map_err(|m| ConfigError::invalid(path, format!("{key}.{k}"), m))?;
                    values.insert(k, v);
                }
            }
            if values.is_empty() {
                return Err(ConfigError::invalid(path, key, format!("no measured values; accepted keys: {}", ResponseKey::accepted())));
            }
            materials.push(Material { name: m.name, values });
        }
        if materials.is_empty() {
            return Err(ConfigError::invalid(path, "material", "no [[material]] entries"));
        }
        Ok(Targets { materials })
    }

    /// The material called `name`, or an error listing the available names.
    pub fn material(&self, path: &Path, name: &str) -> Result<&Material, ConfigError> {
        self.materials.iter().find(|m| m.name == name).ok_or_else(|| {
            let names: Vec<String> = self.materials.iter().map(|m| format!("\"{}\"", m.name)).collect();
            ConfigError::invalid(path, "material", format!("no material named \"{name}\"; available: {}", names.join(", ")))
        })
    }
}
