//! Provenance keys with real LIGGGHTS: a stage reruns when the program's
//! bytes change, and a sweep directory refuses finished points computed
//! from other inputs (naming what changed) unless told to rerun or keep them.

use crate::helpers::{ft4cal, require_program};
use std::path::Path;
use std::time::Duration;

/// A LIGGGHTS wrapper script in `dir`; `tag` changes its bytes, not what it runs.
fn wrapper(dir: &Path, tag: &str) {
    let p = dir.join("liggghts-wrap");
    std::fs::write(&p, format!("#!/bin/sh\n# {tag}\nexec liggghts \"$@\"\n")).unwrap();
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(&p, std::fs::Permissions::from_mode(0o755)).unwrap();
}

/// 300 particles, unconditioned, compression only, in two steps: seconds per run.
const SCENE: &str = "tests = [\"compress\"]\n[conditioning]\ncycles = 0\n[compress]\nsteps_pa = [1000.0, 4000.0]\n[numerics]\nparticles = 300\n[engine]\nliggghts = \"./liggghts-wrap\"\n";

fn stderr_of(mut c: assert_cmd::Command, ok: bool) -> String {
    let o = c.timeout(Duration::from_secs(900)).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.success(), ok, "{err}");
    err
}

#[test]
fn a_changed_program_reruns_its_stages() {
    require_program("liggghts");
    let dir = tempfile::tempdir().unwrap();
    wrapper(dir.path(), "first");
    let scene = dir.path().join("scene.toml");
    std::fs::write(&scene, SCENE).unwrap();
    let run = || {
        let mut c = ft4cal();
        c.args(["run", "--runner", "liggghts", "--scene"]).arg(&scene).arg("--out").arg(dir.path().join("run"));
        stderr_of(c, true)
    };
    assert!(run().contains("fill: started"));
    assert!(run().contains("fill: reused"), "same program: reused");
    let r: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.path().join("run/responses.json")).unwrap()).unwrap();
    assert_eq!(r["provenance"]["key"].as_str().map(str::len), Some(64), "{}", r["provenance"]);
    assert_eq!(r["provenance"]["inputs"]["tests"], serde_json::json!(["compress"]));
    wrapper(dir.path(), "rebuilt");
    let again = run();
    assert!(again.contains("fill: started") && again.contains("compress: started"), "a rebuilt program reruns every stage: {again}");
}

#[test]
fn a_sweep_refuses_points_from_other_inputs_unless_told() {
    require_program("liggghts");
    let dir = tempfile::tempdir().unwrap();
    wrapper(dir.path(), "first");
    std::fs::write(dir.path().join("scene.toml"), SCENE).unwrap();
    let study = dir.path().join("study.toml");
    std::fs::write(&study, "scene = \"scene.toml\"\n[design]\ncenter = 0\n[factors]\nfriction = [0.1, 0.2]\n").unwrap();
    let out = dir.path().join("sweep");
    let sweep = |extra: &[&str], ok: bool| {
        let mut c = ft4cal();
        c.args(["sweep", "--runner", "liggghts", "--jobs", "2", "--quiet", "--study"]).arg(&study).arg("--out").arg(&out).args(extra);
        stderr_of(c, ok)
    };
    assert!(sweep(&[], true).contains("2 points, 0 already finished, 2 run now"));
    assert!(sweep(&[], true).contains("2 points, 2 already finished, 0 run now"), "unchanged: reused");

    // Each changed input is refused before anything runs, and named.
    std::fs::write(dir.path().join("scene.toml"), SCENE.replace("[1000.0, 4000.0]", "[1000.0, 5000.0]")).unwrap();
    let e = sweep(&[], false);
    assert!(e.contains("2 finished point(s) were computed from other inputs") && e.contains("the scene") && e.contains("the decks"), "{e}");
    assert!(e.contains("--rerun-changed") && e.contains("--keep-changed") && e.contains("another --out"), "{e}");
    std::fs::write(dir.path().join("scene.toml"), SCENE).unwrap();
    let e = sweep(&["--ranks", "2"], false);
    assert!(e.contains("the MPI ranks"), "{e}");
    wrapper(dir.path(), "rebuilt");
    let e = sweep(&[], false);
    assert!(e.contains("the LIGGGHTS program") && !e.contains("the scene"), "{e}");
    std::fs::write(&study, "scene = \"scene.toml\"\ntests = [\"compress\"]\n[fixed]\nrestitution = 0.5\n[design]\ncenter = 0\n[factors]\nfriction = [0.1, 0.2]\n").unwrap();
    let e = sweep(&[], false);
    assert!(e.contains("the scene"), "a study's [fixed] changes every point's scene: {e}");

    // On purpose: kept as they are, or run again.
    let kept = sweep(&["--keep-changed"], true);
    assert!(kept.contains("2 already finished, 0 run now") && kept.contains("kept on purpose"), "{kept}");
    let rerun = sweep(&["--rerun-changed"], true);
    assert!(rerun.contains("0 already finished, 2 run now") && rerun.contains("run again"), "{rerun}");
    assert!(sweep(&[], true).contains("2 already finished, 0 run now"), "rerun points carry the new key");
}

/// calibrate's validation run: reused when its inputs are this run's, run
/// again (naming what changed) when they are not. The sweep is kept on
/// purpose (`--keep-changed`) so that only the validation run sees the change.
/// Wall friction, not compression: at 300 particles the compression steps
/// often find no steady window (issue 10), and a calibration needs results.
#[test]
fn calibrate_reuses_its_validation_run_only_on_equal_inputs() {
    require_program("liggghts");
    let dir = tempfile::tempdir().unwrap();
    wrapper(dir.path(), "first");
    // Two wall-friction steps and no minimum travel in the first (default
    // 1 d): what is tested is the reuse, not the angle's accuracy.
    let scene = SCENE.replace("\"compress\"", "\"wallfric\"").replace("[compress]\nsteps_pa = [1000.0, 4000.0]", "[wallfric]\nsteps_pa = [7000.0, 1000.0]\nmin_travel_d = 0.0");
    assert!(scene.contains("[wallfric]") && !scene.contains("compress"), "{scene}");
    std::fs::write(dir.path().join("scene.toml"), scene).unwrap();
    let study = dir.path().join("study.toml");
    std::fs::write(&study, "scene = \"scene.toml\"\n[design]\ncenter = 1\n[factors]\nwall_friction = [0.1, 0.3]\n").unwrap();
    let targets = dir.path().join("targets.toml");
    std::fs::write(&targets, "[[material]]\nname = \"m\"\nwall_friction_angle = 10.0\n").unwrap();
    let out = dir.path().join("cal");
    let calibrate = |extra: &[&str]| {
        let mut c = ft4cal();
        c.args(["calibrate", "--runner", "liggghts", "--jobs", "2", "--material", "m", "--study"]).arg(&study).arg("--targets").arg(&targets).arg("--out").arg(&out).args(extra);
        let o = c.timeout(Duration::from_secs(900)).output().unwrap();
        let text = String::from_utf8_lossy(&o.stdout).into_owned() + &String::from_utf8_lossy(&o.stderr);
        assert!(o.status.success(), "{text}");
        text
    };
    let first = calibrate(&[]);
    assert!(first.contains("3 run, 0 failed") && !first.contains("reusing the finished validation run"), "{first}");
    // It leaves the material for the user's decks and the HTML report.
    let material = crate::helpers::read_json(&out.join("material.json"));
    let mu_w = material["calibrated"]["wall_friction"].as_f64().expect("calibrated wall friction");
    assert_eq!(material["properties"][3]["name"], "coefficientFriction");
    assert_eq!(material["properties"][3]["numbers"][1].as_f64(), Some(mu_w), "particle–wall friction is the calibrated one");
    assert!(std::fs::read_to_string(out.join("material.liggghts")).unwrap().contains("coefficientFriction peratomtypepair 2"));
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(html.contains("Calibration for m") && html.contains("wall_friction_angle"), "report.html");
    let key = |p: &str| -> serde_json::Value { serde_json::from_str::<serde_json::Value>(&std::fs::read_to_string(out.join(p)).unwrap()).unwrap()["provenance"]["key"].clone() };
    let k1 = key("validation/responses.json");
    let again = calibrate(&[]);
    assert!(again.contains("reusing the finished validation run"), "same inputs: reused: {again}");
    assert_eq!(key("validation/responses.json"), k1);
    // Without a terminal, progress is plain lines with the time left (the
    // validation run's stages, here); --quiet silences them.
    assert!(first.contains("(3/3 points; ") && first.contains("stages; ") && first.contains(" elapsed, ~"), "{first}");
    // With --jobs 2 the validation run's plan put its stages on 2 ranks
    // (`auto`); --ranks 1 is another plan.
    let changed = calibrate(&["--ranks", "1", "--keep-changed", "--quiet"]);
    assert!(!changed.contains(" elapsed"), "--quiet: {changed}");
    assert!(changed.contains("was computed from other inputs") && changed.contains("the MPI ranks") && changed.contains("running it again"), "{changed}");
    assert_ne!(key("validation/responses.json"), k1, "the rerun carries the new key");
}
