//! Rolling resistance as the scene turns it on (`material.rolling_friction`,
//! `rolling_model`), checked against the analytic motion of a sphere on an
//! incline, in real LIGGGHTS.
//!
//! A sphere (radius r) rests on the floor under gravity tilted by θ. A
//! rolling torque capped at M = μ_r·R*·F_n (R* = r on a wall, F_n = m g cos θ)
//! holds it while tan θ ≤ μ_r (moments about the contact point:
//! m g sin θ·r ≤ M). Above that it rolls without slip with
//! a = (5/7)·g·(sin θ − μ_r cos θ) (m a = m g sin θ − F_t,
//! (2/5) m r² α = F_t r − M, a = α r), so from rest x(t) = a t²/2. EPSD2
//! reaches the cap through a stiff rolling spring, CDT applies it at once
//! against the rolling velocity. Tolerance 1 % (measured: +0.3 %, +0.1 %): the normal force
//! oscillates a little about m g cos θ after the sphere is set down at its
//! static overlap, and EPSD2's spring phase lasts a few steps. Without the
//! rolling model the sphere rolls twice as far (checked), so the test can
//! fail.

use crate::helpers::{DECK_HEADER, require_program};
use ft4cal::config::scene::Scene;
use ft4cal::deck::contact::{contact_keywords, properties_for_types};
use std::path::Path;

const R: f64 = 1e-3;
const RHO: f64 = 1540.0;
const G: f64 = 9.81;
const T_RUN: f64 = 0.1;
const DT: f64 = 2e-6;

/// x of the sphere after T_RUN on a floor tilted by atan(`tan_theta`) [m].
fn roll(scene_toml: &str, tan_theta: f64) -> f64 {
    require_program("liggghts");
    let scene = Scene::parse(Path::new("roll.toml"), scene_toml).unwrap();
    let m = &scene.material;
    let mass = RHO * 4.0 / 3.0 * std::f64::consts::PI * R.powi(3);
    let cos = 1.0 / (1.0 + tan_theta * tan_theta).sqrt();
    // Static Hertz overlap: m g cos θ = 4/3 E* √R δ^{3/2}, E* = E/(2(1−ν²)) for equal materials.
    let e_star = m.young_pa / (2.0 * (1.0 - m.poisson * m.poisson));
    let delta = (3.0 * mass * G * cos / (4.0 * e_star * R.sqrt())).powf(2.0 / 3.0);
    let mut d = String::from(DECK_HEADER);
    d += "region box block -0.01 0.02 -0.01 0.01 0 0.01 units box\ncreate_box 2 box\n";
    for p in properties_for_types(&scene, 2).unwrap() {
        d += &format!("fix {} all property/global {} {}\n", p.id, p.name, p.values);
    }
    let c = contact_keywords(&scene);
    d += &format!("pair_style gran {c}\npair_coeff * *\n");
    d += &format!("fix floor all wall/gran {c} primitive type 2 zplane 0\n");
    d += &format!("timestep {DT}\nfix gravi all gravity {G} vector {} 0 {}\n", tan_theta * cos, -cos);
    d += &format!("create_atoms 1 single 0 0 {} units box\nset atom * diameter {} density {RHO}\n", R - delta, 2.0 * R);
    d += &format!("fix integr all nve/sphere\nvariable x equal x[1]\nrun {}\nprint \"XEND ${{x}}\"\n", (T_RUN / DT).round());
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("in.roll"), d).unwrap();
    let o = std::process::Command::new("liggghts").args(["-in", "in.roll", "-log", "log.roll"]).current_dir(dir.path()).output().unwrap();
    let log = std::fs::read_to_string(dir.path().join("log.roll")).unwrap_or_default();
    assert!(o.status.success() && !log.contains("ERROR"), "{}\n{log}", String::from_utf8_lossy(&o.stdout));
    log.lines().find_map(|l| l.strip_prefix("XEND ")).expect("XEND line").trim().parse().unwrap()
}

/// x(T_RUN) = a T²/2 with a = (5/7) g (sin θ − μ_r cos θ), or 0 when held.
fn expected(tan_theta: f64, mu_r: f64) -> f64 {
    let cos = 1.0 / (1.0 + tan_theta * tan_theta).sqrt();
    let a = 5.0 / 7.0 * G * cos * (tan_theta - mu_r).max(0.0);
    a * T_RUN * T_RUN / 2.0
}

#[test]
fn rolling_resistance_holds_and_slows_a_sphere_on_an_incline_as_theory_says() {
    let mu_r = 0.1;
    let scene = |model: &str| format!("[material]\nfriction = 0.5\nrestitution = 0.5\nrolling_friction = {mu_r}\nrolling_model = \"{model}\"\n");
    let x_roll = expected(2.0 * mu_r, mu_r); // 3.4 mm
    for model in ["epsd2", "cdt"] {
        let x = roll(&scene(model), 2.0 * mu_r);
        eprintln!("{model}: {x:.5e} m against {x_roll:.5e} m ({:+.2} %)", 100.0 * (x / x_roll - 1.0));
        assert!((x - x_roll).abs() <= 0.01 * x_roll, "{model}: rolled {x:.4e} m, theory {x_roll:.4e} m");
    }
    // Below the threshold EPSD2 holds the sphere.
    let held = roll(&scene("epsd2"), 0.5 * mu_r);
    eprintln!("epsd2 held at tan θ = μ_r/2: moved {held:.3e} m");
    assert!(held.abs() < 0.01 * x_roll, "epsd2 at tan θ = μ_r/2 moved {held:.3e} m");
    // Without rolling resistance it rolls twice as far: a = (5/7) g sin θ.
    let free = roll("[material]\nfriction = 0.5\nrestitution = 0.5\n", 2.0 * mu_r);
    let x_free = expected(2.0 * mu_r, 0.0);
    eprintln!("no rolling model: {free:.5e} m against {x_free:.5e} m ({:+.2} %)", 100.0 * (free / x_free - 1.0));
    assert!((free - x_free).abs() <= 0.01 * x_free, "no rolling model: {free:.4e} m, theory {x_free:.4e} m");
}
