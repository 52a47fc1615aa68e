//! Running a plan's stages on an engine: in dependency order, those whose
//! input is ready side by side within the core budget, finished stages
//! reused ([`super::reuse`]), a stage whose input failed skipped.

use super::reuse::{self, StageKey};
use super::{Engine, EngineError, RunOptions, RunningStage, StageOutcome};
use crate::deck::{Manifest, Stage};
use std::collections::BTreeMap;
use std::path::Path;
use crate::progress::Progress;
use std::time::Duration;

/// Is a stage ready? `Some(true)`: its input finished and passed;
/// `Some(false)`: its input failed or was skipped; `None`: not yet known.
fn ready(stage: &Stage, done: &BTreeMap<String, StageOutcome>) -> Option<bool> {
    match &stage.depends_on {
        None => Some(true),
        Some(d) => done.get(d).map(StageOutcome::is_ok),
    }
}

/// Run every stage of `manifest` with `engine` under `out_dir` (one folder
/// per stage). `jobs / ranks` stages run at once; `timeout` bounds each.
/// Returns every stage's outcome by name (skipped stages included); `Err`
/// only when a stage could not be started or a stamp not written.
pub fn run_stages(
    engine: &dyn Engine,
    manifest: &Manifest,
    opts: &RunOptions,
    timeout: Duration,
    out_dir: &Path,
) -> Result<BTreeMap<String, StageOutcome>, EngineError> {
    let slots = (opts.jobs.max(1) / engine.ranks()).max(1);
    // A stage's cost bound is its step cap (every stage of a run moves
    // about the same particles).
    let bounds: Vec<f64> = manifest.stages.iter().map(|s| s.max_steps as f64).collect();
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
        ranks: engine.ranks(),
    };
    let mut done: BTreeMap<String, StageOutcome> = BTreeMap::new();
    let mut reused: Vec<String> = Vec::new();
    let mut running: Vec<(&Stage, Box<dyn RunningStage>)> = Vec::new();
    let mut pending: Vec<&Stage> = manifest.stages.iter().collect();
    while !pending.is_empty() || !running.is_empty() {
        // Start what is ready.
        let mut i = 0;
        while i < pending.len() && running.len() < slots {
            let st = pending[i];
            match ready(st, &done) {
                None => {
                    i += 1; // its input is still pending or running
                    continue;
                }
                Some(false) => {
                    progress.skipped(&format!("{}: skipped (its input failed)", st.name), st.max_steps as f64);
                    done.insert(st.name.clone(), StageOutcome::skipped(&st.name));
                    pending.remove(i);
                    continue;
                }
                Some(true) => {}
            }
            pending.remove(i);
            let dir = out_dir.join(&st.name);
            let input_reused = st.depends_on.as_ref().is_none_or(|d| reused.contains(d));
            if let Some(o) = (opts.reuse_stages && input_reused).then(|| reuse::reuse(engine, st, &dir, &key_of(st))).flatten() {
                progress.skipped(&format!("{}: reused (finished earlier with this deck)", st.name), st.max_steps as f64);
                reused.push(st.name.clone());
                done.insert(st.name.clone(), o);
                continue;
            }
            reuse::forget(&dir)?;
            running.push((st, engine.start(st, &dir, timeout)?));
            say(format!("{}: started (at most {} steps)", st.name, st.max_steps));
        }
        // Collect what finished.
        let mut k = 0;
        while k < running.len() {
            let Some(o) = running[k].1.poll()? else {
                k += 1;
                continue;
            };
            let (st, _) = running.remove(k);
            match &o.failure {
                None => {
                    reuse::stamp(st, &out_dir.join(&st.name), &key_of(st), o.report.wall_time_s)?;
                    let r = &o.report;
                    let line = format!("{}: ok in {:.0} s ({} steps, {:.2} M atom-steps/s)", st.name, r.wall_time_s, r.steps, r.atom_steps_per_s / 1e6);
                    progress.finished(&line, st.max_steps as f64, r.wall_time_s, true);
                }
                Some(f) => {
                    let line = format!("{}: failed ({}) after {:.0} s: {}", st.name, f.kind, o.report.wall_time_s, f.message);
                    progress.finished(&line, st.max_steps as f64, o.report.wall_time_s, false);
                }
            }
            done.insert(st.name.clone(), o);
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    progress.finish();
    Ok(done)
}
