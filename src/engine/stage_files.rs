//! What every engine checks in the files a stage leaves (the series, the
//! restart, the `FT4CAL` markers of its log), the same way.

use super::output::FailureKind;
use crate::deck::{SERIES_FILE, Stage};
use crate::parse::{PrintFile, markers};
use std::path::Path;

/// The hold loops a stage's log says reached their window cap
/// (`FT4CAL capped <label>`), and the warning for each.
pub fn capped_loops(stage: &Stage, log: &str) -> (Vec<String>, Vec<String>) {
    let loops: Vec<String> = markers(log, "FT4CAL").iter().filter(|m| m.words.first().is_some_and(|w| w == "capped")).map(|m| m.words[1..].join(" ")).collect();
    let warnings = loops.iter().map(|l| format!("{}: loop `{l}` reached its window cap before its criterion", stage.name)).collect();
    (loops, warnings)
}

/// What is wrong with the outputs of a stage that ran to its end: a
/// non-finite value in the series, no series, or a restart not written.
pub fn output_problem(stage: &Stage, dir: &Path, series: Option<&PrintFile>) -> Option<(FailureKind, String)> {
    let problem = match series {
        Some(p) => p.non_finite().first().map(|n| (FailureKind::Nan, format!("{SERIES_FILE} line {}: {} in column `{}`", n.line, n.value, n.column))),
        None => Some((FailureKind::NoOutput, format!("{SERIES_FILE} missing or unreadable"))),
    };
    problem.or_else(|| stage.restart.as_ref().filter(|r| !dir.join(r).is_file()).map(|r| (FailureKind::NoOutput, format!("{r} was not written"))))
}
