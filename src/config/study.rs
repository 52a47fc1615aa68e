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
//! replicates = 2                   # optional: each factorial run twice, own seeds
//! seed = 7                         # optional: base seed (default: the scene's)
//! foldover = "all"                 # optional: fold-over runs appended ("all" or a factor)
//! seeds = "per_run"                # optional: every run its own seed (default per_replicate)
//! axial = 1.0                      # optional: axial runs at coded ±α appended (central composite)
//! [factors]                        # name = [low, high], in the scene's units
//! young_pa = [20e6, 30e6]
//! [slurm]                          # optional: for `sweep --executor slurm`
//! partition = "short"
//! time = "4:00:00"                 # per array task
//! array_limit = 8                  # tasks at once
//! sbatch = ["--account=dem"]       # extra #SBATCH lines
//! ```

use super::{load_toml, ConfigError};
use super::scene::TestKind;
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
    fixed: OrderedMap<f64>,
    #[serde(default)]
    design: DesignSection,
    factors: OrderedMap<[f64; 2]>,
    #[serde(default)]
    slurm: StudySlurm,
}

/// The study's `[slurm]` table: how its sweep asks Slurm for each array
/// task (`ft4cal sweep --executor slurm`; flags given on the command line
/// win, `--sbatch` lines add to `sbatch`).
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudySlurm {
    /// `#SBATCH --partition`.
    pub partition: Option<String>,
    /// `#SBATCH --time` per array task, in Slurm's format (`2:00:00`).
    pub time: Option<String>,
    /// Array tasks running at once (`%K`).
    pub array_limit: Option<usize>,
    /// Extra `#SBATCH` arguments, one per line: `["--account=dem", "--qos=short"]`.
    #[serde(default)]
    pub sbatch: Vec<String>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct DesignSection {
    runs: Option<usize>,
    #[serde(default)]
    center: usize,
    #[serde(default)]
    generators: Vec<String>,
    /// Repeats of each factorial run, each with its own seed.
    replicates: Option<usize>,
    /// Base seed of the replicates (default: the scene's `seed`).
    seed: Option<u64>,
    /// Fold-over runs appended: `all` or a factor name.
    foldover: Option<String>,
    /// `per_replicate` (default) or `per_run`.
    seeds: Option<String>,
    /// α of axial runs appended (a central composite design).
    axial: Option<f64>,
}

/// A TOML table read in file order (`[factors]` order names the letters
/// A, B, …), values of type `V`.
#[derive(Debug)]
struct OrderedMap<V>(Vec<(String, V)>);

impl<V> Default for OrderedMap<V> {
    fn default() -> Self {
        OrderedMap(Vec::new())
    }
}

impl<'de, V: Deserialize<'de>> Deserialize<'de> for OrderedMap<V> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Entries<V>(std::marker::PhantomData<V>);
        impl<'de, V: Deserialize<'de>> Visitor<'de> for Entries<V> {
            type Value = OrderedMap<V>;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a table of name = value")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut m: A) -> Result<OrderedMap<V>, A::Error> {
                let mut v = Vec::new();
                while let Some(entry) = m.next_entry::<String, V>()? {
                    v.push(entry);
                }
                Ok(OrderedMap(v))
            }
        }
        d.deserialize_map(Entries(std::marker::PhantomData))
    }
}

/// A validated study.
#[derive(Debug, Clone, PartialEq)]
pub struct Study {
    pub path: PathBuf,
    /// The base scene, resolved relative to the study file.
    pub scene: PathBuf,
    /// Tests run at every point; `None` = the scene's.
    pub tests: Option<Vec<TestKind>>,
    /// Scene parameters fixed for the whole study, applied before the factors.
    pub fixed: Vec<(String, f64)>,
    pub design: Design,
    /// `[slurm]`: defaults of the Slurm executor.
    pub slurm: StudySlurm,
}

/// Every factor and fixed value names a scene parameter (canonical name or
/// alias), and no parameter is named twice, under any of its names: a
/// parameter is either fixed or varied, and varied once.
fn check_parameter_names(path: &Path, factors: &[Factor], fixed: &[(String, f64)]) -> Result<(), ConfigError> {
    use crate::config::scene::parameters;
    let names = factors.iter().map(|f| ("factors", f.name.as_str())).chain(fixed.iter().map(|(n, _)| ("fixed", n.as_str())));
    let mut seen: Vec<(&str, &str, &'static str)> = Vec::new();
    for (table, name) in names {
        let p = parameters::find(name)
            .ok_or_else(|| ConfigError::invalid(path, format!("{table}.{name}"), format!("unknown parameter; accepted: {}", parameters::names())))?;
        if let Some((t0, n0, _)) = seen.iter().find(|(_, _, key)| *key == p.key) {
            let why = if *t0 == table { "varied once" } else { "either fixed or varied" };
            return Err(ConfigError::invalid(
                path,
                format!("{table}.{name}"),
                format!("is `{}` ({}), already given as `{t0}.{n0}`; a parameter is {why}", p.name, p.key),
            ));
        }
        seen.push((table, name, p.key));
    }
    Ok(())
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
        check_parameter_names(path, &factors, &raw.fixed.0)?;
        let tests = raw
            .tests
            .as_deref()
            .map(TestKind::parse_list)
            .transpose()
            .map_err(|m| ConfigError::invalid(path, "tests", m))?;
        let d = &raw.design;
        let base = path.parent().unwrap_or(Path::new("."));
        let scene = base.join(&raw.scene);
        let design = Design::from_spec(factors, d.runs, &d.generators, d.center).map_err(|e| ConfigError::invalid(path, "design", e.to_string()))?;
        // Seeds count from the scene's own seed unless the study names one,
        // so a study without replicates runs every point as before.
        let seed = match d.seed {
            Some(s) => s,
            None => crate::config::scene::Scene::load(&scene)?.seed,
        };
        let mut design = design.replicated(d.replicates.unwrap_or(1), seed).map_err(|e| ConfigError::invalid(path, "design", e.to_string()))?;
        if let Some(scheme) = &d.seeds {
            design.seeds = crate::doe::design::SeedScheme::parse(scheme).map_err(|m| ConfigError::invalid(path, "design.seeds", m))?;
        }
        let design = match &d.foldover {
            Some(on) => design.folded_over(on).map_err(|e| ConfigError::invalid(path, "design.foldover", e.to_string()))?,
            None => design,
        };
        let design = match d.axial {
            Some(a) => design.with_axial(a).map_err(|e| ConfigError::invalid(path, "design.axial", e.to_string()))?,
            None => design,
        };
        if raw.slurm.array_limit == Some(0) {
            return Err(ConfigError::invalid(path, "slurm.array_limit", "0 tasks at once: give at least 1 (or leave it out for no limit)"));
        }
        Ok(Study { path: path.to_path_buf(), scene, tests, fixed: raw.fixed.0, design, slurm: raw.slurm })
    }
}
