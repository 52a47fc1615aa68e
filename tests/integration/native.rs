//! `--runner native` runs the fill, conditioning and compression with the
//! Rust DEM (issue 14), on a machine without LIGGGHTS: here with no
//! program on PATH and every engine path pointing nowhere. The same seed
//! gives the same bits on 1 and 2 threads.

use crate::helpers::{ft4cal, read_json, scene_file};

/// A 200-particle SJKR2 bed: conditioned, split and compressed to 4 kPa in
/// about 10 s of one core.
const SCENE: &str = r#"name = "native-tiny"
seed = 7
tests = ["compress"]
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
[compress]
steps_pa = [1000.0, 4000.0]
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
fn the_native_engine_compresses_a_conditioned_bed_without_liggghts_the_same_on_any_thread_count() {
    let dir = tempfile::tempdir().unwrap();
    let scene = scene_file(dir.path(), SCENE);
    let (one, two) = (dir.path().join("one"), dir.path().join("two"));
    run_native(&scene, &one, "1", &[]).success();
    run_native(&scene, &two, "2", &[]).success();
    let r = read_json(&one.join("responses.json"));
    assert_eq!(r["status"], "ok", "{r:#}");
    assert_eq!(r["provenance"]["engine"], "native");
    let c = r["responses"]["compressibility"].as_f64().unwrap();
    let rho = r["responses"]["bulk_density"].as_f64().unwrap();
    // A loose cohesive bed of lactose-like spheres (1540 kg/m³): a packing
    // fraction of 0.35–0.65, and a compressibility of a few percent.
    assert!((0.35 * 1540.0..0.65 * 1540.0).contains(&rho), "bulk density {rho} kg/m³");
    assert!((0.0..30.0).contains(&c), "compressibility {c} %");
    for stage in ["fill", "condition", "compress"] {
        for file in ["series.txt", "figures.txt"] {
            let (a, b) = (std::fs::read(one.join(stage).join(file)).unwrap(), std::fs::read(two.join(stage).join(file)).unwrap());
            assert!(a == b, "{stage}/{file} differs between 1 and 2 threads");
        }
    }
    // The stages report their figures as LIGGGHTS' do.
    let figures = &r["stages"][2]["figures"];
    assert!(figures["max_overlap_d"].as_f64().unwrap() > 0.0 && figures["lost_particles"] == 0, "{figures:#}");

    // What it cannot run yet is refused before anything runs, with what does.
    let refused = run_native(&scene, &dir.path().join("shear"), "1", &["--tests", "shear"]).failure();
    let err = String::from_utf8_lossy(&refused.get_output().stderr).into_owned();
    assert!(err.contains("shear_pre") && err.contains("--tests compress") && err.contains("--runner liggghts"), "{err}");
}
