//! `ft4cal run`.

use crate::cli::RunArgs;
use anyhow::{Context, bail};
use ft4cal::config::scene::Scene;
use ft4cal::engine::{RunOptions, RunStatus, run_scene};

pub fn run(args: &RunArgs) -> anyhow::Result<()> {
    let scene = Scene::load(&args.scene)?;
    super::point_runner(args.runner, args.stages.ranks)?; // refuses --runner native
    let opts = RunOptions { reuse_stages: !args.fresh, progress: true, ..super::run_options(&args.stages, &scene)? };
    let out = run_scene(&scene, &opts, &args.out)
        .with_context(|| format!("running {} with LIGGGHTS", args.scene.display()))?;
    for s in &out.stages {
        let status = if s.reused { format!("{} (reused)", s.status) } else { s.status.clone() };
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
    println!("{}", args.out.join("responses.json").display());
    if out.status == RunStatus::Failed {
        for f in &out.failures {
            eprintln!(
                "error: stage {} failed ({}): {}{}",
                f.stage,
                f.kind,
                f.message,
                f.deck_line.as_ref().map(|l| format!(" at {l}")).unwrap_or_default()
            );
        }
        bail!("{} stage(s) failed; responses.json lists what was measured", out.failures.len());
    }
    Ok(())
}
