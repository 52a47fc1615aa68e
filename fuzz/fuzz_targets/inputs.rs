//! The input loaders (scene, study, targets, model) on arbitrary bytes,
//! read from a real file as the CLI reads them: the first byte chooses the
//! loader, the rest is the file. Each returns a value or a ConfigError,
//! never panics, never hangs. A study's `scene = "scene.toml"` finds the
//! shipped smoke scene beside it.
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::path::PathBuf;
use std::sync::OnceLock;

fn workdir() -> &'static PathBuf {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let d = std::env::temp_dir().join(format!("ft4cal-fuzz-inputs-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        let smoke = concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/scenes/smoke.toml");
        std::fs::copy(smoke, d.join("scene.toml")).unwrap();
        d
    })
}

fuzz_target!(|data: &[u8]| {
    let Some((&which, body)) = data.split_first() else { return };
    let dir = workdir();
    let (name, load): (&str, fn(&std::path::Path) -> bool) = match which % 4 {
        0 => ("fuzzed-scene.toml", |p| ft4cal::config::scene::Scene::load(p).is_ok()),
        1 => ("study.toml", |p| ft4cal::config::Study::load(p).is_ok()),
        2 => ("targets.toml", |p| ft4cal::config::Targets::load(p).is_ok()),
        _ => ("model.json", |p| ft4cal::doe::model::Model::load(p).is_ok()),
    };
    let path = dir.join(name);
    std::fs::write(&path, body).unwrap();
    let _ = load(&path);
});
