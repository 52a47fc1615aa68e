//! One module per command; each turns its parsed arguments into library calls.

mod calibrate;
mod crosscheck;
mod design;
mod export;
mod fidelity;
mod fit;
mod gen_deck;
mod invert;
mod plan;
mod report;
mod run;
mod stability;
mod sweep;

use crate::cli::{Command, CoreArgs, ExecutorArg, ExecutorArgs, LauncherArg, StageArgs};
use anyhow::bail;
use ft4cal::engine::RunOptions;

/// Run one command.
pub fn dispatch(command: Command) -> anyhow::Result<()> {
    match command {
        Command::Design(a) => design::run(&a),
        Command::GenDeck(a) => gen_deck::run(&a),
        Command::Run(a) => run::run(&a),
        Command::Sweep(a) => sweep::run(&a),
        Command::Fit(a) => fit::run(&a),
        Command::Invert(a) => invert::run(&a),
        Command::Calibrate(a) => calibrate::run(&a),
        Command::Crosscheck(a) => crosscheck::run(&a),
        Command::Fidelity(a) => fidelity::run(&a),
        Command::Plan(a) => plan::run(&a),
        Command::Stability(a) => stability::run(&a),
        Command::Export(a) => export::run(&a),
        Command::Report(a) => report::run(&a),
    }
}

/// The run options of `--ranks` and `--jobs` (`None`: decided from the
/// scene: its ranks, and as many cores as one stage uses).
fn run_options(cores: &CoreArgs) -> RunOptions {
    let ranks = cores.ranks;
    RunOptions { ranks, jobs: cores.jobs.map(|j| j as usize).or(ranks.map(|r| r.least())).unwrap_or(1), ..RunOptions::default() }
}

/// The run options of one scene's `--tests`, `--ranks`, `--jobs`; jobs
/// default to the ranks of one stage of `scene`.
fn stage_options(a: &StageArgs, scene: &ft4cal::config::scene::Scene) -> RunOptions {
    let mut o = run_options(&a.cores);
    o.tests = a.tests.clone();
    if a.cores.jobs.is_none() {
        o.jobs = o.ranks_for(scene).least();
    }
    o
}

/// The executor of `--executor` and its Slurm flags, over the study's
/// `[slurm]` table (flags win; `--sbatch` lines come after the study's).
fn executor(a: &ExecutorArgs, study: &ft4cal::config::Study) -> anyhow::Result<ft4cal::sweep::Executor> {
    use ft4cal::sweep::slurm::{MpiLauncher, SlurmOptions};
    if a.executor == ExecutorArg::Local {
        let given = [
            ("--partition", a.partition.is_some()),
            ("--time", a.time.is_some()),
            ("--array-limit", a.array_limit.is_some()),
            ("--sbatch", !a.sbatch.is_empty()),
            ("--emit-only", a.emit_only),
            ("--mpi-launcher", a.mpi_launcher.is_some()),
            ("--poll-interval", a.poll_interval.is_some()),
        ];
        if let Some((flag, _)) = given.iter().find(|(_, g)| *g) {
            bail!("{flag} is a Slurm option: give it with --executor slurm");
        }
        return Ok(ft4cal::sweep::Executor::Local);
    }
    let poll = a.poll_interval.unwrap_or(10.0);
    // Slurm forgets an ended job after MinJobAge (300 s by default): a
    // longer interval would miss how tasks ended.
    if !(poll.is_finite() && (0.1..=120.0).contains(&poll)) {
        bail!("--poll-interval {poll}: give seconds between 0.1 and 120 (Slurm keeps an ended job's state for MinJobAge, 300 s by default)");
    }
    let s = &study.slurm;
    Ok(ft4cal::sweep::Executor::Slurm(SlurmOptions {
        partition: a.partition.clone().or_else(|| s.partition.clone()),
        time: a.time.clone().or_else(|| s.time.clone()),
        array_limit: a.array_limit.map(|k| k as usize).or(s.array_limit),
        sbatch: s.sbatch.iter().chain(&a.sbatch).cloned().collect(),
        emit_only: a.emit_only,
        launcher: match a.mpi_launcher {
            Some(LauncherArg::Srun) => MpiLauncher::Srun,
            _ => MpiLauncher::Mpirun,
        },
        poll: std::time::Duration::from_secs_f64(poll),
    }))
}
