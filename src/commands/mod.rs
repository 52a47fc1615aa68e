//! One module per command; each turns its validated arguments into library calls.

mod calibrate;
mod crosscheck;
mod design;
mod fit;
mod gen_deck;
mod invert;
mod run;
mod sweep;

use crate::cli::Command;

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
    }
}
