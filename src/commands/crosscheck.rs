//! `ft4cal crosscheck`: the native DEM against LIGGGHTS, scenario by scenario.

use anyhow::Context;
use ft4cal::dem::crosscheck::{self, Options, ScenarioResult};

use crate::cli::{CrosscheckArgs, TableFormat};

pub fn run(args: &CrosscheckArgs) -> anyhow::Result<()> {
    let (work_dir, temporary) = match &args.work {
        Some(w) => (w.clone(), false),
        None => (std::env::temp_dir().join(format!("ft4cal-crosscheck-{}", std::process::id())), true),
    };
    if let Some(p) = &args.plugin_driver {
        anyhow::ensure!(p.is_file(), "plugin driver {} does not exist (build it with liggghts/build-plugins.sh)", p.display());
    }
    // Same search as `ft4cal run` ($FT4CAL_DRIVER, the source tree, PATH).
    let plugin_driver = if args.spec_formulas { None } else { args.plugin_driver.clone().or_else(ft4cal::engine::liggghts::find_driver) };
    let options = Options {
        liggghts: args.liggghts.clone(),
        plugin_driver,
        work_dir: work_dir.clone(),
        filter: args.filter.clone(),
        spec_formulas: args.spec_formulas,
    };
    let results = crosscheck::run_all(&options).context("crosscheck");
    if temporary {
        let _ = std::fs::remove_dir_all(&work_dir);
    }
    let results = results?;
    anyhow::ensure!(!results.is_empty(), "no scenario matches the filter {:?}", args.filter.as_deref().unwrap_or(""));
    match args.format {
        TableFormat::Json => println!("{}", serde_json::to_string_pretty(&serde_json::json!({ "scenarios": results }))?),
        TableFormat::Csv => print!("{}", csv_table(&results)?),
        TableFormat::Text => print!("{}", text_table(&results)),
    }
    let failed: Vec<&str> = results.iter().filter(|r| !r.passed).map(|r| r.name.as_str()).collect();
    anyhow::ensure!(failed.is_empty(), "{} scenario(s) beyond tolerance: {}", failed.len(), failed.join(", "));
    Ok(())
}

fn reference(r: &ScenarioResult) -> String {
    serde_json::to_value(r.reference).ok().and_then(|v| v.as_str().map(str::to_string)).unwrap_or_default()
}

fn text_table(results: &[ScenarioResult]) -> String {
    let mut out = format!(
        "{:<36} {:>5} {:>10} {:>10} {:>10} {:>10} {:>10} {:>7}  {}\n",
        "scenario", "steps", "rel dF", "rel dT", "rel dv", "dx/r", "spec dFc", "tol", "reference"
    );
    for r in results {
        out += &format!(
            "{:<36} {:>5} {:>10.2e} {:>10.2e} {:>10.2e} {:>10.2e} {:>10} {:>7.0e}  {}{}\n",
            r.name,
            r.steps,
            r.max_rel_force_diff,
            r.max_rel_torque_diff,
            r.max_rel_velocity_diff,
            r.max_rel_position_diff,
            r.max_rel_cohesion_spec_diff.map_or("-".to_string(), |d| format!("{d:.2e}")),
            r.tolerance,
            reference(r),
            if r.passed { "" } else { "  FAILED" }
        );
    }
    out
}

fn csv_table(results: &[ScenarioResult]) -> anyhow::Result<String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record([
        "name",
        "models",
        "steps",
        "max_rel_force_diff",
        "max_rel_torque_diff",
        "max_rel_velocity_diff",
        "max_rel_position_diff",
        "max_rel_cohesion_spec_diff",
        "tolerance",
        "reference",
        "passed",
    ])?;
    for r in results {
        w.write_record([
            r.name.clone(),
            r.models.join("+"),
            r.steps.to_string(),
            format!("{:e}", r.max_rel_force_diff),
            format!("{:e}", r.max_rel_torque_diff),
            format!("{:e}", r.max_rel_velocity_diff),
            format!("{:e}", r.max_rel_position_diff),
            r.max_rel_cohesion_spec_diff.map_or(String::new(), |d| format!("{d:e}")),
            format!("{:e}", r.tolerance),
            reference(r),
            r.passed.to_string(),
        ])?;
    }
    Ok(String::from_utf8(w.into_inner()?)?)
}
