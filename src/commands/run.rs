//! `ft4cal run`.

use crate::cli::RunArgs;
use anyhow::{Context, bail};
use ft4cal::config::scene::Scene;
use ft4cal::engine::{RunOptions, RunStatus, Runner};

pub fn run(args: &RunArgs) -> anyhow::Result<()> {
    let scene = Scene::load(&args.scene)?;
    let runner = Runner::from(args.runner);
    runner.check()?;
    let opts = RunOptions { reuse_stages: !args.fresh, progress: ft4cal::progress::ProgressMode::from_quiet(args.stages.quiet), ..super::stage_options(&args.stages, &scene) };
    let out = ft4cal::pipeline::run_scene(&scene, runner, &opts, &args.out)
        .with_context(|| format!("running {} with {}", args.scene.display(), runner.as_str()))?;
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
