//! Sweeps: every design point of a study, run by an engine, collected into
//! `results.csv` (docs/cli-and-files.md). Resumable and safe to interrupt.
//!
//! Layout of a sweep directory:
//! ```text
//! DIR/design.json          the design (as `ft4cal design --format json`)
//! DIR/results.csv          run, factors (physical), responses, status, …
//! DIR/sweep.json           each local session: wall time, cores, points run, utilisation
//! DIR/runs/run-001/        one engine output directory per point;
//!     responses.json       written atomically last: its presence = finished
//! ```
//! A point is finished when its `responses.json` exists and parses. On a
//! rerun, finished points are kept as they are (a failed one runs again
//! with `--retry-failed`, or when a signal from outside stopped it); an unfinished point (an
//! interrupted run) runs again in its directory, reusing the stages it had
//! finished (their `stage.json` still matches, see [`crate::engine`]). `results.csv` is
//! rebuilt atomically from the finished points after each one completes, so
//! it is never half-written and always says which runs are still pending.

pub mod audit;
pub mod fidelity;
pub mod stability;
pub mod runner;
pub mod slurm;
pub mod store;

use crate::config::scene::Scene;
use crate::config::{ConfigError, Study};
use crate::doe::design_file::DesignDoc;
pub use runner::PointRunner;

/// Why a command that runs a series of scenes (`fidelity`, `stability`,
/// `plan`) stopped.
#[derive(Debug, thiserror::Error)]
pub enum ScenesError {
    #[error(transparent)]
    Config(#[from] ConfigError),
    #[error("{label}: {source}")]
    Engine { label: String, source: crate::engine::EngineError },
    #[error("{}: {source}", path.display())]
    Io { path: PathBuf, source: std::io::Error },
    /// A reference run failed: nothing to compare with.
    #[error("the reference run failed ({0}); nothing to compare with")]
    ReferenceFailed(String),
    /// The request itself cannot be met.
    #[error("{0}")]
    Request(String),
    /// The runs do not support the result asked for.
    #[error("{0}")]
    Measurement(String),
}
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use crate::progress::{Progress, ProgressMode};
pub use store::{PointState, Store};

/// Why a sweep cannot run.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    #[error(transparent)]
    Config(#[from] ConfigError),
    #[error("{}: {source}", path.display())]
    Io { path: PathBuf, source: std::io::Error },
    #[error("{}: {message}", path.display())]
    Store { path: PathBuf, message: String },
    #[error("design point {run}: {message}")]
    Point { run: usize, message: String },
    #[error("{}: {message}", path.display())]
    Changed { path: PathBuf, message: String },
    #[error("slurm: {0}")]
    Slurm(#[from] slurm::SlurmError),
}

/// Where a sweep's points run.
#[derive(Debug, Clone, Default)]
pub enum Executor {
    /// On this machine, `jobs / ranks` points at a time (the default).
    #[default]
    Local,
    /// As one Slurm job array ([`slurm`]).
    Slurm(slurm::SlurmOptions),
}

/// What a sweep does with finished points whose inputs changed (their
/// provenance key differs from the point's now).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ChangedPoints {
    /// Stop before running anything, naming what changed (the default).
    #[default]
    Refuse,
    /// Run them again (stages whose own key still matches are reused).
    Rerun,
    /// Keep their results on purpose.
    Keep,
}

/// Options of a sweep beyond the study.
#[derive(Debug, Clone)]
pub struct SweepOptions {
    /// CPU cores the sweep may keep busy: `jobs / ranks` points run at
    /// once on shared cores (a point takes freed cores for its ready
    /// stages); `None`: the ranks of one stage (one point at a time).
    pub jobs: Option<usize>,
    /// Run points whose previous attempt failed again (default: keep them).
    pub retry_failed: bool,
    /// Show the points' progress on stderr.
    pub progress: ProgressMode,
    /// Finished points computed from other inputs.
    pub changed: ChangedPoints,
    pub executor: Executor,
}

/// What a sweep did.
#[derive(Debug, Clone, Default)]
pub struct SweepSummary {
    pub total: usize,
    pub already_done: usize,
    pub ran: usize,
    pub failed: Vec<usize>,
    /// Finished points whose inputs changed, kept (`--keep-changed`) or run again (`--rerun-changed`).
    pub changed: Vec<usize>,
    /// Slurm: the arrays submitted now.
    pub submitted: Vec<String>,
    /// Slurm: the arrays found queued or running and waited for.
    pub waited_for: Vec<String>,
    /// Slurm with `emit_only`: the batch script written for the user to submit.
    pub emitted: Option<PathBuf>,
    /// Slurm: points whose task ended without a `responses.json` (cancelled,
    /// timed out, killed, or `ft4cal run` could not start), with how.
    pub unfinished: Vec<(usize, String)>,
    /// Local: busy core-seconds of the points run now / (wall time × cores)
    /// (also in `DIR/sweep.json`).
    pub utilisation: Option<f64>,
}

/// The study's scene before any factor is set: the base scene with the
/// study's `[fixed]` parameters and `tests` applied.
pub fn study_scene(study: &Study, base: &Scene) -> Result<Scene, SweepError> {
    let mut base = base.clone();
    for (name, v) in &study.fixed {
        base.set_parameter(name, *v).map_err(|e| match e {
            ConfigError::Invalid { message, .. } => ConfigError::invalid(&study.path, format!("fixed.{name}"), message),
            other => other,
        })?;
    }
    if let Some(tests) = &study.tests {
        base.tests = tests.clone();
    }
    Ok(base)
}

/// The scene of every design point: the study scene with the factors and
/// the run's seed set.
pub fn point_scenes(study: &Study, base: &Scene) -> Result<Vec<(usize, Scene)>, SweepError> {
    let d = &study.design;
    let base = study_scene(study, base)?;
    d.runs()
        .iter()
        .map(|r| {
            let mut s = base.clone();
            s.seed = r.seed;
            for (f, v) in d.factors.iter().zip(d.physical(r)) {
                s.set_parameter(&f.name, v).map_err(|e| match e {
                    ConfigError::Invalid { message, .. } => ConfigError::invalid(&study.path, format!("factors.{}", f.name), format!("{message} (at design point {}, value {v})", r.run)),
                    other => other,
                })?;
            }
            Ok((r.run, s))
        })
        .collect()
}

/// Run (or resume) the sweep of `study` into `out`.
pub fn run_sweep(study: &Study, runner: &PointRunner, out: &Path, opts: &SweepOptions) -> Result<SweepSummary, SweepError> {
    let base = Scene::load(&study.scene)?;
    let points = point_scenes(study, &base)?;
    // Each point runs on the ranks of its smallest stage (one core each
    // under `auto`), `jobs / ranks` points at a time, its inputs (decks
    // included) those of that run. The points share one core budget: a
    // point whose neighbours have finished (the sweep's tail) runs its
    // ready stages side by side on the freed cores.
    let ranks = runner.options.ranks_for(&base).least();
    let cores = opts.jobs.unwrap_or(ranks).max(1);
    let budget = std::sync::Arc::new(crate::engine::schedule::CoreBudget::new(cores));
    let point_options = crate::engine::RunOptions { jobs: ranks, progress: ProgressMode::Quiet, cores: Some(budget), ..runner.options.clone() };
    let runner = &PointRunner { options: point_options, ..runner.clone() };
    // Slurm: the tasks still queued or running write into their run
    // directories; the store leaves those alone.
    let slurm = match &opts.executor {
        Executor::Slurm(so) => {
            std::fs::create_dir_all(out).map_err(|e| SweepError::Io { path: out.to_path_buf(), source: e })?;
            let abs = std::fs::canonicalize(out).map_err(|e| SweepError::Io { path: out.to_path_buf(), source: e })?;
            let name = slurm::job_name(&abs);
            let flying = slurm::in_flight(&name, so.emit_only)?;
            Some((so, abs, name, flying))
        }
        Executor::Local => None,
    };
    let busy: std::collections::BTreeSet<usize> = slurm.as_ref().map(|(_, _, _, f)| f.keys().copied().collect()).unwrap_or_default();
    let store = Store::open_keeping(out, DesignDoc::new(&study.design), base.seed, &busy)?;
    let mut summary = SweepSummary { total: points.len(), ..Default::default() };
    let mut todo = Vec::new();
    // Refused points grouped by what changed, so that every one is named.
    let mut refused: std::collections::BTreeMap<String, Vec<usize>> = Default::default();
    for (run, scene) in points {
        // In flight on Slurm: its task decides, the wait reports it.
        if busy.contains(&run) {
            todo.push((run, scene));
            continue;
        }
        match store.state(run) {
            PointState::Finished(o) => {
                let now = runner.inputs(&scene).map_err(|e| SweepError::Point { run, message: e.to_string() })?;
                let changed = match &o.provenance.inputs {
                    Some(was) => was.differences(&now),
                    None => vec!["(it was recorded before provenance keys)"],
                };
                if !changed.is_empty() {
                    summary.changed.push(run);
                    match opts.changed {
                        ChangedPoints::Refuse => refused.entry(changed.join(", ")).or_default().push(run),
                        ChangedPoints::Rerun => todo.push((run, scene)),
                        ChangedPoints::Keep => summary.already_done += 1,
                    }
                } else if o.is_complete() || !(opts.retry_failed || o.was_interrupted()) {
                    summary.already_done += 1;
                } else {
                    todo.push((run, scene));
                }
            }
            _ => todo.push((run, scene)),
        }
    }
    if !refused.is_empty() {
        let count: usize = refused.values().map(Vec::len).sum();
        let shown = refused.iter().map(|(what, runs)| format!("{}: {what}", runs_named(runs))).collect::<Vec<_>>().join("; ");
        return Err(SweepError::Changed {
            path: out.to_path_buf(),
            message: format!(
                "{} finished point(s) were computed from other inputs than the study gives now: {shown}. Start anew with another --out (or remove this directory), run them again with --rerun-changed, or keep their results on purpose with --keep-changed",
                count
            ),
        });
    }
    store.write_results()?;
    if let Some((so, abs, name, flying)) = &slurm {
        let bounds = todo.iter().map(|(r, s)| (*r, runner.cost_bound(s))).collect();
        let runs: Vec<usize> = todo.iter().map(|(r, _)| *r).collect();
        let s = slurm::SlurmSweep { study, store: &store, out: abs, runner: runner.name(), ranks, job_name: name, bounds };
        slurm::run(&s, &runs, flying, &mut summary, opts, so)?;
        return Ok(summary);
    }
    if todo.is_empty() {
        return Ok(summary);
    }
    let jobs = (cores / ranks).max(1).min(todo.len());
    let bounds: Vec<f64> = todo.iter().map(|(_, s)| runner.cost_bound(s)).collect();
    let bar = Progress::new(opts.progress, &format!("sweep ({})", runner.name()), "points", summary.total - todo.len(), &bounds, jobs);
    let next = AtomicUsize::new(0);
    let outcome: Mutex<(Vec<usize>, Option<SweepError>, usize)> = Mutex::new((Vec::new(), None, 0));
    let busy_core_s = Mutex::new(0.0_f64);
    let started = std::time::Instant::now();
    std::thread::scope(|s| {
        for _ in 0..jobs {
            s.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::SeqCst);
                let Some((run, scene)) = todo.get(i) else { break };
                bar.say(&format!("point {run}: started"));
                let t0 = std::time::Instant::now();
                let result = store.prepare(*run).and_then(|dir| {
                    runner.run_point(scene, &dir).map_err(|e| SweepError::Point { run: *run, message: e.to_string() })
                });
                let (status, ok) = match &result {
                    Ok(r) if r.is_complete() => ("ok".to_string(), true),
                    Ok(r) => (format!("failed: {}", r.failures.first().map_or("", |f| f.message.as_str())), false),
                    Err(e) => (format!("not run: {e}"), false),
                };
                let mut o = outcome.lock().unwrap_or_else(|p| p.into_inner());
                match result {
                    Ok(r) => {
                        *busy_core_s.lock().unwrap_or_else(|p| p.into_inner()) += r.busy_core_s();
                        o.2 += 1;
                        if !r.is_complete() {
                            o.0.push(*run);
                        }
                        if let Err(e) = store.write_results() {
                            o.1.get_or_insert(e);
                        }
                    }
                    Err(e) => {
                        // Nothing could run (missing program, bad deck): stop
                        // handing out points, keep what finished.
                        next.store(usize::MAX / 2, Ordering::SeqCst);
                        o.1.get_or_insert(e);
                    }
                }
                drop(o);
                bar.finished(&format!("point {run}: {status} in {:.0} s", t0.elapsed().as_secs_f64()), bounds[i], t0.elapsed().as_secs_f64(), ok);
            });
        }
    });
    bar.finish();
    let (failed, err, ran) = outcome.into_inner().unwrap_or_else(|p| p.into_inner());
    store.write_results()?;
    let session = store::Session::new(started.elapsed().as_secs_f64(), cores, ran, busy_core_s.into_inner().unwrap_or_else(|p| p.into_inner()));
    summary.utilisation = session.utilisation;
    let logged = store.record_session(session);
    if let Some(e) = err {
        return Err(e); // the points' error first: it says what went wrong
    }
    logged?;
    summary.ran = ran;
    summary.failed = failed;
    summary.failed.sort();
    Ok(summary)
}

/// Names a sorted list of run numbers compactly: "run 3", "runs 1–4, 7".
fn runs_named(runs: &[usize]) -> String {
    let mut spans: Vec<(usize, usize)> = Vec::new();
    for &r in runs {
        match spans.last_mut() {
            Some((_, hi)) if *hi + 1 == r => *hi = r,
            _ => spans.push((r, r)),
        }
    }
    let text = spans.iter().map(|&(lo, hi)| if lo == hi { lo.to_string() } else { format!("{lo}–{hi}") }).collect::<Vec<_>>().join(", ");
    if runs.len() == 1 { format!("run {text}") } else { format!("runs {text}") }
}

#[cfg(test)]
mod tests {
    use super::runs_named;

    #[test]
    fn run_lists_are_named_compactly() {
        assert_eq!(runs_named(&[3]), "run 3");
        assert_eq!(runs_named(&[1, 2, 3, 4, 7]), "runs 1–4, 7");
        assert_eq!(runs_named(&[2, 5]), "runs 2, 5");
    }
}
