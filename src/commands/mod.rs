//! One module per command; each turns its validated arguments into library calls.

mod calibrate;
mod crosscheck;
mod design;
mod fidelity;
mod fit;
mod gen_deck;
mod invert;
mod run;
mod sweep;

use crate::cli::{Command, Runner};

/// The LIGGGHTS runner for design points, or the one refusal of
/// `--runner native` shared by `run`, `sweep` and `calibrate`.
pub fn point_runner(runner: Runner, ranks: Option<u32>) -> anyhow::Result<ft4cal::sweep::LiggghtsRunner> {
    match runner {
        Runner::Liggghts => Ok(ft4cal::sweep::LiggghtsRunner {
            options: ft4cal::engine::RunOptions { ranks: ranks.map(|r| r as usize), ..Default::default() },
        }),
        Runner::Native => anyhow::bail!(
            "--runner native: the native engine cannot run whole FT4 scenes yet (it mirrors the contact laws only; see `ft4cal crosscheck`); use --runner liggghts"
        ),
    }
}

/// The run options of `--tests`, `--ranks`, `--jobs` for `scene` (jobs
/// default to the ranks of one stage); test names are checked here.
pub fn run_options(a: &crate::cli::StageArgs, scene: &ft4cal::config::scene::Scene) -> anyhow::Result<ft4cal::engine::RunOptions> {
    use ft4cal::config::scene::TestKind;
    let tests = a.tests.as_deref().map(TestKind::parse_list).transpose().map_err(anyhow::Error::msg)?;
    Ok(ft4cal::engine::RunOptions {
        tests,
        ranks: a.ranks.map(|r| r as usize),
        jobs: a.jobs.unwrap_or(a.ranks.map_or(scene.numerics.ranks, |r| r as usize)),
        ..Default::default()
    })
}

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
    }
}
