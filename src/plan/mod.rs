//! `ft4cal plan`: measure a scene's seed scatter at two (or more) bed sizes,
//! fit scatter ∝ N^(−1/2) ([`scatter`]), and print the particles × seeds
//! that reach each requested coefficient of variation with their cost in
//! core-hours (docs/doe.md#precision-planner).
//!
//! Layout: `DIR/runs/n<particles>-s<seed>/` (one engine output directory per
//! run; stage reuse makes a rerun resume), `DIR/plan.json`, `DIR/plan.svg`.
//!
//! Cost: the atom-steps of one run are fitted as c·N^q over the measured
//! sizes and divided by the measured atom-steps per core-second (Σ atoms ×
//! steps / Σ stage wall time × ranks over the finished runs).

pub mod scatter;

use crate::config::scene::Scene;
use crate::engine::{RunOptions, RunOutput, RunStatus, Runner};
use crate::responses::ResponseKey;
use scatter::{PowerLaw, ScatterLaw, SizeScatter};
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::Path;

/// A requested precision: the CV of a response's mean over seeds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CvTarget {
    pub key: ResponseKey,
    pub cv: f64,
}

impl std::str::FromStr for CvTarget {
    type Err = String;

    /// `KEY=FRACTION`, e.g. `pre_shear_stress=0.03` (3 %).
    fn from_str(s: &str) -> Result<CvTarget, String> {
        let (key, cv) = crate::doe::inversion::key_value(s, "KEY=FRACTION, e.g. pre_shear_stress=0.03 for 3 %", "a CV")?;
        if cv <= 0.0 || cv >= 1.0 {
            return Err(format!("`{s}`: the CV is a fraction between 0 and 1 (0.03 for 3 %)"));
        }
        Ok(CvTarget { key, cv })
    }
}

/// What to measure and what to reach.
#[derive(Debug, Clone)]
pub struct PlanRequest {
    /// Bed sizes (the scene's `particles`), at least two, distinct.
    pub sizes: Vec<usize>,
    /// Seeds per size (at least two): the scene's seed and the next ones.
    pub seeds: usize,
    pub targets: Vec<CvTarget>,
    /// The options table runs from 1 to this many seeds.
    pub max_seeds: usize,
}

/// Rounding of planned bed sizes (particles).
pub const ROUND_PARTICLES: usize = 100;

/// An option is flagged as extrapolated beyond this factor of the measured sizes.
pub const EXTRAPOLATION_FACTOR: f64 = 4.0;

/// One measured run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlanRun {
    /// The scene's `particles`.
    pub particles: usize,
    pub seed: u64,
    pub status: RunStatus,
    /// Particles in the tested bed (after the split).
    pub bed_particles: u64,
    /// Σ stage wall time × ranks \[core-s\].
    pub core_seconds: f64,
    /// Σ atoms × steps over the stages.
    pub atom_steps: f64,
    pub responses: BTreeMap<ResponseKey, f64>,
    /// `stage: message` per failed stage.
    pub failures: Vec<String>,
}

impl PlanRun {
    fn of(particles: usize, out: &RunOutput) -> PlanRun {
        let (core_seconds, atom_steps) = crate::sweep::fidelity::cost(out);
        PlanRun {
            particles,
            seed: out.provenance.seed,
            status: out.status,
            bed_particles: out.provenance.particle_count,
            core_seconds,
            atom_steps,
            responses: out.responses.clone(),
            failures: out.failures.iter().map(|f| format!("{}: {}", f.stage, f.message)).collect(),
        }
    }
}

/// One response's scatter at every size and its law.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ResponseScatter {
    pub unit: &'static str,
    /// Ascending in particles.
    pub sizes: Vec<SizeScatter>,
    pub law: ScatterLaw,
    /// (mean at the largest size − mean at the smallest)/|mean at the smallest|.
    pub mean_change: Option<f64>,
    /// That difference over its standard error √(s₁²/k₁ + s₂²/k₂).
    pub mean_change_t: Option<f64>,
}

impl ResponseScatter {
    fn largest(&self) -> &SizeScatter {
        self.sizes.last().expect("at least two sizes")
    }
}

/// What one target needs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TargetPlan {
    pub key: ResponseKey,
    pub cv: f64,
    /// Seeds that reach it at the largest measured size (no law needed).
    pub seeds_at_largest: Option<usize>,
    /// The largest measured size.
    pub largest_particles: usize,
    /// Particles × seeds the law asks for (`None`: zero mean).
    pub particle_seeds: Option<f64>,
    pub law_holds: bool,
}

/// Particles and seeds that reach every target, and what they cost.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlanOption {
    pub seeds: usize,
    /// Rounded up to [`ROUND_PARTICLES`].
    pub particles: usize,
    /// The target that sets the size.
    pub limited_by: ResponseKey,
    /// seeds × the cost of one run at `particles`.
    pub core_hours: f64,
    /// Outside [smallest/4, 4 × largest] measured size.
    pub extrapolated: bool,
}

/// `plan.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Plan {
    pub scene: String,
    pub engine: String,
    pub sizes: Vec<usize>,
    pub seeds: Vec<u64>,
    pub runs: Vec<PlanRun>,
    /// Σ atom-steps / Σ core-seconds over the finished runs.
    pub atom_steps_per_core_s: f64,
    /// Atom-steps of one run against particles.
    pub atom_steps_law: PowerLaw,
    pub responses: BTreeMap<ResponseKey, ResponseScatter>,
    pub targets: Vec<TargetPlan>,
    pub options: Vec<PlanOption>,
    pub warnings: Vec<String>,
}

/// Why a plan cannot be made.
pub type PlanError = crate::sweep::ScenesError;

impl PlanRequest {
    /// Refuse what cannot be planned, before anything runs.
    pub fn check(&self) -> Result<(), PlanError> {
        let mut sizes = self.sizes.clone();
        sizes.sort_unstable();
        sizes.dedup();
        if sizes.len() < 2 || sizes.len() != self.sizes.len() {
            return Err(PlanError::Request(format!("--sizes {:?}: two or more distinct bed sizes are needed (e.g. --sizes 1200,2400)", self.sizes)));
        }
        if self.seeds < 2 {
            return Err(PlanError::Request(format!("--seeds {}: a scatter needs at least 2 seeds per size", self.seeds)));
        }
        if self.targets.is_empty() {
            return Err(PlanError::Request("no --cv KEY=FRACTION given: say which response needs which precision".into()));
        }
        if self.max_seeds == 0 {
            return Err(PlanError::Request("--max-seeds 0: the options need at least one seed".into()));
        }
        Ok(())
    }
}

/// The scene of every run: `(particles, seed, scene, directory label)`,
/// largest first (the longest runs start first).
pub fn run_scenes(scene: &Scene, req: &PlanRequest) -> Result<Vec<(usize, Scene, String)>, PlanError> {
    let mut sizes = req.sizes.clone();
    sizes.sort_unstable_by(|a, b| b.cmp(a));
    let mut out = Vec::new();
    for n in sizes {
        for k in 0..req.seeds as u64 {
            let mut s = scene.clone();
            s.set_parameter("particles", n as f64).map_err(|e| PlanError::Request(format!("--sizes {n}: {e}")))?;
            s.seed = scene.seed + k;
            out.push((n, s, format!("n{n}-s{}", scene.seed + k)));
        }
    }
    Ok(out)
}

/// Measure every run into `out_dir/runs/`, `jobs` cores busy (runs side by
/// side, each on its scene's or `opts`' ranks), then plan and write
/// `plan.json` and `plan.svg`, showing the runs' progress as `progress` says.
pub fn run(
    scene: &Scene,
    req: &PlanRequest,
    runner: Runner,
    opts: &RunOptions,
    jobs: usize,
    out_dir: &Path,
    progress: crate::progress::ProgressMode,
) -> Result<Plan, PlanError> {
    use rayon::prelude::*;
    req.check()?;
    let todo = run_scenes(scene, req)?;
    let ranks = opts.ranks_for(scene).least();
    let opts = RunOptions { jobs: ranks, ..opts.clone() };
    let threads = (jobs / ranks).max(1).min(todo.len());
    let bounds: Vec<f64> = todo.iter().map(|(_, s, _)| crate::pipeline::cost_bound(s, &opts).unwrap_or(1.0)).collect();
    let bar = crate::progress::Progress::new(progress, &format!("plan ({})", runner.as_str()), "runs", 0, &bounds, threads);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| PlanError::Request(format!("cannot start the run threads: {e}")))?;
    let outputs: Vec<Result<PlanRun, PlanError>> = pool.install(|| {
        todo.par_iter()
            .with_max_len(1)
            .zip(&bounds)
            .map(|((n, s, label), bound)| {
                let t0 = std::time::Instant::now();
                let out = crate::pipeline::run_scene(s, runner, &opts, &out_dir.join("runs").join(label))
                    .map_err(|source| PlanError::Engine { label: label.clone(), source })?;
                bar.finished(&format!("{label}: {}", out.status.as_str()), *bound, t0.elapsed().as_secs_f64(), out.is_complete());
                Ok(PlanRun::of(*n, &out))
            })
            .collect()
    });
    bar.finish();
    let runs = outputs.into_iter().collect::<Result<Vec<PlanRun>, PlanError>>()?;
    let plan = make_plan(&scene.name, runner.as_str(), req, runs)?;
    write_outputs(out_dir, &plan)?;
    Ok(plan)
}

/// The plan from the measured runs (any order).
pub fn make_plan(scene: &str, engine: &str, req: &PlanRequest, mut runs: Vec<PlanRun>) -> Result<Plan, PlanError> {
    req.check()?;
    runs.sort_by_key(|r| (r.particles, r.seed));
    let mut sizes = req.sizes.clone();
    sizes.sort_unstable();
    let mut warnings: Vec<String> = runs
        .iter()
        .filter(|r| r.status != RunStatus::Ok)
        .map(|r| format!("run n{}-s{} {}: {}; its measured responses are kept", r.particles, r.seed, r.status.as_str(), r.failures.join("; ")))
        .collect();
    let ok: Vec<&PlanRun> = runs.iter().filter(|r| r.core_seconds > 0.0).collect();
    let atom_steps_per_core_s = ok.iter().map(|r| r.atom_steps).sum::<f64>() / ok.iter().map(|r| r.core_seconds).sum::<f64>();
    let mean_cost: Vec<(f64, f64)> = sizes
        .iter()
        .filter_map(|&n| {
            let at: Vec<f64> = ok.iter().filter(|r| r.particles == n && r.status == RunStatus::Ok).map(|r| r.atom_steps).collect();
            (!at.is_empty()).then(|| (n as f64, at.iter().sum::<f64>() / at.len() as f64))
        })
        .collect();
    let atom_steps_law = PowerLaw::fit(&mean_cost)
        .filter(|_| atom_steps_per_core_s.is_finite())
        .ok_or_else(|| PlanError::Measurement("the cost needs finished runs at two sizes; see the runs' failures".into()))?;
    let mut responses = BTreeMap::new();
    for key in ResponseKey::ALL {
        let per_size: Option<Vec<SizeScatter>> = sizes
            .iter()
            .map(|&n| {
                let v: Vec<f64> = runs.iter().filter(|r| r.particles == n).filter_map(|r| r.responses.get(&key).copied()).collect();
                SizeScatter::of(n, &v)
            })
            .collect();
        let Some(per_size) = per_size else { continue };
        let law = scatter::fit_law(&per_size).expect("two or more sizes");
        let (a, b) = (&per_size[0], per_size.last().expect("two or more sizes"));
        let se = (a.sd.powi(2) / a.runs as f64 + b.sd.powi(2) / b.runs as f64).sqrt();
        let r = ResponseScatter {
            unit: key.unit(),
            mean_change: (a.mean != 0.0).then(|| (b.mean - a.mean) / a.mean.abs()),
            mean_change_t: (se > 0.0).then(|| (b.mean - a.mean) / se),
            sizes: per_size,
            law,
        };
        warnings.extend(response_warnings(key, &r));
        responses.insert(key, r);
    }
    let mut targets = Vec::new();
    for t in &req.targets {
        let r = responses.get(&t.key).ok_or_else(|| {
            PlanError::Measurement(format!("--cv {}: not measured at every size by two or more runs (measured: {})", t.key.as_str(), responses.keys().map(|k| k.as_str()).collect::<Vec<_>>().join(", ")))
        })?;
        targets.push(TargetPlan {
            key: t.key,
            cv: t.cv,
            seeds_at_largest: scatter::seeds_for(r.largest(), t.cv),
            largest_particles: r.largest().particles,
            particle_seeds: scatter::particles_for(&r.law, r.largest().mean, t.cv, 1),
            law_holds: r.law.holds,
        });
    }
    let options = plan_options(&targets, &atom_steps_law, atom_steps_per_core_s, &sizes, req.max_seeds);
    if options.iter().any(|o| o.extrapolated) {
        warnings.push(format!("options marked * lie more than {EXTRAPOLATION_FACTOR}× outside the measured sizes: their scatter and cost are extrapolated"));
    }
    let seeds = (0..req.seeds as u64).map(|k| runs.first().map_or(0, |r| r.seed) + k).collect();
    Ok(Plan { scene: scene.into(), engine: engine.into(), sizes, seeds, runs, atom_steps_per_core_s, atom_steps_law, responses, targets, options, warnings })
}

/// The law's verdict and a bed-size bias, in words.
fn response_warnings(key: ResponseKey, r: &ResponseScatter) -> Vec<String> {
    let mut w = Vec::new();
    let k = key.as_str();
    match (r.law.holds, r.law.p) {
        (false, Some(p)) => w.push(format!(
            "{k}: scatter ∝ N^(-1/2) is rejected (p = {p:.3}, fitted exponent {}); sizes from the law are unverified, `seeds at largest` is the safe figure",
            r.law.fitted_exponent.map_or("n/a".into(), |b| format!("{:+.2}", -b))
        )),
        (false, None) => w.push(format!("{k}: a size has zero scatter; the N^(-1/2) law cannot be checked")),
        _ => {}
    }
    if let (Some(t), Some(c)) = (r.mean_change_t, r.mean_change)
        && t.abs() > 2.0
    {
        w.push(format!("{k}: its mean changes with bed size by {:+.1} % (t = {t:.1}): the smaller bed is biased, not only noisy", 100.0 * c));
    }
    w
}

/// Round up to [`ROUND_PARTICLES`], at least one unit.
fn round_particles(n: f64) -> usize {
    (scatter::ceil_tolerant(n / ROUND_PARTICLES as f64) as usize).max(1) * ROUND_PARTICLES
}

/// For 1 ..= `max_seeds` seeds: the particles every target needs (the
/// largest), and the cost of that many runs.
fn plan_options(targets: &[TargetPlan], cost: &PowerLaw, rate: f64, sizes: &[usize], max_seeds: usize) -> Vec<PlanOption> {
    let (lo, hi) = (sizes[0] as f64 / EXTRAPOLATION_FACTOR, *sizes.last().expect("two sizes") as f64 * EXTRAPOLATION_FACTOR);
    (1..=max_seeds)
        .filter_map(|k| {
            let (limited_by, need) = targets
                .iter()
                .filter_map(|t| Some((t.key, t.particle_seeds? / k as f64)))
                .max_by(|a, b| a.1.total_cmp(&b.1))?;
            let particles = round_particles(need);
            let n = particles as f64;
            Some(PlanOption { seeds: k, particles, limited_by, core_hours: k as f64 * cost.at(n) / rate / 3600.0, extrapolated: n < lo || n > hi })
        })
        .collect()
}

/// `plan.json` and `plan.svg`, each written atomically.
fn write_outputs(out_dir: &Path, plan: &Plan) -> Result<(), PlanError> {
    let p = out_dir.join("plan.json");
    let json = serde_json::to_string_pretty(plan).expect("plan serializes");
    crate::util::write_atomic(&p, json.as_bytes()).map_err(|source| PlanError::Io { path: p.clone(), source })?;
    let p = out_dir.join("plan.svg");
    crate::report::plan_figure::scatter_against_size(&p, plan)
        .map_err(|e| PlanError::Io { path: p.clone(), source: std::io::Error::other(e.to_string()) })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn run(particles: usize, seed: u64, tau: f64, atom_steps: f64) -> PlanRun {
        PlanRun {
            particles,
            seed,
            status: RunStatus::Ok,
            bed_particles: particles as u64,
            core_seconds: atom_steps / 1e6,
            atom_steps,
            responses: [(ResponseKey::PreShearStress, tau)].into(),
            failures: Vec::new(),
        }
    }

    fn request(cv: f64) -> PlanRequest {
        PlanRequest { sizes: vec![1000, 4000], seeds: 3, targets: vec![CvTarget { key: ResponseKey::PreShearStress, cv }], max_seeds: 4 }
    }

    /// Scatter 0.2 at 1 000 and 0.1 at 4 000 particles around 2 kPa: the law
    /// holds, a = 0.2·√1000; CV 5 % needs a²/(c ȳ)² = 40/0.01 = 4 000
    /// particle-seeds. Atom-steps ∝ N² (1e9 at 1 000, 16e9 at 4 000) at 1e6
    /// per core-second: 4 000 particles × 1 seed cost 16e9/1e6 s = 4.44 h.
    #[test]
    fn plan_from_runs_that_follow_the_law() {
        let runs = vec![
            run(1000, 1, 1.8, 1e9),
            run(1000, 2, 2.0, 1e9),
            run(1000, 3, 2.2, 1e9),
            run(4000, 1, 1.9, 16e9),
            run(4000, 2, 2.0, 16e9),
            run(4000, 3, 2.1, 16e9),
        ];
        let p = make_plan("s", "liggghts", &request(0.05), runs).unwrap();
        let r = &p.responses[&ResponseKey::PreShearStress];
        assert_relative_eq!(r.sizes[0].sd, 0.2, max_relative = 1e-12);
        assert_relative_eq!(r.sizes[1].sd, 0.1, max_relative = 1e-12);
        assert!(r.law.holds);
        assert_relative_eq!(p.targets[0].particle_seeds.unwrap(), 4000.0, max_relative = 1e-9);
        assert_eq!(p.targets[0].seeds_at_largest, Some(1));
        assert_relative_eq!(p.atom_steps_per_core_s, 1e6, max_relative = 1e-12);
        assert_relative_eq!(p.atom_steps_law.exponent, 2.0, max_relative = 1e-12);
        let o: Vec<(usize, usize)> = p.options.iter().map(|o| (o.seeds, o.particles)).collect();
        assert_eq!(o, [(1, 4000), (2, 2000), (3, 1400), (4, 1000)]);
        assert_relative_eq!(p.options[0].core_hours, 16e9 / 1e6 / 3600.0, max_relative = 1e-9);
        // Two seeds of 2 000: 2 × (2000)²·1e-3 atom-steps = 8e9 → 2.22 h.
        assert_relative_eq!(p.options[1].core_hours, 8e9 / 1e6 / 3600.0, max_relative = 1e-9);
        assert!(p.warnings.is_empty(), "{:?}", p.warnings);
    }

    #[test]
    fn a_mean_that_moves_with_size_and_a_tight_target_are_warned() {
        let runs = vec![run(1000, 1, 1.0, 1e9), run(1000, 2, 1.01, 1e9), run(4000, 1, 2.0, 16e9), run(4000, 2, 2.01, 16e9)];
        let p = make_plan("s", "liggghts", &PlanRequest { seeds: 2, ..request(1e-5) }, runs).unwrap();
        assert!(p.warnings.iter().any(|w| w.contains("mean changes with bed size by +99")), "{:?}", p.warnings);
        assert!(p.options.iter().all(|o| o.extrapolated));
        assert!(p.warnings.iter().any(|w| w.contains("extrapolated")));
    }

    #[test]
    fn bad_requests_and_unmeasured_targets_are_refused() {
        for (req, says) in [
            (PlanRequest { sizes: vec![1000], ..request(0.05) }, "two or more distinct"),
            (PlanRequest { sizes: vec![1000, 1000], ..request(0.05) }, "two or more distinct"),
            (PlanRequest { seeds: 1, ..request(0.05) }, "at least 2 seeds"),
            (PlanRequest { targets: vec![], ..request(0.05) }, "no --cv"),
        ] {
            let e = req.check().unwrap_err().to_string();
            assert!(e.contains(says), "{e}");
        }
        let runs = vec![run(1000, 1, 1.0, 1e9), run(1000, 2, 1.1, 1e9), run(4000, 1, 1.0, 16e9), run(4000, 2, 1.1, 16e9)];
        let req = PlanRequest { seeds: 2, targets: vec![CvTarget { key: ResponseKey::YieldSlope, cv: 0.1 }], ..request(0.05) };
        let e = make_plan("s", "liggghts", &req, runs).unwrap_err().to_string();
        assert!(e.contains("yield_slope") && e.contains("measured: pre_shear_stress"), "{e}");
        assert!("pre_shear_stress=1.5".parse::<CvTarget>().unwrap_err().contains("between 0 and 1"));
        assert!("nonsense=0.1".parse::<CvTarget>().is_err());
        assert_eq!("yield_slope=0.05".parse::<CvTarget>().unwrap(), CvTarget { key: ResponseKey::YieldSlope, cv: 0.05 });
    }

    #[test]
    fn runs_are_labelled_by_size_and_seed_largest_first() {
        let s = Scene::parse(Path::new("s.toml"), "seed = 7\n").unwrap();
        let req = PlanRequest { sizes: vec![600, 1200], seeds: 2, ..request(0.05) };
        let labels: Vec<String> = run_scenes(&s, &req).unwrap().into_iter().map(|(n, sc, l)| {
            assert_eq!(sc.numerics.target_particles(), n);
            l
        }).collect();
        assert_eq!(labels, ["n1200-s7", "n1200-s8", "n600-s7", "n600-s8"]);
        let bad = PlanRequest { sizes: vec![10, 1200], ..req };
        assert!(run_scenes(&s, &bad).unwrap_err().to_string().contains("in [100, "));
    }
}
