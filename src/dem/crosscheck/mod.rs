//! `ft4cal crosscheck`: scripted scenarios run in the native DEM and in
//! LIGGGHTS from the same initial state, compared step by step.
//!
//! A scenario ([`Scenario`]) is plain data: particles, walls, materials,
//! cohesion model, gravity, added forces, time step. [`native`] runs it in
//! [`crate::dem::system::System`]; [`deck`] renders the LIGGGHTS deck from
//! `templates/crosscheck/scenario.lmp.tera`; [`dump`] reads LIGGGHTS'
//! per-step `dump custom`; [`compare`] measures the differences. Scenarios
//! of the plugin models run against LIGGGHTS only when the plugin driver is
//! given; otherwise [`spec_check`] checks the native cohesion force of every
//! contact and step against the formulas of `docs/contact-law.md#cohesion-models` (that check also runs,
//! as an extra column, when LIGGGHTS does).
//!
//! LIGGGHTS 3.8 behaviours the scenarios exposed (the native engine mirrors
//! both):
//! - With the default `contact_distance_factor 1.0` a particle pair that
//!   separates is never passed to `surfacesClose`, so its tangential spring
//!   (and a plugin's cohesion history) survives and is reused if the pair
//!   touches again while still in the neighbour list. Most scenarios set
//!   `neigh_modify contact_distance_factor 1.01` ([`CONTACT_DISTANCE_FACTOR`]);
//!   at 1.0 a native engine that reset the spring differed from the cluster
//!   scenario by 5 % of the peak force at step 21, and
//!   `none_cluster_settle_springs_kept` runs it at 1.0. The stage decks
//!   keep 1.0. Walls reset their history on separation either way.
//! - In the set-up force pass of a `run` the history is not advanced, so a
//!   contact that exists at the start has ξ = 0 and takes the sticking
//!   branch: the full damping force -γ_t v_t is applied without the Coulomb
//!   cap for that one evaluation.

pub mod collision;
pub mod compare;
pub mod deck;
pub mod dump;
pub mod native;
pub mod scenarios;
pub mod spec_check;

use crate::engine::process::{self, Launch};
use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::dem::contact::sphere_cylinder::Cylinder;
use crate::dem::contact::sphere_plane::Plane;
use crate::dem::contact::sphere_triangle::Triangle;
use crate::dem::model::cohesion::{Cohesion, Hsf, Hvdw, Property, Sjkr2, Sjkr3, SjkrHys};
use crate::dem::particles::ParticleInit;
use crate::dem::system::AddedForce;
use crate::dem::{DemError, Vec3};

/// Most scenarios' `neigh_modify contact_distance_factor`: a pair that
/// separates starts afresh. The stage decks keep LIGGGHTS' default 1,
/// where it keeps its spring while listed; one cluster scenario runs at 1
/// too, and the native engine follows either
/// ([`crate::dem::System::contact_distance_factor`]).
pub const CONTACT_DISTANCE_FACTOR: f64 = 1.01;

/// Steps over which the forces are compared (the first 1 000).
pub const COMPARED_STEPS: u64 = 1000;

/// Target relative force difference against LIGGGHTS (relative to the
/// scenario's peak force).
pub const FORCE_TOLERANCE: f64 = 1e-9;

/// Errors of a cross-check run.
#[derive(Debug, thiserror::Error)]
pub enum CrosscheckError {
    #[error("scenario `{scenario}`: {source}")]
    Dem {
        scenario: String,
        #[source]
        source: DemError,
    },
    #[error("cannot write {}: {source}", path.display())]
    Write {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("cannot run LIGGGHTS `{}`: {source} (install it with liggghts/install.sh or pass --liggghts PATH)", program.display())]
    Spawn {
        program: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("LIGGGHTS failed on scenario `{scenario}` ({status}); see {}: {last_lines}", log.display())]
    Liggghts { scenario: String, status: String, log: PathBuf, last_lines: String },
    #[error("{}:{line}: {message}", path.display())]
    Dump { path: PathBuf, line: usize, message: String },
    #[error(
        "scenarios {} need the ft4cal plugin driver, and none was found ($FT4CAL_DRIVER, liggghts/build/liggghts-ft4, liggghts-ft4 on PATH): \
         build it with liggghts/build-plugins.sh (liggghts/install.sh does), give --plugin-driver PATH, or pass --spec-formulas to check \
         these models against the formulas of docs/contact-law.md alone, without LIGGGHTS",
        scenarios.join(", ")
    )]
    NoDriver { scenarios: Vec<String> },
    #[error("cannot render the deck of scenario `{scenario}`: {message}")]
    Template { scenario: String, message: String },
    #[error("scenario `{scenario}`: LIGGGHTS wrote {liggghts} steps and {atoms_l} atoms, the native run {native} steps and {atoms_n} atoms")]
    Mismatch { scenario: String, liggghts: usize, native: usize, atoms_l: usize, atoms_n: usize },
}

/// The cohesion model of a scenario, with its parameters (the same for
/// particle pairs and the particle–wall contacts).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CohesionChoice {
    None,
    Sjkr2(Sjkr2),
    Sjkr3(Sjkr3),
    SjkrHys(SjkrHys),
    Hvdw(Hvdw),
    Hsf(Hsf),
}

impl CohesionChoice {
    /// The model keyword (`none`, `sjkr2`, `sjkr3`, `sjkr_hys`, `hvdw`, `hsf`).
    pub fn name(&self) -> &'static str {
        use crate::dem::model::cohesion::NoCohesion;
        match self {
            CohesionChoice::None => NoCohesion::NAME,
            CohesionChoice::Sjkr2(_) => Sjkr2::NAME,
            CohesionChoice::Sjkr3(_) => Sjkr3::NAME,
            CohesionChoice::SjkrHys(_) => SjkrHys::NAME,
            CohesionChoice::Hvdw(_) => Hvdw::NAME,
            CohesionChoice::Hsf(_) => Hsf::NAME,
        }
    }

    /// LIGGGHTS `cohesion` keyword, if any.
    pub fn keyword(&self) -> Option<&'static str> {
        use crate::dem::model::cohesion::NoCohesion;
        match self {
            CohesionChoice::None => NoCohesion::LIGGGHTS_KEYWORD,
            CohesionChoice::Sjkr2(_) => Sjkr2::LIGGGHTS_KEYWORD,
            CohesionChoice::Sjkr3(_) => Sjkr3::LIGGGHTS_KEYWORD,
            CohesionChoice::SjkrHys(_) => SjkrHys::LIGGGHTS_KEYWORD,
            CohesionChoice::Hvdw(_) => Hvdw::LIGGGHTS_KEYWORD,
            CohesionChoice::Hsf(_) => Hsf::LIGGGHTS_KEYWORD,
        }
    }

    /// Is the model built into Debian's LIGGGHTS (no plugin needed)?
    pub fn is_stock(&self) -> bool {
        matches!(self, CohesionChoice::None | CohesionChoice::Sjkr2(_))
    }

    /// LIGGGHTS `tangential_reduce on`.
    pub fn tangential_reduce(&self) -> bool {
        match self {
            CohesionChoice::None => false,
            CohesionChoice::Sjkr2(m) => m.tangential_reduce(),
            CohesionChoice::Sjkr3(m) => m.tangential_reduce(),
            CohesionChoice::SjkrHys(m) => m.tangential_reduce(),
            CohesionChoice::Hvdw(m) => m.tangential_reduce(),
            CohesionChoice::Hsf(m) => m.tangential_reduce(),
        }
    }

    /// The same model with `tangential_reduce` set (no effect on `none`).
    pub fn with_tangential_reduce(self, on: bool) -> CohesionChoice {
        match self {
            CohesionChoice::None => self,
            CohesionChoice::Sjkr2(m) => CohesionChoice::Sjkr2(Sjkr2 { tangential_reduce: on, ..m }),
            CohesionChoice::Sjkr3(m) => CohesionChoice::Sjkr3(Sjkr3 { tangential_reduce: on, ..m }),
            CohesionChoice::SjkrHys(m) => CohesionChoice::SjkrHys(SjkrHys { tangential_reduce: on, ..m }),
            CohesionChoice::Hvdw(m) => CohesionChoice::Hvdw(Hvdw { tangential_reduce: on, ..m }),
            CohesionChoice::Hsf(m) => CohesionChoice::Hsf(Hsf { tangential_reduce: on, ..m }),
        }
    }

    /// The `fix property/global` values of the deck.
    pub fn properties(&self) -> Vec<Property> {
        match self {
            CohesionChoice::None => Vec::new(),
            CohesionChoice::Sjkr2(m) => m.liggghts_properties(),
            CohesionChoice::Sjkr3(m) => m.liggghts_properties(),
            CohesionChoice::SjkrHys(m) => m.liggghts_properties(),
            CohesionChoice::Hvdw(m) => m.liggghts_properties(),
            CohesionChoice::Hsf(m) => m.liggghts_properties(),
        }
    }
}

/// Material constants of one contact kind.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactMaterial {
    pub young_pa: f64,
    pub poisson: f64,
    pub restitution: f64,
    pub friction: f64,
}

/// A wall of a scenario.
#[derive(Debug, Clone, PartialEq)]
pub enum WallSpec {
    Plane(Plane),
    Cylinder(Cylinder),
    /// A triangle mesh (`mesh/surface`).
    Mesh(MeshWall),
}

/// A mesh wall: its triangles and how it turns.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshWall {
    pub triangles: Vec<Triangle>,
    /// Spin about the z axis through the origin [rad/s], counter-clockwise
    /// seen from above (`move/mesh rotate/variable`, after the integrator
    /// as in the stage decks); 0 for a static mesh.
    pub omega_rad_s: f64,
}

impl WallSpec {
    /// A static mesh of `triangles`.
    pub fn mesh(triangles: Vec<Triangle>) -> WallSpec {
        WallSpec::Mesh(MeshWall { triangles, omega_rad_s: 0.0 })
    }
}

/// One scripted scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// Contains the model keyword and the kind (impact, oblique, wall, cluster).
    pub name: String,
    /// What the scenario exercises, one line.
    pub about: &'static str,
    pub cohesion: CohesionChoice,
    /// Particle material (and particle–particle restitution and friction).
    pub particle: ContactMaterial,
    /// Wall material (and particle–wall restitution and friction).
    pub wall: ContactMaterial,
    pub particles: Vec<ParticleInit>,
    pub walls: Vec<WallSpec>,
    /// Gravitational acceleration [m/s²].
    pub gravity: Vec3,
    pub forces: Vec<AddedForce>,
    /// Time step [s] and number of steps.
    pub dt: f64,
    pub steps: u64,
    /// LIGGGHTS `limitForce on` (clamp tensile normal force to 0).
    pub limit_force: bool,
    /// `neigh_modify contact_distance_factor` ([`CONTACT_DISTANCE_FACTOR`] unless a scenario tests another).
    pub contact_distance_factor: f64,
}

impl Scenario {
    /// The models the scenario uses, e.g. `["hertz", "tangential_history", "sjkr2"]`.
    pub fn models(&self) -> Vec<String> {
        let mut m = vec!["hertz".to_string(), "tangential_history".to_string()];
        if self.cohesion.keyword().is_some() {
            m.push(self.cohesion.name().to_string());
        }
        m
    }
}

/// How a scenario was checked.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Reference {
    /// Against Debian's LIGGGHTS.
    Liggghts,
    /// Against LIGGGHTS with the ft4cal plugin driver.
    LiggghtsPlugins,
    /// The native cohesion force of each contact and step against the docs/contact-law.md#cohesion-models formulas.
    SpecFormulas,
}

/// The outcome of one scenario (one element of the JSON `scenarios` array).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ScenarioResult {
    pub name: String,
    pub models: Vec<String>,
    /// Steps compared.
    pub steps: u64,
    /// max over compared steps and particles of |F_native - F_ref| / max |F_ref|.
    pub max_rel_force_diff: f64,
    pub tolerance: f64,
    /// Why the tolerance is what it is, and what the reference was.
    pub tolerance_note: String,
    pub reference: Reference,
    pub passed: bool,
    /// Same measure for torques (0 when the reference has no torque).
    pub max_rel_torque_diff: f64,
    /// max |v_native - v_ref| / max |v_ref|.
    pub max_rel_velocity_diff: f64,
    /// max |x_native - x_ref| / smallest radius.
    pub max_rel_position_diff: f64,
    /// Peak force of the reference [N].
    pub peak_force_n: f64,
    /// For cohesive scenarios: max |F_coh,native - F_coh,spec| / peak force
    /// over every contact and step, the docs/contact-law.md#cohesion-models formulas evaluated
    /// independently (`null` for `none`).
    pub max_rel_cohesion_spec_diff: Option<f64>,
}

/// Where and with what to run LIGGGHTS.
#[derive(Debug, Clone)]
pub struct Options {
    /// Debian's `liggghts` executable.
    pub liggghts: PathBuf,
    /// The ft4cal plugin driver, for the plugin models' scenarios.
    pub plugin_driver: Option<PathBuf>,
    /// Check the plugin models against the formulas of docs/contact-law.md
    /// instead of LIGGGHTS with the driver. Only this chooses that check:
    /// without it a missing driver is an error, never a quiet downgrade.
    pub spec_formulas: bool,
    /// Working directory for decks and dumps.
    pub work_dir: PathBuf,
    /// Only scenarios whose name contains this string.
    pub filter: Option<String>,
}

/// Run every (selected) scenario; results in scenario order.
pub fn run_all(options: &Options) -> Result<Vec<ScenarioResult>, CrosscheckError> {
    let chosen: Vec<Scenario> = scenarios::all().into_iter().filter(|s| options.filter.as_deref().is_none_or(|f| s.name.contains(f))).collect();
    if options.plugin_driver.is_none() && !options.spec_formulas {
        let need: Vec<String> = chosen.iter().filter(|s| !s.cohesion.is_stock()).map(|s| s.name.clone()).collect();
        if !need.is_empty() {
            return Err(CrosscheckError::NoDriver { scenarios: need });
        }
    }
    chosen.iter().map(|s| run_one(s, options)).collect()
}

/// Run one scenario in both engines (or against the formulas of docs/contact-law.md) and compare.
pub fn run_one(s: &Scenario, options: &Options) -> Result<ScenarioResult, CrosscheckError> {
    let native = native::run(s).map_err(|source| CrosscheckError::Dem { scenario: s.name.clone(), source })?;
    let steps = s.steps.min(COMPARED_STEPS);
    let program = if s.cohesion.is_stock() {
        Some(options.liggghts.as_path())
    } else if options.spec_formulas {
        None
    } else {
        Some(options.plugin_driver.as_deref().ok_or_else(|| CrosscheckError::NoDriver { scenarios: vec![s.name.clone()] })?)
    };
    match program {
        Some(program) => {
            let reference = if s.cohesion.is_stock() { Reference::Liggghts } else { Reference::LiggghtsPlugins };
            let frames = run_liggghts(s, program, &options.work_dir)?;
            let path = options.work_dir.join(&s.name).join(deck::NATIVE_DUMP_FILE);
            crate::util::write_atomic(&path, dump::format(&native.frames).as_bytes()).map_err(|source| CrosscheckError::Write { path, source })?;
            let c = compare::frames(s, &native.frames, &frames, steps)?;
            Ok(result(s, steps, reference, c, liggghts_note(reference), spec_diff(s, &native, steps)))
        }
        None => {
            let c = spec_check::check(s, &native, steps);
            let spec = Some(c.max_rel_force_diff);
            Ok(result(s, steps, Reference::SpecFormulas, c, SPEC_NOTE.to_string(), spec))
        }
    }
}

fn spec_diff(s: &Scenario, native: &native::NativeRun, steps: u64) -> Option<f64> {
    (s.cohesion != CohesionChoice::None).then(|| spec_check::check(s, native, steps).max_rel_force_diff)
}

const SPEC_NOTE: &str = "1e-9 of the peak force; reference: docs/contact-law.md#cohesion-models formulas evaluated independently on every native \
contact and step (cohesion force only; Hertz, tangential history and integration are checked against LIGGGHTS by \
the none/sjkr2 scenarios). Chosen with --spec-formulas, so this scenario did not run in LIGGGHTS.";

fn liggghts_note(r: Reference) -> String {
    let which = match r {
        Reference::LiggghtsPlugins => "LIGGGHTS 3.8 with the ft4cal plugin driver",
        _ => "Debian's LIGGGHTS 3.8",
    };
    format!(
        "1e-9 of the peak force (the target); reference: {which}, dump custom at 17 significant digits every step; \
         differences come from summation order only"
    )
}

fn result(
    s: &Scenario,
    steps: u64,
    reference: Reference,
    c: compare::Comparison,
    note: String,
    spec: Option<f64>,
) -> ScenarioResult {
    let passed = c.max_rel_force_diff <= FORCE_TOLERANCE
        && c.max_rel_torque_diff <= FORCE_TOLERANCE
        && spec.is_none_or(|d| d <= FORCE_TOLERANCE);
    ScenarioResult {
        name: s.name.clone(),
        models: s.models(),
        steps,
        max_rel_force_diff: c.max_rel_force_diff,
        tolerance: FORCE_TOLERANCE,
        tolerance_note: note,
        reference,
        passed,
        max_rel_torque_diff: c.max_rel_torque_diff,
        max_rel_velocity_diff: c.max_rel_velocity_diff,
        max_rel_position_diff: c.max_rel_position_diff,
        peak_force_n: c.peak_force_n,
        max_rel_cohesion_spec_diff: spec,
    }
}

/// Wall-clock limit of one scenario's LIGGGHTS run (each takes well under a second).
const SCENARIO_TIMEOUT: std::time::Duration = std::time::Duration::from_secs(300);

/// Render the deck, run LIGGGHTS in `work/<scenario>/` through the one
/// launcher ([`crate::engine::process`]: time-out, process group), read its dump.
pub fn run_liggghts(s: &Scenario, program: &Path, work: &Path) -> Result<Vec<dump::Frame>, CrosscheckError> {
    let dir = work.join(&s.name);
    std::fs::create_dir_all(&dir).map_err(|source| CrosscheckError::Write { path: dir.clone(), source })?;
    let files = deck::render(s)?;
    for (name, text) in &files {
        let path = dir.join(name);
        crate::util::write_atomic(&path, text.as_bytes()).map_err(|source| CrosscheckError::Write { path, source })?;
    }
    let args = ["-in", deck::DECK_FILE, "-log", "log.lammps"].map(String::from).to_vec();
    let launch = Launch { program: program.to_path_buf(), mpirun: "mpirun".into(), ranks: 1, dir: dir.clone(), args, timeout: SCENARIO_TIMEOUT };
    let ended = process::run_to_end(&launch).map_err(|source| CrosscheckError::Spawn { program: program.to_path_buf(), source })?;
    if !ended.status.is_some_and(|s| s.success()) {
        let text = crate::parse::read_text(&ended.screen).unwrap_or_default();
        let last: Vec<&str> = text.lines().rev().take(3).collect();
        let status = if ended.timed_out { format!("killed after {:.0} s", ended.wall_s) } else { format!("{:?}", ended.status) };
        return Err(CrosscheckError::Liggghts {
            scenario: s.name.clone(),
            status,
            log: ended.log,
            last_lines: last.into_iter().rev().collect::<Vec<_>>().join(" | "),
        });
    }
    dump::read(&dir.join(deck::DUMP_FILE))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Without the driver and without `--spec-formulas` the plugin scenarios
    /// are refused before anything runs, each named; the stock ones still
    /// need no driver.
    #[test]
    fn a_missing_driver_is_refused_not_downgraded() {
        let options = |filter: &str| Options {
            liggghts: PathBuf::from("/nonexistent/liggghts"),
            plugin_driver: None,
            work_dir: std::env::temp_dir(),
            filter: Some(filter.into()),
            spec_formulas: false,
        };
        match run_all(&options("hvdw")) {
            Err(e @ CrosscheckError::NoDriver { .. }) => {
                let m = e.to_string();
                assert!(m.contains("hvdw_") && m.contains("--spec-formulas") && m.contains("build-plugins.sh"), "{m}");
            }
            other => panic!("expected NoDriver, got {other:?}"),
        }
        // A stock scenario goes on to LIGGGHTS (absent here, so it fails to spawn).
        assert!(matches!(run_all(&options("none_impact_pair_1ms")), Err(CrosscheckError::Spawn { .. })));
    }
}
