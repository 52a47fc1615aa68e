//! `ft4cal fidelity`.

use crate::cli::{FidelityArgs, TableFormat};
use anyhow::Context;
use ft4cal::config::scene::Scene;
use ft4cal::responses::ResponseKey;
use ft4cal::engine::Runner;
use ft4cal::sweep::fidelity;

pub fn run(args: &FidelityArgs) -> anyhow::Result<()> {
    let scene = Scene::load(&args.scene)?;
    let runner = Runner::from(args.runner);
    let opts = super::stage_options(&args.stages, &scene);
    let progress = ft4cal::progress::ProgressMode::from_quiet(args.stages.quiet);
    let rows = fidelity::run(&scene, &args.knobs, runner, &opts, &args.out, progress)
        .with_context(|| format!("fidelity benchmark of {}", args.scene.display()))?;
    match args.format {
        TableFormat::Json => {
            println!("{}", serde_json::to_string_pretty(&rows)?);
            return Ok(());
        }
        TableFormat::Csv => {
            print!("{}", fidelity::to_csv(&rows));
            return Ok(());
        }
        TableFormat::Text => {}
    }
    let keys: Vec<ResponseKey> = ResponseKey::ALL.into_iter().filter(|k| rows[0].responses.contains_key(k)).collect();
    let mut head = format!("{:<24} {:<7} {:>9} {:>6} {:>9}", "variant", "status", "core-s", "cost", "overlap");
    for k in &keys {
        head += &format!(" {:>14}", k.as_str().chars().take(14).collect::<String>());
    }
    println!("{head}  (overlap: the deepest of any stage, % of d_min; responses: reference value, then relative error of each variant)");
    for r in &rows {
        let overlap = r.max_overlap_d.map_or("-".to_string(), |d| format!("{:.3} %", 100.0 * d));
        let mut line = format!("{:<24} {:<7} {:>9.1} {:>6.2} {overlap:>9}", r.label, r.status.as_str(), r.core_seconds, r.cost_ratio);
        for k in &keys {
            let cell = match (r.knob.is_none(), r.responses.get(k), r.relative_error.get(k)) {
                (true, Some(v), _) => format!("{v:.4} {}", k.unit()),
                (false, _, Some(e)) => format!("{:+.2} %", 100.0 * e),
                _ => "-".into(),
            };
            line += &format!(" {cell:>14}");
        }
        println!("{line}");
    }
    for f in ["fidelity.csv", "fidelity.json", "fidelity.svg"] {
        eprintln!("wrote {}", args.out.join(f).display());
    }
    Ok(())
}
