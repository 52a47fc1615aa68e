//! `ft4cal gen-deck`.

use crate::cli::GenDeckArgs;
use anyhow::Context;
use ft4cal::config::scene::Scene;

pub fn run(args: &GenDeckArgs) -> anyhow::Result<()> {
    let scene = Scene::load(&args.scene)?;
    let ranks = args.ranks.unwrap_or(scene.numerics.ranks);
    let jobs = args.jobs.map_or(ranks.least(), |j| j as usize);
    let plan = ft4cal::ft4::plan(&scene, None, ranks, jobs).with_context(|| format!("generating decks for {}", args.scene.display()))?;
    ft4cal::deck::write_plan(&plan, &args.out).with_context(|| format!("writing decks into {}", args.out.display()))?;
    let manifest = &plan.manifest;
    let g = &manifest.geometry;
    eprintln!(
        "{} stage(s), {} mesh(es) in {}; scale s = {:.4}, vessel {:.3} × {:.3} mm, dt = {:.3e} s = {:.2} t_R",
        manifest.stages.len(),
        manifest.meshes.len(),
        args.out.display(),
        g.scale,
        2e3 * g.vessel_radius_m,
        1e3 * g.vessel_height_m,
        manifest.timestep.dt_s,
        manifest.timestep.fraction
    );
    let max_steps: u64 = manifest.stages.iter().map(|s| s.max_steps).sum();
    eprintln!(
        "cost bound: {} steps over all stages × ~{} particles = {:.2e} atom-steps (loops stop earlier when their criteria are met)",
        max_steps,
        g.insert_count,
        max_steps as f64 * g.insert_count as f64
    );
    println!("{}", args.out.join("manifest.json").display());
    Ok(())
}
