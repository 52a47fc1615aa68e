//! `ft4cal sweep`: run every design point of a study (resumable).

use crate::cli::SweepArgs;
use ft4cal::config::Study;
use ft4cal::sweep::{run_sweep, SweepOptions};

pub fn run(a: &SweepArgs) -> anyhow::Result<()> {
    let study = Study::load(&a.study)?;
    let runner = super::point_runner(a.runner, a.ranks)?;
    let opts = SweepOptions { jobs: a.jobs.max(1), retry_failed: a.retry_failed, progress: !a.quiet };
    let s = run_sweep(&study, &runner, &a.out, &opts)?;
    eprintln!(
        "sweep: {} points, {} already finished, {} run now, {} failed{}",
        s.total,
        s.already_done,
        s.ran,
        s.failed.len(),
        if s.failed.is_empty() { String::new() } else { format!(" (runs {:?}; see DIR/results.csv `message`)", s.failed) }
    );
    eprintln!("results: {}", a.out.join("results.csv").display());
    Ok(())
}
