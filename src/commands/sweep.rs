//! `ft4cal sweep`: run every design point of a study (resumable).

use crate::cli::SweepArgs;
use ft4cal::config::Study;
use ft4cal::engine::Runner;
use ft4cal::sweep::{PointRunner, SweepOptions, run_sweep};

pub fn run(a: &SweepArgs) -> anyhow::Result<()> {
    if a.exec.executor == crate::cli::ExecutorArg::Slurm && a.cores.jobs.is_some() {
        anyhow::bail!("--jobs is the local executor's core budget: with --executor slurm each array task asks Slurm for --ranks cores, and --array-limit bounds the tasks at once");
    }
    let study = Study::load(&a.study)?;
    let runner = Runner::from(a.runner);
    let points = PointRunner { runner, options: super::run_options(&a.cores) };
    let opts = SweepOptions { jobs: a.cores.jobs.map(|j| j as usize), retry_failed: a.retry_failed, progress: ft4cal::progress::ProgressMode::from_quiet(a.quiet), changed: a.changed.into(), executor: super::executor(&a.exec, &study)? };
    let s = run_sweep(&study, &points, &a.out, &opts)?;
    let failed = if s.failed.is_empty() { String::new() } else { format!(" (runs {:?}; see DIR/results.csv `message`)", s.failed) };
    eprintln!("sweep: {} points, {} already finished, {} run now, {} failed{failed}", s.total, s.already_done, s.ran, s.failed.len());
    if let Some(u) = s.utilisation {
        eprintln!("sweep: the cores were busy {:.0} % of the time (DIR/sweep.json)", 100.0 * u);
    }
    if !s.changed.is_empty() {
        let what = if a.changed.keep_changed { "kept on purpose" } else { "run again" };
        eprintln!("sweep: runs {:?} had been computed from other inputs: {what}", s.changed);
    }
    for id in &s.waited_for {
        eprintln!("sweep: waited for Slurm array {id}, found queued or running");
    }
    for id in &s.submitted {
        eprintln!("sweep: submitted Slurm array {id}");
    }
    for (run, how) in &s.unfinished {
        eprintln!("sweep: point {run} has no results: {how}; the same command submits it again");
    }
    if let Some(script) = &s.emitted {
        eprintln!("sweep: wrote {} (nothing submitted). Submit it with\n  sbatch {}\nthen run this command again without --emit-only to wait for the array and collect its results", script.display(), script.display());
        return Ok(());
    }
    eprintln!("results: {}", a.out.join("results.csv").display());
    Ok(())
}
