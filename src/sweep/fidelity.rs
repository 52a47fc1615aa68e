//! Fidelity benchmark (`docs/numerics.md#fidelity-benchmark`): run time against error, one knob at a
//! time. The scene as given is the high-fidelity reference; every variant
//! changes one knob (particle count, dt/t_R, tip speed, settle tolerance,
//! Young's modulus, … any [`crate::config::scene::PARAMETERS`] name) and is
//! compared with it response by response. A `seed` knob reruns the
//! reference fidelity with other seeds: its errors are the scatter of an
//! equally good run, the floor below which no knob's error means anything.
//!
//! Layout: `DIR/reference/`, `DIR/<knob>=<value>/` (one engine output
//! directory each; stage reuse makes a rerun resume), `DIR/fidelity.csv`,
//! `DIR/fidelity.json`, `DIR/fidelity.svg`.

use crate::config::scene::Scene;
use crate::config::ConfigError;
use crate::engine::{RunOptions, RunOutput, RunStatus, Runner};
use crate::pipeline::run_scene;
use crate::responses::ResponseKey;
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// One knob and the values it is lowered to.
#[derive(Debug, Clone, PartialEq)]
pub struct Knob {
    pub name: String,
    pub values: Vec<f64>,
}

/// The knob name that reruns the reference with other seeds.
pub const SEED_KNOB: &str = "seed";

impl std::str::FromStr for Knob {
    type Err = String;

    fn from_str(text: &str) -> Result<Knob, String> {
        Knob::parse(text)
    }
}

impl Knob {
    /// `NAME=V1,V2,…` (e.g. `particles=600,1200`, `seed=2,3`).
    pub fn parse(text: &str) -> Result<Knob, String> {
        let accepted = "accepted: NAME=V1,V2,… with NAME a scene parameter or `seed`, e.g. particles=600,1200";
        let (name, values) = text.split_once('=').ok_or_else(|| format!("knob `{text}`: no `=`; {accepted}"))?;
        let values = values
            .split(',')
            .map(|v| v.trim().parse::<f64>().map_err(|_| format!("knob `{text}`: `{v}` is not a number; {accepted}")))
            .collect::<Result<Vec<f64>, String>>()?;
        let name = name.trim();
        if name.is_empty() {
            return Err(format!("knob `{text}`: empty name; {accepted}"));
        }
        if name == SEED_KNOB && values.iter().any(|v| *v < 0.0 || v.fract() != 0.0) {
            return Err(format!("knob `{text}`: seeds are whole numbers ≥ 0"));
        }
        Ok(Knob { name: name.to_string(), values })
    }
}

/// A scene to run: the reference, or the reference with one knob changed.
#[derive(Debug, Clone)]
pub struct Variant {
    /// `reference` or `<knob>=<value>`: also its directory name.
    pub label: String,
    pub knob: Option<(String, f64)>,
    pub scene: Scene,
}

/// The reference and one variant per knob value, each validated (a value
/// the scene refuses is reported with the knob and the scene's reason).
pub fn variants(reference: &Scene, knobs: &[Knob]) -> Result<Vec<Variant>, ConfigError> {
    let mut out = vec![Variant { label: "reference".into(), knob: None, scene: reference.clone() }];
    for k in knobs {
        for &v in &k.values {
            let mut scene = reference.clone();
            if k.name == SEED_KNOB {
                scene.seed = v as u64;
            } else {
                scene.set_parameter(&k.name, v)?;
            }
            out.push(Variant { label: format!("{}={v}", k.name), knob: Some((k.name.clone(), v)), scene });
        }
    }
    Ok(out)
}

/// One variant against the reference.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FidelityRow {
    pub label: String,
    pub knob: Option<String>,
    pub value: Option<f64>,
    pub status: RunStatus,
    /// Σ over stages of wall time × ranks \[core-s\]: the cost, independent
    /// of how many stages ran side by side (and kept when stages are reused).
    pub core_seconds: f64,
    /// `core_seconds` / the reference's.
    pub cost_ratio: f64,
    /// Σ atoms × steps over the stages.
    pub atom_steps: f64,
    pub particles: u64,
    /// The deepest overlap of any stage / d_min (`None`: no figures).
    pub max_overlap_d: Option<f64>,
    pub responses: BTreeMap<ResponseKey, f64>,
    /// (value − reference)/|reference| per response both runs have.
    pub relative_error: BTreeMap<ResponseKey, f64>,
    /// Largest |relative error|; `None` when no response compares.
    pub max_abs_relative_error: Option<f64>,
}

/// Σ stage wall time × ranks \[core-s\] and Σ atoms × steps of a run.
pub fn cost(out: &RunOutput) -> (f64, f64) {
    let core_s = out.stages.iter().map(|s| s.wall_time_s * out.stage_ranks(s) as f64).sum();
    let atom_steps = out.stages.iter().map(|s| s.atoms as f64 * s.steps as f64).sum();
    (core_s, atom_steps)
}

/// Compare `out` (of `variant`) with the reference run.
pub fn compare(variant: &Variant, out: &RunOutput, reference: &RunOutput) -> FidelityRow {
    let (core_seconds, atom_steps) = cost(out);
    let (ref_core_s, _) = cost(reference);
    let relative_error: BTreeMap<ResponseKey, f64> = out
        .responses
        .iter()
        .filter_map(|(k, v)| reference.responses.get(k).filter(|r| **r != 0.0).map(|r| (*k, (v - r) / r.abs())))
        .collect();
    FidelityRow {
        label: variant.label.clone(),
        knob: variant.knob.as_ref().map(|k| k.0.clone()),
        value: variant.knob.as_ref().map(|k| k.1),
        status: out.status,
        core_seconds,
        cost_ratio: if ref_core_s > 0.0 { core_seconds / ref_core_s } else { f64::NAN },
        atom_steps,
        particles: out.provenance.particle_count,
        max_overlap_d: out.worst_overlap_d().map(|(d, _)| d),
        responses: out.responses.clone(),
        max_abs_relative_error: relative_error.values().map(|e| e.abs()).reduce(f64::max),
        relative_error,
    }
}

/// Why the benchmark stopped.
pub type FidelityError = super::ScenesError;

/// Run the reference and every variant (one after the other, each with
/// `opts`) into `out_dir`, compare, and write `fidelity.csv`,
/// `fidelity.json` and `fidelity.svg` there, showing the variants'
/// progress as `progress` says.
pub fn run(
    reference: &Scene,
    knobs: &[Knob],
    runner: Runner,
    opts: &RunOptions,
    out_dir: &Path,
    progress: crate::progress::ProgressMode,
) -> Result<Vec<FidelityRow>, FidelityError> {
    let all = variants(reference, knobs)?;
    let bounds: Vec<f64> = all.iter().map(|v| crate::pipeline::cost_bound(&v.scene, opts).unwrap_or(1.0)).collect();
    let bar = crate::progress::Progress::new(progress, &format!("fidelity ({})", runner.as_str()), "variants", 0, &bounds, 1);
    let mut outputs = Vec::new();
    for (i, v) in all.iter().enumerate() {
        bar.say(&format!("{}: started", v.label));
        let t0 = std::time::Instant::now();
        let out = run_scene(&v.scene, runner, opts, &out_dir.join(&v.label))
            .map_err(|source| FidelityError::Engine { label: v.label.clone(), source })?;
        bar.finished(&format!("{}: {}", v.label, out.status.as_str()), bounds[i], t0.elapsed().as_secs_f64(), out.status == RunStatus::Ok);
        if i == 0 && out.status != RunStatus::Ok {
            let why: Vec<String> = out.failures.iter().map(|f| format!("{}: {}", f.stage, f.message)).collect();
            return Err(FidelityError::ReferenceFailed(why.join("; ")));
        }
        outputs.push(out);
    }
    bar.finish();
    let rows: Vec<FidelityRow> = all.iter().zip(&outputs).map(|(v, o)| compare(v, o, &outputs[0])).collect();
    write_outputs(out_dir, &rows)?;
    Ok(rows)
}

/// The rows as CSV: label, knob, value, status, core_seconds, cost_ratio,
/// atom_steps, particles, max_overlap_d, then value and relative error per response, and
/// the largest |relative error| (empty cells where a value is undefined).
pub fn to_csv(rows: &[FidelityRow]) -> String {
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header: Vec<String> =
        ["label", "knob", "value", "status", "core_seconds", "cost_ratio", "atom_steps", "particles", "max_overlap_d"].map(String::from).to_vec();
    for k in ResponseKey::ALL {
        header.push(k.as_str().to_string()); // units fixed by the key
        header.push(format!("{}_relative_error", k.as_str()));
    }
    header.push("max_abs_relative_error".into());
    w.write_record(&header).expect("in-memory CSV");
    let num = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v}"));
    for r in rows {
        let mut rec = vec![
            r.label.clone(),
            r.knob.clone().unwrap_or_default(),
            num(r.value),
            r.status.as_str().to_string(),
            format!("{}", r.core_seconds),
            format!("{}", r.cost_ratio),
            format!("{}", r.atom_steps),
            r.particles.to_string(),
            num(r.max_overlap_d),
        ];
        for k in ResponseKey::ALL {
            rec.push(num(r.responses.get(&k).copied()));
            rec.push(num(r.relative_error.get(&k).copied()));
        }
        rec.push(num(r.max_abs_relative_error));
        w.write_record(&rec).expect("in-memory CSV");
    }
    String::from_utf8(w.into_inner().expect("in-memory CSV")).expect("CSV of UTF-8 strings")
}

/// `fidelity.csv` ([`to_csv`]), `fidelity.json` (the rows) and
/// `fidelity.svg`, each written atomically.
fn write_outputs(out_dir: &Path, rows: &[FidelityRow]) -> Result<(), FidelityError> {
    let io = |path: PathBuf| move |source| FidelityError::Io { path, source };
    let bytes = to_csv(rows).into_bytes();
    let p = out_dir.join("fidelity.csv");
    crate::util::write_atomic(&p, &bytes).map_err(io(p.clone()))?;
    let p = out_dir.join("fidelity.json");
    let json = serde_json::to_string_pretty(rows).expect("rows serialize");
    crate::util::write_atomic(&p, json.as_bytes()).map_err(io(p.clone()))?;
    let points: Vec<(String, bool, f64, f64)> = rows[1..]
        .iter()
        .filter_map(|r| Some((r.label.clone(), r.knob.as_deref() == Some(SEED_KNOB), r.cost_ratio, r.max_abs_relative_error?)))
        .collect();
    let p = out_dir.join("fidelity.svg");
    crate::report::run_figures::fidelity(&p, &points)
        .map_err(|e| FidelityError::Io { path: p.clone(), source: std::io::Error::other(e.to_string()) })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn knobs_parse_and_bad_ones_say_what_is_accepted() {
        assert_eq!(Knob::parse("particles=600,1200").unwrap(), Knob { name: "particles".into(), values: vec![600.0, 1200.0] });
        assert_eq!(Knob::parse("seed=2").unwrap().values, [2.0]);
        for (bad, says) in [("particles", "no `=`"), ("dt_fraction=0.3,x", "`x` is not a number"), ("=1", "empty name"), ("seed=1.5", "whole numbers")] {
            let e = Knob::parse(bad).unwrap_err();
            assert!(e.contains(says), "{bad}: {e}");
        }
    }

    #[test]
    fn variants_change_one_knob_each_and_refuse_what_the_scene_refuses() {
        let s = Scene::parse(Path::new("s.toml"), "seed = 7\n").unwrap();
        let knobs = [Knob::parse("dt_fraction=0.1,0.3").unwrap(), Knob::parse("seed=8").unwrap()];
        let v = variants(&s, &knobs).unwrap();
        let labels: Vec<&str> = v.iter().map(|v| v.label.as_str()).collect();
        assert_eq!(labels, ["reference", "dt_fraction=0.1", "dt_fraction=0.3", "seed=8"]);
        assert_eq!((v[2].scene.numerics.dt_fraction, v[2].scene.seed), (0.3, 7));
        assert_eq!((v[3].scene.numerics.dt_fraction, v[3].scene.seed), (s.numerics.dt_fraction, 8));
        let e = variants(&s, &[Knob::parse("dt_fraction=0.9").unwrap()]).unwrap_err().to_string();
        assert!(e.contains("max_dt_fraction"), "{e}");
        let e = variants(&s, &[Knob::parse("speed=2").unwrap()]).unwrap_err().to_string();
        assert!(e.contains("unknown parameter") && e.contains("tip_speed_m_s"), "{e}");
    }
}
