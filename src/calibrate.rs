//! A whole calibration: design → sweep → fit → invert → validation run at
//! the optimum → `report.md`. Every step writes its files under the output
//! directory and is resumable: rerunning reuses finished sweep points and a
//! finished validation run.
//!
//! Layout: `DIR/sweep/` (the sweep), `DIR/model.json` (+ figures),
//! `DIR/inversion.json`, `DIR/validation/` (a run directory with
//! `parameters.json`), `DIR/report.md`, the calibrated material for the
//! user's decks (`DIR/material.liggghts`, `DIR/material.json`) and the
//! self-contained `DIR/report.html`.

use crate::config::scene::Scene;
use crate::config::{ConfigError, Study, Targets};
use crate::doe::fit_sweep::{FitRequest, FitSweepError, SweepFit, fit_sweep};
use crate::doe::inversion::{InvertRequest, InversionError, InversionReport};
use crate::doe::model::Model;
use crate::engine::{EngineError, RunRecord};
use crate::responses::ResponseKey;
use crate::sweep::{PointRunner, SweepError, SweepOptions, SweepSummary, run_sweep, study_scene};
use crate::util::{sig, write_atomic};
use indexmap::IndexMap;
use std::path::{Path, PathBuf};

/// Why a calibration stopped.
#[derive(Debug, thiserror::Error)]
pub enum CalibrateError {
    #[error(transparent)]
    Config(#[from] ConfigError),
    #[error(transparent)]
    Sweep(#[from] SweepError),
    #[error(transparent)]
    Fit(#[from] FitSweepError),
    #[error(transparent)]
    Inversion(#[from] InversionError),
    #[error(transparent)]
    Figure(#[from] crate::report::figures::FigureError),
    #[error("validation run: {0}")]
    Engine(#[from] EngineError),
    #[error("setting `{name}` = {value} for the validation run: {source}")]
    Parameter { name: String, value: f64, source: ConfigError },
    #[error(transparent)]
    Export(#[from] crate::export::ExportError),
    #[error(transparent)]
    Html(#[from] crate::report::html::HtmlError),
    #[error("{}: {source}", path.display())]
    Io { path: PathBuf, source: std::io::Error },
    /// The sweep has not run every point (written for submission by hand,
    /// or Slurm tasks that ended without results): nothing to fit yet.
    #[error("{0}")]
    SweepNotDone(String),
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> CalibrateError + '_ {
    move |source| CalibrateError::Io { path: path.to_path_buf(), source }
}

/// What a calibration produced.
#[derive(Debug, Clone)]
pub struct Calibration {
    pub sweep: SweepSummary,
    pub fit: SweepFit,
    pub inversion: InversionReport,
    /// The inversion as text (parameters, responses, sensitivities).
    pub inversion_text: String,
    /// Warnings of the inversion (left-out targets, fit cautions).
    pub warnings: Vec<String>,
    pub validation: RunRecord,
    /// `report.md`.
    pub report: String,
}

/// What to calibrate: a study against one material of a targets file.
#[derive(Debug, Clone)]
pub struct CalibrateRequest<'a> {
    pub study: &'a Study,
    pub targets: &'a Targets,
    /// The targets file (for messages).
    pub targets_path: &'a Path,
    /// The material's name in the targets file.
    pub material: &'a str,
}

/// Calibrate into `out`; `say` is told each step as it starts.
pub fn calibrate(req: &CalibrateRequest, runner: &PointRunner, sweep_opts: &SweepOptions, out: &Path, say: &dyn Fn(&str)) -> Result<Calibration, CalibrateError> {
    let study = req.study;
    let material = req.targets.material(req.targets_path, req.material)?.clone(); // fail before the long part
    std::fs::create_dir_all(out).map_err(io(out))?;
    say(&format!("[1/5] design: {} points", study.design.runs().len()));
    let sweep_dir = out.join("sweep");
    say(&format!("[2/5] sweep into {}", sweep_dir.display()));
    let sweep = run_sweep(study, runner, &sweep_dir, sweep_opts)?;
    if let Some(script) = &sweep.emitted {
        return Err(CalibrateError::SweepNotDone(format!(
            "the sweep's batch script is {} (nothing submitted): submit it with `sbatch`, then run this command again without --emit-only",
            script.display()
        )));
    }
    if !sweep.unfinished.is_empty() {
        let which: Vec<String> = sweep.unfinished.iter().map(|(r, how)| format!("point {r}: {how}")).collect();
        return Err(CalibrateError::SweepNotDone(format!("{} sweep point(s) have no results ({}); run this command again to submit them again", which.len(), which.join("; "))));
    }
    say(&format!("      {} points: {} reused, {} run, {} failed", sweep.total, sweep.already_done, sweep.ran, sweep.failed.len()));

    say("[3/5] fit");
    let model_path = out.join("model.json");
    let fit = fit_sweep(&sweep_dir, &FitRequest::default())?;
    fit.write(&model_path)?;

    say(&format!("[4/5] invert for \"{}\"", material.name));
    let model = Model::from_file(&model_path, &fit.model)?;
    let (inversion, warnings) = crate::doe::inversion::run(&fit.model, &model, &material, &InvertRequest::default())?;
    let inversion_text = inversion.to_text(&model);
    let p = out.join("inversion.json");
    write_atomic(&p, serde_json::to_string_pretty(&inversion).expect("report serializes").as_bytes()).map_err(io(&p))?;
    if let Some(u) = &inversion.uncertainty {
        let optimum: Vec<(String, f64)> = inversion.physical.iter().map(|(k, v)| (k.clone(), *v)).collect();
        if optimum.len() >= 2 {
            crate::report::figures::uncertainty_pairs(&out.join("uncertainty.svg"), u, &optimum)?;
        }
    }

    say("[5/5] validation run at the optimum");
    let base = study_scene(study, &Scene::load(&study.scene)?)?;
    // The validation run shows its stages as the sweep showed its points.
    let shown = PointRunner { options: crate::engine::RunOptions { progress: sweep_opts.progress, ..runner.options.clone() }, ..runner.clone() };
    let validation = validate(&base, &inversion.physical, &shown, &out.join("validation"), say)?;
    let report = report(&material.name, &inversion, &validation, &fit.fits);
    let p = out.join("report.md");
    write_atomic(&p, report.as_bytes()).map_err(io(&p))?;
    say("      material.liggghts, material.json, report.html");
    let exported = crate::export::export(&crate::export::ExportInputs {
        scene: &base,
        scene_path: &study.path,
        inversion: &inversion,
        inversion_path: &out.join("inversion.json"),
        model: Some((&fit.model, &model_path)),
        validation: Some((&validation, &out.join("validation").join(crate::pipeline::RESPONSES_FILE))),
    })?;
    for (name, text) in [("material.liggghts", exported.to_liggghts()), ("material.json", serde_json::to_string_pretty(&exported).expect("export serializes") + "\n")] {
        let p = out.join(name);
        write_atomic(&p, text.as_bytes()).map_err(io(&p))?;
    }
    crate::report::html::write_report(out)?;
    Ok(Calibration { sweep, fit, inversion, inversion_text, warnings, validation, report })
}

/// The fits behind the calibration: runs, in-sample and leave-one-out
/// prediction errors, the noise the standard errors rest on, and the
/// lack-of-fit verdict at 5 %.
fn fit_table(fits: &[crate::doe::fit::ResponseFit]) -> String {
    let pct = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{:.1} %", 100.0 * v));
    let mut s = String::from("\n## Fits\n\n| response | runs | R² | prediction error (in-sample) | prediction error (leave-one-out) | noise SD (source, df) | lack of fit |\n|---|---|---|---|---|---|---|\n");
    for f in fits {
        let noise = f.standard_errors.as_ref().map_or("-".to_string(), |e| e.noise.describe());
        let lof = crate::doe::noise::lack_of_fit_verdict(f.lack_of_fit.as_ref());
        s += &format!("| {} | {} | {} | {} | {} | {noise} | {lof} |\n", f.name, f.runs_used.len(), sig(f.r2, 3), pct(f.relative_prediction_error), pct(f.prediction_error_loo));
    }
    s
}

/// Run the scene at the inversion's physical parameters, or reuse a finished
/// run in `dir` with the same provenance key (parameters, scene, decks,
/// tests, ranks, programs). A run with another key runs again in `dir`,
/// reusing only the stages whose own key still matches.
fn validate(base: &Scene, params: &IndexMap<String, f64>, runner: &PointRunner, dir: &Path, say: &dyn Fn(&str)) -> Result<RunRecord, CalibrateError> {
    let scene = base.with_parameters(params).map_err(|(name, value, source)| CalibrateError::Parameter { name, value, source })?;
    let stamp = dir.join("parameters.json");
    let old_run = std::fs::read_to_string(dir.join(crate::pipeline::RESPONSES_FILE)).ok().and_then(|t| serde_json::from_str::<RunRecord>(&t).ok());
    if let Some(run) = old_run {
        let now = runner.inputs(&scene)?;
        match &run.provenance.inputs {
            Some(was) if *was == now => {
                say(&format!("      reusing the finished validation run in {}", dir.display()));
                return Ok(run);
            }
            Some(was) => say(&format!("      the validation run in {} was computed from other inputs ({}): running it again", dir.display(), was.differences(&now).join(", "))),
            None => say(&format!("      the validation run in {} has no provenance key: running it again", dir.display())),
        }
    }
    std::fs::create_dir_all(dir).map_err(io(dir))?;
    let out = runner.run_point(&scene, dir)?;
    write_atomic(&stamp, serde_json::to_string_pretty(params).expect("parameters serialize").as_bytes()).map_err(io(&stamp))?;
    Ok(out.to_record())
}

/// `report.md`: parameters at the optimum, targets against predictions and
/// the validation run, what is out of reach, cautions, failed stages.
pub fn report(material: &str, inv: &InversionReport, val: &RunRecord, fits: &[crate::doe::fit::ResponseFit]) -> String {
    let mut s = format!("# Calibration for {material}\n\n## Parameters at the optimum\n\n");
    match &inv.uncertainty {
        Some(u) => {
            s += &format!("| factor | value | coded | median of draws | {:.0} % interval |\n|---|---|---|---|---|\n", 100.0 * u.level);
            for (name, v) in &inv.physical {
                let i = &u.parameters[name];
                s += &format!("| {name} | {} | {:+.3} | {} | {} … {} |\n", sig(*v, 5), inv.coded.get(name).copied().unwrap_or(f64::NAN), sig(i.median, 4), sig(i.low, 4), sig(i.high, 4));
            }
            s += &format!("\nIntervals: {} ({} draws); {:.0} % of the draws ended on a bound.\n", u.method, u.draws, 100.0 * u.on_bounds);
            if inv.physical.len() >= 2 {
                s += "\n![Parameter draws, in pairs; the optimum is the red cross](uncertainty.svg)\n";
            }
            for c in &u.cautions {
                s += &format!("\nCaution: {c}.\n");
            }
        }
        None => {
            s += "| factor | value | coded |\n|---|---|---|\n";
            for (name, v) in &inv.physical {
                s += &format!("| {name} | {} | {:+.3} |\n", sig(*v, 5), inv.coded.get(name).copied().unwrap_or(f64::NAN));
            }
            s += "\nNo intervals: the model carries no noise (no repeated runs and no residual degrees of freedom).\n";
        }
    }
    s += "\n## Responses\n\n| response | target | predicted | validation run | validation vs prediction |\n|---|---|---|---|---|\n";
    for (key, t) in &inv.target {
        let k = ResponseKey::parse(key);
        let p = inv.predicted.get(key).copied().unwrap_or(f64::NAN);
        let (vs, dev) = match k.and_then(|k| val.responses.get(&k).copied()) {
            Some(v) => (sig(v, 4), format!("{:+.1} %", 100.0 * (v - p) / p)),
            None => ("failed".into(), "-".into()),
        };
        s += &format!("| {key} [{}] | {} | {} | {vs} | {dev} |\n", k.map_or("", |k| k.unit()), sig(*t, 4), sig(p, 4));
    }
    if !inv.out_of_reach.is_empty() {
        s += &format!("\nOut of the model's reach within the bounds: {}.\n", inv.out_of_reach.join(", "));
    }
    for c in &inv.fit_cautions {
        s += &format!("\nCaution: {c}.\n");
    }
    s += &fit_table(fits);
    for f in &val.failures {
        s += &format!("\nValidation stage `{}` failed ({}): {}\n", f.stage, f.kind, f.message);
    }
    s += &format!(
        "\nObjective {}; validation wall time {:.0} s, {} particles.\n",
        sig(inv.objective, 4),
        val.provenance.wall_time_s,
        val.provenance.particle_count
    );
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::doe::fit::{FitOptions, Observation, fit_response};
    use crate::doe::{Design, Factor};

    /// A replicated 2² fit with a curvature the model lacks: the table
    /// names pure error as the noise and reports the lack of fit.
    #[test]
    fn the_fit_table_gives_noise_and_lack_of_fit() {
        let f = vec![Factor::new("a", 0.0, 1.0).unwrap(), Factor::new("b", 0.0, 1.0).unwrap()];
        let d = Design::new(f.clone(), &[], 3).unwrap().replicated(2, 1).unwrap();
        let obs: Vec<Observation> = d
            .runs()
            .into_iter()
            .map(|r| {
                let wobble = if r.replicate % 2 == 0 { 0.01 } else { -0.01 };
                Observation { run: r.run, y: 1.0 + r.coded[0] + if r.center { 0.5 } else { 0.0 } + wobble, coded: r.coded }
            })
            .collect();
        let fit = fit_response("pre_shear_stress", &f, &obs, &FitOptions::default()).unwrap();
        let t = fit_table(&[fit]);
        assert!(t.contains("| pre_shear_stress | 11 |") && t.contains("(pure error, 6)"), "{t}");
        assert!(t.contains("the model misses more than the noise"), "{t}");
    }
}
