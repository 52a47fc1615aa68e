//! The Slurm executor: the points of a sweep as one Slurm job array
//! (docs/cli-and-files.md#slurm).
//!
//! ```text
//! DIR/slurm/sweep.sbatch     the batch script of the last array (submit it by hand with --emit-only)
//! DIR/slurm/manifest.json    job name, paths, and every array written or submitted: job id, runs
//! DIR/slurm/logs/J_N.out     what array J's task N printed
//! DIR/runs/run-NNN/slurm-exit  "CODE JOBID", written by the task when `ft4cal run` returns
//! ```
//! Array task N runs design point N (`ft4cal run --study S --point N`),
//! so the sweep finds its tasks by job name alone: a resumed sweep waits
//! for the arrays still queued or running, whoever submitted them, and
//! submits only the points that are neither finished nor in flight.
//! Results are collected as the local executor's are: each finished point's
//! `responses.json`, rebuilt into `results.csv` as points end.

pub mod queue;
pub mod script;

use super::{PointState, Store, SweepError, SweepOptions, SweepSummary};
use crate::config::Study;
use crate::progress::Progress;
use crate::util::write_atomic;
pub use queue::{SlurmError, Task};
pub use script::MpiLauncher;
use serde::{Deserialize, Serialize};
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::time::Duration;

/// The exit file an array task leaves in its run directory.
pub const EXIT_FILE: &str = "slurm-exit";
/// Where a point's earlier `responses.json` goes when its task starts again
/// (the batch script moves it).
pub const PREVIOUS_RESPONSES: &str = "responses.previous.json";

/// How the sweep talks to Slurm.
#[derive(Debug, Clone, Default)]
pub struct SlurmOptions {
    /// `#SBATCH --partition`.
    pub partition: Option<String>,
    /// `#SBATCH --time` (Slurm's formats: `MM`, `HH:MM:SS`, `D-HH`, …).
    pub time: Option<String>,
    /// Tasks running at once: the `%K` of `--array`.
    pub array_limit: Option<usize>,
    /// Extra `#SBATCH` arguments, one line each (the study's `[slurm] sbatch`, then the flags').
    pub sbatch: Vec<String>,
    /// Write the script and the manifest, submit nothing.
    pub emit_only: bool,
    pub launcher: MpiLauncher,
    /// Between two looks at the queue.
    pub poll: Duration,
}

/// `DIR/slurm/manifest.json`.
#[derive(Debug, Clone, Serialize, Deserialize, Default)]
pub struct Manifest {
    pub job_name: String,
    pub study: PathBuf,
    pub ft4cal: PathBuf,
    pub runner: String,
    pub ranks: usize,
    pub script: PathBuf,
    /// Every array written, oldest first.
    pub submissions: Vec<Submission>,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Submission {
    /// `None`: written with --emit-only, for the user to submit.
    pub job_id: Option<String>,
    /// The `--array` list.
    pub array: String,
    pub runs: Vec<usize>,
    pub script_sha256: String,
    /// Seconds since the Unix epoch.
    pub written_unix: u64,
}

fn slurm_dir(out: &Path) -> PathBuf {
    out.join("slurm")
}

fn io(path: &Path) -> impl Fn(std::io::Error) -> SweepError + '_ {
    move |source| SweepError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// The job name of the sweep in `out` (an absolute path):
/// `ft4cal-sweep-HASH`, HASH from the path alone, so two sweeps never
/// share one and a renamed study still finds its arrays.
pub fn job_name(out: &Path) -> String {
    let hash = crate::util::sha256_hex(out.as_os_str().as_encoded_bytes());
    format!("ft4cal-sweep-{}", &hash[..12])
}

/// The sweep's tasks that are still queued or running, latest array per
/// run. Without Slurm's commands (a machine that only writes the script)
/// none, when `lenient`.
pub fn in_flight(name: &str, lenient: bool) -> Result<BTreeMap<usize, Task>, SlurmError> {
    match queue::tasks_named(name) {
        Ok(tasks) => Ok(latest_per_run(tasks)
            .into_iter()
            .filter(|(_, t)| t.is_active())
            .collect()),
        Err(SlurmError::Missing { .. }) if lenient => Ok(BTreeMap::new()),
        Err(e) => Err(e),
    }
}

/// For each run, the task of its newest array (largest job id).
fn latest_per_run(tasks: Vec<Task>) -> BTreeMap<usize, Task> {
    let mut m: BTreeMap<usize, Task> = BTreeMap::new();
    let id = |t: &Task| t.job_id.parse::<u64>().unwrap_or(0);
    for t in tasks {
        // An active task wins over an ended one; among equals, the newest array.
        if m.get(&t.run).is_none_or(|old| (t.is_active(), id(&t)) >= (old.is_active(), id(old))) {
            m.insert(t.run, t);
        }
    }
    m
}

/// What the executor needs of the sweep.
pub struct SlurmSweep<'a> {
    pub study: &'a Study,
    pub store: &'a Store,
    /// Absolute.
    pub out: &'a Path,
    pub runner: &'a str,
    pub ranks: usize,
    pub job_name: &'a str,
    /// Cost bound per run [atom-steps], for the progress estimate.
    pub bounds: BTreeMap<usize, f64>,
}

/// Submit the points of `todo` that are not in flight as one array (or
/// only write it, `emit_only`), then wait for every task of the sweep and
/// collect what they left.
pub fn run(
    s: &SlurmSweep,
    todo: &[usize],
    flying: &BTreeMap<usize, Task>,
    summary: &mut SweepSummary,
    opts: &SweepOptions,
    slurm: &SlurmOptions,
) -> Result<(), SweepError> {
    let submit: Vec<usize> = todo
        .iter()
        .copied()
        .filter(|r| !flying.contains_key(r))
        .collect();
    let mut watch: BTreeSet<usize> = flying.keys().copied().collect();
    summary.waited_for = flying
        .values()
        .map(|t| t.job_id.clone())
        .collect::<BTreeSet<_>>()
        .into_iter()
        .collect();
    if !submit.is_empty() {
        let (script, submission, mut manifest) = write_array(s, &submit, slurm)?;
        if slurm.emit_only {
            manifest.submissions.push(submission);
            write_manifest(s.out, &manifest)?;
            summary.emitted = Some(script);
            return Ok(());
        }
        let id = queue::submit(&script)?;
        manifest.submissions.push(Submission {
            job_id: Some(id.clone()),
            ..submission
        });
        write_manifest(s.out, &manifest)?;
        summary.submitted.push(id);
        watch.extend(&submit);
    } else if slurm.emit_only {
        return Ok(());
    }
    if watch.is_empty() {
        return Ok(());
    }
    wait(s, &watch, summary, opts, slurm)
}

/// Write the batch script for `runs`; returns it with its submission
/// (without a job id yet) and the manifest to add it to.
fn write_array(
    s: &SlurmSweep,
    runs: &[usize],
    slurm: &SlurmOptions,
) -> Result<(PathBuf, Submission, Manifest), SweepError> {
    // Each task sets its point's earlier responses.json aside and removes
    // its exit file when it starts (the script does), so nothing is moved
    // before Slurm has the array, and what the task leaves is all that is read.
    for run in runs {
        s.store.prepare(*run)?;
    }
    let dir = slurm_dir(s.out);
    std::fs::create_dir_all(dir.join("logs")).map_err(io(&dir))?;
    let script_path = dir.join("sweep.sbatch");
    let study = std::fs::canonicalize(&s.study.path).map_err(io(&s.study.path))?;
    let ft4cal = std::env::current_exe().map_err(io(Path::new("ft4cal")))?;
    check_script_inputs(s.out, &study, &ft4cal, slurm).map_err(|m| SweepError::Store { path: s.out.to_path_buf(), message: m })?;
    let array = queue::array_spec(runs, slurm.array_limit);
    let collect = collect_command(&study, s, slurm);
    let text = script::render(&script::ScriptInputs {
        job_name: s.job_name,
        array: &array,
        runs,
        out: s.out,
        study: &study,
        ft4cal: &ft4cal,
        script: &script_path,
        runner: s.runner,
        ranks: s.ranks,
        partition: slurm.partition.as_deref(),
        time: slurm.time.as_deref(),
        extra: &slurm.sbatch,
        launcher: slurm.launcher,
        collect: &collect,
    });
    write_atomic(&script_path, text.as_bytes()).map_err(io(&script_path))?;
    let submission = Submission {
        job_id: None,
        array,
        runs: runs.to_vec(),
        script_sha256: crate::util::sha256_hex(text.as_bytes()),
        written_unix: now_unix(),
    };
    let mut m = read_manifest(s.out)?.unwrap_or_default();
    m.job_name = s.job_name.to_string();
    m.study = study;
    m.ft4cal = ft4cal;
    m.runner = s.runner.to_string();
    m.ranks = s.ranks;
    m.script = script_path.clone();
    Ok((script_path, submission, m))
}

/// What the script's `#SBATCH` header cannot carry, named with where it
/// came from: paths and values with line breaks, a sweep directory with
/// white space or `%`, and extra lines that would take over the directives
/// the executor relies on (job name, array, output).
fn check_script_inputs(out: &Path, study: &Path, ft4cal: &Path, slurm: &SlurmOptions) -> Result<(), String> {
    script::check_sbatch_text("the sweep directory", &out.to_string_lossy(), true)?;
    script::check_sbatch_text("the study's path", &study.to_string_lossy(), false)?;
    script::check_sbatch_text("ft4cal's path", &ft4cal.to_string_lossy(), false)?;
    for (what, v) in [("--partition (or [slurm] partition)", &slurm.partition), ("--time (or [slurm] time)", &slurm.time)] {
        if let Some(v) = v {
            script::check_sbatch_text(what, v, false)?;
        }
    }
    for line in &slurm.sbatch {
        script::check_sbatch_text("the extra #SBATCH argument (--sbatch or [slurm] sbatch)", line, false)?;
        script::check_not_reserved(line)?;
    }
    Ok(())
}

/// The command that waits for the array and collects it, with the Slurm
/// options that would go into a later submission.
fn collect_command(study: &Path, s: &SlurmSweep, slurm: &SlurmOptions) -> String {
    let q = |t: &str| script::shell_quote(t);
    let mut c = format!("ft4cal sweep --study {} --runner {} --out {} --executor slurm", q(&study.to_string_lossy()), s.runner, q(&s.out.to_string_lossy()));
    c.push_str(&format!(" --ranks {}", s.ranks));
    for (flag, value) in [("--partition", &slurm.partition), ("--time", &slurm.time)] {
        if let Some(v) = value {
            c.push_str(&format!(" {flag} {}", q(v)));
        }
    }
    if let Some(k) = slurm.array_limit {
        c.push_str(&format!(" --array-limit {k}"));
    }
    for line in &slurm.sbatch {
        c.push_str(&format!(" --sbatch={}", q(line)));
    }
    if slurm.launcher == MpiLauncher::Srun {
        c.push_str(" --mpi-launcher srun");
    }
    c
}

fn now_unix() -> u64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs())
}

/// `DIR/slurm/manifest.json`, if there is one.
pub fn read_manifest(out: &Path) -> Result<Option<Manifest>, SweepError> {
    let p = slurm_dir(out).join("manifest.json");
    match std::fs::read_to_string(&p) {
        Ok(t) => serde_json::from_str(&t)
            .map(Some)
            .map_err(|e| SweepError::Store {
                path: p,
                message: format!("not a Slurm manifest ({e})"),
            }),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(SweepError::Io { path: p, source: e }),
    }
}

fn write_manifest(out: &Path, m: &Manifest) -> Result<(), SweepError> {
    let p = slurm_dir(out).join("manifest.json");
    let json = serde_json::to_string_pretty(m).expect("manifest serializes");
    write_atomic(&p, json.as_bytes()).map_err(io(&p))
}

/// Look at the queue every `poll` until no task of `watch` is queued or
/// running; report each point as its task ends.
fn wait(
    s: &SlurmSweep,
    watch: &BTreeSet<usize>,
    summary: &mut SweepSummary,
    opts: &SweepOptions,
    slurm: &SlurmOptions,
) -> Result<(), SweepError> {
    let bounds: Vec<f64> = watch
        .iter()
        .map(|r| s.bounds.get(r).copied().unwrap_or(1.0))
        .collect();
    let slots = slurm
        .array_limit
        .unwrap_or(watch.len())
        .clamp(1, watch.len().max(1));
    let bar = Progress::new(
        opts.progress,
        &format!("sweep ({}, slurm)", s.runner),
        "points",
        summary.total - watch.len(),
        &bounds,
        slots,
    );
    let mut ended: BTreeSet<usize> = BTreeSet::new();
    // A point ends when two looks in a row find its task neither queued nor
    // running: a task requeued (after a node failure or preemption) shows
    // as active again in between, and a file system shared over the
    // network gets one poll to show the task's last writes.
    let mut inactive_once: BTreeSet<usize> = BTreeSet::new();
    let mut seen: BTreeMap<usize, Task> = BTreeMap::new();
    let mut errors_in_a_row = 0;
    let mut last_status = String::new();
    let mut accounting: BTreeMap<String, Option<Vec<Task>>> = BTreeMap::new();
    loop {
        let tasks = match queue::tasks_named(s.job_name) {
            Ok(t) => {
                errors_in_a_row = 0;
                latest_per_run(t)
            }
            Err(e) => {
                errors_in_a_row += 1;
                if errors_in_a_row >= 10 {
                    bar.finish();
                    return Err(e.into());
                }
                bar.say(&format!("warning: {e} (trying again)"));
                std::thread::sleep(slurm.poll);
                continue;
            }
        };
        let active: BTreeSet<usize> = tasks
            .iter()
            .filter(|(r, t)| watch.contains(r) && t.is_active())
            .map(|(r, _)| *r)
            .collect();
        for (r, t) in &tasks {
            if watch.contains(r) {
                seen.insert(*r, t.clone());
            }
        }
        let status = queue_status(&tasks, watch);
        if status != last_status && !status.is_empty() {
            bar.say(&format!("slurm: {status}"));
            last_status = status;
        }
        let newly: Vec<usize> = watch
            .iter()
            .filter(|r| !active.contains(r) && !ended.contains(r) && inactive_once.contains(r))
            .copied()
            .collect();
        inactive_once = watch.iter().filter(|r| !active.contains(r)).copied().collect();
        for run in &newly {
            ended.insert(*run);
            let bound = s.bounds.get(run).copied().unwrap_or(1.0);
            match s.store.state(*run) {
                PointState::Finished(o) => {
                    summary.ran += 1;
                    let ok = o.is_complete();
                    let status = if ok {
                        "ok".to_string()
                    } else {
                        format!(
                            "failed: {}",
                            o.failures.first().map_or("", |f| f.message.as_str())
                        )
                    };
                    if !ok {
                        summary.failed.push(*run);
                    }
                    bar.finished(
                        &format!("point {run}: {status} in {:.0} s", o.provenance.wall_time_s),
                        bound,
                        o.provenance.wall_time_s,
                        ok,
                    );
                }
                _ => {
                    let how = how_it_ended(s.out, *run, seen.get(run), &mut accounting);
                    bar.skipped(&format!("point {run}: {how}"), bound);
                    summary.unfinished.push((*run, how));
                }
            }
        }
        if !newly.is_empty() {
            s.store.write_results()?;
        }
        if ended.len() == watch.len() {
            break;
        }
        // The second look at a point that just left the queue comes soon.
        let quick = !inactive_once.iter().all(|r| ended.contains(r));
        std::thread::sleep(if quick { slurm.poll.min(Duration::from_secs(2)) } else { slurm.poll });
    }
    bar.finish();
    summary.failed.sort();
    Ok(())
}

/// "2 running, 3 pending (Resources)" over the watched runs' tasks.
fn queue_status(tasks: &BTreeMap<usize, Task>, watch: &BTreeSet<usize>) -> String {
    let mut counts: BTreeMap<String, usize> = BTreeMap::new();
    for (_, t) in tasks
        .iter()
        .filter(|(r, t)| watch.contains(r) && t.is_active())
    {
        let key = if t.state == "PENDING" && !t.reason.is_empty() && t.reason != "None" {
            format!("pending ({})", t.reason)
        } else {
            t.state.to_lowercase()
        };
        *counts.entry(key).or_default() += 1;
    }
    counts
        .iter()
        .map(|(k, n)| format!("{n} {k}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Why a point's task ended without `responses.json`: its exit code, the
/// state Slurm last showed (or its accounting), and where its log is.
fn how_it_ended(
    out: &Path,
    run: usize,
    seen: Option<&Task>,
    accounting: &mut BTreeMap<String, Option<Vec<Task>>>,
) -> String {
    let dir = Store::run_dir(out, run);
    // "CODE JOBID"; an exit file of another array (a task cancelled before
    // it started leaves the one of an earlier attempt) says nothing here.
    let exit = std::fs::read_to_string(dir.join(EXIT_FILE)).ok().and_then(|t| {
        let mut w = t.split_whitespace();
        let (code, job) = (w.next()?.to_string(), w.next().unwrap_or(""));
        seen.is_none_or(|s| s.job_id == job).then_some(code)
    });
    let mut state = seen.filter(|t| !t.is_active()).map(|t| t.state.clone());
    if let Some(t) = seen {
        let acct = accounting
            .entry(t.job_id.clone())
            .or_insert_with(|| queue::accounting(&t.job_id).ok().flatten());
        if let Some(a) = acct.as_ref().and_then(|a| a.iter().find(|x| x.run == run)) {
            state = Some(format!("{} ({})", a.state, a.reason));
        }
    }
    let mut parts = Vec::new();
    parts.push(match (&state, &exit, seen) {
        (Some(s), _, _) => format!("task ended {s}"),
        (None, Some(_), _) => "task ended".to_string(),
        (None, None, Some(t)) => format!("its task (last seen {}) is no longer known to Slurm", t.state),
        (None, None, None) => "its task is no longer known to Slurm".to_string(),
    });
    match exit {
        Some(code) => parts.push(format!(
            "`ft4cal run` exited with code {code} without writing responses.json"
        )),
        None => {
            parts.push("without writing its exit file (cancelled, timed out or killed)".to_string())
        }
    }
    if let Some(log) = seen
        .map(|t| {
            slurm_dir(out)
                .join("logs")
                .join(format!("{}_{run}.out", t.job_id))
        })
        .filter(|l| l.exists())
    {
        parts.push(format!("log: {}", log.display()));
    }
    parts.join("; ")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn task(job: &str, run: usize, state: &str) -> Task {
        Task {
            job_id: job.into(),
            run,
            state: state.into(),
            reason: "None".into(),
        }
    }

    #[test]
    fn the_newest_array_of_a_run_decides_and_ended_tasks_are_not_in_flight() {
        let m = latest_per_run(vec![
            task("9", 1, "CANCELLED"),
            task("12", 1, "RUNNING"),
            task("12", 2, "COMPLETED"),
            task("10", 3, "PENDING"),
            task("14", 3, "CANCELLED"),
        ]);
        assert_eq!(m[&1].job_id, "12");
        assert_eq!(m[&3].job_id, "10", "a newer array's ended task must not hide an older one still queued");
        let flying: Vec<usize> = m
            .iter()
            .filter(|(_, t)| t.is_active())
            .map(|(r, _)| *r)
            .collect();
        assert_eq!(flying, vec![1, 3]);
    }

    #[test]
    fn queue_status_counts_states_and_reasons_of_the_watched_runs() {
        let mut m = BTreeMap::new();
        m.insert(1, task("5", 1, "RUNNING"));
        m.insert(
            2,
            Task {
                reason: "Resources".into(),
                ..task("5", 2, "PENDING")
            },
        );
        m.insert(3, task("5", 3, "COMPLETED"));
        m.insert(4, task("5", 4, "RUNNING"));
        let watch: BTreeSet<usize> = [1, 2, 3].into();
        assert_eq!(queue_status(&m, &watch), "1 pending (Resources), 1 running");
    }
}
