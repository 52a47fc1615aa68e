//! `ft4cal plan` with real LIGGGHTS: a compress-only bed at two small sizes,
//! two seeds each, checked against the runs' own responses.json files.

use crate::helpers::{ft4cal, require_program};
use std::time::Duration;

/// Sample SD (n − 1) of a few values.
fn sd(v: &[f64]) -> f64 {
    let m = v.iter().sum::<f64>() / v.len() as f64;
    (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (v.len() - 1) as f64).sqrt()
}

#[test]
fn plan_measures_scatter_at_two_sizes_and_prices_the_options() {
    require_program("liggghts");
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("scene.toml");
    std::fs::write(&scene, "seed = 11\ntests = [\"compress\"]\n[conditioning]\ncycles = 0\n[compress]\nsteps_pa = [1000.0, 4000.0]\n").unwrap();
    let out = dir.path().join("plan");
    let o = ft4cal()
        .args(["plan", "--scene", scene.to_str().unwrap(), "--runner", "liggghts", "--sizes", "200,400", "--seeds", "2", "--max-seeds", "3"])
        .args(["--cv", "bulk_density=0.002", "--cv", "compressibility=0.05", "--jobs", "2", "--out", out.to_str().unwrap()])
        .timeout(Duration::from_secs(900))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{err}");
    assert!(err.contains("(4/4 runs; ") && err.contains(" elapsed, ~"), "progress per run, with the time left: {err}");
    assert!(text.contains("bulk_density") && text.contains("core-hours"), "{text}");
    let plan: serde_json::Value = serde_json::from_slice(&std::fs::read(out.join("plan.json")).unwrap()).unwrap();
    assert_eq!(plan["seeds"], serde_json::json!([11, 12]));
    assert_eq!(plan["runs"].as_array().unwrap().len(), 4);
    // The scatter at each size is the sample SD of the runs' own responses.json.
    for n in [200, 400] {
        let v: Vec<f64> = [11, 12]
            .iter()
            .map(|s| {
                let r: serde_json::Value = serde_json::from_slice(&std::fs::read(out.join(format!("runs/n{n}-s{s}/responses.json"))).unwrap()).unwrap();
                assert_eq!(r["status"], "ok", "n{n}-s{s}");
                r["responses"]["bulk_density"].as_f64().unwrap()
            })
            .collect();
        let size = plan["responses"]["bulk_density"]["sizes"].as_array().unwrap().iter().find(|z| z["particles"] == n).unwrap().clone();
        let got = size["sd"].as_f64().unwrap();
        assert!((got - sd(&v)).abs() <= 1e-12 * sd(&v).max(1e-300), "n = {n}: plan SD {got}, runs {v:?}");
    }
    let law = &plan["responses"]["bulk_density"]["law"];
    assert_eq!(law["test"], "f");
    let p = law["p"].as_f64().unwrap();
    assert!((0.0..=1.0).contains(&p), "{law}");
    let options = plan["options"].as_array().unwrap();
    assert_eq!(options.len(), 3);
    for (k, o) in options.iter().enumerate() {
        assert_eq!(o["seeds"], k + 1);
        let n = o["particles"].as_u64().unwrap();
        assert!(n >= 100 && n % 100 == 0, "{o}");
        assert!(o["core_hours"].as_f64().unwrap() > 0.0, "{o}");
    }
    // More seeds never need more particles.
    let ns: Vec<u64> = options.iter().map(|o| o["particles"].as_u64().unwrap()).collect();
    assert!(ns.windows(2).all(|w| w[1] <= w[0]), "{ns:?}");
    assert!(plan["atom_steps_per_core_s"].as_f64().unwrap() > 1e4);
    assert!(std::fs::read_to_string(out.join("plan.svg")).unwrap().contains("bulk_density"));
}

#[test]
fn plan_refuses_bad_requests_before_running_anything() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("scene.toml");
    std::fs::write(&scene, "tests = [\"compress\"]\n").unwrap();
    let out = dir.path().join("plan");
    let s = scene.to_str().unwrap();
    for (args, says) in [
        (vec!["--cv", "bulk_density=0.01", "--sizes", "300"], "two or more distinct"),
        (vec!["--cv", "bulk_density=2"], "between 0 and 1"),
        (vec!["--cv", "density=0.1"], "density"),
        (vec!["--cv", "bulk_density=0.01", "--sizes", "50,300"], "--sizes 50: "),
        (vec!["--cv", "bulk_density=0.01", "--sizes", "50,300"], "must be in [100, 1e8]"),
    ] {
        let o = ft4cal().args(["plan", "--scene", s, "--runner", "liggghts", "--out", out.to_str().unwrap()]).args(&args).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success() && err.contains(says), "{args:?}: {err}");
        assert!(!out.join("runs").exists(), "{args:?}: something ran");
    }
}
