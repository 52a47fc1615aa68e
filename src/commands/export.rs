//! `ft4cal export`: a calibrated material for the user's own decks ([`ft4cal::export`]).

use crate::cli::{ExportArgs, ExportFormat};
use anyhow::Context;
use ft4cal::config::scene::Scene;
use ft4cal::config::{Study, load_json};
use ft4cal::export::{ExportInputs, export};
use std::path::{Path, PathBuf};

/// `given`, else `default` when that file exists.
fn beside(given: &Option<PathBuf>, default: PathBuf) -> Option<PathBuf> {
    given.clone().or_else(|| default.is_file().then_some(default))
}

pub fn run(a: &ExportArgs) -> anyhow::Result<()> {
    let (scene, scene_path) = match (&a.scene, &a.study) {
        (Some(p), _) => (Scene::load(p)?, p.clone()),
        (None, Some(p)) => {
            let study = Study::load(p)?;
            (ft4cal::sweep::study_scene(&study, &Scene::load(&study.scene)?)?, p.clone())
        }
        (None, None) => anyhow::bail!("give --scene or --study"),
    };
    let inversion = load_json(&a.invert)?;
    let dir = a.invert.parent().unwrap_or(Path::new("."));
    let model_path = beside(&a.model, dir.join("model.json"));
    let model = model_path.as_ref().map(|p| load_json(p)).transpose()?;
    let validation_path = beside(&a.validation, dir.join("validation").join(ft4cal::pipeline::RESPONSES_FILE));
    let validation = validation_path.as_ref().map(|p| load_json(p)).transpose()?;
    let inp = ExportInputs {
        scene: &scene,
        scene_path: &scene_path,
        inversion: &inversion,
        inversion_path: &a.invert,
        model: model.as_ref().zip(model_path.as_deref()),
        validation: validation.as_ref().zip(validation_path.as_deref()),
    };
    let e = export(&inp)?;
    let text = match a.format {
        ExportFormat::Liggghts => e.to_liggghts(),
        ExportFormat::Json => serde_json::to_string_pretty(&e)? + "\n",
    };
    ft4cal::util::write_atomic(&a.out, text.as_bytes()).with_context(|| format!("writing {}", a.out.display()))?;
    match a.format {
        ExportFormat::Json => print!("{text}"),
        ExportFormat::Liggghts => println!("{}", a.out.display()),
    }
    if e.validity.factors.is_empty() {
        eprintln!("warning: no model file: the export gives no fitted factor ranges (pass --model)");
    }
    Ok(())
}
