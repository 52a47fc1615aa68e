//! Running a plan's stages on an engine: in dependency order, those whose
//! input is ready side by side within the core budget, highest priority
//! first, each on the ranks the plan gave it ([`super::critical_path`]);
//! finished stages reused ([`super::reuse`]), a stage whose input failed
//! skipped.
//!
//! A ready stage that does not fit in the free cores waits, and so do the
//! ready stages below it (no back-filling): the planned widest stages are
//! those that would otherwise leave cores idle, and letting smaller ones
//! past could starve them.

use super::reuse::{self, StageKey};
use super::{Engine, EngineError, RunOptions, RunningStage, StageOutcome};
use crate::deck::{Manifest, Stage};
use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Mutex;
use crate::progress::Progress;
use std::time::{Duration, Instant};

/// Cores that runs side by side share (the points of a sweep): a stage
/// starts only when its ranks fit in what is free, so a point whose
/// neighbours have finished takes their cores for its own ready stages.
#[derive(Debug)]
pub struct CoreBudget {
    total: usize,
    busy: Mutex<usize>,
}

impl CoreBudget {
    /// A budget of `total` cores (at least one), none taken.
    pub fn new(total: usize) -> CoreBudget {
        CoreBudget { total: total.max(1), busy: Mutex::new(0) }
    }

    /// The cores in the budget.
    pub fn total(&self) -> usize {
        self.total
    }

    /// Take `n` cores if they are free, or if none is taken (a stage wider
    /// than the budget runs alone rather than never); they are given back
    /// when the [`Held`] is dropped.
    pub fn try_take(&self, n: usize) -> Option<Held<'_>> {
        let mut busy = self.busy.lock().unwrap_or_else(|p| p.into_inner());
        let fits = *busy + n <= self.total || *busy == 0;
        fits.then(|| {
            *busy += n;
            Held { budget: self, n }
        })
    }

    /// The cores taken now.
    #[cfg(test)]
    fn busy(&self) -> usize {
        *self.busy.lock().unwrap_or_else(|p| p.into_inner())
    }
}

/// Cores taken from a [`CoreBudget`], given back on drop (also when a
/// run stops on an error).
#[derive(Debug)]
pub struct Held<'a> {
    budget: &'a CoreBudget,
    n: usize,
}

impl Drop for Held<'_> {
    fn drop(&mut self) {
        let mut busy = self.budget.busy.lock().unwrap_or_else(|p| p.into_inner());
        *busy = busy.saturating_sub(self.n);
    }
}

/// A stage running on cores it holds.
struct Running<'a> {
    stage: &'a Stage,
    process: Box<dyn RunningStage>,
    /// When it started, from the start of the run [s].
    started_at_s: f64,
    _cores: Held<'a>,
}

/// Is a stage ready? `Some(true)`: its input finished and passed;
/// `Some(false)`: its input failed or was skipped; `None`: not yet known.
fn ready(stage: &Stage, done: &BTreeMap<String, StageOutcome>) -> Option<bool> {
    match &stage.depends_on {
        None => Some(true),
        Some(d) => done.get(d).map(StageOutcome::is_ok),
    }
}

/// Run every stage of `manifest` with `engine` under `out_dir` (one folder
/// per stage). Stages run side by side while their ranks fit in the
/// shared budget `opts.cores`, else in `opts.jobs` cores (a stage wider
/// than the budget runs alone); `timeout` bounds each.
/// Returns every stage's outcome by name (skipped stages included); `Err`
/// only when a stage could not be started or a stamp not written.
pub fn run_stages(
    engine: &dyn Engine,
    manifest: &Manifest,
    opts: &RunOptions,
    timeout: Duration,
    out_dir: &Path,
) -> Result<BTreeMap<String, StageOutcome>, EngineError> {
    let own;
    let budget: &CoreBudget = match &opts.cores {
        Some(shared) => shared,
        None => {
            own = CoreBudget::new(opts.jobs);
            &own
        }
    };
    let slots = (budget.total() / manifest.stages.iter().map(|s| s.ranks).min().unwrap_or(1).max(1)).max(1);
    // The progress weighs each stage by its cost (`cost_steps`: the step cap
    // without the loading allowance a collapsing bed may use; every stage
    // of a run moves about the same particles).
    let bounds: Vec<f64> = manifest.stages.iter().map(|s| s.cost_steps as f64).collect();
    let progress = Progress::new(opts.progress, &format!("run ({})", engine.name()), "stages", 0, &bounds, slots);
    let say = |line: String| progress.say(&line);
    let identity = super::identity::ProgramIdentity::of(engine.program()).map_err(|e| EngineError::io(engine.program(), e))?;
    // A stage depends on the meshes its deck reads, not on those other
    // tests add to the plan: a compress-only run reuses a full run's fill.
    let key_of = |st: &Stage| StageKey {
        deck_sha256: st.sha256.clone(),
        meshes_sha256: manifest.meshes.iter().filter(|m| st.meshes.contains(&m.file)).map(|m| m.sha256.clone()).collect(),
        program: engine.program().to_path_buf(),
        identity: identity.clone(),
        ranks: st.ranks,
    };
    let mut done: BTreeMap<String, StageOutcome> = BTreeMap::new();
    let mut reused: Vec<String> = Vec::new();
    let run_started = Instant::now();
    let mut running: Vec<Running> = Vec::new();
    // Stages known not to be reusable (checked once: a check hashes outputs).
    let mut fresh: Vec<&str> = Vec::new();
    let mut pending: Vec<&Stage> = manifest.stages.iter().collect();
    pending.sort_by(|a, b| b.priority.total_cmp(&a.priority)); // stable: plan order on ties
    while !pending.is_empty() || !running.is_empty() {
        // Start what is ready, highest priority first.
        let mut i = 0;
        while i < pending.len() {
            let st = pending[i];
            match ready(st, &done) {
                None => {
                    i += 1; // its input is still pending or running
                    continue;
                }
                Some(false) => {
                    progress.skipped(&format!("{}: skipped (its input failed)", st.name), st.cost_steps as f64);
                    done.insert(st.name.clone(), StageOutcome::skipped(&st.name));
                    pending.remove(i);
                    continue;
                }
                Some(true) => {}
            }
            let dir = out_dir.join(&st.name);
            let input_reused = st.depends_on.as_ref().is_none_or(|d| reused.contains(d));
            if !fresh.contains(&st.name.as_str()) {
                if let Some(o) = (opts.reuse_stages && input_reused).then(|| reuse::reuse(engine, st, &dir, &key_of(st))).flatten() {
                    pending.remove(i);
                    progress.skipped(&format!("{}: reused (finished earlier with this deck)", st.name), st.cost_steps as f64);
                    reused.push(st.name.clone());
                    done.insert(st.name.clone(), o);
                    continue;
                }
                fresh.push(&st.name);
            }
            let Some(held) = budget.try_take(st.ranks) else {
                break; // it waits for cores, and so does everything below it
            };
            pending.remove(i);
            reuse::forget(&dir)?;
            running.push(Running { stage: st, process: engine.start(st, &dir, timeout)?, started_at_s: run_started.elapsed().as_secs_f64(), _cores: held });
            let on = if st.ranks > 1 { format!(" on {} ranks", st.ranks) } else { String::new() };
            say(format!("{}: started{on} (at most {} steps)", st.name, st.max_steps));
        }
        // Collect what finished.
        let mut k = 0;
        while k < running.len() {
            let Some(mut o) = running[k].process.poll()? else {
                k += 1;
                continue;
            };
            let done_one = running.remove(k); // gives its cores back
            let st = done_one.stage;
            o.report.started_at_s = Some(done_one.started_at_s);
            match &o.failure {
                None => {
                    reuse::stamp(st, &out_dir.join(&st.name), &key_of(st), o.report.wall_time_s)?;
                    let r = &o.report;
                    let line = format!("{}: ok in {:.0} s ({} steps, {:.2} M atom-steps/s)", st.name, r.wall_time_s, r.steps, r.atom_steps_per_s / 1e6);
                    progress.finished(&line, st.cost_steps as f64, r.wall_time_s, true);
                }
                Some(f) => {
                    let line = format!("{}: failed ({}) after {:.0} s: {}", st.name, f.kind, o.report.wall_time_s, f.message);
                    progress.finished(&line, st.cost_steps as f64, o.report.wall_time_s, false);
                }
            }
            done.insert(st.name.clone(), o);
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    progress.finish();
    Ok(done)
}

#[cfg(test)]
mod tests {
    use super::CoreBudget;

    #[test]
    fn a_budget_lends_what_is_free_and_gets_it_back_on_drop() {
        let b = CoreBudget::new(2);
        let one = b.try_take(1).expect("2 free");
        assert!(b.try_take(2).is_none(), "1 free, 2 asked");
        let two = b.try_take(1).expect("1 free");
        assert_eq!(b.busy(), 2);
        assert!(b.try_take(1).is_none());
        drop(one);
        assert_eq!(b.busy(), 1);
        drop(two);
        assert_eq!(b.busy(), 0);
        // Wider than the budget: only alone.
        let wide = b.try_take(3).expect("alone");
        assert!(b.try_take(1).is_none());
        drop(wide);
        assert_eq!(b.busy(), 0);
    }
}
