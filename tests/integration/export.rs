//! `ft4cal export`: the exported include file, loaded into a small real
//! LIGGGHTS deck (stock LIGGGHTS for `none` and `sjkr2`, the plugin driver
//! for `sjkr3`), sets every property to the exported value.
//!
//! The deck includes the file, runs the exported `pair_style` and wall
//! model on two touching particles over a wall (so the contact model
//! reads every property, and refuses a missing or misnamed one), then
//! prints every property's stored value through `f_ID[i]`, `f_ID[i][j]` or
//! `f_ID`. Tolerance: LIGGGHTS prints equal-style variables with `%.15g`,
//! so a value read back agrees to 1e-13 relative or it is not the value.

use crate::helpers::{DECK_HEADER, driver, ft4cal, read_json, repo, require_program};
use std::path::Path;

/// The committed quick-study inversion with its optimum replaced.
fn inversion(dir: &Path, physical: &[(&str, f64)]) -> std::path::PathBuf {
    let mut inv = read_json(&repo("validation/quick-replicated/inversion.json"));
    inv["physical"] = physical.iter().map(|(k, v)| (k.to_string(), serde_json::json!(v))).collect::<serde_json::Map<_, _>>().into();
    inv["coded"] = physical.iter().map(|(k, _)| (k.to_string(), serde_json::json!(0.0))).collect::<serde_json::Map<_, _>>().into();
    let p = dir.join("inversion.json");
    std::fs::write(&p, serde_json::to_string(&inv).unwrap()).unwrap();
    p
}

/// A deck that loads `include` and prints `CHECK id index value` for every
/// element of every exported property.
fn deck(export: &serde_json::Value) -> String {
    let c = &export["contact"];
    let mut d = String::from(DECK_HEADER);
    d += "region box block -0.002 0.002 -0.002 0.002 0 0.004 units box\ncreate_box 2 box\ninclude material.liggghts\n";
    d += &format!("{}\npair_coeff * *\n", c["pair_style"].as_str().unwrap());
    d += &format!("fix wall all wall/gran {} primitive type 2 zplane 0{}\n", c["wall_model"].as_str().unwrap(), c["wall_settings"].as_str().unwrap());
    d += "timestep 1e-7\nfix gravi all gravity 9.81 vector 0 0 -1\n\
          create_atoms 1 single 0 0 0.000099 units box\ncreate_atoms 1 single 0 0 0.000297 units box\n\
          set atom * diameter 2e-4 density 1540\nfix integr all nve/sphere\nrun 20\n";
    for p in export["properties"].as_array().unwrap() {
        let id = p["id"].as_str().unwrap();
        let n = p["numbers"].as_array().unwrap().len();
        let refs: Vec<String> = match p["style"].as_str().unwrap() {
            "scalar" => vec![id.to_string()],
            "peratomtype" => (1..=n).map(|i| format!("{id}[{i}]")).collect(),
            _ => {
                let t = (n as f64).sqrt() as usize;
                (1..=t).flat_map(|i| (1..=t).map(move |j| format!("{id}[{i}][{j}]"))).collect()
            }
        };
        for (k, r) in refs.iter().enumerate() {
            d += &format!("variable c{id}_{k} equal f_{r}\nprint \"CHECK {id} {k} ${{c{id}_{k}}}\"\n");
        }
    }
    d
}

fn check_export(model: &str, material: &str, cohesion: &str, physical: &[(&str, f64)], plugin: bool) {
    require_program("liggghts");
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("scene.toml");
    std::fs::write(&scene, format!("[material]\nfriction = 0.3\n{material}[wall]\nfriction = 0.45\nrestitution = 0.5\n[cohesion]\nmodel = \"{model}\"\n{cohesion}")).unwrap();
    let inv = inversion(dir.path(), physical);
    let model_json = repo("validation/quick-replicated/model.json");
    let include = dir.path().join("material.liggghts");
    let args = |fmt: &str, out: &Path| {
        let mut c = ft4cal();
        c.args(["export", "--scene"]).arg(&scene).arg("--invert").arg(&inv).arg("--out").arg(out).args(["--format", fmt]);
        c
    };
    // With the quick study's model (friction, cohesion_energy_density): its
    // ranges are the validity range, and an optimum with another factor is
    // refused by name, as coming from another calibration.
    let o = args("json", &include).arg("--model").arg(&model_json).output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    if physical.iter().all(|(k, _)| ["friction", "cohesion_energy_density"].contains(k)) {
        let e: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap_or_else(|_| panic!("{stderr}"));
        assert_eq!(e["validity"]["factors"][1]["high"].as_f64(), Some(90000.0), "{}", e["validity"]);
    } else {
        assert!(!o.status.success() && stderr.contains("the model has no factor"), "{stderr}");
    }
    args("liggghts", &include).assert().success();
    let out = args("json", &dir.path().join("material.json")).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let export: serde_json::Value = serde_json::from_slice(&out.stdout).expect("stdout is the JSON document");
    assert_eq!(export, read_json(&dir.path().join("material.json")), "stdout and the file agree");
    assert_eq!(export["contact"]["plugin"].is_null(), !plugin, "{}", export["contact"]);
    let text = std::fs::read_to_string(&include).unwrap();
    assert!(text.contains(if plugin { "libft4cohesion.so" } else { "no plugin is needed" }), "{text}");
    // The calibrated values sit in their properties (particle element
    // first), the scene's wall values on the pairs with type 2.
    let first = |property: &str, k: usize| {
        let p = export["properties"].as_array().unwrap().iter().find(|p| p["name"] == property).unwrap_or_else(|| panic!("no {property}"));
        p["numbers"][k].as_f64().unwrap()
    };
    for (name, value) in physical {
        assert_eq!(export["calibrated"][name].as_f64(), Some(*value), "{name}");
        let property = match *name {
            "friction" => "coefficientFriction",
            "young_pa" => "youngsModulus",
            "cohesion_energy_density" => "cohesionEnergyDensity",
            "bond_number" => "initialBondNumber",
            "rolling_friction" => "coefficientRollingFriction",
            other => panic!("no property known for {other}"),
        };
        assert_eq!(first(property, 0), *value, "{property}");
    }
    let restitution = (first("coefficientRestitution", 0), first("coefficientRestitution", 1), first("coefficientRestitution", 3));
    assert_eq!((first("coefficientFriction", 1), restitution), (0.45, (0.6, 0.5, 0.5)), "particle–wall and wall–wall pairs carry the wall's values");

    std::fs::write(dir.path().join("in.check"), deck(&export)).unwrap();
    let program = if plugin { driver() } else { "liggghts".into() };
    let run = std::process::Command::new(program).args(["-in", "in.check", "-log", "log.check"]).current_dir(dir.path()).output().unwrap();
    let log = std::fs::read_to_string(dir.path().join("log.check")).unwrap_or_default();
    assert!(run.status.success() && !log.contains("ERROR"), "LIGGGHTS failed:\n{}\n{}", String::from_utf8_lossy(&run.stdout), log);
    let mut checked = 0;
    for p in export["properties"].as_array().unwrap() {
        let id = p["id"].as_str().unwrap();
        for (k, want) in p["numbers"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).enumerate() {
            let prefix = format!("CHECK {id} {k} ");
            let got: f64 = log.lines().find_map(|l| l.strip_prefix(&prefix)).unwrap_or_else(|| panic!("no `{prefix}` line in the log:\n{log}")).trim().parse().unwrap();
            assert!((got - want).abs() <= 1e-13 * want.abs(), "{} ({id}) element {k}: LIGGGHTS has {got}, the export {want}", p["name"]);
            checked += 1;
        }
    }
    let n_props = export["properties"].as_array().unwrap().len();
    assert!(n_props >= 4 && checked >= 2 + 2 + 4 + 4, "{checked} values of {n_props} properties");
}

#[test]
fn export_none_loads_in_stock_liggghts() {
    check_export("none", "", "", &[("friction", 0.23), ("young_pa", 3.1e7)], false);
}

#[test]
fn export_sjkr2_loads_in_stock_liggghts() {
    check_export("sjkr2", "", "cohesion_energy_density = 5000\n", &[("friction", 0.17), ("cohesion_energy_density", 35944.739190224296)], false);
}

#[test]
fn export_sjkr3_loads_in_the_plugin_driver() {
    check_export("sjkr3", "", "cohesion_energy_density = 5000\nbond_number = 10\n", &[("cohesion_energy_density", 12000.0), ("bond_number", 37.5)], true);
}

/// With rolling resistance on, the exported model carries
/// `rolling_friction epsd2` and `coefficientRollingFriction`.
#[test]
fn export_with_rolling_resistance_loads_in_stock_liggghts() {
    check_export("sjkr2", "rolling_friction = 0.05\n", "cohesion_energy_density = 5000\n", &[("rolling_friction", 0.12), ("cohesion_energy_density", 20000.0)], false);
}
