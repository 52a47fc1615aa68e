//! `ft4cal invert`: parameters whose predicted responses match a target powder.

use crate::cli::{InvertArgs, ReportFormat};
use ft4cal::config::Targets;
use ft4cal::doe::inversion::InvertRequest;
use ft4cal::doe::model::{Model, ModelFile};
use ft4cal::doe::uncertainty::UncertaintyOptions;

pub fn run(a: &InvertArgs) -> anyhow::Result<()> {
    let raw: ModelFile = ft4cal::config::load_json(&a.model)?;
    let model = Model::from_file(&a.model, &raw)?;
    let targets = Targets::load(&a.targets)?;
    let material = targets.material(&a.targets, &a.material)?;
    let uncertainty = (a.draws > 0).then(|| UncertaintyOptions {
        draws: a.draws,
        level: a.level,
        seed: a.seed,
        noise: a.noise.iter().map(|n| (n.key.as_str().to_string(), n.sd)).collect(),
    });
    let req = InvertRequest { responses: a.responses.clone(), weights: a.weights.clone(), bounds: a.bounds.clone(), seed: a.seed, uncertainty };
    let (report, warnings) = ft4cal::doe::inversion::run(&raw, &model, material, &req)?;
    for w in &warnings {
        eprintln!("warning: {w}");
    }
    match a.format {
        ReportFormat::Json => println!("{}", serde_json::to_string_pretty(&report)?),
        ReportFormat::Text => print!("{}", report.to_text(&model)),
    }
    for f in &report.outside_fitted_range {
        eprintln!("warning: `{f}` lies outside the fitted range: the prediction is an extrapolation");
    }
    for r in &report.out_of_reach {
        eprintln!("warning: target `{r}` is out of the model's reach within the bounds");
    }
    Ok(())
}
