//! `ft4cal plan`.

use crate::cli::{PlanArgs, ReportFormat};
use anyhow::Context;
use ft4cal::config::scene::Scene;
use ft4cal::engine::Runner;
use ft4cal::plan::{self, Plan, PlanRequest};

pub fn run(args: &PlanArgs) -> anyhow::Result<()> {
    let scene = Scene::load(&args.scene)?;
    let runner = Runner::from(args.runner);
    let n = scene.numerics.target_particles();
    let req = PlanRequest {
        sizes: args.sizes.clone().unwrap_or_else(|| vec![n, 2 * n]),
        seeds: args.seeds as usize,
        targets: args.cv.clone(),
        max_seeds: args.max_seeds as usize,
    };
    req.check()?;
    let opts = super::stage_options(&args.stages, &scene);
    let jobs = args.stages.cores.jobs.map_or(opts.jobs, |j| j as usize);
    let total = req.sizes.len() * req.seeds;
    eprintln!("plan: {total} runs ({} sizes × {} seeds) into {}", req.sizes.len(), req.seeds, args.out.display());
    let progress = ft4cal::progress::ProgressMode::from_quiet(args.stages.quiet);
    let p = plan::run(&scene, &req, runner, &opts, jobs, &args.out, progress).with_context(|| format!("planning {}", args.scene.display()))?;
    match args.format {
        ReportFormat::Json => println!("{}", serde_json::to_string_pretty(&p)?),
        ReportFormat::Text => print!("{}", text(&p)),
    }
    for w in &p.warnings {
        eprintln!("warning: {w}");
    }
    for f in ["plan.json", "plan.svg"] {
        eprintln!("wrote {}", args.out.join(f).display());
    }
    Ok(())
}

/// The scatter table, the law per response, and the options.
fn text(p: &Plan) -> String {
    let mut s = format!("seed scatter of {} ({}), {} seeds per size\n", p.scene, p.engine, p.seeds.len());
    s += &format!("{:<24} {:>9} {:>5} {:>11} {:>10} {:>7}   N^-1/2 law\n", "response", "particles", "runs", "mean", "SD", "CV");
    for (k, r) in &p.responses {
        for (i, z) in r.sizes.iter().enumerate() {
            let cv = z.cv.map_or("-".into(), |c| format!("{:.1} %", 100.0 * c));
            let law = if i > 0 {
                String::new()
            } else {
                let verdict = match (r.law.holds, r.law.p) {
                    (true, Some(p)) => format!("holds (p = {p:.2})"),
                    (false, Some(p)) => format!("REJECTED (p = {p:.3})"),
                    _ => "untested (zero scatter)".into(),
                };
                // s ∝ N^(−β): the exponent of N is −β, signed (a scatter that grows with N shows +).
                let exponent = r.law.fitted_exponent.map_or("-".into(), |b| format!("{:+.2}", -b));
                format!("   a = {} {}·√N, fitted exponent {exponent}, {verdict}", ft4cal::util::sig(r.law.coefficient, 4), k.unit())
            };
            s += &format!("{:<24} {:>9} {:>5} {:>11.5} {:>10.4} {:>7}{law}\n", if i == 0 { k.as_str() } else { "" }, z.particles, z.runs, z.mean, z.sd, cv);
        }
    }
    s += &format!("\ncost: {:.3} M atom-steps per core-second; atom-steps of one run ≈ {:.3e}·N^{:.2}\n", p.atom_steps_per_core_s / 1e6, p.atom_steps_law.coefficient, p.atom_steps_law.exponent);
    s += "\ntargets (CV of the mean over seeds):\n";
    for t in &p.targets {
        let seeds = t.seeds_at_largest.map_or("-".into(), |k| k.to_string());
        let ns = t.particle_seeds.map_or("-".into(), |x| format!("{x:.0}"));
        s += &format!("  {} ≤ {:.1} %: {seeds} seeds at {} particles (measured); particles × seeds ≈ {ns}{}\n", t.key.as_str(), 100.0 * t.cv, t.largest_particles, if t.law_holds { "" } else { " (law not verified)" });
    }
    s += &format!("\n{:>6} {:>10} {:>11}  limited by\n", "seeds", "particles", "core-hours");
    for o in &p.options {
        s += &format!("{:>6} {:>10} {:>11.2}  {}{}\n", o.seeds, o.particles, o.core_hours, o.limited_by.as_str(), if o.extrapolated { " *" } else { "" });
    }
    s
}
