//! Study file (TOML): a scene with some parameters replaced by factor ranges,
//! plus the design.
//!
//! ```toml
//! scene = "../scenes/smoke.toml"   # everything not varied comes from here
//! tests = ["shear", "compress"]    # optional; default: the scene's tests
//! [fixed]                          # optional: scene parameters set for every point
//! particles = 3000
//! [design]
//! runs = 16                        # factorial runs; omit for the full factorial
//! center = 1                       # centre points
//! generators = ["E=ABCD"]          # optional; overrides the built-in choice
//! [factors]                        # name = [low, high], in the scene's units
//! young_pa = [20e6, 30e6]
//! ```

use super::{load_toml, ConfigError};
use crate::doe::{Design, Factor};
use serde::de::{Deserializer, MapAccess, Visitor};
use serde::Deserialize;
use std::path::{Path, PathBuf};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct StudyFile {
    scene: PathBuf,
    /// Tests to run at every point (default: the scene's).
    tests: Option<Vec<String>>,
    /// Scene parameters fixed for the whole study: name = value.
    #[serde(default)]
    fixed: OrderedValues,
    #[serde(default)]
    design: DesignSection,
    factors: OrderedFactors,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct DesignSection {
    runs: Option<usize>,
    #[serde(default)]
    center: usize,
    #[serde(default)]
    generators: Vec<String>,
}

/// `[factors]` in file order (the order names the letters A, B, …).
#[derive(Debug)]
struct OrderedFactors(Vec<(String, [f64; 2])>);

impl<'de> Deserialize<'de> for OrderedFactors {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = OrderedFactors;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a table of factor = [low, high]")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut m: A) -> Result<OrderedFactors, A::Error> {
                let mut v = Vec::new();
                while let Some((k, r)) = m.next_entry::<String, [f64; 2]>()? {
                    v.push((k, r));
                }
                Ok(OrderedFactors(v))
            }
        }
        d.deserialize_map(V)
    }
}

/// `[fixed]` in file order.
#[derive(Debug, Default)]
struct OrderedValues(Vec<(String, f64)>);

impl<'de> Deserialize<'de> for OrderedValues {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = OrderedValues;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a table of parameter = number")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut m: A) -> Result<OrderedValues, A::Error> {
                let mut v = Vec::new();
                while let Some((k, x)) = m.next_entry::<String, f64>()? {
                    v.push((k, x));
                }
                Ok(OrderedValues(v))
            }
        }
        d.deserialize_map(V)
    }
}

/// A validated study.
#[derive(Debug, Clone, PartialEq)]
pub struct Study {
    pub path: PathBuf,
    /// The base scene, resolved relative to the study file.
    pub scene: PathBuf,
    /// Tests run at every point; `None` = the scene's.
    pub tests: Option<Vec<String>>,
    /// Scene parameters fixed for the whole study, applied before the factors.
    pub fixed: Vec<(String, f64)>,
    pub design: Design,
}

impl Study {
    pub fn load(path: &Path) -> Result<Study, ConfigError> {
        let raw: StudyFile = load_toml(path)?;
        let mut factors = Vec::new();
        for (name, [low, high]) in raw.factors.0 {
            let f = Factor::new(&name, low, high)
                .ok_or_else(|| ConfigError::invalid(path, format!("factors.{name}"), format!("need [low, high] with finite low < high, got [{low}, {high}]")))?;
            factors.push(f);
        }
        if factors.is_empty() {
            return Err(ConfigError::invalid(path, "factors", "no factors; give at least one `name = [low, high]`"));
        }
        let d = &raw.design;
        let design = match (d.runs, d.generators.is_empty()) {
            (Some(runs), true) => Design::with_runs(factors, runs, d.center),
            (None, _) => Design::new(factors, &d.generators, d.center),
            (Some(runs), false) => Design::new(factors, &d.generators, d.center).and_then(|des| {
                if des.factorial_runs() == runs {
                    Ok(des)
                } else {
                    Err(crate::doe::DesignError::BadRunCount { runs, message: format!("the generators give {} runs", des.factorial_runs()) })
                }
            }),
        }
        .map_err(|e| ConfigError::invalid(path, "design", e.to_string()))?;
        let base = path.parent().unwrap_or(Path::new("."));
        Ok(Study { path: path.to_path_buf(), scene: base.join(&raw.scene), tests: raw.tests, fixed: raw.fixed.0, design })
    }
}
