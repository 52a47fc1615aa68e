//! `ft4cal export`: a calibrated material for the user's own LIGGGHTS decks
//! (docs/cli-and-files.md#ft4cal-export).
//!
//! The scene (or study) gives everything that is not calibrated; the
//! inversion's physical parameters are set on it, and the material and
//! cohesion properties are written as `fix property/global` lines over two
//! atom types, 1 = particles and 2 = walls, with spec §4's property names
//! (the same lines the decks carry, [`crate::deck::contact`]). Beside them:
//! the model keywords, the plugin the model needs, and where the
//! calibration is valid (the fitted factor ranges, the size distribution,
//! the time step, the targets with their predicted and validated values).

use crate::config::ConfigError;
use crate::config::scene::Scene;
use crate::deck::contact::{Property, contact_keywords, model_settings, properties_for_types};
use crate::deck::TimeStep;
use crate::doe::inversion::InversionReport;
use crate::doe::model::ModelFile;
use crate::engine::RunRecord;
use crate::responses::ResponseKey;
use indexmap::IndexMap;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Atom types of an exported material: 1 particles, 2 walls.
pub const EXPORT_TYPES: usize = 2;

/// The plugin library built by `liggghts/install.sh`.
pub const PLUGIN_LIBRARY: &str = "libft4cohesion.so";

/// Why an export could not be made.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    #[error(transparent)]
    Config(#[from] ConfigError),
    #[error("{}: {message}", path.display())]
    Input { path: PathBuf, message: String },
    #[error("setting the calibrated `{name}` = {value} on the scene: {source}")]
    Parameter { name: String, value: f64, source: ConfigError },
    #[error("{0}")]
    Scene(String),
}

/// The exported material (`--format json`; the include file says the same).
#[derive(Debug, Clone, Serialize)]
pub struct MaterialExport {
    pub ft4cal_version: String,
    /// The calibrated material's name (the inversion's).
    pub material: String,
    pub source: Source,
    /// `pair_style gran` / `fix wall/gran` keywords and the plugin, if any.
    pub contact: Contact,
    /// Atom type → what it is.
    pub atom_types: IndexMap<String, String>,
    /// The calibrated parameters, physical units (the inversion's optimum).
    pub calibrated: IndexMap<String, f64>,
    /// Every `fix property/global` line, in the order written.
    pub properties: Vec<Property>,
    pub particles: Particles,
    pub validity: Validity,
}

/// Where the export comes from.
#[derive(Debug, Clone, Serialize)]
pub struct Source {
    pub scene: String,
    pub inversion: String,
    pub model: Option<String>,
    pub validation: Option<String>,
}

/// The contact model as LIGGGHTS keywords.
#[derive(Debug, Clone, Serialize)]
pub struct Contact {
    /// `none`, `sjkr2`, `sjkr3`, `sjkr_hys`, `hvdw`, `hsf`.
    pub cohesion: String,
    /// `pair_style gran …` line.
    pub pair_style: String,
    /// Model keywords of `fix wall/gran`; settings go after the geometry.
    pub wall_model: String,
    /// Settings after the wall geometry (` tangential_reduce on`), or empty.
    pub wall_settings: String,
    /// The plugin the model needs, `null` for stock LIGGGHTS models.
    pub plugin: Option<Plugin>,
}

/// How to load the ft4cal plugin for a plugin model.
#[derive(Debug, Clone, Serialize)]
pub struct Plugin {
    pub library: String,
    /// How to run a deck with it.
    pub load: Vec<String>,
}

/// The particles the calibration was made with.
#[derive(Debug, Clone, Serialize)]
pub struct Particles {
    pub density_kg_m3: f64,
    /// Median diameter [m].
    pub diameter_m: f64,
    /// Diameter of each size class [m].
    pub class_diameters_m: Vec<f64>,
    /// Mass fraction of each class.
    pub mass_fractions: Vec<f64>,
}

/// Where the calibration holds.
#[derive(Debug, Clone, Serialize)]
pub struct Validity {
    /// Fitted factor ranges (physical units); empty without a model file.
    pub factors: Vec<FactorRange>,
    pub timestep: TimeStep,
    pub targets: Vec<TargetRow>,
    /// What the calibration did not reach.
    pub out_of_reach: Vec<String>,
}

/// One fitted factor: its range and calibrated value.
#[derive(Debug, Clone, Serialize)]
pub struct FactorRange {
    pub name: String,
    pub low: f64,
    pub high: f64,
    pub unit: Option<String>,
    pub value: Option<f64>,
}

/// One target: measured, predicted by the model, and simulated in the
/// validation run.
#[derive(Debug, Clone, Serialize)]
pub struct TargetRow {
    pub response: String,
    pub unit: String,
    pub target: f64,
    pub predicted: Option<f64>,
    pub validated: Option<f64>,
}

/// What the export is made from; `model` and `validation` are optional.
pub struct ExportInputs<'a> {
    /// The scene the study varies (a study's fixed values already set).
    pub scene: &'a Scene,
    pub scene_path: &'a Path,
    pub inversion: &'a InversionReport,
    pub inversion_path: &'a Path,
    pub model: Option<(&'a ModelFile, &'a Path)>,
    pub validation: Option<(&'a RunRecord, &'a Path)>,
}

/// Build the export: the scene at the calibrated parameters.
pub fn export(inp: &ExportInputs) -> Result<MaterialExport, ExportError> {
    let inv = inp.inversion;
    if let Some((model, path)) = inp.model {
        let names: Vec<&str> = model.factors.iter().map(|f| f.name.as_str()).collect();
        if let Some(missing) = inv.physical.keys().find(|k| !names.contains(&k.as_str())) {
            return Err(ExportError::Input {
                path: path.into(),
                message: format!("the model has no factor `{missing}`, which the inversion calibrated: they come from different calibrations"),
            });
        }
    }
    let scene = inp.scene.with_parameters(&inv.physical).map_err(|(name, value, source)| ExportError::Parameter { name, value, source })?;
    let properties = properties_for_types(&scene, EXPORT_TYPES).map_err(ExportError::Scene)?;
    let model = scene.cohesion.model;
    let keywords = contact_keywords(&scene);
    let settings = model_settings(&scene);
    let plugin = model.is_plugin().then(|| Plugin {
        library: PLUGIN_LIBRARY.into(),
        load: vec![
            "liggghts-ft4 -in YOUR_DECK  (the ft4cal driver, liggghts/build/liggghts-ft4 after liggghts/install.sh)".into(),
            format!("LD_PRELOAD=/path/to/liggghts/build/{PLUGIN_LIBRARY} liggghts -in YOUR_DECK"),
            format!("mpirun -np N -x LD_PRELOAD=/path/to/liggghts/build/{PLUGIN_LIBRARY} liggghts -in YOUR_DECK"),
        ],
    });
    let m = &scene.material;
    let timestep = TimeStep::of_scene(&scene).map_err(|e| ExportError::Scene(e.to_string()))?;
    let factors = inp.model.map_or_else(Vec::new, |(model, _)| {
        model
            .factors
            .iter()
            .map(|f| FactorRange { name: f.name.clone(), low: f.low, high: f.high, unit: f.unit.clone(), value: inv.physical.get(&f.name).copied() })
            .collect()
    });
    let targets = inv
        .target
        .iter()
        .map(|(k, &t)| TargetRow {
            response: k.clone(),
            unit: ResponseKey::parse(k).map_or("", |k| k.unit()).to_string(),
            target: t,
            predicted: inv.predicted.get(k).copied(),
            validated: inp.validation.and_then(|(v, _)| ResponseKey::parse(k).and_then(|k| v.responses.get(&k).copied())),
        })
        .collect();
    let shown = |p: &Path| p.display().to_string();
    Ok(MaterialExport {
        ft4cal_version: env!("CARGO_PKG_VERSION").into(),
        material: inv.material.clone(),
        source: Source {
            scene: shown(inp.scene_path),
            inversion: shown(inp.inversion_path),
            model: inp.model.map(|(_, p)| shown(p)),
            validation: inp.validation.map(|(_, p)| shown(p)),
        },
        contact: Contact {
            cohesion: model.as_str().into(),
            pair_style: format!("pair_style gran {keywords}{settings}"),
            wall_model: keywords,
            wall_settings: settings,
            plugin,
        },
        atom_types: IndexMap::from([("1".to_string(), "particles".to_string()), ("2".to_string(), "walls (vessel, tools, meshes)".to_string())]),
        calibrated: inv.physical.clone(),
        properties,
        particles: Particles {
            density_kg_m3: m.density_kg_m3,
            diameter_m: m.diameter_m,
            class_diameters_m: m.size_ratios.iter().map(|r| r * m.diameter_m).collect(),
            mass_fractions: m.mass_fractions.clone(),
        },
        validity: Validity { factors, timestep, targets, out_of_reach: inv.out_of_reach.clone() },
    })
}

use crate::util::sig_or_dash as num;

impl MaterialExport {
    /// The LIGGGHTS include file: a comment header, then the property lines.
    pub fn to_liggghts(&self) -> String {
        let mut s = String::new();
        let c = &self.contact;
        let _ = writeln!(s, "# ft4cal {} — calibrated material \"{}\"", self.ft4cal_version, self.material);
        let _ = writeln!(s, "# Include it in your deck after create_box with 2 atom types (particles type 1, walls type 2): include this_file");
        let _ = writeln!(s, "# Source: scene {}, inversion {}", self.source.scene, self.source.inversion);
        if let Some(m) = &self.source.model {
            let _ = writeln!(s, "#   model {m}");
        }
        if let Some(v) = &self.source.validation {
            let _ = writeln!(s, "#   validation run {v}");
        }
        let _ = writeln!(s, "#\n# Atom types: {}", self.atom_types.iter().map(|(k, v)| format!("{k} = {v}")).collect::<Vec<_>>().join(", "));
        let _ = writeln!(s, "#\n# Contact model (write these in your deck):");
        let _ = writeln!(s, "#   {}", c.pair_style);
        let _ = writeln!(s, "#   pair_coeff * *");
        let _ = writeln!(s, "#   fix ID all wall/gran {} <geometry, e.g. primitive type 2 zplane 0>{}", c.wall_model, c.wall_settings);
        match &c.plugin {
            Some(p) => {
                let _ = writeln!(s, "# Cohesion `{}` is an ft4cal plugin model: it needs {} loaded into LIGGGHTS 3.8, e.g.", c.cohesion, p.library);
                for l in &p.load {
                    let _ = writeln!(s, "#   {l}");
                }
            }
            None => {
                let _ = writeln!(s, "# Stock LIGGGHTS 3.8 runs this model; no plugin is needed.");
            }
        }
        let p = &self.particles;
        let _ = writeln!(s, "#\n# Particles: density {} kg/m³; size classes (diameter [m] : mass fraction):", num(Some(p.density_kg_m3)));
        let classes: Vec<String> = p.class_diameters_m.iter().zip(&p.mass_fractions).map(|(d, w)| format!("{} : {}", num(Some(*d)), num(Some(*w)))).collect();
        let _ = writeln!(s, "#   {}", classes.join(", "));
        let v = &self.validity;
        let _ = writeln!(s, "#\n# Valid within:");
        for f in &v.factors {
            let unit = f.unit.as_deref().filter(|u| *u != "-").map(|u| format!(" {u}")).unwrap_or_default();
            let _ = writeln!(s, "#   {} in [{}, {}]{unit}, calibrated {}", f.name, num(Some(f.low)), num(Some(f.high)), num(f.value));
        }
        if v.factors.is_empty() {
            let _ = writeln!(s, "#   (factor ranges unknown: no model file was given)");
        }
        let t = &v.timestep;
        let _ = writeln!(s, "#   time step {:e} s = {} of the Rayleigh time {:e} s of the smallest particle", t.dt_s, num(Some(t.fraction)), t.rayleigh_s);
        let _ = writeln!(s, "#\n# Targets (target / predicted by the fit / simulated at the optimum):");
        for r in &v.targets {
            let _ = writeln!(s, "#   {} [{}]: {} / {} / {}", r.response, r.unit, num(Some(r.target)), num(r.predicted), num(r.validated));
        }
        if !v.out_of_reach.is_empty() {
            let _ = writeln!(s, "#   out of the fitted model's reach: {}", v.out_of_reach.join(", "));
        }
        let _ = writeln!(s, "#\n# Calibrated: {}", self.calibrated.iter().map(|(k, v)| format!("{k} = {}", num(Some(*v)))).collect::<Vec<_>>().join(", "));
        for p in &self.properties {
            let _ = writeln!(s, "fix {} all property/global {} {}", p.id, p.name, p.values);
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn inversion(physical: &[(&str, f64)]) -> InversionReport {
        let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/validation/quick-replicated/inversion.json")).unwrap();
        let mut inv: InversionReport = serde_json::from_str(&text).unwrap();
        inv.physical = physical.iter().map(|(k, v)| (k.to_string(), *v)).collect();
        inv
    }

    /// The calibrated values reach the property lines, over two types, and
    /// the header names the model and where it is valid.
    #[test]
    fn calibrated_values_reach_the_lines() {
        let scene = Scene::parse(Path::new("s.toml"), "[cohesion]\nmodel = \"sjkr2\"\ncohesion_energy_density = 1000\n[wall]\nfriction = 0.3\n").unwrap();
        let inv = inversion(&[("friction", 0.2), ("cohesion_energy_density", 35000.0)]);
        let inp = ExportInputs { scene: &scene, scene_path: Path::new("s.toml"), inversion: &inv, inversion_path: Path::new("inv.json"), model: None, validation: None };
        let e = export(&inp).unwrap();
        let text = e.to_liggghts();
        assert!(text.contains("fix m4 all property/global coefficientFriction peratomtypepair 2 2e-1 3e-1 3e-1 3e-1\n"), "{text}");
        assert!(text.contains("fix m5 all property/global cohesionEnergyDensity peratomtypepair 2 3.5e4 3.5e4 3.5e4 3.5e4\n"), "{text}");
        assert!(text.contains("#   pair_style gran model hertz tangential history cohesion sjkr2\n"), "{text}");
        assert!(text.contains("no plugin is needed") && text.contains("factor ranges unknown"), "{text}");
        assert_eq!(e.validity.targets.len(), 5);
    }

    #[test]
    fn a_parameter_the_scene_lacks_is_refused() {
        let scene = Scene::parse(Path::new("s.toml"), "").unwrap();
        let inv = inversion(&[("no_such_thing", 1.0)]);
        let inp = ExportInputs { scene: &scene, scene_path: Path::new("s.toml"), inversion: &inv, inversion_path: Path::new("inv.json"), model: None, validation: None };
        let e = export(&inp).unwrap_err().to_string();
        assert!(e.contains("no_such_thing"), "{e}");
    }
}
