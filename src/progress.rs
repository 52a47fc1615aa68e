//! Live progress of long work (stages of a run, points of a sweep) on
//! stderr: a bar on a terminal, plain lines without one, nothing when quiet.
//!
//! The estimate of the time left comes from the work's cost bound and the
//! rate measured so far. Every unit (stage or point) has a bound B_i on any
//! scale (a stage's step cap; a point's Σ step caps × target particles,
//! in atom-steps); when
//! units finish, the measured rate of one slot is r = Σ B_done / Σ t_done
//! over the units that succeeded (a failed one may have stopped early)
//! (bound per second of one core-slot, so a unit that stops early because
//! it was steady makes the rate faster, as it should), and with `slots`
//! units side by side the time left is ≈ Σ B_left / (r · slots). Before the
//! first unit finishes there is no estimate.

use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// How progress is shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ProgressMode {
    /// A bar when stderr is a terminal, else plain lines.
    #[default]
    Auto,
    /// Plain lines, one per event.
    Lines,
    /// Nothing.
    Quiet,
}

impl ProgressMode {
    /// `Quiet` when `quiet`, else `Auto`.
    pub fn from_quiet(quiet: bool) -> ProgressMode {
        if quiet { ProgressMode::Quiet } else { ProgressMode::Auto }
    }
}

#[derive(Debug, Default)]
struct Counts {
    done: usize,
    bound_done: f64,
    seconds_done: f64,
    bound_left: f64,
    /// The time left [s] as estimated at the last event, and when.
    estimate: Option<(Instant, f64)>,
}

impl Counts {
    /// Re-estimate the time left: Σ B_left / (r · slots).
    fn estimate(&mut self, slots: usize) {
        if self.seconds_done > 0.0 && self.bound_done > 0.0 {
            let rate = self.bound_done / self.seconds_done;
            self.estimate = Some((Instant::now(), self.bound_left / (rate * slots as f64)));
        }
    }

    /// "~m:ss left", counting down between events.
    fn left(&self, unit: &str) -> String {
        match self.estimate {
            Some((at, s)) => match Duration::try_from_secs_f64((s - at.elapsed().as_secs_f64()).max(0.0)) {
                Ok(d) => format!("~{} left", clock(d)),
                Err(_) => "time left unknown".into(),
            },
            None => format!("time left known after the first {}", unit.trim_end_matches('s')),
        }
    }
}

/// Progress over `total` units of work.
pub struct Progress {
    bar: Option<ProgressBar>,
    lines: bool,
    started: Instant,
    unit: &'static str,
    total: usize,
    slots: usize,
    counts: Arc<Mutex<Counts>>,
}

/// `h:mm:ss` or `m:ss`, to the nearest second.
pub fn clock(d: Duration) -> String {
    let s = d.as_secs_f64().round() as u64;
    if s >= 3600 { format!("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60) } else { format!("{}:{:02}", s / 60, s % 60) }
}

impl Progress {
    /// Progress of `done` units finished before this start and the units
    /// still to run, whose cost bounds are `bounds` (any positive scale),
    /// `slots` at a time.
    pub fn new(mode: ProgressMode, prefix: &str, unit: &'static str, done: usize, bounds: &[f64], slots: usize) -> Progress {
        let total = done + bounds.len();
        let terminal = std::io::stderr().is_terminal();
        let bound_left = bounds.iter().sum();
        let counts = Arc::new(Mutex::new(Counts { done, bound_left, ..Counts::default() }));
        let bar = (mode == ProgressMode::Auto && terminal).then(|| {
            let b = ProgressBar::new(total as u64);
            let shared = Arc::clone(&counts);
            let style = ProgressStyle::with_template("{prefix} [{bar:30}] {pos}/{len} {unit}, {since} elapsed, {left}")
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .with_key("since", |state: &indicatif::ProgressState, w: &mut dyn std::fmt::Write| {
                    let _ = w.write_str(&clock(state.elapsed()));
                })
                .with_key("unit", move |_: &indicatif::ProgressState, w: &mut dyn std::fmt::Write| {
                    let _ = w.write_str(unit);
                })
                .with_key("left", move |_: &indicatif::ProgressState, w: &mut dyn std::fmt::Write| {
                    let _ = w.write_str(&shared.lock().unwrap_or_else(|p| p.into_inner()).left(unit));
                });
            b.set_style(style.progress_chars("=> "));
            b.set_prefix(prefix.to_string());
            b.set_position(done as u64);
            b.enable_steady_tick(Duration::from_secs(1));
            b
        });
        let lines = mode == ProgressMode::Lines || (mode == ProgressMode::Auto && !terminal);
        let p = Progress { bar, lines, started: Instant::now(), unit, total, slots: slots.max(1), counts };
        if p.lines {
            eprintln!("{prefix}: {done}/{total} {unit} done, {} to run, {} at a time", bounds.len(), p.slots);
        }
        p
    }

    fn counts(&self) -> std::sync::MutexGuard<'_, Counts> {
        self.counts.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// "12:04 elapsed, ~35:10 left" (the estimate once a unit finished).
    pub fn timing(&self) -> String {
        format!("{} elapsed, {}", clock(self.started.elapsed()), self.counts().left(self.unit))
    }

    /// Say a line (above the bar on a terminal).
    pub fn say(&self, line: &str) {
        match &self.bar {
            Some(b) => b.println(line),
            None if self.lines => eprintln!("[{}] {line}", clock(self.started.elapsed())),
            None => {}
        }
    }

    /// A unit of bound `bound` finished after `seconds` of its own wall
    /// time; a unit that failed (`ok` false) leaves the work left without
    /// entering the measured rate.
    pub fn finished(&self, line: &str, bound: f64, seconds: f64, ok: bool) {
        let done = {
            let mut c = self.counts();
            c.done += 1;
            c.bound_left = (c.bound_left - bound).max(0.0);
            if ok && seconds > 0.0 {
                c.bound_done += bound;
                c.seconds_done += seconds;
            }
            c.estimate(self.slots);
            c.done
        };
        if let Some(b) = &self.bar {
            b.set_position(done as u64);
        }
        self.say(&format!("{line} ({done}/{} {}; {})", self.total, self.unit, self.timing()));
    }

    /// A unit that needed no running (reused) leaves the work left.
    pub fn skipped(&self, line: &str, bound: f64) {
        let done = {
            let mut c = self.counts();
            c.done += 1;
            c.bound_left = (c.bound_left - bound).max(0.0);
            c.estimate(self.slots);
            c.done
        };
        if let Some(b) = &self.bar {
            b.set_position(done as u64);
        }
        self.say(line);
    }

    /// Remove the bar.
    pub fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two units of bound 10 finished in 5 s each: 2 bound/s per slot; 60
    /// bound left over 2 slots is 15 s. A unit that failed at once leaves
    /// the work left but not the rate (counted, the rate would double and
    /// the 40 left would read 5 s instead of 10).
    #[test]
    fn time_left_is_the_bound_left_at_the_measured_rate() {
        let p = Progress::new(ProgressMode::Quiet, "t", "points", 0, &[10.0, 10.0, 20.0, 20.0, 20.0], 2);
        assert!(p.timing().contains("time left known after the first point"), "{}", p.timing());
        p.finished("a", 10.0, 5.0, true);
        p.finished("b", 10.0, 5.0, true);
        assert!(p.timing().ends_with("~0:15 left"), "{}", p.timing());
        p.finished("failed at once", 20.0, 0.01, false);
        assert!(p.timing().ends_with("~0:10 left"), "{}", p.timing());
        p.skipped("c", 20.0);
        assert!(p.timing().ends_with("~0:05 left"), "{}", p.timing());
    }

    #[test]
    fn clock_reads_like_a_clock() {
        assert_eq!(clock(Duration::from_secs(65)), "1:05");
        assert_eq!(clock(Duration::from_secs(3 * 3600 + 62)), "3:01:02");
    }
}
