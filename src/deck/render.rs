//! Rendering: the [`Planner`] every stage is rendered through (base
//! context, templates, meshes), the resulting [`Plan`] and `manifest.json`.
//! Which stages a scene has is decided by the FT4 tests ([`crate::ft4::plan`]).

use super::contact::{contact_keywords, model_settings, properties};
use super::geometry::{ScaledGeometry, processor_grid};
use super::mesh::{self, Triangle};
use super::timestep::TimeStep;
use super::DeckError;
use crate::config::scene::{GRAVITY_M_S2, Scene, TestKind};
use crate::responses::YieldRule;
use serde::Serialize;
use serde_json::json;
use sha2::{Digest, Sha256};
use std::collections::BTreeMap;
use std::path::Path;

/// The templates, compiled into the binary so decks do not depend on the
/// working directory. Names are paths under `templates/`.
const TEMPLATES: &[(&str, &str)] = &[
    ("common/setup.tera", include_str!("../../templates/common/setup.tera")),
    ("common/physics.tera", include_str!("../../templates/common/physics.tera")),
    ("common/tool.tera", include_str!("../../templates/common/tool.tera")),
    ("common/macros.tera", include_str!("../../templates/common/macros.tera")),
    ("fill.tera", include_str!("../../templates/fill.tera")),
    ("condition.tera", include_str!("../../templates/condition.tera")),
    ("common/split.tera", include_str!("../../templates/common/split.tera")),
    ("shear_pre.tera", include_str!("../../templates/shear_pre.tera")),
    ("shear_yield.tera", include_str!("../../templates/shear_yield.tera")),
    ("compress.tera", include_str!("../../templates/compress.tera")),
    ("wallfric.tera", include_str!("../../templates/wallfric.tera")),
];

/// Samples per window are taken every this many steps.
const SAMPLE_EVERY: usize = 10;

/// Samples of the numerical figures per window: each costs one extra
/// force pass (one per 200 steps at 2 000-step windows: about 0.5 % of
/// the pair time by count, not benchmarked).
const FIGURES_PER_WINDOW: usize = 10;

/// What a stage does (and the set points its responses are read against),
/// independent of the engine that runs it.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum StageKind {
    Fill,
    Condition { cycles: usize },
    ShearPre { sigma_pa: f64 },
    ShearYield { sigma_pa: f64 },
    Compress { steps_pa: Vec<f64> },
    Wallfric { consolidation_pa: f64, steps_pa: Vec<f64> },
}

impl StageKind {
    /// `fill`, `condition`, `shear_pre`, `shear_yield`, `compress` or `wallfric`
    /// (`numerics.stage_dt_fraction` keys).
    pub fn as_str(&self) -> &'static str {
        match self {
            StageKind::Fill => "fill",
            StageKind::Condition { .. } => "condition",
            StageKind::ShearPre { .. } => "shear_pre",
            StageKind::ShearYield { .. } => "shear_yield",
            StageKind::Compress { .. } => "compress",
            StageKind::Wallfric { .. } => "wallfric",
        }
    }
}

/// The series file every stage writes in its folder
/// (`docs/ft4-procedures.md#stage-outputs`).
pub const SERIES_FILE: &str = "series.txt";

/// One engine run in its own folder.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Stage {
    /// Stage name = folder name, e.g. `shear_yield_2`.
    pub name: String,
    #[serde(flatten)]
    pub kind: StageKind,
    /// The stage whose restart this one reads.
    pub depends_on: Option<String>,
    /// The restart file this stage writes for the stages that start from it.
    pub restart: Option<String>,
    /// Deck file inside the stage folder.
    pub deck: String,
    /// SHA-256 of the deck text.
    pub sha256: String,
    /// Upper bound of the steps the deck can run (all loops capped): the
    /// cost is known before the run.
    pub max_steps: u64,
    /// The steps the critical path and the run's progress weigh the stage
    /// by: `max_steps` without the loading allowance of its holds
    /// ([`Planner::loading_max_windows`]), the bound for a bed that reaches
    /// each set point within `numerics.max_windows`, the typical bed (of the
    /// runs kept so far only a collapsing cohesive corner needed more,
    /// `validation/loading-allowance/`).
    pub cost_steps: u64,
    /// What the stage's numerical figures are measured against.
    pub figures: FigureScales,
    /// Its time step as a fraction of the Rayleigh time
    /// (`numerics.stage_dt_fraction`, else `dt_fraction`).
    pub dt_fraction: f64,
    /// The mesh files its deck reads (`../meshes/<file>`), in order of first mention.
    pub meshes: Vec<String>,
    /// MPI ranks it runs on (its deck's processor grid is fitted to them).
    pub ranks: usize,
    /// Its priority on the run's critical path (higher starts first among
    /// ready stages), in steps ([`Stage::cost_steps`], [`crate::engine::critical_path`]).
    pub priority: f64,
}

/// The mesh files a deck reads: every `../meshes/<file>` it names.
fn meshes_read_by(deck: &str) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for part in deck.split("../meshes/").skip(1) {
        let file: String = part.chars().take_while(|c| !c.is_whitespace()).collect();
        if !file.is_empty() && !out.contains(&file) {
            out.push(file);
        }
    }
    out
}

/// The scales of a stage's numerical figures (`figures.txt`,
/// [`crate::engine::StageFigures`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FigureScales {
    /// Overlaps are reported relative to the smallest particle diameter [m].
    pub d_min_m: f64,
    /// The fastest the stage moves anything on purpose [m/s]: the tool's
    /// tip or approach speed, the settling drag's terminal velocity.
    pub reference_speed_m_s: f64,
    /// A deepest overlap above this fraction of `d_min_m` is a warning
    /// (`numerics.overlap_warning_d`).
    pub overlap_warning_d: f64,
    /// The largest normal stress of the stage [Pa] ([`super::limits::stage_stress_pa`]).
    pub stress_pa: f64,
    /// The static Hertz overlap of a mean contact under `stress_pa`, / d_min
    /// ([`super::limits::static_hertz_overlap_m`]): what a bed at rest
    /// overlaps whatever the time step.
    pub static_overlap_d: f64,
}

/// The file of a stage's numerical figures.
pub const FIGURES_FILE: &str = "figures.txt";

impl Stage {
    /// The files later work reads from this stage: its series and restart.
    pub fn outputs(&self) -> impl Iterator<Item = &str> {
        std::iter::once(SERIES_FILE).chain(self.restart.as_deref())
    }
}

/// A stage as a test plans it, before its deck is rendered.
#[derive(Debug, Clone, PartialEq)]
pub struct StageSpec {
    pub name: String,
    pub kind: StageKind,
    pub depends_on: Option<String>,
    pub restart: Option<String>,
    /// [`Stage::cost_steps`].
    pub cost_steps: u64,
    /// The steps its holds' loading allowance adds to the bound
    /// ([`Planner::allowance_steps`]): [`Stage::max_steps`] is
    /// `cost_steps + allowance_steps`.
    pub allowance_steps: u64,
    /// The fastest the stage moves anything on purpose [m/s] ([`FigureScales`]).
    pub reference_speed_m_s: f64,
}

/// The restart the tests start from: the prepared (filled, conditioned,
/// split) vessel.
#[derive(Debug, Clone, PartialEq)]
pub struct StartPoint {
    pub stage: String,
    pub restart: String,
}

impl StartPoint {
    /// The restart as a stage deck names it (`../<stage>/<file>`).
    pub fn deck_path(&self) -> String {
        format!("../{}/{}", self.stage, self.restart)
    }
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
    /// The most MPI ranks any stage runs on (each stage has its own).
    pub ranks: usize,
    /// The processor grid of those ranks.
    pub processors: [usize; 3],
    pub stages: Vec<Stage>,
    /// The rule the yield decks stop on and the extraction applies
    /// (present with the shear test).
    pub yield_rule: Option<YieldRule>,
    pub meshes: Vec<MeshFile>,
    /// SHA-256 over all decks then all meshes, in manifest order.
    pub deck_hash: String,
}

impl Manifest {
    /// The stage named `name`.
    pub fn stage(&self, name: &str) -> Option<&Stage> {
        self.stages.iter().find(|s| s.name == name)
    }
}

/// A manifest with the rendered texts, before anything is written.
#[derive(Debug, Clone)]
pub struct Plan {
    pub manifest: Manifest,
    /// Deck text per stage, in `manifest.stages` order.
    pub decks: Vec<String>,
    /// The values each deck was rendered from (its template context), in
    /// the same order: what the native engine runs a stage by, so that it
    /// follows the same set points, windows and rules as the deck.
    pub parameters: Vec<serde_json::Value>,
    /// STL text per mesh, in `manifest.meshes` order.
    pub meshes: Vec<String>,
}

fn is_prime(n: u64) -> bool {
    if n < 2 {
        return false;
    }
    let mut d = 2;
    while d * d <= n {
        if n.is_multiple_of(d) {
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

/// The MPI ranks of each stage of a plan: `default`, unless `per_stage`
/// names the stage.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct StageRanks {
    pub default: usize,
    pub per_stage: BTreeMap<String, usize>,
}

impl StageRanks {
    /// Every stage on `ranks` ranks.
    pub fn all(ranks: usize) -> StageRanks {
        StageRanks { default: ranks.max(1), per_stage: BTreeMap::new() }
    }

    /// The ranks of stage `name`.
    pub fn of(&self, name: &str) -> usize {
        self.per_stage.get(name).copied().unwrap_or(self.default).max(1)
    }
}

/// Builds a [`Plan`]: the geometry, time step and the context every deck
/// shares, then one stage at a time from its template, then the meshes.
pub struct Planner<'a> {
    pub scene: &'a Scene,
    pub tests: Vec<TestKind>,
    pub geometry: ScaledGeometry,
    pub timestep: TimeStep,
    /// Set by the shear test: the rule its yield decks stop on.
    pub yield_rule: Option<YieldRule>,
    /// Set by the preparation (fill, conditioning): where the tests start.
    pub start: Option<StartPoint>,
    ranks: StageRanks,
    contact: String,
    base: tera::Context,
    tera: tera::Tera,
    stages: Vec<(Stage, String, serde_json::Value)>,
    meshes: Vec<(String, usize, String)>,
}

impl<'a> Planner<'a> {
    /// Geometry, time step and the shared deck context of `scene`, for
    /// `tests` (sorted, without repeats), each stage on the MPI ranks
    /// `ranks` gives it.
    pub fn new(scene: &'a Scene, tests: Vec<TestKind>, ranks: StageRanks) -> Result<Planner<'a>, DeckError> {
        let n = &scene.numerics;
        let g = ScaledGeometry::new(scene);
        let ts = TimeStep::of_scene(scene)?;
        let props = properties(scene).map_err(DeckError::Scene)?;
        let contact = contact_keywords(scene);
        let window = n.window_steps;
        let mut base = tera::Context::new();
        base.insert("scene_name", &scene.name);
        base.insert("dt", &ts.dt_s);
        base.insert("dt_fraction", &ts.fraction);
        base.insert("rayleigh", &ts.rayleigh_s);
        base.insert("max_dt_fraction", &n.max_dt_fraction);
        base.insert("skin", &(n.skin_fraction * g.d_max_m));
        base.insert("properties", &props);
        base.insert("contact", &contact);
        base.insert("model_settings", &model_settings(scene));
        base.insert("gravity", &GRAVITY_M_S2);
        base.insert("vessel_radius", &g.vessel_radius_m);
        base.insert("vessel_height", &g.vessel_height_m);
        base.insert("window", &window);
        base.insert("sample_every", &SAMPLE_EVERY);
        base.insert("window_samples", &(window / SAMPLE_EVERY));
        base.insert("print_every", &(window / 20));
        base.insert("figures_every", &(window / FIGURES_PER_WINDOW));
        base.insert("thermo_every", &window);
        base.insert("max_windows", &n.max_windows);
        base.insert("setpoint_tolerance", &n.setpoint_tolerance);
        base.insert("steady_tolerance", &n.steady_tolerance);
        base.insert("steady_windows", &n.steady_windows);
        // Holds without a steadiness test, and the test of τ the rotating
        // holds share (macro `hold`, `qs`).
        base.insert("no_steady", &Vec::<serde_json::Value>::new());
        base.insert("steady_tau", &json!([{"q": "tauw", "scale": "abs(v_tauw)", "tol": n.steady_tolerance}]));
        base.insert("gain", &n.controller_gain_m_s);
        base.insert("vmax", &n.approach_speed_m_s);
        base.insert("dumps", &n.dumps);
        base.insert("stress_scale", &n.controller_stress_scale_pa);
        base.insert("integral_time", &(n.controller_integral_windows * window as f64 * ts.dt_s));
        Ok(Planner {
            scene,
            tests,
            geometry: g,
            timestep: ts,
            yield_rule: None,
            start: None,
            ranks,
            contact,
            base,
            tera: tera()?,
            stages: Vec::new(),
            meshes: Vec::new(),
        })
    }

    /// The contact model without cohesion (keywords, material properties,
    /// settings) in `ctx`: a stage that runs cohesionless.
    pub fn without_cohesion(&self, ctx: &mut tera::Context) -> Result<(), DeckError> {
        let mut s = self.scene.clone();
        s.cohesion = Default::default();
        ctx.insert("contact", &contact_keywords(&s));
        ctx.insert("properties", &properties(&s).map_err(DeckError::Scene)?);
        ctx.insert("model_settings", &model_settings(&s));
        Ok(())
    }

    /// The time step of stage kind `kind` [s] (`numerics.stage_dt_fraction`, else the scene's).
    pub fn stage_dt_s(&self, kind: &str) -> f64 {
        self.scene.numerics.dt_fraction_of(kind) * self.timestep.rayleigh_s
    }

    /// Steps of one deck window (`numerics.window_steps`).
    pub fn window_steps(&self) -> u64 {
        self.scene.numerics.window_steps as u64
    }

    /// Steps of one capped loop (`numerics.max_windows` windows).
    pub fn loop_cap_steps(&self) -> u64 {
        self.scene.numerics.max_windows as u64 * self.window_steps()
    }

    /// The window cap of a hold that loads the bed to `sigma_pa` in a
    /// stage of kind `kind` from wherever its tool stands:
    /// `numerics.max_windows` plus ⌈f·H / (v·w·Δt)⌉, the windows the tool
    /// needs to travel f = `numerics.loading_travel_fraction` of the vessel
    /// height H at its speed bound v ([`Planner::tool_speed_m_s`]), with w
    /// the window's steps and Δt the kind's time step. While v is below
    /// `numerics.approach_speed_m_s`, v ∝ H, and the allowance is the same
    /// number of windows at any vessel size; where that speed caps v (the
    /// standard preset from about 8.4 kPa), the allowance grows with H.
    pub fn loading_max_windows(&self, kind: &str, sigma_pa: f64) -> u64 {
        let n = &self.scene.numerics;
        let travel_m = n.loading_travel_fraction * self.geometry.vessel_height_m;
        let per_window_m = self.tool_speed_m_s(sigma_pa) * n.window_steps as f64 * self.stage_dt_s(kind);
        n.max_windows as u64 + (travel_m / per_window_m).ceil() as u64
    }

    /// The steps the loading allowance adds to a stage whose loading holds
    /// have the window caps `caps` ([`Planner::loading_max_windows`]): each
    /// cap's windows beyond `numerics.max_windows`.
    pub fn allowance_steps(&self, caps: &[u64]) -> u64 {
        let plain = self.scene.numerics.max_windows as u64;
        caps.iter().map(|cap| (cap - plain) * self.window_steps()).sum()
    }

    /// Rows `fix print` writes per window.
    pub fn rows_per_window(&self) -> usize {
        20
    }

    /// The shared context with the stage name set.
    pub fn context(&self, stage: &str) -> tera::Context {
        let mut c = self.base.clone();
        c.insert("stage", stage);
        c
    }

    /// Where a test starts: the prepared vessel (set by [`crate::ft4::plan`]
    /// before any test plans its stages).
    pub fn start(&self) -> Result<&StartPoint, DeckError> {
        self.start.as_ref().ok_or_else(|| DeckError::Scene("no prepared vessel to start from (the fill is planned first)".into()))
    }

    /// The context of a stage that starts from the prepared vessel: the
    /// shared context, the stage name and `start_restart`.
    pub fn test_context(&self, stage: &str) -> Result<tera::Context, DeckError> {
        let mut c = self.context(stage);
        c.insert("start_restart", &self.start()?.deck_path());
        Ok(c)
    }

    /// The fastest a tool may move while it loads the bed towards σ [Pa]
    /// [m/s]: the approach speed, bounded so that the bulk strain rate
    /// v/H keeps the inertial number I = (v/H)·d/√(σ/ρ) below the
    /// quasi-static limit (`docs/ft4-procedures.md#inertial-number`):
    /// v ≤ I_qs·H·√(σ/ρ)/d, with H the vessel height, d the nominal
    /// diameter and ρ the particle density.
    pub fn tool_speed_m_s(&self, sigma_pa: f64) -> f64 {
        let m = &self.scene.material;
        let bound = crate::responses::QUASI_STATIC_INERTIAL_NUMBER * self.geometry.vessel_height_m * (sigma_pa / m.density_kg_m3).sqrt() / m.diameter_m;
        self.scene.numerics.approach_speed_m_s.min(bound)
    }

    /// The shear head as a deck tool: mesh `head.stl`, atom type 3;
    /// `track_z`: the deck creates the mesh, so it knows its height.
    pub fn head_tool(&self, track_z: bool) -> serde_json::Value {
        let g = &self.geometry;
        let k = tool_torque_factor(self.scene, true);
        json!({"id": "head", "file": "head.stl", "type": 3, "radius": g.head_radius_m, "gap": 0.6 * g.d_max_m, "track_z": track_z, "torque_factor": k})
    }

    /// A flat disc (piston, wall-friction disc) as deck tool `id`: mesh
    /// `disc.stl`, atom type 2 (wall material).
    pub fn disc_tool(&self, id: &str) -> serde_json::Value {
        let g = &self.geometry;
        let k = tool_torque_factor(self.scene, false);
        json!({"id": id, "file": "disc.stl", "type": 2, "radius": g.tool_radius_m, "gap": 0.6 * g.d_max_m, "track_z": true, "torque_factor": k})
    }

    /// Render `template` with `ctx` as the deck of `spec`.
    pub fn stage(&mut self, spec: StageSpec, template: &str, ctx: &tera::Context) -> Result<(), DeckError> {
        let n = &self.scene.numerics;
        let fraction = n.dt_fraction_of(spec.kind.as_str());
        let mut ctx = ctx.clone();
        let ranks = self.ranks.of(&spec.name);
        ctx.insert("grid", &processor_grid(ranks));
        if fraction != n.dt_fraction {
            let ts = TimeStep::new(self.geometry.d_min_m / 2.0, self.scene.material.density_kg_m3, self.scene.material.young_pa, self.scene.material.poisson, fraction, n.max_dt_fraction)?;
            ctx.insert("dt", &ts.dt_s);
            ctx.insert("dt_fraction", &ts.fraction);
        }
        let limit = if n.check_dt_limits { super::limits::for_stage(&spec.kind, spec.reference_speed_m_s, self.scene, self.geometry.vessel_height_m, super::limits::MEASURED) } else { None };
        if let Some(l) = limit.filter(|l| fraction > l.stable_fraction) {
            return Err(DeckError::AboveStableLimit(Box::new(super::AboveStableLimit {
                stage: spec.name.clone(),
                fraction,
                limit: l,
                origin: super::limits::SOURCE,
            })));
        }
        let text = self
            .tera
            .render(template, &ctx)
            .map_err(|e| DeckError::Template { template: template.into(), message: error_chain(&e) })?;
        let m = &self.scene.material;
        let stress_pa = super::limits::stage_stress_pa(&spec.kind, self.scene, self.geometry.vessel_height_m);
        let figures = FigureScales {
            d_min_m: self.geometry.d_min_m,
            reference_speed_m_s: spec.reference_speed_m_s,
            overlap_warning_d: self.scene.numerics.overlap_warning_d,
            stress_pa,
            static_overlap_d: super::limits::static_hertz_overlap_m(stress_pa, m.young_pa, m.poisson, m.diameter_m) / self.geometry.d_min_m,
        };
        let stage = Stage {
            name: spec.name,
            kind: spec.kind,
            depends_on: spec.depends_on,
            restart: spec.restart,
            deck: "in.deck".into(),
            sha256: crate::util::sha256_hex(text.as_bytes()),
            max_steps: spec.cost_steps + spec.allowance_steps,
            cost_steps: spec.cost_steps,
            figures,
            dt_fraction: fraction,
            meshes: meshes_read_by(&text),
            ranks,
            priority: 0.0,
        };
        self.stages.push((stage, text, ctx.into_json()));
        Ok(())
    }

    /// Add mesh `file` (once: a second test asking for the same file shares it).
    pub fn mesh(&mut self, file: &str, solid: &str, tris: impl FnOnce() -> Vec<Triangle>) {
        if !self.meshes.iter().any(|(f, _, _)| f == file) {
            let tris = tris();
            self.meshes.push((file.to_string(), tris.len(), mesh::to_stl(solid, &tris)));
        }
    }

    /// The plan: every stage rendered, meshes, manifest and deck hash.
    pub fn finish(self) -> Plan {
        let mut hasher = Sha256::new();
        for (_, text, _) in &self.stages {
            hasher.update(text.as_bytes());
        }
        for (_, _, text) in &self.meshes {
            hasher.update(text.as_bytes());
        }
        let deck_hash: String = hasher.finalize().iter().map(|b| format!("{b:02x}")).collect();
        let widest = self.stages.iter().map(|(s, _, _)| s.ranks).max().unwrap_or(self.ranks.default);
        let manifest = Manifest {
            scene: self.scene.name.clone(),
            seed: self.scene.seed,
            tests: self.tests,
            geometry: self.geometry,
            timestep: self.timestep,
            contact: self.contact,
            needs_plugin: self.scene.cohesion.model.is_plugin(),
            ranks: widest,
            processors: processor_grid(widest),
            stages: self.stages.iter().map(|(s, _, _)| s.clone()).collect(),
            yield_rule: self.yield_rule,
            meshes: self
                .meshes
                .iter()
                .map(|(f, n, text)| MeshFile { file: f.clone(), triangles: *n, sha256: crate::util::sha256_hex(text.as_bytes()) })
                .collect(),
            deck_hash,
        };
        let (decks, parameters) = self.stages.into_iter().map(|(_, t, c)| (t, c)).unzip();
        Plan {
            manifest,
            decks,
            parameters,
            meshes: self.meshes.into_iter().map(|(_, _, t)| t).collect(),
        }
    }
}

/// Write a rendered plan under `out_dir`: `manifest.json`, `meshes/`, and
/// `<stage>/in.deck` per stage.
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

/// k of τ = k·|T|/R³ for a tool, in the deck and in the extraction: the
/// shear head (`shear_head`) follows `shear.torque_convention`; a flat disc
/// (piston, wall-friction disc) slides on the bed with τ = μ_w σ uniform
/// over it.
pub fn tool_torque_factor(scene: &Scene, shear_head: bool) -> f64 {
    if shear_head { scene.shear.torque_convention.factor() } else { crate::responses::UNIFORM_TORQUE_FACTOR }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_deck_reads_the_meshes_it_names() {
        let deck = "fix head all mesh/surface/stress file ../meshes/head.stl type 3\n# ../meshes/head.stl again\nfix b all mesh/surface file ../meshes/disc.stl type 2\n";
        assert_eq!(meshes_read_by(deck), ["head.stl", "disc.stl"]);
        assert!(meshes_read_by("read_restart ../fill/fill.restart\n").is_empty());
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
}
