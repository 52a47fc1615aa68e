//! `ft4cal stability` with real LIGGGHTS on a 300-particle compress-only
//! bed: compress's time step alone raised to 0.3 and 3.0 Rayleigh times.
//! At 3.0 the stage blows up (a Hertz contact under 4 kPa is unstable for
//! ω·dt > 2, ω = √(k_n/m*): about 1.5 t_R for one contact, less with six);
//! the figures are checked against the runs' own files.

use crate::helpers::{ft4cal, read_json, require_program, scene_file};
use std::time::Duration;

#[test]
fn stability_sweeps_one_stage_type_finds_its_limit_and_reuses_the_rest() {
    require_program("liggghts");
    let dir = tempfile::tempdir().unwrap();
    let scene = scene_file(dir.path(), "seed = 5\ntests = [\"compress\"]\n[conditioning]\ncycles = 0\n[numerics]\nparticles = 300\n[compress]\nsteps_pa = [1000.0, 4000.0]\n");
    let out = dir.path().join("stab");
    let o = ft4cal()
        .args(["stability", "--scene", scene.to_str().unwrap(), "--runner", "liggghts", "--stages", "compress", "--fractions", "0.3,3.0"])
        .args(["--reference-seeds", "2", "--jobs", "2", "--out", out.to_str().unwrap()])
        .timeout(Duration::from_secs(900))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{err}");
    assert!(text.contains("compress   stable up to 0.3"), "{text}");
    let s = read_json(&out.join("stability.json"));
    let st = &s["stages"][0];
    assert_eq!(st["stage"], "compress");
    assert_eq!(st["dt_fractions"], serde_json::json!([0.3, 3.0]));
    assert_eq!(st["status"][1], "unstable", "{st}");
    let why = st["failures"][1].as_str().unwrap();
    assert!(why.starts_with("compress: lost_atoms") || why.starts_with("compress: nan"), "{why}");
    assert_eq!(st["stable_limit"], 0.3);
    assert_eq!(st["accurate_limit"] == 0.3, st["status"][0] == "ok", "{st}");
    // The error is recomputed from the runs' responses.json: the swept run
    // against the mean of the two reference seeds.
    let c = |p: &str| read_json(&out.join(p))["responses"]["compressibility"].as_f64().unwrap();
    let mean = 0.5 * (c("reference-seed5/responses.json") + c("reference-seed6/responses.json"));
    let e = (c("compress/dt=0.3/responses.json") - mean) / mean;
    let got = st["response_error"]["compressibility"][0].as_f64().unwrap();
    assert!((got - e).abs() < 1e-12, "{got} vs {e}");
    assert!(st["max_overlap_d"][0].as_f64().unwrap() > 0.0);
    // Only compress ran again: the fill is the reference's, reused.
    let r = read_json(&out.join("compress/dt=0.3/responses.json"));
    let fill = r["stages"].as_array().unwrap().iter().find(|x| x["name"] == "fill").unwrap().clone();
    assert_eq!(fill["reused"], true, "{fill}");
    // The swept deck runs at 0.3 t_R, the fill at the scene's 0.2.
    let m = read_json(&out.join("compress/dt=0.3/manifest.json"));
    let t_r = m["timestep"]["rayleigh_s"].as_f64().unwrap();
    let dt_of = |stage: &str| -> f64 {
        let deck = std::fs::read_to_string(out.join(format!("compress/dt=0.3/{stage}/in.deck"))).unwrap();
        deck.lines().find_map(|l| l.strip_prefix("timestep ")).unwrap().trim().parse().unwrap()
    };
    assert!((dt_of("compress") / t_r - 0.3).abs() < 1e-12 && (dt_of("fill") / t_r - 0.2).abs() < 1e-12);
    assert!(std::fs::read_to_string(out.join("stability-compress.svg")).unwrap().starts_with("<svg"));
}

/// A stage above the stable limit `ft4cal stability` measured for its kind
/// is refused before any deck is written, with the limit and where it
/// comes from; `check_dt_limits = false` lets it through.
#[test]
fn a_stage_above_its_measured_stable_limit_is_refused_with_the_source() {
    let dir = tempfile::tempdir().unwrap();
    let text = |check: bool| format!("tests = [\"compress\"]\n[numerics]\nmax_dt_fraction = 10.0\ncheck_dt_limits = {check}\nstage_dt_fraction = {{ compress = 5.0 }}\n");
    let refused = scene_file(dir.path(), &text(true));
    let o = ft4cal().args(["gen-deck", "--scene", refused.to_str().unwrap(), "--out", dir.path().join("a").to_str().unwrap()]).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "{err}");
    assert!(err.contains("stage `compress`: time step 5.000 of the Rayleigh time is above its stable limit") && err.contains("validation/stability/smoke"), "{err}");
    assert!(!dir.path().join("a/compress/in.deck").exists());
    let allowed = dir.path().join("allowed.toml");
    std::fs::write(&allowed, text(false)).unwrap();
    let o = ft4cal().args(["gen-deck", "--scene", allowed.to_str().unwrap(), "--out", dir.path().join("b").to_str().unwrap()]).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

/// The limits `gen-deck` carries to a scene with another load bracket what
/// `ft4cal stability` measured on it (`validation/stability/second-e/`,
/// `speed/`): for each stage, the measured interval between the last
/// fraction that ran and the first that lost atoms overlaps the carried one
/// between the stable limit and the blow-up (the measured blow-up carried by
/// the same factor). A constant fraction fails this at 4× E (the pre-shear
/// ran at 1.25 where the smoke scene's lost atoms at 1.2); the first speed
/// rule (impact speed in proportion to the tool) failed it at 20× the tip
/// speed (carried blow-up 0.70; 0.75 ran).
#[test]
fn the_carried_limits_bracket_the_measured_ones_at_another_stiffness_and_speed() {
    let cases = [
        ("second-e/smoke-e1e8.toml", "condition", "second-e/stability.json"),
        ("second-e/smoke-e1e8.toml", "shear_pre", "second-e/continued-shear_pre/stability.json"),
        ("second-e/smoke-e1e8.toml", "compress", "second-e/stability.json"),
        ("second-e/smoke-e1e8.toml", "wallfric", "second-e/continued-wallfric/stability.json"),
        ("speed/smoke-fast-shear.toml", "shear_pre", "speed/stability.json"),
    ];
    let number_after = |text: &str, key: &str| -> Option<f64> { text.split(key).nth(1)?.split([' ', ';', ',']).next()?.parse().ok() };
    let dir = tempfile::tempdir().unwrap();
    for (scene, kind, sweep) in cases {
        let text = std::fs::read_to_string(crate::helpers::repo(&format!("validation/stability/{scene}"))).unwrap();
        let text = text.replacen("[numerics]", &format!("[numerics]\nmax_dt_fraction = 9.0\nstage_dt_fraction = {{ {kind} = 8.0 }}"), 1);
        let path = dir.path().join(format!("{kind}.toml"));
        std::fs::write(&path, text).unwrap();
        let o = ft4cal().args(["gen-deck", "--scene", path.to_str().unwrap(), "--out", dir.path().join(kind).to_str().unwrap()]).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        // The refusal gives the carried limit and the measurement it came from
        // ("<kind> ran at F and blew up at B"); the blow-up is carried by the same factor.
        let parse = |key: &str| number_after(&err, key).unwrap_or_else(|| panic!("{scene} {kind}: no `{key}` in {err}"));
        let (stable, ran_m, blew_m) = (parse("above its stable limit "), parse(&format!("{kind} ran at ")), parse("and blew up at "));
        let blow = stable * blew_m / ran_m;
        let st = read_json(&crate::helpers::repo(&format!("validation/stability/{sweep}")));
        let st = st["stages"].as_array().unwrap().iter().find(|s| s["stage"] == kind).unwrap().clone();
        let (f, status) = (st["dt_fractions"].as_array().unwrap(), st["status"].as_array().unwrap());
        let ran = f.iter().zip(status).filter(|(_, s)| *s != "unstable").map(|(f, _)| f.as_f64().unwrap()).fold(0.0, f64::max);
        let lost = f.iter().zip(status).find(|(_, s)| *s == "unstable").map_or(f64::INFINITY, |(f, _)| f.as_f64().unwrap());
        eprintln!("{scene} {kind}: carried {stable:.3}–{blow:.3}, measured {ran}–{lost}");
        assert!(ran < blow && lost > stable, "{scene} {kind}: carried {stable}–{blow}, measured ran {ran}, lost atoms at {lost}");
    }
}
