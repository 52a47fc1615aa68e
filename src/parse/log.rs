//! The LIGGGHTS log / screen text: thermo blocks, errors, warnings, the
//! version line, atom counts, `Loop time` lines and signs of trouble.
//!
//! Shape of the text (LIGGGHTS 3.8): each `run` prints `Memory usage per
//! processor = …`, then a header line of thermo column names (prefixes
//! `f_`/`v_`/`c_` stripped by LIGGGHTS; kept here exactly as printed, e.g.
//! `Step Atoms KinEng rke zmax`), then data lines, interleaved with other
//! text (`WARNING: …`, `insertion: …`, `INFO: …`), and `Loop time of …`
//! ends the block. A run killed hard has no `Loop time` line (its block is
//! reported truncated); a run stopped by SIGTERM prints `SIGINT/SIGTERM
//! caught` and a `Loop time` line whose step count is the *requested* one,
//! so steps are counted from the `Step` column when it exists. A header is
//! the line after `Memory usage …`, or (`run N pre no` prints no such line)
//! a line of words followed by a row of as many numbers.
//! `thermo_modify line multi` output is not supported.

use super::lines::{Line, fields, last_line_complete, lines};
use super::number::{parse_field, parse_unsigned};
use super::table::{NonFinite, Table};
use super::{ParseError, read_text};
use nom::bytes::complete::{tag, take_till};
use nom::character::complete::{space0, space1, u32 as nom_u32, u64 as nom_u64};
use nom::{IResult, Parser};
use std::path::Path;

/// Everything ft4cal reads from one LIGGGHTS log or screen capture.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize)]
pub struct LiggghtsLog {
    /// The version banner, if present.
    pub version: Option<LiggghtsVersion>,
    /// One entry per `run` (thermo block), in order.
    pub runs: Vec<ThermoRun>,
    /// Every `ERROR: …` / `ERROR on proc N: …` line.
    pub errors: Vec<LiggghtsError>,
    /// Every `WARNING: …` line.
    pub warnings: Vec<LogMessage>,
    /// `Lost atoms: original N current M` messages (warning or error).
    pub lost_atoms: Vec<LostAtoms>,
    /// LIGGGHTS caught SIGINT/SIGTERM and stopped the run early.
    pub interrupted: bool,
}

/// The version banner, e.g. `LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0, …)`.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct LiggghtsVersion {
    /// e.g. `LIGGGHTS-PUBLIC 3.8.0`.
    pub version: String,
    /// The whole banner line.
    pub banner: String,
}

/// One thermo block: the table of one `run`.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ThermoRun {
    /// 1-based line of the header.
    pub header_line: usize,
    /// The data, columns named as printed (`Step`, `Atoms`, `KinEng`, …).
    pub table: Table,
    /// The `Loop time` line that closed the block; `None` when truncated.
    pub loop_time: Option<LoopTime>,
    /// A final partial data line was dropped (output cut mid-line).
    pub partial_last_line: bool,
}

/// `Loop time of W on P procs for S steps with A atoms`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct LoopTime {
    /// 1-based line.
    pub line: usize,
    /// Wall-clock time of the run \[s\].
    pub wall_s: f64,
    /// MPI ranks.
    pub procs: u32,
    /// Steps as printed (the requested count, also for interrupted runs).
    pub steps: u64,
    /// Atoms at the end of the run.
    pub atoms: u64,
}

/// An `ERROR` line.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct LiggghtsError {
    /// 1-based line in the log.
    pub line: usize,
    /// The LIGGGHTS message without the `ERROR:` prefix and without the
    /// trailing source location, e.g. `Invalid fix style: "wall/granx"`.
    pub message: String,
    /// `N` of `ERROR on proc N:`.
    pub proc: Option<u32>,
    /// The LIGGGHTS source location, e.g. `./src/modify.cpp:850`.
    pub source_location: Option<String>,
    /// A file the message names (e.g. `does_not_exist.stl` of `Cannot open
    /// mesh file does_not_exist.stl`): the last word with a file extension.
    pub named_file: Option<String>,
    /// A line number the message names (e.g. an STL element's `(line 12)`).
    pub named_line: Option<usize>,
    /// The last non-empty, non-data line before the error. In a `-log`
    /// file, which echoes every command, this is the failing command; find
    /// it in the deck with [`locate_command`].
    pub preceding_line: Option<String>,
}

/// A free-text message (warning) with its line.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct LogMessage {
    /// 1-based line.
    pub line: usize,
    /// Text after `WARNING:` (or `WARNING on proc N:`).
    pub text: String,
}

/// A `Lost atoms` message. (LIGGGHTS 3.8 prints the current count for both
/// numbers in its warning; the thermo `Atoms` column shows the real drop,
/// see [`ThermoRun::atom_drops`].)
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct LostAtoms {
    /// 1-based line.
    pub line: usize,
    pub original: Option<u64>,
    pub current: Option<u64>,
    /// Was it an `ERROR` (run aborted) rather than a warning?
    pub fatal: bool,
}

/// Measured cost of the completed runs of a log.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Throughput {
    /// Σ over runs of steps × mean atom count.
    pub atom_steps: f64,
    /// Σ of the `Loop time` wall times \[s\].
    pub wall_s: f64,
    /// MPI ranks (of the last run).
    pub procs: u32,
}

impl Throughput {
    /// Atom-steps per second of wall time.
    pub fn atom_steps_per_s(&self) -> f64 {
        self.atom_steps / self.wall_s
    }

    /// Atom-steps per second per MPI rank.
    pub fn atom_steps_per_s_per_core(&self) -> f64 {
        self.atom_steps_per_s() / f64::from(self.procs.max(1))
    }
}

impl ThermoRun {
    /// No `Loop time` line closed this block (run killed or aborted).
    pub fn is_truncated(&self) -> bool {
        self.loop_time.is_none()
    }

    /// Steps actually run: the span of the `Step` column when present
    /// (right for interrupted runs), else the `Loop time` count.
    pub fn steps_run(&self) -> Option<u64> {
        if let Ok(step) = self.table.column("Step")
            && let (Some(first), Some(last)) = (step.first(), step.last())
            && first.is_finite()
            && last.is_finite()
            && last >= first
        {
            return Some((last - first) as u64);
        }
        self.loop_time.map(|l| l.steps)
    }

    /// Decreases of the `Atoms` column within the block, as
    /// `(line, before, after)`: atoms lost during the run (deliberate
    /// deletions happen between runs and do not show here).
    pub fn atom_drops(&self) -> Vec<(usize, f64, f64)> {
        let Ok(atoms) = self.table.column("Atoms") else {
            return Vec::new();
        };
        atoms
            .windows(2)
            .enumerate()
            .filter(|(_, w)| w[1] < w[0])
            .map(|(i, w)| (self.table.source_line(i + 1).unwrap_or(0), w[0], w[1]))
            .collect()
    }

    /// Mean of the `Atoms` column, else the `Loop time` atom count.
    fn mean_atoms(&self) -> Option<f64> {
        if let Ok(a) = self.table.column("Atoms")
            && !a.is_empty()
        {
            return Some(a.iter().sum::<f64>() / a.len() as f64);
        }
        self.loop_time.map(|l| l.atoms as f64)
    }
}

impl LiggghtsLog {
    /// The atom count at the end: the last `Loop time` count, else the last
    /// value of an `Atoms` thermo column.
    pub fn atom_count(&self) -> Option<u64> {
        for run in self.runs.iter().rev() {
            if let Some(l) = run.loop_time {
                return Some(l.atoms);
            }
            if let Ok(a) = run.table.column("Atoms")
                && let Some(v) = a.last()
                && v.is_finite()
                && *v >= 0.0
            {
                return Some(*v as u64);
            }
        }
        None
    }

    /// The last run ended without a `Loop time` line.
    pub fn is_truncated(&self) -> bool {
        self.runs.last().is_some_and(|r| r.is_truncated())
    }

    /// No error, no interruption, last block closed.
    pub fn is_complete(&self) -> bool {
        self.errors.is_empty() && !self.interrupted && !self.is_truncated()
    }

    /// Every non-finite thermo value, with the index of its run.
    pub fn non_finite(&self) -> Vec<(usize, NonFinite)> {
        self.runs
            .iter()
            .enumerate()
            .flat_map(|(i, r)| r.table.non_finite().into_iter().map(move |n| (i, n)))
            .collect()
    }

    /// Cost of the runs that have a `Loop time` line (steps from
    /// [`ThermoRun::steps_run`], atoms the mean of the `Atoms` column).
    /// `None` when no run completed or the wall time is zero.
    pub fn throughput(&self) -> Option<Throughput> {
        let mut t = Throughput {
            atom_steps: 0.0,
            wall_s: 0.0,
            procs: 1,
        };
        let mut any = false;
        for run in &self.runs {
            let (Some(l), Some(steps), Some(atoms)) = (run.loop_time, run.steps_run(), run.mean_atoms()) else {
                continue;
            };
            any = true;
            t.atom_steps += steps as f64 * atoms;
            t.wall_s += l.wall_s;
            t.procs = l.procs;
        }
        (any && t.wall_s > 0.0).then_some(t)
    }

    /// One sentence per sign of trouble (errors, interruption, truncated
    /// block, lost atoms, atom drops, non-finite values); empty when clean.
    pub fn problems(&self) -> Vec<String> {
        let mut out = Vec::new();
        for e in &self.errors {
            out.push(format!("line {}: LIGGGHTS error: {}", e.line, e.message));
        }
        if self.interrupted {
            out.push("LIGGGHTS caught SIGINT/SIGTERM and stopped early".to_string());
        }
        if let Some(r) = self.runs.last().filter(|r| r.is_truncated()) {
            out.push(format!(
                "thermo block starting at line {} has no `Loop time` line (run killed or aborted)",
                r.header_line
            ));
        }
        for l in &self.lost_atoms {
            out.push(format!("line {}: lost atoms reported", l.line));
        }
        for r in &self.runs {
            for (line, a, b) in r.atom_drops() {
                out.push(format!("line {line}: atom count fell from {a} to {b} during a run"));
            }
        }
        for (_, n) in self.non_finite() {
            out.push(format!(
                "line {}: non-finite thermo value {} in column `{}`",
                n.line, n.value, n.column
            ));
        }
        out
    }
}

/// Parse a whole log or screen capture.
pub fn parse_log(text: &str) -> Result<LiggghtsLog, ParseError> {
    let all = lines(text);
    let last_complete = last_line_complete(text);
    let mut log = LiggghtsLog::default();
    let mut open: Option<ThermoRun> = None;
    let mut expect_header = false;
    let mut preceding: Option<String> = None;

    for (idx, line) in all.iter().enumerate() {
        let t = line.text.trim();
        if t.is_empty() {
            continue;
        }
        let is_last = idx + 1 == all.len();
        if let Ok((_, (proc, message))) = error_line(t) {
            close(&mut log, &mut open);
            log.errors
                .push(make_error(line.number, proc, message, preceding.clone()));
            if let Some(l) = lost_atoms(message, line.number, true) {
                log.lost_atoms.push(l);
            }
            preceding = Some(t.to_string());
            continue;
        }
        if let Ok((_, text)) = warning_line(t) {
            log.warnings.push(LogMessage {
                line: line.number,
                text: text.trim().to_string(),
            });
            if let Some(l) = lost_atoms(text, line.number, false) {
                log.lost_atoms.push(l);
            }
            continue;
        }
        if let Ok((_, lt)) = loop_time_line(t) {
            let lt = LoopTime {
                line: line.number,
                ..lt
            };
            match open.take() {
                Some(mut run) => {
                    run.loop_time = Some(lt);
                    log.runs.push(run);
                }
                None => log.runs.push(ThermoRun {
                    header_line: line.number,
                    table: Table::new(format!("thermo run {}", log.runs.len() + 1), Vec::new()),
                    loop_time: Some(lt),
                    partial_last_line: false,
                }),
            }
            continue;
        }
        if log.version.is_none()
            && let Ok((_, v)) = version_line(t)
        {
            log.version = Some(LiggghtsVersion {
                version: v.trim().to_string(),
                banner: t.to_string(),
            });
            continue;
        }
        if t.contains("SIGINT/SIGTERM caught") {
            log.interrupted = true;
        }
        if t.starts_with("Memory usage per processor") {
            close(&mut log, &mut open);
            expect_header = true;
            continue;
        }
        let fs = fields(line.text);
        let first_is_number = parse_field(fs[0].text).is_some();
        let all_words = fs.iter().all(|f| parse_field(f.text).is_none());
        let header_by_shape = all_words && open.is_none() && next_is_data_row(&all[idx + 1..], fs.len());
        if all_words && (expect_header || header_by_shape) {
            expect_header = false;
            close(&mut log, &mut open);
            let columns = fs.iter().map(|f| f.text.to_string()).collect();
            open = Some(ThermoRun {
                header_line: line.number,
                table: Table::new(
                    format!("thermo run {} (line {})", log.runs.len() + 1, line.number),
                    columns,
                ),
                loop_time: None,
                partial_last_line: false,
            });
            continue;
        }
        expect_header = false;
        if first_is_number && let Some(run) = open.as_mut() {
            match data_row(line, run.table.columns().len()) {
                Ok(values) => run.table.push_row(&values, line.number),
                Err(_) if is_last && !last_complete => run.partial_last_line = true,
                Err(e) => return Err(e),
            }
            continue;
        }
        preceding = Some(t.to_string());
    }
    close(&mut log, &mut open);
    Ok(log)
}

/// Read and parse a log or screen file.
pub fn parse_log_file(path: &Path) -> Result<LiggghtsLog, ParseError> {
    parse_log(&read_text(path)?).map_err(|e| e.with_path(path))
}

/// The 1-based line of the deck where `command` (e.g.
/// [`LiggghtsError::preceding_line`]) was given: the last line whose
/// whitespace-normalised text equals it; failing that (LIGGGHTS echoes
/// commands after `${var}` substitution), the last line with the same first
/// two words (command and fix/variable id, e.g. `fix head`). `None` when
/// neither is found.
pub fn locate_command(deck: &str, command: &str) -> Option<usize> {
    let want: Vec<&str> = command.split_whitespace().collect();
    if want.is_empty() {
        return None;
    }
    let deck_lines = lines(deck);
    let exact = deck_lines
        .iter()
        .rev()
        .find(|l| l.text.split_whitespace().eq(want.iter().copied()));
    if let Some(l) = exact {
        return Some(l.number);
    }
    if want.len() < 2 {
        return None;
    }
    deck_lines
        .iter()
        .rev()
        .find(|l| l.text.split_whitespace().take(2).eq(want.iter().take(2).copied()))
        .map(|l| l.number)
}

/// A line the deck printed on purpose (`print "FT4CAL …"`), found by its
/// leading word.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Marker {
    /// 1-based line.
    pub line: usize,
    /// The words after the prefix that are not `key=value` pairs, in order.
    pub words: Vec<String>,
    /// `key=value` pairs whose value parses as a number (nan/inf included).
    pub values: Vec<(String, f64)>,
    /// The whole line, trimmed.
    pub text: String,
}

impl Marker {
    /// The value of `key=…`, if present.
    pub fn value(&self, key: &str) -> Option<f64> {
        self.values.iter().find(|(k, _)| k == key).map(|(_, v)| *v)
    }
}

/// Every line whose first whitespace-separated word is `prefix` (e.g.
/// `FT4CAL`), split into words and `key=value` numbers. Echoed commands
/// (`print "FT4CAL …"`) start with `print` and are not matched.
pub fn markers(text: &str, prefix: &str) -> Vec<Marker> {
    lines(text)
        .iter()
        .filter_map(|l| {
            let mut it = l.text.split_whitespace();
            if it.next() != Some(prefix) {
                return None;
            }
            let mut m = Marker {
                line: l.number,
                words: Vec::new(),
                values: Vec::new(),
                text: l.text.trim().to_string(),
            };
            for w in it {
                match w.split_once('=').and_then(|(k, v)| parse_field(v).map(|v| (k, v))) {
                    Some((k, v)) if !k.is_empty() => m.values.push((k.to_string(), v)),
                    _ => m.words.push(w.to_string()),
                }
            }
            Some(m)
        })
        .collect()
}

/// Is the next non-blank line a row of `n` numbers? (Identifies a thermo
/// header that has no `Memory usage` line before it, as after
/// `run N pre no`.)
fn next_is_data_row(rest: &[Line<'_>], n: usize) -> bool {
    rest.iter().find(|l| !l.text.trim().is_empty()).is_some_and(|l| {
        let fs = fields(l.text);
        fs.len() == n && fs.iter().all(|f| parse_field(f.text).is_some())
    })
}

fn close(log: &mut LiggghtsLog, open: &mut Option<ThermoRun>) {
    if let Some(run) = open.take() {
        log.runs.push(run);
    }
}

/// All fields of a data line as numbers, exactly `ncols` of them.
pub(crate) fn data_row(line: &Line<'_>, ncols: usize) -> Result<Vec<f64>, ParseError> {
    let fs = fields(line.text);
    let mut values = Vec::with_capacity(fs.len());
    for f in &fs {
        match parse_field(f.text) {
            Some(v) => values.push(v),
            None => {
                return Err(ParseError::syntax(
                    line.number,
                    f.column,
                    format!("expected a number (or nan/inf), found `{}`", f.text),
                ));
            }
        }
    }
    if values.len() != ncols {
        let column = if values.len() > ncols {
            fs[ncols].column
        } else {
            line.text.chars().count() + 1
        };
        return Err(ParseError::syntax(
            line.number,
            column,
            format!("expected {ncols} values (one per column), found {}", values.len()),
        ));
    }
    Ok(values)
}

fn make_error(line: usize, proc: Option<u32>, message: &str, preceding: Option<String>) -> LiggghtsError {
    let message = message.trim();
    let (message, source_location) = split_source_location(message);
    LiggghtsError {
        line,
        message: message.to_string(),
        proc,
        source_location,
        named_file: named_file(message),
        named_line: named_line(message),
        preceding_line: preceding,
    }
}

/// Split `msg (./src/file.cpp:123)` into the message and the location.
fn split_source_location(message: &str) -> (&str, Option<String>) {
    if let Some(stripped) = message.strip_suffix(')')
        && let Some(open) = stripped.rfind('(')
    {
        let inner = &stripped[open + 1..];
        if let Some((file, num)) = inner.rsplit_once(':')
            && !file.is_empty()
            && parse_unsigned(num).is_some()
        {
            return (message[..open].trim_end(), Some(inner.to_string()));
        }
    }
    (message, None)
}

/// The last word of a message that looks like a file name: `stem.ext` with
/// a short alphanumeric extension that starts with a letter (so numbers
/// like `1.5e-3` are not taken).
fn named_file(message: &str) -> Option<String> {
    message
        .split_whitespace()
        .map(|w| w.trim_matches(|c: char| matches!(c, '"' | '\'' | ',' | ';' | ':' | '(' | ')')))
        .rev()
        .find(|w| {
            w.rsplit_once('.').is_some_and(|(stem, ext)| {
                !stem.is_empty()
                    && (1..=8).contains(&ext.len())
                    && ext.chars().all(|c| c.is_ascii_alphanumeric())
                    && ext.starts_with(|c: char| c.is_ascii_alphabetic())
            })
        })
        .map(str::to_string)
}

/// A `line N` mention inside a message.
fn named_line(message: &str) -> Option<usize> {
    let mut rest = message;
    while let Some(i) = rest.find("line ") {
        rest = &rest[i + 5..];
        let digits: String = rest.chars().take_while(|c| c.is_ascii_digit()).collect();
        if let Ok(n) = digits.parse::<usize>() {
            return Some(n);
        }
    }
    None
}

/// `ERROR: msg` or `ERROR on proc N: msg`.
fn error_line(input: &str) -> IResult<&str, (Option<u32>, &str)> {
    let (rest, _) = tag("ERROR").parse(input)?;
    let (rest, proc) = nom::combinator::opt((tag(" on proc "), nom_u32).map(|(_, p)| p)).parse(rest)?;
    let (rest, _) = tag(":").parse(rest)?;
    Ok(("", (proc, rest)))
}

/// `WARNING: msg` or `WARNING on proc N: msg`.
fn warning_line(input: &str) -> IResult<&str, &str> {
    let (rest, _) = tag("WARNING").parse(input)?;
    let (rest, _) = nom::combinator::opt((tag(" on proc "), nom_u32)).parse(rest)?;
    let (rest, _) = tag(":").parse(rest)?;
    Ok(("", rest))
}

/// `LIGGGHTS (Version <version>, …)`.
fn version_line(input: &str) -> IResult<&str, &str> {
    let (rest, _) = (tag("LIGGGHTS"), space0, tag("("), space0, tag("Version"), space1).parse(input)?;
    take_till(|c| c == ',' || c == ')').parse(rest)
}

/// `Loop time of W on P procs for S steps with A atoms…`.
fn loop_time_line(input: &str) -> IResult<&str, LoopTime> {
    let (rest, (_, wall_s, _, procs, _, steps, _, atoms)) = (
        tag("Loop time of "),
        super::number::number,
        tag(" on "),
        nom_u32,
        (tag(" procs"), take_till(|c| c == 'f'), tag("for ")),
        nom_u64,
        tag(" steps with "),
        nom_u64,
    )
        .parse(input)?;
    Ok((
        rest,
        LoopTime {
            line: 0,
            wall_s,
            procs,
            steps,
            atoms,
        },
    ))
}

/// `… Lost atoms: original N current M …` inside a message.
fn lost_atoms(message: &str, line: usize, fatal: bool) -> Option<LostAtoms> {
    let i = message.find("Lost atoms")?;
    let rest = &message[i..];
    let number_after = |key: &str| -> Option<u64> {
        let j = rest.find(key)? + key.len();
        let digits: String = rest[j..]
            .trim_start()
            .chars()
            .take_while(|c| c.is_ascii_digit())
            .collect();
        digits.parse().ok()
    };
    Some(LostAtoms {
        line,
        original: number_after("original"),
        current: number_after("current"),
        fatal,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn loop_time_line_parses() {
        let (_, l) = loop_time_line(
            "Loop time of 2.59949 on 1 procs for 10000000 steps with 600 atoms, finish time Sun Dec 13 09:06:50 2026",
        )
        .unwrap();
        assert_eq!((l.wall_s, l.procs, l.steps, l.atoms), (2.59949, 1, 10_000_000, 600));
    }

    #[test]
    fn error_line_splits_message_and_source() {
        let log = parse_log("ERROR on proc 0: Cannot open mesh file x.stl (./src/input_mesh_tri.cpp:105)\n").unwrap();
        let e = &log.errors[0];
        assert_eq!(e.message, "Cannot open mesh file x.stl");
        assert_eq!(e.proc, Some(0));
        assert_eq!(e.source_location.as_deref(), Some("./src/input_mesh_tri.cpp:105"));
        assert_eq!(e.named_file.as_deref(), Some("x.stl"));
        assert_eq!(named_file("Invalid fix style: \"wall/granx\""), None);
        assert_eq!(
            named_file("Cannot open restart file ../fill/fill.restart"),
            Some("../fill/fill.restart".into())
        );
        assert_eq!(named_file("value 1.5e-3 too small"), None);
        assert_eq!(
            (
                named_file("Mesh h.stl: element 3 (line 12) has 7 neighs"),
                named_line("element 3 (line 12) has")
            ),
            (Some("h.stl".into()), Some(12))
        );
    }

    #[test]
    fn bad_data_line_inside_a_block_is_located() {
        let text = "Memory usage per processor = 4 Mbytes\nStep Atoms\n0 10\n100 1x\n200 10\n";
        let e = parse_log(text).unwrap_err();
        assert_eq!(e.location(), Some((4, 5)), "{e}");
        let text = "Memory usage per processor = 4 Mbytes\nStep Atoms\n0 10 7\n";
        assert_eq!(parse_log(text).unwrap_err().location(), Some((3, 6)));
    }

    #[test]
    fn locate_command_finds_the_last_matching_deck_line() {
        let deck = "run 10\nfix  bad all\trun 5\nfix bad all run 5\nfix head all mesh/surface file ${f}\nrun 7\n";
        assert_eq!(locate_command(deck, "fix bad all run 5"), Some(3));
        assert_eq!(locate_command(deck, "fix head all mesh/surface file h.stl"), Some(4));
        assert_eq!(locate_command(deck, "nope"), None);
        assert_eq!(
            locate_command(deck, "run 9"),
            None,
            "`run 9` is neither a deck line nor its first two words"
        );
    }

    #[test]
    fn markers_split_words_and_values() {
        let text = "print \"FT4CAL window a ${n}\"\nFT4CAL window step1 3 sigma=2987.5 tau=nan\nFT4CAL capped step2\n";
        let m = markers(text, "FT4CAL");
        assert_eq!(m.len(), 2);
        assert_eq!(
            (m[0].line, m[0].words.clone()),
            (2, vec!["window".to_string(), "step1".into(), "3".into()])
        );
        assert_eq!(m[0].value("sigma"), Some(2987.5));
        assert!(m[0].value("tau").unwrap().is_nan());
        assert_eq!(m[1].words, ["capped", "step2"]);
    }
}
