//! `ft4cal run`.

use crate::cli::RunArgs;
use anyhow::{Context, bail};
use ft4cal::config::scene::Scene;
use ft4cal::engine::{RunOptions, RunStatus, Runner};

/// The scene of `--scene`, or of `--study` + `--point` (as the sweep
/// builds it: the study's `[fixed]`, tests, factors and seed applied), with
/// what to call it in messages.
fn scene_of(args: &RunArgs) -> anyhow::Result<(Scene, String)> {
    match (&args.scene, &args.study, args.point) {
        (Some(path), _, _) => Ok((Scene::load(path)?, path.display().to_string())),
        (None, Some(study_path), Some(point)) => {
            let study = ft4cal::config::Study::load(study_path)?;
            let base = Scene::load(&study.scene)?;
            let points = ft4cal::sweep::point_scenes(&study, &base)?;
            let n = points.len();
            let scene = points.into_iter().find(|(r, _)| *r == point).map(|(_, s)| s);
            let scene = scene.ok_or_else(|| anyhow::anyhow!("--point {point}: the design of {} has runs 1 to {n}", study_path.display()))?;
            Ok((scene, format!("point {point} of {}", study_path.display())))
        }
        _ => bail!("give --scene FILE, or --study FILE with --point N"),
    }
}

pub fn run(args: &RunArgs) -> anyhow::Result<()> {
    let (mut scene, label) = scene_of(args)?;
    if let Some(seed) = args.seed {
        scene.seed = seed;
    }
    let runner = Runner::from(args.runner);
    let opts = RunOptions { reuse_stages: !args.fresh, progress: ft4cal::progress::ProgressMode::from_quiet(args.stages.quiet), ..super::stage_options(&args.stages, &scene) };
    let out = ft4cal::pipeline::run_scene(&scene, runner, &opts, &args.out)
        .with_context(|| format!("running {label} with {}", runner.as_str()))?;
    for s in &out.stages {
        let status = if s.reused { format!("{} (reused)", s.status.as_str()) } else { s.status.as_str().to_string() };
        eprintln!("{:<16} {:<12} {:>7.1} s {:>9} steps {:>6} atoms {:>6.2} M atom-steps/s", s.name, status, s.wall_time_s, s.steps, s.atoms, s.atom_steps_per_s / 1e6);
    }
    for (k, v) in &out.responses {
        eprintln!("{k} = {v:.4} {}", k.unit());
    }
    for f in &out.details.figures {
        eprintln!("figure: {}", args.out.join(f).display());
    }
    for w in &out.warnings {
        eprintln!("warning: {w}");
    }
    println!("{}", args.out.join(ft4cal::pipeline::RESPONSES_FILE).display());
    if out.status == RunStatus::Failed {
        for f in &out.failures {
            let at = f.deck_line.as_ref().map(|l| format!(" at {l}")).unwrap_or_default();
            eprintln!("error: stage {} failed ({}): {}{at}", f.stage, f.kind, f.message);
        }
        bail!("{} stage(s) failed; responses.json lists what was measured", out.failures.len());
    }
    Ok(())
}
