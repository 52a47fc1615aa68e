//! The JSON document of a design (`ft4cal design --format json`, and
//! `design.json` of a sweep directory), docs/cli-and-files.md. Keys beyond the spec:
//! `ranges` (low/high per factor), `word_length_pattern`, `warnings`.

use super::design::Design;
use super::factor::Factor;
use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DesignDoc {
    pub factors: Vec<String>,
    pub generators: Vec<String>,
    pub defining_relation: Vec<String>,
    /// Shortest defining word; `null` for a full factorial (nothing aliased).
    pub resolution: Option<usize>,
    /// Alias chain of every main effect and two-factor interaction.
    pub aliases: Map<String, Value>,
    pub runs: Vec<RunDoc>,
    /// `name → [low, high]`, physical units.
    pub ranges: Map<String, Value>,
    #[serde(default)]
    pub word_length_pattern: Vec<usize>,
    #[serde(default)]
    pub warnings: Vec<String>,
    /// Repeats of each factorial run (1 in design files written before
    /// replicates).
    #[serde(default = "one")]
    pub replicates: usize,
    /// `all` or the factor whose signs the fold-over runs switch.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub foldover: Option<String>,
    /// `per_replicate` or `per_run` (absent: per_replicate).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seeds: Option<String>,
    /// α of the axial runs, when the design has them.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub axial: Option<f64>,
}

fn one() -> usize {
    1
}

/// A coded level as JSON: an integer for −1, 0, +1 (as design files have
/// always written them), else the number (axial runs at ±α).
fn coded_value(x: f64) -> Value {
    if x.fract() == 0.0 { Value::from(x as i64) } else { Value::from(x) }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunDoc {
    pub run: usize,
    pub center: bool,
    /// Replicate of the design point (1 = the first; centre points count
    /// their own); absent in design files written before replicates.
    #[serde(default = "one")]
    pub replicate: usize,
    /// Seed of the run's scene; absent in design files written before
    /// replicates (the scene's seed was used).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
    /// A run of the fold-over half.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub folded: bool,
    /// An axial run of a central composite design.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub axial: bool,
    pub coded: Map<String, Value>,
    pub physical: Map<String, Value>,
}

impl RunDoc {
    /// Is `new` the same design point as `self` (read from an existing
    /// sweep directory)? A run recorded without a seed (written before
    /// replicates) ran on the scene's seed `scene_seed`, so it matches only
    /// a first replicate on that seed.
    pub fn same_point(&self, new: &RunDoc, scene_seed: u64) -> bool {
        let seed_ok = match self.seed {
            Some(s) => new.seed == Some(s),
            None => new.replicate == 1 && new.seed == Some(scene_seed),
        };
        self.run == new.run && self.center == new.center && self.coded == new.coded && self.physical == new.physical && self.replicate == new.replicate && self.folded == new.folded && self.axial == new.axial && seed_ok
    }
}

impl DesignDoc {
    /// Does `new` extend this design (same factors and ranges, and this
    /// design's runs as its first runs, e.g. a fold-over appended)?
    /// `scene_seed` is the seed runs recorded without one ran on.
    pub fn is_prefix_of(&self, new: &DesignDoc, scene_seed: u64) -> bool {
        self.factors == new.factors && self.ranges == new.ranges && self.runs.len() <= new.runs.len() && self.runs.iter().zip(&new.runs).all(|(o, n)| o.same_point(n, scene_seed))
    }

    pub fn new(d: &Design) -> DesignDoc {
        let names = d.names();
        let aliases = d
            .low_order_effects()
            .into_iter()
            .map(|e| (e.name(&names), Value::from(d.aliases(e).iter().map(|a| a.name(&names)).collect::<Vec<_>>())))
            .collect();
        let runs = d
            .runs()
            .iter()
            .map(|r| RunDoc {
                run: r.run,
                center: r.center,
                replicate: r.replicate,
                seed: Some(r.seed),
                folded: r.folded,
                axial: r.axial,
                coded: names.iter().zip(&r.coded).map(|(n, &x)| (n.clone(), coded_value(x))).collect(),
                physical: names.iter().zip(d.physical(r)).map(|(n, v)| (n.clone(), Value::from(v))).collect(),
            })
            .collect();
        DesignDoc {
            factors: names.clone(),
            generators: d.generator_names(),
            defining_relation: d.defining_relation().iter().map(|w| w.name(&names)).collect(),
            resolution: d.resolution(),
            aliases,
            runs,
            ranges: d.factors.iter().map(|f| (f.name.clone(), Value::from(vec![f.low, f.high]))).collect(),
            word_length_pattern: d.word_length_pattern(),
            warnings: warnings(d),
            replicates: d.replicates,
            foldover: d.foldover.map(|f| f.name(&names)),
            seeds: Some(d.seeds.as_str().to_string()),
            axial: d.axial,
        }
    }

    /// Factors with their ranges, in design order; `Err(name)` for a factor
    /// without a usable range.
    pub fn factors(&self) -> Result<Vec<Factor>, String> {
        self.factors
            .iter()
            .map(|n| {
                let r = self.ranges.get(n).and_then(|v| v.as_array());
                let lo = r.and_then(|a| a.first()).and_then(Value::as_f64);
                let hi = r.and_then(|a| a.get(1)).and_then(Value::as_f64);
                lo.zip(hi).and_then(|(l, h)| Factor::new(n, l, h)).ok_or_else(|| n.clone())
            })
            .collect()
    }
}

/// Warnings a design deserves (printed on stderr by `design`).
pub fn warnings(d: &Design) -> Vec<String> {
    let mut w = Vec::new();
    if d.main_effects_alias_interactions() {
        let names = d.names();
        let hit: Vec<String> = (0..names.len())
            .filter(|&i| d.aliases(super::Word::factor(i)).iter().any(|a| a.len() == 2))
            .map(|i| names[i].clone())
            .collect();
        w.push(format!(
            "resolution {} design: main effects are aliased with two-factor interactions ({}); their estimates are confounded — use more runs or other generators",
            super::design::roman(d.resolution().unwrap_or(0)),
            hit.join(", ")
        ));
    }
    w
}
