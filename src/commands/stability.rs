//! `ft4cal stability`.

use crate::cli::{StabilityArgs, TableFormat};
use anyhow::Context;
use ft4cal::config::scene::Scene;
use ft4cal::engine::Runner;
use ft4cal::sweep::stability::{self, StabilityOptions};

pub fn run(args: &StabilityArgs) -> anyhow::Result<()> {
    let scene = Scene::load(&args.scene)?;
    let runner = Runner::from(args.runner);
    let mut opts = super::run_options(&args.cores);
    if args.cores.jobs.is_none() {
        opts.jobs = opts.ranks_for(&scene).least();
    }
    opts.progress = ft4cal::progress::ProgressMode::from_quiet(args.quiet);
    let o = StabilityOptions { stages: args.stages.clone(), fractions: args.fractions.clone(), reference_seeds: args.reference_seeds, tolerance: args.tolerance };
    let s = stability::run(&scene, &o, runner, &opts, &args.out).with_context(|| format!("time-step sweep of {}", args.scene.display()))?;
    if args.format == TableFormat::Json {
        println!("{}", serde_json::to_string_pretty(&s)?);
        return Ok(());
    }
    println!("reference: dt = {} t_R, seeds {:?}, noise band max(2·SD, {} %)", s.reference.dt_fraction, s.reference.seeds, 100.0 * s.tolerance);
    println!("{:<10} {:>8} {:<9} {:>9} {:>12}  failure", "stage", "dt/t_R", "status", "overlap", "max |error|");
    for st in &s.stages {
        for (i, f) in st.dt_fractions.iter().enumerate() {
            let err = st.max_error(i);
            let cell = |v: Option<f64>| v.map_or("-".to_string(), |x| format!("{:.2} %", 100.0 * x));
            let status = format!("{:?}", st.status[i]).to_lowercase();
            println!("{:<10} {f:>8} {status:<9} {:>9} {:>12}  {}", st.stage.as_str(), cell(st.max_overlap_d[i]), cell(err), st.failures[i].as_deref().unwrap_or(""));
        }
        let lim = |v: Option<f64>| v.map_or("none".to_string(), |x| x.to_string());
        println!(
            "{:<10} stable up to {}, accurate up to {} (the scene runs {}; {} of its steps saved at the accurate limit)",
            st.stage.as_str(),
            lim(st.stable_limit),
            lim(st.accurate_limit),
            st.scene_fraction,
            st.cost_saved.map_or("-".to_string(), |c| format!("{:.0} %", 100.0 * c))
        );
    }
    for f in std::iter::once("stability.json".to_string()).chain(s.stages.iter().map(|st| format!("stability-{}.svg", st.stage.as_str()))) {
        eprintln!("wrote {}", args.out.join(f).display());
    }
    Ok(())
}
