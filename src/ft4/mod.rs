//! The FT4 tests as simulated (`docs/ft4-procedures.md`): each test is one
//! type behind [`Ft4Test`] that knows its stages and decks, which series it
//! reads, its extraction, set-point checks, figures and typed details.
//! Every test starts from the one filled vessel ([`fill`]).
//!
//! Adding a test: one file here implementing [`Ft4Test`] (with its
//! template under `templates/`), a [`TestKind`] variant, and one line in
//! [`TESTS`] (plus its typed field in [`Details`] through
//! [`TestDetails::store`]).

pub mod compress;
pub mod condition;
pub mod fill;
pub mod series;
pub mod shear;
pub mod wallfric;

use crate::config::scene::{Ranks, Scene, TestKind};
use crate::deck::{DeckError, Manifest, Plan, Planner, Stage, StageKind, StageRanks};
use crate::engine::critical_path;
use crate::engine::{Details, Failure, SetPointSummary, StageOutcome};
use crate::report::figures::FigureError;
use crate::responses::{
    CompressTest, DEFAULT_SHEAR_BAND_DIAMETERS, ExtractOptions, QUASI_STATIC_INERTIAL_NUMBER, ResponseKey, ShearTest,
    SteadyStage, SteadyState, WallFrictionTest, inertial_number_of_rotation,
};
use series::ToolSeries;
use std::collections::BTreeMap;
use std::path::Path;

/// One FT4 test.
pub trait Ft4Test: Sync {
    fn kind(&self) -> TestKind;
    /// Add this test's stages (they start from the fill) and meshes.
    fn plan(&self, p: &mut Planner) -> Result<(), DeckError>;
    /// Responses, details and checks from the finished stages; `None` when
    /// a stage the test needs did not finish (its failure is on record).
    fn evaluate(&self, run: &FinishedRun) -> Option<Result<TestReport, Failure>>;
}

/// Every test, in report order.
pub static TESTS: [&dyn Ft4Test; 3] = [&shear::Shear, &compress::Compress, &wallfric::WallFriction];

/// The test of `kind`.
pub fn test(kind: TestKind) -> &'static dyn Ft4Test {
    *TESTS.iter().find(|t| t.kind() == kind).expect("every TestKind has a test in TESTS")
}

/// Stages, decks and meshes of `scene` for `tests` (default: the scene's):
/// the fill, then each test's stages, each stage on the MPI ranks and with
/// the priority its place on the critical path gives it within `jobs`
/// cores ([`crate::engine::critical_path`]).
pub fn plan(scene: &Scene, tests: Option<&[TestKind]>, ranks: Ranks, jobs: usize) -> Result<Plan, DeckError> {
    let mut tests = tests.map(<[TestKind]>::to_vec).unwrap_or_else(|| scene.tests.clone());
    tests.sort();
    tests.dedup();
    if tests.is_empty() {
        return Err(DeckError::Scene("no test requested".into()));
    }
    let first = plan_on(scene, &tests, StageRanks::all(ranks.least()))?;
    let tasks = tasks_of(&first.manifest);
    let schedule = match ranks {
        Ranks::Fixed(n) => critical_path::fixed(&tasks, jobs, n),
        Ranks::Auto => critical_path::plan(&tasks, jobs),
    };
    let mut plan = if schedule.ranks.iter().all(|&r| r == ranks.least()) {
        first
    } else {
        let per_stage = first.manifest.stages.iter().zip(&schedule.ranks).map(|(s, &r)| (s.name.clone(), r)).collect();
        plan_on(scene, &tests, StageRanks { default: ranks.least(), per_stage })?
    };
    for (st, p) in plan.manifest.stages.iter_mut().zip(&schedule.priority) {
        st.priority = *p;
    }
    Ok(plan)
}

/// The stages of a plan as [`critical_path`] tasks: each costs its
/// [`crate::deck::Stage::cost_steps`].
pub fn tasks_of(m: &Manifest) -> Vec<critical_path::Task> {
    let index = |name: &str| m.stages.iter().position(|s| s.name == name);
    m.stages
        .iter()
        .map(|s| critical_path::Task { depends_on: s.depends_on.as_deref().and_then(index), cost: s.cost_steps as f64 })
        .collect()
}

/// The plan of `tests` with each stage on the ranks `ranks` gives it.
fn plan_on(scene: &Scene, tests: &[TestKind], ranks: StageRanks) -> Result<Plan, DeckError> {
    let mut p = Planner::new(scene, tests.to_vec(), ranks)?;
    fill::plan(&mut p)?;
    condition::plan(&mut p)?;
    for &kind in tests {
        test(kind).plan(&mut p)?;
    }
    Ok(p.finish())
}

/// A test's typed details, stored under its own key of [`Details`].
#[derive(Debug, Clone, PartialEq)]
pub enum TestDetails {
    Shear(Box<ShearTest>),
    Compress(Box<CompressTest>),
    Wallfric(Box<WallFrictionTest>),
}

impl TestDetails {
    /// Put the details where `responses.json` has them (`details.shear`, …).
    pub fn store(self, d: &mut Details) {
        match self {
            TestDetails::Shear(t) => d.shear = Some(*t),
            TestDetails::Compress(t) => d.compress = Some(*t),
            TestDetails::Wallfric(t) => d.wallfric = Some(*t),
        }
    }
}

/// What one test found.
#[derive(Debug)]
pub struct TestReport {
    pub responses: Vec<(ResponseKey, f64)>,
    pub details: TestDetails,
    /// How well every controlled stage held its normal stress.
    pub set_points: Vec<SetPointSummary>,
    /// Inertial number per rotating stage.
    pub inertial_numbers: Vec<(String, f64)>,
    pub warnings: Vec<String>,
    /// Figures drawn beside `responses.json` (relative path, outcome).
    pub figures: Vec<(String, Result<(), FigureError>)>,
}

impl TestReport {
    /// A report with the test's responses and details, nothing else yet.
    pub fn new(responses: Vec<(ResponseKey, f64)>, details: TestDetails) -> TestReport {
        TestReport { responses, details, set_points: Vec::new(), inertial_numbers: Vec::new(), warnings: Vec::new(), figures: Vec::new() }
    }
}

/// The finished stages of one run, as the tests read them.
pub struct FinishedRun<'a> {
    pub scene: &'a Scene,
    pub manifest: &'a Manifest,
    pub outcomes: &'a BTreeMap<String, StageOutcome>,
    pub out_dir: &'a Path,
    /// Extraction criteria matching the decks ([`series::options`]).
    pub options: ExtractOptions,
}

impl FinishedRun<'_> {
    /// The stages of the plan of one kind, in plan order.
    pub fn stages(&self, kind: impl Fn(&StageKind) -> bool) -> Vec<&Stage> {
        self.manifest.stages.iter().filter(|s| kind(&s.kind)).collect()
    }

    /// The series of a stage that ran and passed its checks, with the
    /// radius of the tool it drove.
    pub fn series<'s>(&'s self, stage: &'s Stage) -> Option<ToolSeries<'s>> {
        let o = self.outcomes.get(&stage.name).filter(|o| o.is_ok())?;
        Some(ToolSeries {
            name: &stage.name,
            table: o.series.as_ref()?,
            radius_m: self.tool_radius_m(&stage.kind),
            torque_factor: crate::deck::tool_torque_factor(self.scene, drives_head(&stage.kind)),
        })
    }

    /// The extraction options for `stage`, with
    /// [`ExtractOptions::deck_accepted`] set when the stage ran and none of
    /// its hold loops reached its cap.
    pub fn options_for(&self, stage: &str) -> ExtractOptions {
        let ts = &self.manifest.timestep;
        let mut o = match self.manifest.stage(stage) {
            Some(s) if s.dt_fraction != ts.fraction => series::options_at(self.manifest, self.scene, s.dt_fraction * ts.rayleigh_s),
            _ => self.options,
        };
        o.deck_accepted = self.outcomes.get(stage).is_some_and(|s| s.is_ok() && s.capped_loops.is_empty());
        o
    }

    /// Did `stage` not run because its input failed?
    pub fn skipped(&self, stage: &str) -> bool {
        self.outcomes.get(stage).is_some_and(|o| o.report.status == crate::engine::StageStatus::Skipped)
    }

    /// Radius of the tool a stage kind drives [m]: the shear head, else the
    /// piston or wall-friction disc.
    pub fn tool_radius_m(&self, kind: &StageKind) -> f64 {
        if drives_head(kind) { self.manifest.geometry.head_radius_m } else { self.manifest.geometry.tool_radius_m }
    }

    /// I of a stage from the speed it ran at (the ω the series holds over
    /// its measurement window), the tool radius and its achieved σ.
    pub fn inertial_number(&self, omega_rad_s: Option<f64>, radius_m: f64, sigma_pa: f64) -> Option<f64> {
        let m = &self.scene.material;
        inertial_number_of_rotation(omega_rad_s?, radius_m, m.diameter_m, DEFAULT_SHEAR_BAND_DIAMETERS, sigma_pa, m.density_kg_m3).ok()
    }

    /// Draw figure `file` (a path relative to the run directory).
    pub fn figure(&self, file: &str, draw: impl FnOnce(&Path) -> Result<(), FigureError>) -> (String, Result<(), FigureError>) {
        (file.to_string(), draw(&self.out_dir.join(file)))
    }
}

/// Does a stage of this kind drive the shear head (else a flat disc)?
fn drives_head(kind: &StageKind) -> bool {
    matches!(kind, StageKind::ShearPre { .. } | StageKind::ShearYield { .. })
}

/// The warning for a steady window kept above its drift limit
/// ([`SteadyState::over_limit`]); `None` for one within it.
pub fn kept_window_warning(what: &str, s: &SteadyState) -> Option<String> {
    s.over_limit.then(|| {
        format!(
            "{what}: the printed samples drift by {:.3} of the reference over the steady window, above {:.3}; kept because the deck's window means held within its tolerance",
            s.relative_drift, s.criterion.max_relative_drift
        )
    })
}

/// The warnings of the kept windows of `stages` ([`kept_window_warning`]).
pub fn kept_window_warnings<'a>(stages: impl IntoIterator<Item = &'a SteadyStage>) -> Vec<String> {
    stages.into_iter().filter_map(|h| kept_window_warning(&h.stage, &h.steady)).collect()
}


/// Everything the tests found in one run.
#[derive(Debug, Default)]
pub struct Evaluation {
    pub responses: BTreeMap<ResponseKey, f64>,
    pub details: Details,
    pub failures: Vec<Failure>,
    pub warnings: Vec<String>,
}

/// Evaluate the prepared bed (a bed that does not fill the vessel fails
/// the run, and no test is evaluated on it), every test of the run's
/// manifest, then the checks common to all: figures listed (a figure that fails is a warning), set points
/// missed, inertial numbers above the quasi-static limit.
pub fn evaluate(run: &FinishedRun) -> Evaluation {
    let mut e = Evaluation::default();
    e.details.geometry = Some(run.manifest.geometry.clone());
    e.details.timestep = Some(run.manifest.timestep);
    match condition::bed(run) {
        Some(Ok(b)) => {
            e.responses.insert(ResponseKey::BulkDensity, b.bulk_density_kg_m3);
            e.details.bed = Some(b);
        }
        // A bed that does not fill the vessel: no test result means anything.
        Some(Err(f)) => {
            e.failures.push(f);
            return e;
        }
        None => {}
    }
    for &kind in &run.manifest.tests {
        match test(kind).evaluate(run) {
            None => {}
            Some(Err(f)) => e.failures.push(f),
            Some(Ok(r)) => {
                e.responses.extend(r.responses);
                e.details.set_points.extend(r.set_points);
                e.details.inertial_numbers.extend(r.inertial_numbers);
                e.warnings.extend(r.warnings);
                for (file, drawn) in r.figures {
                    match drawn {
                        Ok(()) => e.details.figures.push(file),
                        Err(err) => e.warnings.push(err.to_string()),
                    }
                }
                r.details.store(&mut e.details);
            }
        }
    }
    for s in e.details.set_points.iter().filter(|s| s.warning) {
        e.warnings.push(format!(
            "{}: normal stress {:.3} kPa is {:+.1} % off its set point {:.3} kPa",
            s.stage,
            s.mean_kpa,
            100.0 * s.relative_deviation,
            s.target_kpa
        ));
    }
    // At the limit within rounding is not above it: the tool speed bound
    // puts an approach exactly at it.
    for (stage, i) in e.details.inertial_numbers.iter().filter(|(_, i)| **i > QUASI_STATIC_INERTIAL_NUMBER * (1.0 + 1e-9)) {
        e.warnings.push(format!("{stage}: inertial number {i:.2e} above {QUASI_STATIC_INERTIAL_NUMBER:e} (not quasi-static)"));
    }
    e
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene(text: &str) -> Scene {
        Scene::parse(Path::new("s.toml"), text).unwrap()
    }

    /// `auto` on 2 cores: the fill and conditioning run alone, so the plan
    /// widens them to both cores (their decks' processor grids say so);
    /// the tests' stages run side by side on one rank each, pre-shear
    /// first (it unlocks the yield stages). On one core `auto` is every
    /// stage on one rank, the decks of `ranks = 1` exactly, so sweeps that
    /// give each point one core keep their decks.
    #[test]
    fn auto_ranks_widen_only_the_stages_that_run_alone() {
        let s = scene("");
        let p = plan(&s, None, Ranks::Auto, 2).unwrap();
        for (st, deck) in p.manifest.stages.iter().zip(&p.decks) {
            let wide = st.name == "fill" || st.name == "condition";
            assert_eq!(st.ranks, if wide { 2 } else { 1 }, "{}", st.name);
            assert!(deck.contains(if wide { "processors 2 1 1" } else { "processors 1 1 1" }), "{}", st.name);
        }
        assert_eq!(p.manifest.ranks, 2);
        let prio = |n: &str| p.manifest.stage(n).unwrap().priority;
        assert!(prio("shear_pre") > prio("wallfric") && prio("shear_pre") > prio("compress"));
        let one = plan(&s, None, Ranks::Auto, 1).unwrap();
        assert_eq!(one.manifest.deck_hash, plan(&s, None, Ranks::Fixed(1), 1).unwrap().manifest.deck_hash);
        assert!(one.manifest.stages.iter().all(|st| st.ranks == 1));
        // Fixed ranks stay fixed whatever the budget.
        assert!(plan(&s, None, Ranks::Fixed(2), 4).unwrap().manifest.stages.iter().all(|st| st.ranks == 2));
    }

    #[test]
    fn every_test_kind_has_one_test() {
        for kind in TestKind::ALL {
            assert_eq!(test(kind).kind(), kind);
        }
        assert_eq!(TESTS.len(), TestKind::ALL.len());
    }

    #[test]
    fn a_scene_renders_only_the_stages_it_needs() {
        let s = scene("tests = [\"compress\"]\n");
        let p = plan(&s, None, Ranks::Fixed(1), 1).unwrap();
        let names: Vec<_> = p.manifest.stages.iter().map(|s| s.name.as_str()).collect();
        assert_eq!(names, ["fill", "condition", "compress"]);
        assert_eq!(p.manifest.meshes.len(), 2, "blade and piston");
        assert!(!p.decks.iter().any(|d| d.contains("dump ")), "no dumps unless asked");
        let all = plan(&scene(""), None, Ranks::Fixed(2), 1).unwrap();
        let n_yield = all.manifest.stages.iter().filter(|s| s.name.starts_with("shear_yield_")).count();
        assert_eq!(n_yield, 5);
        assert!(all.decks[0].contains("processors 2 1 1"));
        // compress and wallfric share the one disc mesh
        let files: Vec<_> = all.manifest.meshes.iter().map(|m| m.file.as_str()).collect();
        assert_eq!(files, ["blade.stl", "head.stl", "disc.stl"]);
        // every yield deck reads the one pre-shear restart
        for (st, d) in all.manifest.stages.iter().zip(&all.decks) {
            if st.name.starts_with("shear_yield") {
                assert!(d.contains("read_restart ../shear_pre/preshear.restart"));
                assert_eq!(st.depends_on.as_deref(), Some("shear_pre"));
            }
        }
    }

    /// Conditioning on: fill (no split) → condition (split) → every test;
    /// off: the fill splits and the tests start from it.
    #[test]
    fn tests_start_from_the_conditioned_vessel_or_the_split_fill() {
        let on = plan(&scene("[conditioning]\ncycles = 2\n"), None, Ranks::Fixed(1), 1).unwrap();
        let names: Vec<_> = on.manifest.stages.iter().map(|s| s.name.as_str()).collect();
        assert_eq!(&names[..3], ["fill", "condition", "shear_pre"]);
        for (st, deck) in on.manifest.stages.iter().zip(&on.decks) {
            match st.name.as_str() {
                "fill" => assert!(!deck.contains("delete_atoms"), "no split before conditioning"),
                "condition" => {
                    assert!(deck.contains("delete_atoms group proud") && deck.matches("# cycle ").count() == 2, "{deck}");
                    assert_eq!(st.depends_on.as_deref(), Some("fill"));
                }
                "shear_pre" | "compress" | "wallfric" => {
                    assert_eq!(st.depends_on.as_deref(), Some("condition"), "{}", st.name);
                    assert!(deck.contains("read_restart ../condition/condition.restart"), "{}", st.name);
                }
                _ => {}
            }
        }
        assert!(on.manifest.meshes.iter().any(|m| m.file == "blade.stl"));
        let off = plan(&scene("[conditioning]\ncycles = 0\nsplit = \"centre\"\n"), None, Ranks::Fixed(1), 1).unwrap();
        assert!(off.manifest.stages.iter().all(|s| s.name != "condition"));
        assert!(off.decks[0].contains("delete_atoms region above"), "the fill splits (centre rule)");
        assert!(off.decks[1].contains("read_restart ../fill/fill.restart"));
        assert!(off.manifest.meshes.iter().all(|m| m.file != "blade.stl"));
    }

    /// The tool speed bound by hand: smoke vessel height H, d = 200 µm,
    /// ρ = 1540 kg/m³, σ = 500 Pa → v = 1e-3·H·√(500/1540)/2e-4; it never
    /// exceeds the approach speed (0.05 m/s).
    #[test]
    fn tools_load_the_bed_quasi_statically() {
        let s = scene("");
        let p = crate::deck::Planner::new(&s, vec![TestKind::Compress], StageRanks::all(1)).unwrap();
        let h = p.geometry.vessel_height_m;
        let v = 1e-3 * h * (500.0f64 / 1540.0).sqrt() / 200e-6;
        assert!((p.tool_speed_m_s(500.0) / v - 1.0).abs() < 1e-12, "{} vs {v}", p.tool_speed_m_s(500.0));
        assert_eq!(p.tool_speed_m_s(1e12), 0.05);
        let deck = &plan(&s, Some(&[TestKind::Compress]), Ranks::Fixed(1), 1).unwrap().decks[2];
        assert!(deck.contains(&format!("variable vmax equal {v}")), "{deck}");
    }

    /// The loading allowance by hand: a hold that loads to σ may also run
    /// ⌈f·H/(v·w·Δt)⌉ windows, the tool's travel over f = 0.5 of the vessel
    /// height at its speed bound v (w = 2000 steps, Δt the stage kind's time
    /// step, set apart per kind here), beyond `max_windows` (30). While v is
    /// below the approach speed, v = 1e-3·H·√(σ/ρ)/d, so the count is
    /// f·d/(1e-3·√(σ/ρ)·w·Δt). The compression steps and the two
    /// consolidations run to those caps, the wall-friction steps (unloading)
    /// to 30; the bounds count them, the critical path's costs do not;
    /// `loading_travel_fraction = 0` gives the plain caps.
    #[test]
    fn loading_holds_may_run_the_windows_of_their_travel() {
        let kinds = "[numerics.stage_dt_fraction]\ncompress = 0.15\nshear_pre = 0.1\nwallfric = 0.25\n";
        let s = scene(kinds);
        let p = crate::deck::Planner::new(&s, TestKind::ALL.to_vec(), StageRanks::all(1)).unwrap();
        let rayleigh = p.timestep.rayleigh_s;
        let cap = |sigma: f64, fraction: f64| {
            let v = 1e-3 * p.geometry.vessel_height_m * (sigma / 1540.0f64).sqrt() / 200e-6;
            assert!(v < 0.05, "σ = {sigma}: the hand formula holds below the approach speed");
            30 + (0.5 * p.geometry.vessel_height_m / (v * 2000.0 * fraction * rayleigh)).ceil() as u64
        };
        let planned = plan(&s, None, Ranks::Fixed(1), 1).unwrap();
        let deck = |stage: &str| &planned.decks[planned.manifest.stages.iter().position(|st| st.name == stage).unwrap()];
        let stage = |name: &str| planned.manifest.stage(name).unwrap();
        let loops = |text: &str, label: &str, n: u64| assert!(text.contains(&format!("variable n_{label} loop {n}\n")), "{label}: {n}\n{text}");
        let steps = &s.compress.steps_pa;
        let caps: Vec<u64> = steps.iter().map(|&sigma| cap(sigma, 0.15)).collect();
        for (k, c) in caps.iter().enumerate() {
            loops(deck("compress"), &format!("step{}", k + 1), *c);
        }
        assert_eq!(stage("compress").max_steps, caps.iter().map(|c| (c + 1) * 2000).sum::<u64>());
        assert_eq!(stage("compress").cost_steps, steps.len() as u64 * 31 * 2000);
        let pre = cap(s.shear.pre_shear_pa, 0.1);
        loops(deck("shear_pre"), "consolidate", pre);
        assert_eq!(stage("shear_pre").max_steps - stage("shear_pre").cost_steps, (pre - 30) * 2000);
        let wall = cap(s.wallfric.consolidation_pa, 0.25);
        loops(deck("wallfric"), "consolidate", wall);
        for k in 1..=s.wallfric.steps_pa.len() {
            loops(deck("wallfric"), &format!("step{k}"), 30);
        }
        assert_eq!(stage("wallfric").max_steps - stage("wallfric").cost_steps, (wall - 30) * 2000);
        assert!(caps.iter().chain([&pre, &wall]).all(|&c| c > 30) && pre != wall, "{caps:?} {pre} {wall}");
        let plain = plan(&scene(&format!("{kinds}[numerics]\nloading_travel_fraction = 0\n")), None, Ranks::Fixed(1), 1).unwrap();
        assert!(plain.manifest.stages.iter().all(|st| st.max_steps == st.cost_steps));
        let e = Scene::parse(Path::new("s.toml"), "[numerics]\nloading_travel_fraction = 1.5\n").unwrap_err().to_string();
        assert!(e.contains("numerics.loading_travel_fraction") && e.contains("[0, 1]"), "{e}");
    }

    #[test]
    fn cohesion_lines_come_from_the_model_table() {
        let p = plan(&scene("[cohesion]\nmodel = \"hsf\"\nbond_number = 100\nmax_bond_number = 400\n"), None, Ranks::Fixed(1), 1).unwrap();
        let fill = &p.decks[0];
        assert!(fill.contains("pair_style gran model hertz tangential history cohesion hsf"));
        assert!(fill.contains("property/global initialBondNumber peratomtypepair 3 1e2"));
        assert!(fill.contains("property/global maximumBondNumber peratomtypepair 3 4e2"));
        assert!(p.manifest.needs_plugin);
    }

    #[test]
    fn unrendered_tera_syntax_never_reaches_a_deck() {
        let p = plan(&scene("[numerics]\ndumps = true\n"), None, Ranks::Fixed(1), 1).unwrap();
        for d in &p.decks {
            assert!(!d.contains("{{") && !d.contains("{%"), "{d}");
            assert!(d.contains("dump d all custom"));
        }
    }
}
