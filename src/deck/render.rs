//! Rendering: scene → stage plan → decks, meshes and `manifest.json`.

use super::contact::{contact_keywords, properties};
use super::geometry::{ScaledGeometry, processor_grid};
use super::mesh;
use super::timestep::TimeStep;
use super::DeckError;
use crate::config::scene::{GRAVITY_M_S2, Scene, TestKind, YieldRuleKind};
use crate::responses::{PlateauRule, YieldRule};
use serde::Serialize;
use serde_json::json;
use sha2::{Digest, Sha256};
use std::path::Path;

/// The templates, compiled into the binary so decks do not depend on the
/// working directory. Names are paths under `templates/`.
const TEMPLATES: &[(&str, &str)] = &[
    ("common/setup.tera", include_str!("../../templates/common/setup.tera")),
    ("common/physics.tera", include_str!("../../templates/common/physics.tera")),
    ("common/tool.tera", include_str!("../../templates/common/tool.tera")),
    ("common/macros.tera", include_str!("../../templates/common/macros.tera")),
    ("fill.tera", include_str!("../../templates/fill.tera")),
    ("shear_pre.tera", include_str!("../../templates/shear_pre.tera")),
    ("shear_yield.tera", include_str!("../../templates/shear_yield.tera")),
    ("compress.tera", include_str!("../../templates/compress.tera")),
    ("wallfric.tera", include_str!("../../templates/wallfric.tera")),
];

/// Samples per window are taken every this many steps.
const SAMPLE_EVERY: usize = 10;

/// What a stage does (and the set points its responses are read against).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum StageKind {
    Fill,
    ShearPre { sigma_pa: f64 },
    ShearYield { sigma_pa: f64 },
    Compress { steps_pa: Vec<f64> },
    Wallfric { consolidation_pa: f64, steps_pa: Vec<f64> },
}

/// One LIGGGHTS run in its own folder.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Stage {
    /// Stage name = folder name, e.g. `shear_yield_2`.
    pub name: String,
    #[serde(flatten)]
    pub kind: StageKind,
    /// The stage whose restart this one reads.
    pub depends_on: Option<String>,
    /// Deck file inside the stage folder.
    pub deck: String,
    /// SHA-256 of the deck text.
    pub sha256: String,
    /// Upper bound of the steps the deck can run (all loops capped) — the
    /// cost is known before the run (spec §8).
    pub max_steps: u64,
}

/// A mesh file under `meshes/`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MeshFile {
    pub file: String,
    pub triangles: usize,
    pub sha256: String,
}

/// `manifest.json`: everything needed to run and to trace the decks.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Manifest {
    pub scene: String,
    pub seed: u64,
    pub tests: Vec<TestKind>,
    pub geometry: ScaledGeometry,
    pub timestep: TimeStep,
    /// `pair_style gran` model keywords.
    pub contact: String,
    /// Does any stage need the plugin driver (`liggghts-ft4`)?
    pub needs_plugin: bool,
    pub ranks: usize,
    pub processors: [usize; 3],
    pub stages: Vec<Stage>,
    /// The rule the yield decks stop on and the extraction applies
    /// (present with the shear test).
    pub yield_rule: Option<YieldRule>,
    pub meshes: Vec<MeshFile>,
    /// SHA-256 over all decks then all meshes, in manifest order.
    pub deck_hash: String,
}

/// A manifest with the rendered texts, before anything is written.
#[derive(Debug, Clone)]
pub struct Plan {
    pub manifest: Manifest,
    /// Deck text per stage, in `manifest.stages` order.
    pub decks: Vec<String>,
    /// STL text per mesh, in `manifest.meshes` order.
    pub meshes: Vec<String>,
}

fn is_prime(n: u64) -> bool {
    if n < 2 {
        return false;
    }
    let mut d = 2;
    while d * d <= n {
        if n % d == 0 {
            return false;
        }
        d += 1;
    }
    true
}

/// LIGGGHTS wants seeds that are primes above 10 000: the smallest prime
/// ≥ 10 007 + a mix of the scene seed and a per-use salt.
pub fn prime_seed(seed: u64, salt: u64) -> u64 {
    let mix = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15).wrapping_add(salt.wrapping_mul(0xBF58_476D_1CE4_E5B9));
    let mut n = 10_007 + (mix >> 11) % 50_000_000;
    while !is_prime(n) {
        n += 1;
    }
    n
}

fn tera() -> Result<tera::Tera, DeckError> {
    let mut t = tera::Tera::default();
    t.add_raw_templates(TEMPLATES.to_vec()).map_err(|e| DeckError::Template {
        template: "templates/".into(),
        message: error_chain(&e),
    })?;
    t.autoescape_on(vec![]);
    Ok(t)
}

fn error_chain(e: &dyn std::error::Error) -> String {
    let mut s = e.to_string();
    let mut src = e.source();
    while let Some(x) = src {
        s.push_str(": ");
        s.push_str(&x.to_string());
        src = x.source();
    }
    s
}

/// Work out stages, geometry, time step and render every deck and mesh.
/// `tests` overrides the scene's list.
pub fn plan(scene: &Scene, tests: Option<&[TestKind]>, ranks: usize) -> Result<Plan, DeckError> {
    let tests: Vec<TestKind> = {
        let mut t = tests.map(|t| t.to_vec()).unwrap_or_else(|| scene.tests.clone());
        t.sort();
        t.dedup();
        t
    };
    if tests.is_empty() {
        return Err(DeckError::Scene("no test requested".into()));
    }
    let m = &scene.material;
    let n = &scene.numerics;
    let g = ScaledGeometry::new(scene);
    let ts = TimeStep::new(g.d_min_m / 2.0, m.density_kg_m3, m.young_pa, m.poisson, n.dt_fraction, n.max_dt_fraction)?;
    let props = properties(scene).map_err(DeckError::Scene)?;
    let contact = contact_keywords(scene);
    let grid = processor_grid(ranks);
    let window = n.window_steps;
    let print_every = window / 20;
    let peak_window = window / 2;
    let yield_rule = tests.contains(&TestKind::Shear).then(|| {
        let s = &scene.shear;
        YieldRule {
            samples_per_window: peak_window / print_every,
            ramp_windows: s.yield_ramp_windows,
            peak_drop: s.peak_drop,
            plateau: (s.yield_rule == YieldRuleKind::PeakOrPlateau)
                .then_some(PlateauRule { rise: s.plateau_rise, windows: s.plateau_windows }),
        }
    });

    // Common context of every stage.
    let mut base = tera::Context::new();
    base.insert("scene_name", &scene.name);
    base.insert("grid", &grid);
    base.insert("dt", &ts.dt_s);
    base.insert("dt_fraction", &ts.fraction);
    base.insert("rayleigh", &ts.rayleigh_s);
    base.insert("max_dt_fraction", &n.max_dt_fraction);
    base.insert("skin", &(n.skin_fraction * g.d_max_m));
    base.insert("properties", &props);
    base.insert("contact", &contact);
    base.insert("gravity", &GRAVITY_M_S2);
    base.insert("vessel_radius", &g.vessel_radius_m);
    base.insert("vessel_height", &g.vessel_height_m);
    base.insert("window", &window);
    base.insert("sample_every", &SAMPLE_EVERY);
    base.insert("window_samples", &(window / SAMPLE_EVERY));
    base.insert("print_every", &print_every);
    base.insert("thermo_every", &window);
    base.insert("max_windows", &n.max_windows);
    base.insert("setpoint_tolerance", &n.setpoint_tolerance);
    base.insert("steady_tolerance", &n.steady_tolerance);
    base.insert("steady_windows", &n.steady_windows);
    base.insert("gain", &n.controller_gain_m_s);
    base.insert("vmax", &n.approach_speed_m_s);
    base.insert("dumps", &n.dumps);

    base.insert("stress_scale", &n.controller_stress_scale_pa);
    base.insert("integral_time", &(n.controller_integral_windows * window as f64 * ts.dt_s));
    // `track_z`: the mesh is created in this deck, so its height is known.
    let head = |track_z: bool| {
        json!({"id": "head", "file": "head.stl", "type": 3, "radius": g.head_radius_m,
               "gap": 0.6 * g.d_max_m, "track_z": track_z})
    };
    let disc_tool = |id: &str| {
        json!({"id": id, "file": "disc.stl", "type": 2, "radius": g.tool_radius_m,
               "gap": 0.6 * g.d_max_m, "track_z": true})
    };

    let t = tera()?;
    let render = |name: &str, ctx: &tera::Context| -> Result<String, DeckError> {
        t.render(name, ctx).map_err(|e| DeckError::Template { template: name.into(), message: error_chain(&e) })
    };
    let w = window as u64;
    let cap = n.max_windows as u64 * w;
    let mut stages: Vec<(Stage, String)> = Vec::new();
    let mut push = |name: String, kind: StageKind, depends: Option<&str>, text: String, max_steps: u64| {
        stages.push((
            Stage {
                name,
                kind,
                depends_on: depends.map(str::to_string),
                deck: "in.deck".into(),
                sha256: crate::util::sha256_hex(text.as_bytes()),
                max_steps,
            },
            text,
        ))
    };

    // Fill.
    {
        let mut c = base.clone();
        c.insert("stage", "fill");
        c.insert("box", &json!({"half": g.box_half_width_m, "bottom": g.box_bottom_m, "top": g.box_top_m}));
        let classes: Vec<_> = m
            .size_ratios
            .iter()
            .zip(&m.mass_fractions)
            .enumerate()
            .map(|(i, (r, f))| json!({"seed": prime_seed(scene.seed, 10 + i as u64), "radius": r * m.diameter_m / 2.0, "fraction": f}))
            .collect();
        c.insert("classes", &classes);
        c.insert("density", &m.density_kg_m3);
        c.insert("seeds", &json!({"distribution": prime_seed(scene.seed, 1), "insert": prime_seed(scene.seed, 2)}));
        c.insert("insert", &json!({"radius": g.insert_radius_m, "bottom": g.insert_bottom_m, "top": g.insert_top_m, "count": g.insert_count}));
        c.insert("terminal_velocity", &n.terminal_velocity_m_s);
        let settle_ke = n.settle_ke_fraction * g.insert_count as f64 * m.mean_particle_mass_kg() * GRAVITY_M_S2 * m.diameter_m;
        c.insert("settle_ke", &settle_ke);
        c.insert("settle_ke_fraction", &n.settle_ke_fraction);
        c.insert("max_settle_windows", &n.max_settle_windows);
        let text = render("fill.tera", &c)?;
        push("fill".into(), StageKind::Fill, None, text, (n.max_settle_windows as u64 + 1) * w);
    }
    let needs_shear_restart = tests.contains(&TestKind::Shear);
    if needs_shear_restart {
        let s = &scene.shear;
        let omega = s.tip_speed_m_s / g.head_radius_m;
        let mut c = base.clone();
        c.insert("stage", "shear_pre");
        c.insert("tool", &head(true));
        c.insert("pre_shear_pa", &s.pre_shear_pa);
        c.insert("tip_speed", &s.tip_speed_m_s);
        c.insert("omega", &omega);
        c.insert("relax_windows", &s.relax_windows);
        let min_windows = s.pre_shear_min_windows(m.diameter_m, window, ts.dt_s);
        if min_windows + n.steady_windows > 2 * n.max_windows {
            return Err(DeckError::Scene(format!(
                "shear.pre_shear_min_travel_d = {} d needs {min_windows} pre-shear windows at {} m/s, more than the pre-shear cap 2·max_windows = {} leaves for the {} steady windows; raise numerics.max_windows or lower the travel",
                s.pre_shear_min_travel_d, s.tip_speed_m_s, 2 * n.max_windows, n.steady_windows
            )));
        }
        c.insert("preshear_min_windows", &min_windows);
        let text = render("shear_pre.tera", &c)?;
        push(
            "shear_pre".into(),
            StageKind::ShearPre { sigma_pa: s.pre_shear_pa },
            Some("fill"),
            text,
            3 * cap + (1 + s.relax_windows as u64) * w,
        );
        for (k, sigma) in s.yield_pa.iter().enumerate() {
            let mut c = base.clone();
            c.insert("stage", &format!("shear_yield_{}", k + 1));
            c.insert("tool", &head(false));
            c.insert("yield_pa", sigma);
            c.insert("omega", &(s.yield_tip_speed_m_s(*sigma) / g.head_radius_m));
            c.insert("peak_window", &peak_window);
            c.insert("ramp_steps", &(s.yield_ramp_windows * peak_window));
            c.insert("rule", &yield_rule);
            let max_peak = 2 * n.max_windows;
            c.insert("max_peak_windows", &max_peak);
            let text = render("shear_yield.tera", &c)?;
            push(
                format!("shear_yield_{}", k + 1),
                StageKind::ShearYield { sigma_pa: *sigma },
                Some("shear_pre"),
                text,
                cap + max_peak as u64 * peak_window as u64,
            );
        }
    }
    if tests.contains(&TestKind::Compress) {
        let cs = &scene.compress;
        let mut c = base.clone();
        c.insert("stage", "compress");
        c.insert("tool", &disc_tool("piston"));
        c.insert("steps", &cs.steps_pa);
        c.insert("creep_tolerance", &cs.creep_tolerance);
        c.insert("creep_windows", &cs.creep_windows);
        let text = render("compress.tera", &c)?;
        push(
            "compress".into(),
            StageKind::Compress { steps_pa: cs.steps_pa.clone() },
            Some("fill"),
            text,
            cs.steps_pa.len() as u64 * (cap + w),
        );
    }
    if tests.contains(&TestKind::Wallfric) {
        let wf = &scene.wallfric;
        let mut c = base.clone();
        c.insert("stage", "wallfric");
        c.insert("tool", &disc_tool("disc"));
        c.insert("consolidation_pa", &wf.consolidation_pa);
        let steps: Vec<_> = wf
            .steps_pa
            .iter()
            .map(|&p| json!({"pa": p, "omega": wf.step_tip_speed_m_s(p) / g.tool_radius_m}))
            .collect();
        c.insert("steps", &steps);
        c.insert("tip_speed", &wf.tip_speed_m_s);
        let text = render("wallfric.tera", &c)?;
        push(
            "wallfric".into(),
            StageKind::Wallfric { consolidation_pa: wf.consolidation_pa, steps_pa: wf.steps_pa.clone() },
            Some("fill"),
            text,
            cap + wf.steps_pa.len() as u64 * (cap + w),
        );
    }

    // Meshes: only those a requested test uses.
    let mut meshes = Vec::new();
    if needs_shear_restart {
        let tris = mesh::shear_head(g.head_radius_m, g.blade_height_m, scene.geometry.blades, g.blade_inner_radius_m);
        meshes.push(("head.stl".to_string(), tris.len(), mesh::to_stl("head", &tris)));
    }
    if tests.contains(&TestKind::Compress) || tests.contains(&TestKind::Wallfric) {
        let tris = mesh::disc(g.tool_radius_m, 0.0, 3, false);
        meshes.push(("disc.stl".to_string(), tris.len(), mesh::to_stl("disc", &tris)));
    }

    let mut hasher = Sha256::new();
    for (_, text) in &stages {
        hasher.update(text.as_bytes());
    }
    for (_, _, text) in &meshes {
        hasher.update(text.as_bytes());
    }
    let deck_hash: String = hasher.finalize().iter().map(|b| format!("{b:02x}")).collect();
    let manifest = Manifest {
        scene: scene.name.clone(),
        seed: scene.seed,
        tests,
        geometry: g,
        timestep: ts,
        contact,
        needs_plugin: scene.cohesion.model.is_plugin(),
        ranks,
        processors: grid,
        stages: stages.iter().map(|(s, _)| s.clone()).collect(),
        yield_rule,
        meshes: meshes
            .iter()
            .map(|(f, n, text)| MeshFile { file: f.clone(), triangles: *n, sha256: crate::util::sha256_hex(text.as_bytes()) })
            .collect(),
        deck_hash,
    };
    Ok(Plan {
        manifest,
        decks: stages.into_iter().map(|(_, t)| t).collect(),
        meshes: meshes.into_iter().map(|(_, _, t)| t).collect(),
    })
}

/// Render the decks of `scene` and write them under `out_dir`:
/// `manifest.json`, `meshes/`, and `<stage>/in.deck` per stage.
pub fn generate(scene: &Scene, tests: Option<&[TestKind]>, ranks: usize, out_dir: &Path) -> Result<Manifest, DeckError> {
    let plan = plan(scene, tests, ranks)?;
    write_plan(&plan, out_dir)?;
    Ok(plan.manifest)
}

/// Write a rendered plan under `out_dir`.
pub fn write_plan(plan: &Plan, out_dir: &Path) -> Result<(), DeckError> {
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| DeckError::Io { path, source }
    };
    for (mesh, text) in plan.manifest.meshes.iter().zip(&plan.meshes) {
        let p = out_dir.join("meshes").join(&mesh.file);
        crate::util::write_atomic(&p, text.as_bytes()).map_err(io(&p))?;
    }
    for (stage, text) in plan.manifest.stages.iter().zip(&plan.decks) {
        let p = out_dir.join(&stage.name).join(&stage.deck);
        crate::util::write_atomic(&p, text.as_bytes()).map_err(io(&p))?;
    }
    let p = out_dir.join("manifest.json");
    let json = serde_json::to_string_pretty(&plan.manifest).expect("manifest serializes");
    crate::util::write_atomic(&p, json.as_bytes()).map_err(io(&p))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene(text: &str) -> Scene {
        Scene::parse(Path::new("s.toml"), text).unwrap()
    }

    #[test]
    fn prime_seeds_are_primes_above_10000_and_differ_by_salt() {
        for seed in [0, 1, 42, u64::MAX] {
            let a = prime_seed(seed, 1);
            let b = prime_seed(seed, 2);
            assert!(a > 10_000 && b > 10_000 && is_prime(a) && is_prime(b) && a != b);
        }
        // is_prime against known values: 10 001 = 73·137, 10 403 = 101·103.
        assert!(is_prime(2) && is_prime(10_007) && is_prime(10_009));
        assert!(!is_prime(0) && !is_prime(1) && !is_prime(10_001) && !is_prime(10_403));
    }

    #[test]
    fn a_scene_renders_only_the_stages_it_needs() {
        let s = scene("tests = [\"compress\"]\n");
        let p = plan(&s, None, 1).unwrap();
        let names: Vec<_> = p.manifest.stages.iter().map(|s| s.name.as_str()).collect();
        assert_eq!(names, ["fill", "compress"]);
        assert_eq!(p.manifest.meshes.len(), 1);
        assert!(!p.decks.iter().any(|d| d.contains("dump ")), "no dumps unless asked");
        let all = plan(&scene(""), None, 2).unwrap();
        let n_yield = all.manifest.stages.iter().filter(|s| s.name.starts_with("shear_yield_")).count();
        assert_eq!(n_yield, 5);
        assert!(all.decks[0].contains("processors 2 1 1"));
        // every yield deck reads the one pre-shear restart
        for (st, d) in all.manifest.stages.iter().zip(&all.decks) {
            if st.name.starts_with("shear_yield") {
                assert!(d.contains("read_restart ../shear_pre/preshear.restart"));
            }
        }
    }

    #[test]
    fn cohesion_lines_come_from_the_model_table() {
        let p = plan(&scene("[cohesion]\nmodel = \"hsf\"\nbond_number = 100\nmax_bond_number = 400\n"), None, 1).unwrap();
        let fill = &p.decks[0];
        assert!(fill.contains("pair_style gran model hertz tangential history cohesion hsf"));
        assert!(fill.contains("property/global initialBondNumber peratomtypepair 3 1e2"));
        assert!(fill.contains("property/global maximumBondNumber peratomtypepair 3 4e2"));
        assert!(p.manifest.needs_plugin);
    }

    #[test]
    fn unrendered_tera_syntax_never_reaches_a_deck() {
        let p = plan(&scene("[numerics]\ndumps = true\n"), None, 1).unwrap();
        for d in &p.decks {
            assert!(!d.contains("{{") && !d.contains("{%"), "{d}");
            assert!(d.contains("dump d all custom"));
        }
    }

    /// The deck's steady drift `variable drift equal c0*v_q+c1*v_p1+…` is the
    /// least-squares drift over the span: for window means m (oldest
    /// first) it equals slope·(n−1) of the extraction's own line fit
    /// (`responses::fit_line`), checked on arbitrary values for 3, 4 and 5
    /// windows.
    #[test]
    fn the_decks_steady_drift_is_the_least_squares_drift() {
        for n in [3usize, 4, 5] {
            let p = plan(&scene(&format!("tests = [\"shear\"]\n[numerics]\nsteady_windows = {n}\n")), None, 1).unwrap();
            let pre = &p.decks[p.manifest.stages.iter().position(|s| s.name == "shear_pre").unwrap()];
            let line = pre.lines().find(|l| l.starts_with("variable drift equal ")).unwrap();
            let expr = line.trim_start_matches("variable drift equal ").replace('-', "+-");
            // Terms c*v_tauw (current, newest) and c*v_pj (j windows back).
            let m: Vec<f64> = (0..n).map(|i| 1000.0 + 37.0 * (i as f64) + [5.0, -3.0, 8.0, 0.0, -6.0][i]).collect();
            let mut drift = 0.0;
            for term in expr.split('+').filter(|t| !t.is_empty()) {
                let (c, var) = term.split_once('*').unwrap();
                let back = if var == "v_tauw" { 0 } else { var.trim_start_matches("v_p").parse::<usize>().unwrap() };
                drift += c.parse::<f64>().unwrap() * m[n - 1 - back];
            }
            let x: Vec<f64> = (0..n).map(|i| i as f64).collect();
            let fit = crate::responses::fit_line("m", &x, &m).unwrap();
            assert!((drift - fit.slope * (n - 1) as f64).abs() < 1e-9, "n = {n}: {line} gives {drift}, fit {fit:?}");
        }
    }

    /// With `scale_tip_speed`, every yield stage and wall-friction step has
    /// the inertial number of its reference (pre-shear, first wall step),
    /// computed through the responses' own I = γ̇d/√(σ/ρ); without it the
    /// speed is one value and I at 1 kPa is √3 times that at 3 kPa.
    #[test]
    fn scaled_tip_speeds_keep_the_inertial_number() {
        use crate::responses::{inertial_number, shear_rate_from_tip_speed};
        let leading = |deck: &str, prefix: &str| -> Vec<f64> {
            deck.lines()
                .filter_map(|l| l.strip_prefix(prefix))
                .filter_map(|r| r.split(|c: char| c == '*' || c.is_whitespace()).next()?.parse::<f64>().ok())
                .filter(|w| *w != 0.0) // the tool set-up's `omega = 0`
                .collect()
        };
        for scale in [true, false] {
            let text = format!("[shear]\nscale_tip_speed = {scale}\n[wallfric]\nscale_tip_speed = {scale}\n");
            let p = plan(&scene(&text), None, 1).unwrap();
            let i_of = |omega: f64, r: f64, sigma: f64| {
                inertial_number(shear_rate_from_tip_speed(omega, r, 2e-3).unwrap(), 200e-6, sigma, 1500.0).unwrap()
            };
            let deck = |name: &str| &p.decks[p.manifest.stages.iter().position(|s| s.name == name).unwrap()];
            let r = p.manifest.geometry.head_radius_m;
            let pre = leading(deck("shear_pre"), "variable omega equal ")[0];
            let i_pre = i_of(pre, r, 3000.0);
            let i_low = i_of(leading(deck("shear_yield_5"), "variable omega equal ")[0], r, 1000.0);
            let expect = if scale { 1.0 } else { 3f64.sqrt() };
            assert!((i_low / i_pre - expect).abs() < 1e-12, "scale {scale}: {i_low} / {i_pre}");
            // Wall friction: one `variable omega` before the loop, then one per step.
            let w = leading(deck("wallfric"), "variable omega equal ");
            let rt = p.manifest.geometry.tool_radius_m;
            let i_first = i_of(w[1], rt, 7000.0);
            let i_last = i_of(w[w.len() - 1], rt, 1000.0);
            let expect = if scale { 1.0 } else { 7f64.sqrt() };
            assert!((i_last / i_first - expect).abs() < 1e-12, "scale {scale}: wall {w:?}");
        }
    }
}
