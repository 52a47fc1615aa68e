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

use crate::cli::{Command, CoreArgs, StageArgs};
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
    let ranks = cores.ranks.map(|r| r as usize);
    RunOptions { ranks, jobs: cores.jobs.map(|j| j as usize).or(ranks).unwrap_or(1), ..RunOptions::default() }
}

/// The run options of one scene's `--tests`, `--ranks`, `--jobs`; jobs
/// default to the ranks of one stage of `scene`.
fn stage_options(a: &StageArgs, scene: &ft4cal::config::scene::Scene) -> RunOptions {
    let mut o = run_options(&a.cores);
    o.tests = a.tests.clone();
    if a.cores.jobs.is_none() {
        o.jobs = o.ranks_for(scene);
    }
    o
}
