//! The `ft4cal` binary: parse the command line, run one command, report errors.

mod cli;
mod commands;

use clap::Parser;

fn main() -> std::process::ExitCode {
    // Output piped into a reader that stops early (`ft4cal design … | head`)
    // ends the program quietly, as it does any Unix tool, instead of a
    // panic in `println!` on the broken pipe. Rust ignores SIGPIPE by
    // default; ft4cal writes to no child's stdin, so nothing else sees it.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = cli::Cli::parse();
    match commands::dispatch(cli.command) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", error_chain(&e));
            std::process::ExitCode::FAILURE
        }
    }
}

/// The error and its causes joined by `: `, skipping a cause whose text the
/// message before it already carries (many messages quote their source).
fn error_chain(e: &anyhow::Error) -> String {
    let mut out = String::new();
    for cause in e.chain() {
        let text = cause.to_string();
        if !out.contains(&text) {
            if !out.is_empty() {
                out.push_str(": ");
            }
            out.push_str(&text);
        }
    }
    out
}
