//! Time-step limits found by sweep (`ft4cal stability`,
//! `docs/numerics.md#time-step-limits`).
//!
//! The scene at its own time step, with `reference_seeds` seeds, is the
//! reference: its mean per response and its seed scatter. For each stage
//! type asked for, the time step of that stage type alone
//! (`numerics.stage_dt_fraction`) is raised through the fractions of the
//! Rayleigh time given, on the reference's first seed; every other stage
//! is the reference's own (its folders are copied so the run reuses them),
//! so a difference comes from the swept stage only. Each fraction is
//! - `unstable`: the engine failed on the swept stage or one after it
//!   (lost atoms, NaN, an engine error, a time-out); the sweep of that
//!   stage stops there;
//! - `drift`: the engine ran every stage, but a response it decides left
//!   the reference's noise band, |x − mean| > max(2·SD, tolerance·|mean|),
//!   or could not be derived at all (an extraction failure, e.g. a τ that
//!   never held steady: the response is off, the integration is not);
//! - `ok`.
//!
//! The stable limit is the largest fraction below the first unstable one;
//! the accurate limit the largest fraction up to which every fraction is
//! `ok`. Layout: `DIR/reference-seed<k>/`, `DIR/<stage>/dt=<f>/`,
//! `DIR/stability.json`, `DIR/stability-<stage>.svg`.

use crate::config::scene::{Scene, TestKind};
use crate::engine::{Failure, FailureKind, RunOptions, Runner};
use crate::pipeline::run_scene;
use crate::responses::ResponseKey;
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::Path;

/// A stage type whose time step is swept.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SweptStage {
    Fill,
    Condition,
    ShearPre,
    Compress,
    Wallfric,
}

impl std::str::FromStr for SweptStage {
    type Err = String;
    fn from_str(s: &str) -> Result<SweptStage, String> {
        SweptStage::ALL.into_iter().find(|k| k.as_str() == s).ok_or_else(|| {
            format!("unknown stage `{s}`; accepted: {}", SweptStage::ALL.map(SweptStage::as_str).join(", "))
        })
    }
}

impl SweptStage {
    pub const ALL: [SweptStage; 5] = [SweptStage::Fill, SweptStage::Condition, SweptStage::ShearPre, SweptStage::Compress, SweptStage::Wallfric];

    pub fn as_str(self) -> &'static str {
        match self {
            SweptStage::Fill => "fill",
            SweptStage::Condition => "condition",
            SweptStage::ShearPre => "shear_pre",
            SweptStage::Compress => "compress",
            SweptStage::Wallfric => "wallfric",
        }
    }

    /// The stage kinds (`numerics.stage_dt_fraction` keys) it sets: the
    /// pre-shear sweep takes the yield stages, which run the same head, along.
    fn kinds(self) -> &'static [&'static str] {
        match self {
            SweptStage::ShearPre => &["shear_pre", "shear_yield"],
            SweptStage::Fill => &["fill"],
            SweptStage::Condition => &["condition"],
            SweptStage::Compress => &["compress"],
            SweptStage::Wallfric => &["wallfric"],
        }
    }

    /// The test whose run exercises it.
    fn test(self) -> TestKind {
        match self {
            SweptStage::ShearPre => TestKind::Shear,
            SweptStage::Wallfric => TestKind::Wallfric,
            SweptStage::Fill | SweptStage::Condition | SweptStage::Compress => TestKind::Compress,
        }
    }

    /// The responses that judge it: those of its test, and for the
    /// preparation the bed's density besides.
    fn responses(self) -> &'static [ResponseKey] {
        match self {
            SweptStage::ShearPre => &[ResponseKey::PreShearStress, ResponseKey::YieldSlope, ResponseKey::YieldIntercept],
            SweptStage::Compress => &[ResponseKey::Compressibility],
            SweptStage::Wallfric => &[ResponseKey::WallFrictionAngle],
            SweptStage::Fill | SweptStage::Condition => &[ResponseKey::BulkDensity, ResponseKey::Compressibility],
        }
    }
}

/// What `ft4cal stability` sweeps.
#[derive(Debug, Clone)]
pub struct StabilityOptions {
    pub stages: Vec<SweptStage>,
    /// Time-step fractions of the Rayleigh time, raised in this order.
    pub fractions: Vec<f64>,
    /// Seeds of the reference (its noise band; 1 = the tolerance alone).
    pub reference_seeds: usize,
    /// Smallest half-width of the noise band, relative to the reference mean.
    pub tolerance: f64,
}

/// How one fraction of one stage went.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FractionStatus {
    Ok,
    Drift,
    Unstable,
}

impl FractionStatus {
    /// The verdict on a run with `failures` whose judged responses did
    /// (`drift`) or did not leave the noise band: an engine failure of any
    /// stage (the swept one, or one after it that its blow-up broke) is
    /// `Unstable`; responses that could not be derived from stages that all
    /// ran are `Drift`.
    pub fn of(failures: &[Failure], drift: bool) -> FractionStatus {
        if failures.iter().any(|f| f.kind != FailureKind::Extraction) {
            FractionStatus::Unstable
        } else if drift || !failures.is_empty() {
            FractionStatus::Drift
        } else {
            FractionStatus::Ok
        }
    }
}

/// The reference: mean and seed standard deviation per response.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Reference {
    pub dt_fraction: f64,
    pub seeds: Vec<u64>,
    pub mean: BTreeMap<ResponseKey, f64>,
    /// Sample standard deviation over the seeds (0 with one seed).
    pub sd: BTreeMap<ResponseKey, f64>,
}

impl Reference {
    /// From the responses of each seed's run.
    fn of(dt_fraction: f64, seeds: Vec<u64>, runs: &[&BTreeMap<ResponseKey, f64>]) -> Reference {
        let (mut mean, mut sd) = (BTreeMap::new(), BTreeMap::new());
        for k in ResponseKey::ALL {
            let v: Vec<f64> = runs.iter().filter_map(|r| r.get(&k).copied()).collect();
            if v.len() == runs.len() && !v.is_empty() {
                mean.insert(k, crate::responses::stats::mean(&v));
                sd.insert(k, crate::responses::stats::std_dev(&v));
            }
        }
        Reference { dt_fraction, seeds, mean, sd }
    }

    /// Half-width of the noise band of `k`, relative to its mean.
    pub fn band(&self, k: ResponseKey, tolerance: f64) -> Option<f64> {
        let m = self.mean.get(&k)?.abs();
        (m > 0.0).then(|| (2.0 * self.sd[&k] / m).max(tolerance))
    }
}

/// One stage type's sweep (an element of `stability.json` → `stages`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StageStability {
    pub stage: SweptStage,
    pub dt_fractions: Vec<f64>,
    pub status: Vec<FractionStatus>,
    /// Deepest overlap of the swept stages / d_min per fraction (`null`: none).
    pub max_overlap_d: Vec<Option<f64>>,
    /// (x − reference mean)/|reference mean| per judged response and fraction.
    pub response_error: BTreeMap<ResponseKey, Vec<Option<f64>>>,
    /// The noise band's half-width per judged response (relative).
    pub noise_band: BTreeMap<ResponseKey, f64>,
    /// Why each unstable fraction failed.
    pub failures: Vec<Option<String>>,
    /// Largest fraction below the first unstable one (`null`: the first one was).
    pub stable_limit: Option<f64>,
    /// Largest fraction up to which every fraction is `ok`.
    pub accurate_limit: Option<f64>,
    /// The scene's own fraction for this stage.
    pub scene_fraction: f64,
    /// 1 − scene_fraction/accurate_limit: the share of the stage's steps a
    /// time step at the accurate limit saves (negative: the scene's is above it).
    pub cost_saved: Option<f64>,
}

impl StageStability {
    /// The largest |relative error| of the judged responses at fraction `i`.
    pub fn max_error(&self, i: usize) -> Option<f64> {
        self.response_error.values().filter_map(|v| v[i]).map(f64::abs).reduce(f64::max)
    }
}

/// `stability.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Stability {
    pub scene: String,
    pub tolerance: f64,
    pub reference: Reference,
    pub stages: Vec<StageStability>,
}

/// Why the sweep stopped.
pub type StabilityError = super::ScenesError;

/// Copy the finished stage folders of `from` that `to` will reuse (every
/// stage whose kind is not swept), so only the swept stages run again.
fn seed_reused_stages(from: &Path, to: &Path, swept: &[&str], plan: &crate::deck::Plan) -> Result<(), StabilityError> {
    for st in &plan.manifest.stages {
        if swept.contains(&st.kind.as_str()) {
            continue;
        }
        let (src, dst) = (from.join(&st.name), to.join(&st.name));
        if !src.join(crate::engine::reuse::STAGE_STAMP).is_file() || dst.exists() {
            continue;
        }
        std::fs::create_dir_all(&dst).map_err(|source| StabilityError::Io { path: dst.clone(), source })?;
        for e in std::fs::read_dir(&src).map_err(|source| StabilityError::Io { path: src.clone(), source })?.flatten() {
            let target = dst.join(e.file_name());
            std::fs::copy(e.path(), &target).map_err(|source| StabilityError::Io { path: target.clone(), source })?;
        }
    }
    Ok(())
}

/// Run the reference and the sweeps into `out_dir` and write
/// `stability.json` and one figure per stage there.
pub fn run(scene: &Scene, o: &StabilityOptions, runner: Runner, opts: &RunOptions, out_dir: &Path) -> Result<Stability, StabilityError> {
    if o.stages.is_empty() || o.fractions.is_empty() || o.reference_seeds == 0 {
        return Err(StabilityError::Request("stability needs at least one stage, one fraction and one reference seed".into()));
    }
    if let Some(f) = o.fractions.iter().find(|f| !(f.is_finite() && **f > 0.0)) {
        return Err(StabilityError::Request(format!("--fractions: {f} is not a positive number")));
    }
    let mut tests: Vec<TestKind> = o.stages.iter().map(|s| s.test()).collect();
    tests.sort();
    tests.dedup();
    // The reference runs every swept test, each fraction's run one test:
    // other stage graphs, which `auto` would give other ranks. Fixed ranks
    // keep the reference's stages reusable and the errors those of dt alone.
    let opts = &RunOptions { ranks: Some(crate::config::scene::Ranks::Fixed(opts.ranks_for(scene).least())), ..opts.clone() };
    let ref_opts = RunOptions { tests: Some(tests), ..opts.clone() };
    let seeds: Vec<u64> = (0..o.reference_seeds as u64).map(|k| scene.seed + k).collect();
    let progress = crate::progress::Progress::new(opts.progress, "stability", "runs", 0, &vec![1.0; seeds.len() + o.stages.len() * o.fractions.len()], 1);
    let mut refs = Vec::new();
    for &seed in &seeds {
        let label = format!("reference-seed{seed}");
        let s = Scene { seed, ..scene.clone() };
        let t0 = std::time::Instant::now();
        let out = run_scene(&s, runner, &RunOptions { progress: crate::progress::ProgressMode::Quiet, ..ref_opts.clone() }, &out_dir.join(&label))
            .map_err(|source| StabilityError::Engine { label: label.clone(), source })?;
        progress.finished(&format!("{label}: {}", out.status.as_str()), 1.0, t0.elapsed().as_secs_f64(), out.is_complete());
        if !out.is_complete() {
            let why: Vec<String> = out.failures.iter().map(|f| format!("{}: {}", f.stage, f.message)).collect();
            return Err(StabilityError::ReferenceFailed(format!("seed {seed}: {}", why.join("; "))));
        }
        refs.push(out);
    }
    let responses: Vec<&BTreeMap<ResponseKey, f64>> = refs.iter().map(|r| &r.responses).collect();
    let reference = Reference::of(scene.numerics.dt_fraction, seeds.clone(), &responses);
    let first_ref = out_dir.join(format!("reference-seed{}", seeds[0]));
    let mut stages = Vec::new();
    for &st in &o.stages {
        let kinds = st.kinds();
        let scene_fraction = scene.numerics.dt_fraction_of(kinds[0]);
        let mut r = StageStability {
            stage: st,
            dt_fractions: Vec::new(),
            status: Vec::new(),
            max_overlap_d: Vec::new(),
            response_error: st.responses().iter().map(|k| (*k, Vec::new())).collect(),
            noise_band: st.responses().iter().filter_map(|k| Some((*k, reference.band(*k, o.tolerance)?))).collect(),
            failures: Vec::new(),
            stable_limit: None,
            accurate_limit: None,
            scene_fraction,
            cost_saved: None,
        };
        let run_opts = RunOptions { tests: Some(vec![st.test()]), progress: crate::progress::ProgressMode::Quiet, ..opts.clone() };
        for &f in &o.fractions {
            let mut s = Scene { seed: seeds[0], ..scene.clone() };
            s.numerics.max_dt_fraction = s.numerics.max_dt_fraction.max(f);
            s.numerics.check_dt_limits = false;
            for k in kinds {
                s.numerics.stage_dt_fraction.insert(k.to_string(), f);
            }
            let label = format!("{}/dt={f}", st.as_str());
            let dir = out_dir.join(&label);
            let plan = run_opts.plan_for(&s, runner)
                .map_err(|e| StabilityError::Engine { label: label.clone(), source: e.into() })?;
            seed_reused_stages(&first_ref, &dir, kinds, &plan)?;
            let t0 = std::time::Instant::now();
            let out = run_scene(&s, runner, &run_opts, &dir).map_err(|source| StabilityError::Engine { label: label.clone(), source })?;
            let swept = |name: &str| plan.manifest.stage(name).is_some_and(|x| kinds.contains(&x.kind.as_str()));
            let overlap = out.stages.iter().filter(|x| swept(&x.name)).filter_map(|x| Some(x.figures.as_ref()?.max_overlap_d)).reduce(f64::max);
            let mut drift = false;
            for (k, errs) in r.response_error.iter_mut() {
                let e = match (out.responses.get(k), reference.mean.get(k)) {
                    (Some(x), Some(m)) if *m != 0.0 => Some((x - m) / m.abs()),
                    _ => None,
                };
                drift |= matches!((e, r.noise_band.get(k)), (Some(e), Some(b)) if e.abs() > *b);
                errs.push(e);
            }
            let status = FractionStatus::of(&out.failures, drift);
            progress.finished(&format!("{label}: {status:?}"), 1.0, t0.elapsed().as_secs_f64(), status != FractionStatus::Unstable);
            r.dt_fractions.push(f);
            r.status.push(status);
            r.max_overlap_d.push(overlap);
            r.failures.push(out.failures.first().map(|x| format!("{}: {} {}", x.stage, x.kind, x.message)));
            if status == FractionStatus::Unstable {
                break;
            }
        }
        r.stable_limit = r.dt_fractions.iter().zip(&r.status).take_while(|(_, s)| **s != FractionStatus::Unstable).map(|(f, _)| *f).last();
        r.accurate_limit = r.dt_fractions.iter().zip(&r.status).take_while(|(_, s)| **s == FractionStatus::Ok).map(|(f, _)| *f).last();
        r.cost_saved = r.accurate_limit.map(|a| 1.0 - scene_fraction / a);
        stages.push(r);
    }
    progress.finish();
    let result = Stability { scene: scene.name.clone(), tolerance: o.tolerance, reference, stages };
    write_outputs(out_dir, &result)?;
    Ok(result)
}

/// `stability.json` and `stability-<stage>.svg`, each written atomically.
fn write_outputs(out_dir: &Path, s: &Stability) -> Result<(), StabilityError> {
    let p = out_dir.join("stability.json");
    let json = serde_json::to_string_pretty(s).expect("stability serializes");
    crate::util::write_atomic(&p, json.as_bytes()).map_err(|source| StabilityError::Io { path: p.clone(), source })?;
    for st in &s.stages {
        let p = out_dir.join(format!("stability-{}.svg", st.stage.as_str()));
        let rows: Vec<crate::report::run_figures::StabilityPoint> = st
            .dt_fractions
            .iter()
            .enumerate()
            .map(|(i, f)| crate::report::run_figures::StabilityPoint {
                fraction: *f,
                max_error: st.max_error(i),
                max_overlap_d: st.max_overlap_d[i],
                unstable: st.status[i] == FractionStatus::Unstable,
            })
            .collect();
        let band = st.noise_band.values().copied().reduce(f64::min);
        crate::report::run_figures::stability(&p, st.stage.as_str(), &rows, band)
            .map_err(|e| StabilityError::Io { path: p.clone(), source: std::io::Error::other(e.to_string()) })?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A τ that never held steady is a response off, not a blow-up: the
    /// sweep goes on; lost atoms anywhere stop it. (Measured: the smoke
    /// scene at E = 100 MPa failed its pre-shear's steadiness at 0.8 t_R
    /// with every overlap below 2 % of d: `validation/stability/second-e/`.)
    #[test]
    fn an_extraction_failure_is_drift_and_an_engine_failure_is_unstable() {
        let extraction = Failure::extraction("shear", "no steady window".into());
        let lost = Failure { kind: FailureKind::LostAtoms, ..Failure::extraction("shear_pre", "Lost atoms".into()) };
        assert_eq!(FractionStatus::of(&[], false), FractionStatus::Ok);
        assert_eq!(FractionStatus::of(&[], true), FractionStatus::Drift);
        assert_eq!(FractionStatus::of(std::slice::from_ref(&extraction), false), FractionStatus::Drift);
        assert_eq!(FractionStatus::of(&[extraction, lost.clone()], false), FractionStatus::Unstable);
        assert_eq!(FractionStatus::of(&[lost], false), FractionStatus::Unstable);
    }

    /// Hand values: three seeds 1.0, 1.2, 1.4 → mean 1.2, SD 0.2, band
    /// max(2·0.2/1.2, 0.05) = 1/3; one seed → the tolerance.
    #[test]
    fn the_noise_band_is_twice_the_seed_scatter_or_the_tolerance() {
        let run = |v: f64| BTreeMap::from([(ResponseKey::Compressibility, v)]);
        let (a, b, c) = (run(1.0), run(1.2), run(1.4));
        let r = Reference::of(0.2, vec![1, 2, 3], &[&a, &b, &c]);
        approx::assert_relative_eq!(r.mean[&ResponseKey::Compressibility], 1.2, max_relative = 1e-12);
        approx::assert_relative_eq!(r.sd[&ResponseKey::Compressibility], 0.2, max_relative = 1e-12);
        approx::assert_relative_eq!(r.band(ResponseKey::Compressibility, 0.05).unwrap(), 1.0 / 3.0, max_relative = 1e-12);
        let d = run(2.0);
        let one = Reference::of(0.2, vec![1], &[&d]);
        assert_eq!(one.band(ResponseKey::Compressibility, 0.05), Some(0.05));
        assert_eq!(one.band(ResponseKey::PreShearStress, 0.05), None);
    }

    #[test]
    fn stage_names_parse_and_bad_ones_say_what_is_accepted() {
        assert_eq!("shear_pre".parse::<SweptStage>(), Ok(SweptStage::ShearPre));
        let e = "shear".parse::<SweptStage>().unwrap_err();
        assert!(e.contains("fill, condition, shear_pre, compress, wallfric"), "{e}");
    }
}
