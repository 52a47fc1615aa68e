//! `ft4cal calibrate`: design → sweep → fit → invert → validation run → report.
//! Every step writes its files under `--out` and is resumable: rerunning the
//! same command reuses finished sweep points and a finished validation run.

use crate::cli::{CalibrateArgs, FitArgs, Format, InvertArgs};
use anyhow::Context;
use ft4cal::config::scene::Scene;
use ft4cal::config::{Study, Targets};
use ft4cal::engine::RunOutput;
use ft4cal::responses::ResponseKey;
use ft4cal::sweep::{run_sweep, study_scene, PointRunner, SweepOptions};
use ft4cal::util::{sig, write_atomic};
use serde_json::Value;

pub fn run(a: &CalibrateArgs) -> anyhow::Result<()> {
    let study = Study::load(&a.study)?;
    let targets = Targets::load(&a.targets)?;
    targets.material(&a.targets, &a.material)?; // fail before the long part
    let runner = super::point_runner(a.runner, a.ranks)?;
    std::fs::create_dir_all(&a.out).with_context(|| format!("creating {}", a.out.display()))?;

    eprintln!("[1/5] design: {} points", study.design.runs().len());
    let sweep_dir = a.out.join("sweep");
    eprintln!("[2/5] sweep into {}", sweep_dir.display());
    let s = run_sweep(&study, &runner, &sweep_dir, &SweepOptions { jobs: a.jobs.max(1), retry_failed: false, progress: true })?;
    eprintln!("      {} points: {} reused, {} run, {} failed", s.total, s.already_done, s.ran, s.failed.len());

    eprintln!("[3/5] fit");
    let model = a.out.join("model.json");
    super::fit::run(&FitArgs { results: sweep_dir.clone(), terms: None, alpha: 0.05, select: ft4cal::doe::fit::Selection::Auto, out: model.clone(), format: Format::Text })?;

    eprintln!("[4/5] invert for \"{}\"", a.material);
    let inv_args = InvertArgs {
        model: model.clone(),
        targets: a.targets.clone(),
        material: a.material.clone(),
        responses: None,
        weights: Vec::new(),
        bounds: Vec::new(),
        seed: 1,
        format: Format::Text,
    };
    let (inversion, text) = super::invert::compute(&inv_args)?;
    print!("{text}");
    write_atomic(&a.out.join("inversion.json"), serde_json::to_string_pretty(&inversion)?.as_bytes())?;

    eprintln!("[5/5] validation run at the optimum");
    let base = study_scene(&study, &Scene::load(&study.scene)?)?;
    let validation = validate(&base, &inversion, &runner, &a.out.join("validation"))?;
    let report = report(&a.material, &inversion, &validation);
    write_atomic(&a.out.join("report.md"), report.as_bytes())?;
    print!("\n{report}");
    eprintln!("report: {}", a.out.join("report.md").display());
    Ok(())
}

/// Run the scene at the inversion's physical parameters, or reuse a finished
/// run made with the same parameters.
fn validate(base: &Scene, inversion: &Value, runner: &dyn PointRunner, dir: &std::path::Path) -> anyhow::Result<RunOutput> {
    let params = &inversion["physical"];
    let mut scene = base.clone();
    for (name, v) in params.as_object().into_iter().flatten() {
        let v = v.as_f64().context("physical parameter is not a number")?;
        scene.set_parameter(name, v).with_context(|| format!("setting `{name}` = {v} for the validation run"))?;
    }
    let stamp = dir.join("parameters.json");
    if let (Ok(old), Ok(out)) = (std::fs::read_to_string(&stamp), std::fs::read_to_string(dir.join("responses.json"))) {
        if serde_json::from_str::<Value>(&old).ok().as_ref() == Some(params) {
            if let Ok(o) = serde_json::from_str::<RunOutput>(&out) {
                eprintln!("      reusing the finished validation run in {}", dir.display());
                return Ok(o);
            }
        }
    }
    if dir.exists() {
        std::fs::remove_dir_all(dir).with_context(|| format!("clearing {}", dir.display()))?;
    }
    std::fs::create_dir_all(dir)?;
    let out = runner.run_point(&scene, dir)?;
    write_atomic(&stamp, serde_json::to_string_pretty(params)?.as_bytes())?;
    Ok(out)
}

fn report(material: &str, inv: &Value, val: &RunOutput) -> String {
    let mut s = format!("# Calibration for {material}\n\n## Parameters at the optimum\n\n| factor | value | coded |\n|---|---|---|\n");
    for (name, v) in inv["physical"].as_object().into_iter().flatten() {
        s += &format!("| {name} | {} | {:+.3} |\n", sig(v.as_f64().unwrap_or(f64::NAN), 5), inv["coded"][name].as_f64().unwrap_or(f64::NAN));
    }
    s += "\n## Responses\n\n| response | target | predicted | validation run | validation vs prediction |\n|---|---|---|---|---|\n";
    for (key, t) in inv["target"].as_object().into_iter().flatten() {
        let unit = ResponseKey::parse(key).map_or("", |k| k.unit());
        let p = inv["predicted"][key].as_f64().unwrap_or(f64::NAN);
        let v = ResponseKey::parse(key).and_then(|k| val.responses.get(&k).copied());
        let (vs, dev) = match v {
            Some(v) => (sig(v, 4), format!("{:+.1} %", 100.0 * (v - p) / p)),
            None => ("failed".into(), "-".into()),
        };
        s += &format!("| {key} [{unit}] | {} | {} | {vs} | {dev} |\n", sig(t.as_f64().unwrap_or(f64::NAN), 4), sig(p, 4));
    }
    let out_of_reach: Vec<&str> = inv["out_of_reach"].as_array().into_iter().flatten().filter_map(Value::as_str).collect();
    if !out_of_reach.is_empty() {
        s += &format!("\nOut of the model's reach within the bounds: {}.\n", out_of_reach.join(", "));
    }
    for c in inv["fit_cautions"].as_array().into_iter().flatten().filter_map(Value::as_str) {
        s += &format!("\nCaution: {c}.\n");
    }
    for f in &val.failures {
        s += &format!("\nValidation stage `{}` failed ({}): {}\n", f.stage, f.kind, f.message);
    }
    s += &format!("\nObjective {}; validation wall time {:.0} s, {} particles.\n", sig(inv["objective"].as_f64().unwrap_or(f64::NAN), 4), val.provenance.wall_time_s, val.provenance.particle_count);
    s
}
