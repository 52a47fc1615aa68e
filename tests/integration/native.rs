//! `--runner native` runs every FT4 test with the Rust DEM (issue 14), on a
//! machine without LIGGGHTS: here with no program on PATH and every engine
//! path pointing nowhere. The same seed gives the same bits on 1 and 2
//! threads.

use crate::helpers::{ft4cal, read_json, scene_file};

/// A 200-particle SJKR2 bed, conditioned and split, with every test cut
/// short (two yield points, two wall-friction steps, the pre-shear's 0.86 d
/// minimum travel of before 9046a41 read over its last 0.5 d): about 25 s
/// of one core. (τ of a bed this small wanders so much that the default 3 d
/// pre-shear met no 5-window steady test in its 106 windows.)
const SCENE: &str = r#"name = "native-tiny"
seed = 7
tests = ["shear", "compress", "wallfric"]
[material]
friction = 0.3
[cohesion]
model = "sjkr2"
cohesion_energy_density = 20000.0
[conditioning]
helix_angle_deg = 45.0
[numerics]
preset = "smoke"
particles = 200
max_settle_windows = 60
[shear]
yield_pa = [2000.0, 1000.0]
pre_shear_min_travel_d = 0.86
pre_shear_read_travel_d = 0.5
[compress]
steps_pa = [1000.0, 4000.0]
[wallfric]
steps_pa = [6000.0, 2000.0]
[engine]
liggghts = "/nonexistent/liggghts"
driver = "/nonexistent/liggghts-ft4"
mpirun = "/nonexistent/mpirun"
"#;

fn run_native(scene: &std::path::Path, out: &std::path::Path, threads: &str, extra: &[&str]) -> assert_cmd::assert::Assert {
    let mut c = ft4cal();
    c.env("PATH", "/nonexistent").env("RAYON_NUM_THREADS", threads);
    c.args(["run", "--runner", "native", "--quiet", "--scene"]).arg(scene).arg("--out").arg(out).args(extra);
    c.assert()
}

#[test]
fn the_native_engine_runs_every_test_without_liggghts_the_same_on_any_thread_count() {
    let dir = tempfile::tempdir().unwrap();
    let scene = scene_file(dir.path(), SCENE);
    let (one, two) = (dir.path().join("one"), dir.path().join("two"));
    // Every test on two threads per stage; the compression again on one thread.
    run_native(&scene, &two, "2", &["--jobs", "1"]).success();
    run_native(&scene, &one, "1", &["--jobs", "1", "--tests", "compress"]).success();
    let r = read_json(&two.join("responses.json"));
    assert_eq!(r["status"], "ok", "{r:#}");
    assert_eq!(r["provenance"]["engine"], "native");
    let v = |k: &str| r["responses"][k].as_f64().unwrap_or_else(|| panic!("no {k}: {r:#}"));
    // A loose cohesive bed of lactose-like spheres (1540 kg/m³): a packing
    // fraction of 0.35–0.65, a compressibility of a few percent, a
    // pre-shear stress of the order of μ_eff·σ_pre (3 kPa) with
    // μ_eff = 0.2–1, a yield slope below 1, a wall friction angle below
    // the particle–wall friction's atan(0.3) = 16.7° plus rolling slack.
    assert!((0.35 * 1540.0..0.65 * 1540.0).contains(&v("bulk_density")));
    assert!((0.0..30.0).contains(&v("compressibility")));
    assert!((0.6..3.0).contains(&v("pre_shear_stress")));
    assert!((0.05..1.0).contains(&v("yield_slope")));
    assert!((1.0..25.0).contains(&v("wall_friction_angle")));
    for stage in ["fill", "condition", "compress"] {
        for file in ["series.txt", "figures.txt"] {
            let (a, b) = (std::fs::read(one.join(stage).join(file)).unwrap(), std::fs::read(two.join(stage).join(file)).unwrap());
            assert!(a == b, "{stage}/{file} differs between 1 and 2 threads");
        }
    }
    // The conditioning runs on the fill's particles until the split: its
    // atom-steps count the particles of every step, not the final count.
    let counts = |stage: &str| read_json(&one.join(stage).join("counts.json"));
    let (fill, cond) = (counts("fill"), counts("condition"));
    let (filled, kept, steps) = (fill["atoms"].as_f64().unwrap(), cond["atoms"].as_f64().unwrap(), cond["steps"].as_f64().unwrap());
    let atom_steps = cond["atom_steps"].as_f64().unwrap();
    assert!(filled > kept, "the split removed particles ({filled} filled, {kept} kept)");
    assert!(atom_steps > steps * kept && atom_steps <= steps * filled, "{atom_steps} atom-steps over {steps} steps of {filled} then {kept} particles");
    // `--seed` replaces the scene's seed: another realisation, recorded as such.
    let seeded = dir.path().join("seeded");
    run_native(&scene, &seeded, "1", &["--jobs", "1", "--tests", "compress", "--seed", "8"]).success();
    assert_eq!(read_json(&seeded.join("responses.json"))["provenance"]["seed"], 8);
    assert_eq!(r["provenance"]["seed"], 7);
    assert!(std::fs::read(seeded.join("fill/series.txt")).unwrap() != std::fs::read(one.join("fill/series.txt")).unwrap(), "seed 8 filled as seed 7 did");
    // The stages report their figures as LIGGGHTS' do.
    let figures = &r["stages"].as_array().unwrap().iter().find(|s| s["name"] == "compress").unwrap()["figures"];
    assert!(figures["max_overlap_d"].as_f64().unwrap() > 0.0 && figures["lost_particles"] == 0, "{figures:#}");

    // What it cannot run yet is refused before anything runs, saying what to do.
    std::fs::create_dir_all(dir.path().join("hvdw")).unwrap();
    let hvdw = scene_file(&dir.path().join("hvdw"), &SCENE.replace("model = \"sjkr2\"\ncohesion_energy_density = 20000.0", "model = \"hvdw\"\nbond_number = 100.0\ndistance_coefficient = 1000.0"));
    let refused = run_native(&hvdw, &dir.path().join("hvdw-out"), "1", &[]).failure();
    let err = String::from_utf8_lossy(&refused.get_output().stderr).into_owned();
    assert!(err.contains("hvdw") && err.contains("--runner liggghts"), "{err}");
    assert!(!dir.path().join("hvdw-out").join("fill").exists(), "nothing ran");
}
