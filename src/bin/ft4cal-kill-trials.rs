//! Randomized kill trials of `ft4cal sweep` (issue 12): kill a running
//! sweep at N seeded random moments, resume it each time, and check that
//! nothing was lost, redone, duplicated or corrupted.
//!
//! 1. Reference: the study swept once without interruption (time T_ref),
//!    unless `--reference DIR` names a finished sweep of the same study.
//! 2. Trials: start (or resume) the sweep in its own process group, wait
//!    U(0.3 s, `--max-delay-s`), send the signal to the group (SIGKILL, or
//!    SIGINT as a Ctrl-C would), wait for every process working in the sweep
//!    directory to be gone, then check that `results.csv` is consistent with
//!    `runs/` up to what a resume repairs, and that no `responses.json`
//!    written before has changed (a finished point run twice). The default
//!    longest wait is the reference's time for the points still pending,
//!    run `--jobs` at a time: T_ref · ⌈pending/jobs⌉ / ⌈points/jobs⌉, so that
//!    kills land anywhere in what is left: in a stage, in a write, between
//!    points, after the end.
//! 3. A sweep that ended by itself within a trial closes its round: its directory
//!    must be clean ([`ft4cal::sweep::audit`]) and its statuses and response
//!    values equal, cell for cell, to the reference's; the next trial starts
//!    a new round in a new directory. After the last trial, the open round is
//!    resumed without interruption and checked the same way.
//!
//! Writes `kill-trials.json` into `--out` and a summary on stdout; exits 1
//! when anything failed.
//!
//! ```text
//! ft4cal-kill-trials --study STUDY --out DIR [--kills 20] [--seed 1] [--jobs 2]
//!                    [--runner liggghts] [--signal kill|int] [--ft4cal PATH]
//! ```

use anyhow::{Context, Result, bail};
use clap::Parser;
use ft4cal::sweep::audit::{Audit, audit};
use rand::{Rng, SeedableRng};
use serde::Serialize;
use std::collections::BTreeMap;
use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant, SystemTime};

#[derive(Parser, Debug)]
#[command(name = "ft4cal-kill-trials", about = "Kill a running ft4cal sweep at random moments, resume it, and check the end state")]
struct Args {
    /// The study to sweep.
    #[arg(long)]
    study: PathBuf,
    /// Directory for the reference sweep, the trial sweep, logs and kill-trials.json.
    #[arg(long)]
    out: PathBuf,
    /// Number of kills.
    #[arg(long, default_value_t = 20)]
    kills: usize,
    /// Seed of the kill moments.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// `--jobs` of every sweep.
    #[arg(long, default_value_t = 2)]
    jobs: usize,
    /// `--runner` of every sweep.
    #[arg(long, default_value = "liggghts")]
    runner: String,
    /// Signal sent to the sweep's process group.
    #[arg(long, value_enum, default_value_t = Signal::Kill)]
    signal: Signal,
    /// Longest wait before a kill [s]; default the reference's time for the
    /// points still pending, `--jobs` at a time (T_ref · ⌈pending/jobs⌉ / ⌈points/jobs⌉).
    #[arg(long)]
    max_delay_s: Option<f64>,
    /// A finished sweep of the same study to compare with, instead of running one.
    #[arg(long)]
    reference: Option<PathBuf>,
    /// The ft4cal program (default: the one beside this program).
    #[arg(long)]
    ft4cal: Option<PathBuf>,
}

#[derive(clap::ValueEnum, Clone, Copy, Debug, Serialize)]
#[serde(rename_all = "lowercase")]
enum Signal {
    /// SIGKILL: the process dies at once, mid-write if it is writing.
    Kill,
    /// SIGINT: what Ctrl-C sends to the terminal's process group.
    Int,
}

impl Signal {
    fn number(self) -> libc::c_int {
        match self {
            Signal::Kill => libc::SIGKILL,
            Signal::Int => libc::SIGINT,
        }
    }
}

/// One trial: when the signal went, and what the sweep directory held after it.
#[derive(Serialize, Debug)]
struct Trial {
    trial: usize,
    /// The round (one sweep directory, `round-K`) the trial belongs to.
    round: usize,
    max_delay_s: f64,
    delay_s: f64,
    /// The sweep had ended before the signal (nothing to interrupt).
    ended_before_signal: bool,
    finished_after: usize,
    /// Processes still working in the directory 30 s after the signal.
    survivors: usize,
    findings: Vec<String>,
}

#[derive(Serialize, Debug)]
struct Report {
    study: PathBuf,
    signal: Signal,
    seed: u64,
    kills: usize,
    jobs: usize,
    /// Points of one sweep of the study.
    points: usize,
    /// Sweeps run to their end through the trials (each one checked).
    rounds: usize,
    reference_wall_s: Option<f64>,
    trials_wall_s: f64,
    /// Signals that interrupted a running sweep.
    interrupted: usize,
    /// Points finished at the ends of the rounds (must be points × rounds).
    finished: usize,
    /// Points without a result at the end of their round.
    lost: usize,
    /// Finished points whose `responses.json` was written again later.
    redone: usize,
    /// Rows of results.csv beyond one per point, or outside the design.
    duplicated: usize,
    /// Unreadable records, stray files or directories, inconsistent rows.
    corrupt: usize,
    /// Status cells different from the reference's.
    status_mismatches: usize,
    /// Response cells different from the reference's (exact comparison).
    value_mismatches: usize,
    trials: Vec<Trial>,
    problems: Vec<String>,
    passed: bool,
}

fn main() {
    match run(Args::parse()) {
        Ok(passed) => std::process::exit(if passed { 0 } else { 1 }),
        Err(e) => {
            eprintln!("ft4cal-kill-trials: {e:#}");
            std::process::exit(2);
        }
    }
}

fn run(args: Args) -> Result<bool> {
    let ft4cal = match &args.ft4cal {
        Some(p) => p.clone(),
        None => std::env::current_exe()?.with_file_name("ft4cal"),
    };
    if !ft4cal.is_file() {
        bail!("{}: no ft4cal program there; give --ft4cal PATH", ft4cal.display());
    }
    if args.kills == 0 {
        bail!("--kills 0: at least one kill is needed");
    }
    let round_dir = |k: usize| args.out.join(format!("round-{k}"));
    if round_dir(1).exists() {
        bail!("{}: a trial directory is already there; give a new --out (a reference may be reused with --reference DIR)", round_dir(1).display());
    }
    std::fs::create_dir_all(args.out.join("logs")).with_context(|| format!("creating {}", args.out.display()))?;
    let sweep = |dir: &Path, log: &str| -> Result<Child> {
        let log = std::fs::File::create(args.out.join("logs").join(log))?;
        Ok(Command::new(&ft4cal)
            .args(["sweep", "--study"])
            .arg(&args.study)
            .args(["--runner", &args.runner, "--jobs", &args.jobs.to_string(), "--quiet", "--out"])
            .arg(dir)
            .stdin(Stdio::null())
            .stdout(log.try_clone()?)
            .stderr(log)
            .process_group(0)
            .spawn()?)
    };

    // 1. The reference.
    let (reference_dir, reference_wall_s) = match &args.reference {
        Some(d) => (d.clone(), None),
        None => {
            let d = args.out.join("reference");
            eprintln!("kill trials: reference sweep into {}", d.display());
            let t = Instant::now();
            let status = sweep(&d, "reference.log")?.wait()?;
            if !status.success() {
                bail!("the reference sweep failed ({status}); see {}", args.out.join("logs/reference.log").display());
            }
            (d, Some(t.elapsed().as_secs_f64()))
        }
    };
    let reference = audit(&reference_dir);
    if !reference.is_clean() || reference.pending > 0 {
        bail!("{}: the reference is not a finished, clean sweep: {:?}", reference_dir.display(), reference.findings());
    }
    let t_ref = reference_wall_s.unwrap_or(60.0);
    let points = reference.runs.max(1);

    // 2. The trials.
    let mut rng = rand_pcg::Pcg64::seed_from_u64(args.seed);
    let mut written: BTreeMap<PathBuf, (String, SystemTime)> = BTreeMap::new();
    let mut redone: Vec<PathBuf> = Vec::new();
    let mut trials = Vec::new();
    let mut rounds: Vec<Audit> = Vec::new();
    let mut problems: Vec<String> = Vec::new();
    let mut round = 1;
    let mut trial_dir = round_dir(round);
    // Points still pending in the open round, from the last trial's audit.
    let mut pending = points;
    let started = Instant::now();
    // Rounds of `--jobs` points at a time that n pending points take.
    let waves = |n: usize| n.max(1).div_ceil(args.jobs.max(1)) as f64;
    for trial in 1..=args.kills {
        let max_delay = args.max_delay_s.unwrap_or(t_ref * waves(pending) / waves(points)).max(0.6);
        let delay = rng.random_range(0.3..max_delay);
        let mut child = sweep(&trial_dir, &format!("trial-{trial:02}.log"))?;
        let t = Instant::now();
        let mut ended = None;
        while t.elapsed().as_secs_f64() < delay {
            if let Some(s) = child.try_wait()? {
                ended = Some(s);
                break;
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        let mut findings = Vec::new();
        if let Some(s) = ended {
            if !s.success() {
                findings.push(format!("the sweep failed by itself ({s}); see logs/trial-{trial:02}.log"));
            }
        } else {
            // SAFETY: the child leads its own process group (process_group(0)),
            // so -pid names ft4cal and what it started in that group.
            unsafe { libc::kill(-(child.id() as libc::pid_t), args.signal.number()) };
            child.wait()?;
        }
        let survivors = wait_for_quiet(&trial_dir, Duration::from_secs(30));
        if survivors > 0 {
            findings.push(format!("{survivors} process(es) still worked in the sweep directory 30 s after the signal (killed now)"));
        }
        // Killed before its first write of results.csv, the sweep has
        // nothing to audit yet (design.json may be there alone).
        let started_writing = trial_dir.join("results.csv").exists() || trial_dir.join("runs").exists();
        let a = if started_writing { audit(&trial_dir) } else { Audit::default() };
        findings.extend(a.problems.iter().cloned());
        for (path, now) in records(&trial_dir) {
            match written.get(&path) {
                Some(was) if *was != now => {
                    findings.push(format!("{}: written again after it was finished", path.display()));
                    redone.push(path.clone());
                }
                _ => {}
            }
            written.insert(path, now);
        }
        eprintln!("kill trials: {trial}/{} (round {round}) after {delay:.1} s of at most {max_delay:.1} s: {} of {} points finished{}", args.kills, a.finished, a.runs, if findings.is_empty() { String::new() } else { format!(", {} finding(s)", findings.len()) });
        if started_writing {
            pending = a.pending;
        }
        trials.push(Trial { trial, round, max_delay_s: max_delay, delay_s: delay, ended_before_signal: ended.is_some(), finished_after: a.finished, survivors, findings });
        // Only a sweep that ended by itself closes its round (checked below);
        // one killed after its last record but before its last results.csv
        // write is left for the next trial's resume to repair.
        if ended.is_some() {
            rounds.push(a);
            round += 1;
            trial_dir = round_dir(round);
            pending = points;
        }
    }

    // 3. The open round resumed to its end, then checked the same way.
    if trial_dir.exists() {
        let status = sweep(&trial_dir, "final.log")?.wait()?;
        if !status.success() {
            problems.push(format!("the final resume failed ({status}); see logs/final.log"));
        }
        for (path, now) in records(&trial_dir) {
            if written.get(&path).is_some_and(|was| *was != now) {
                problems.push(format!("{}: written again by the final resume", path.display()));
                redone.push(path);
            }
        }
        rounds.push(audit(&trial_dir));
    }
    let trials_wall_s = started.elapsed().as_secs_f64();
    let (mut status_mismatches, mut value_mismatches, mut duplicated, mut corrupt) = (0, 0, 0, 0);
    for (k, end) in rounds.iter().enumerate() {
        let mut found = end.findings();
        let (s, v) = compare(&reference, end, &mut found);
        status_mismatches += s;
        value_mismatches += v;
        let d = end.problems.iter().filter(|p| p.contains(" rows for run ") || p.contains("which the design does not hold")).count();
        duplicated += d;
        corrupt += end.problems.len() - d + end.stale_rows.len() + end.temporaries.len();
        if end.runs != reference.runs {
            found.push(format!("{} points in the design, the reference's {}", end.runs, reference.runs));
        }
        problems.extend(found.into_iter().map(|f| format!("round {}: {f}", k + 1)));
    }
    problems.extend(trials.iter().flat_map(|t| t.findings.iter().map(move |f| format!("trial {}: {f}", t.trial))));
    let report = Report {
        study: args.study.clone(),
        signal: args.signal,
        seed: args.seed,
        kills: args.kills,
        jobs: args.jobs,
        points: reference.runs,
        rounds: rounds.len(),
        reference_wall_s,
        trials_wall_s,
        interrupted: trials.iter().filter(|t| !t.ended_before_signal).count(),
        finished: rounds.iter().map(|r| r.finished).sum(),
        lost: rounds.iter().map(|r| r.pending).sum(),
        redone: redone.len(),
        duplicated,
        corrupt,
        status_mismatches,
        value_mismatches,
        passed: problems.is_empty(),
        trials,
        problems,
    };
    let json = serde_json::to_string_pretty(&report)?;
    ft4cal::util::write_atomic(&args.out.join("kill-trials.json"), json.as_bytes())?;
    print_summary(&report);
    Ok(report.passed)
}

/// Status and value cells of `end` that differ from `reference`'s; each
/// difference is also added to `problems`.
fn compare(reference: &Audit, end: &Audit, problems: &mut Vec<String>) -> (usize, usize) {
    let (mut statuses, mut values) = (0, 0);
    for (run, want) in &reference.statuses {
        if end.statuses.get(run) != Some(want) {
            statuses += 1;
            problems.push(format!("run {run}: status `{}`, the reference's `{want}`", end.statuses.get(run).map_or("(none)", String::as_str)));
        }
        for (key, want) in reference.values.get(run).into_iter().flatten() {
            let got = end.values.get(run).and_then(|v| v.get(key));
            if got != Some(want) {
                values += 1;
                problems.push(format!("run {run}: {key} = `{}`, the reference's `{want}`", got.map_or("(none)", String::as_str)));
            }
        }
    }
    (statuses, values)
}

/// SHA-256 and modification time of every `responses.json` under `dir/runs`.
fn records(dir: &Path) -> Vec<(PathBuf, (String, SystemTime))> {
    let Ok(entries) = std::fs::read_dir(dir.join("runs")) else { return Vec::new() };
    let mut out: Vec<_> = entries
        .flatten()
        .filter_map(|e| {
            let p = e.path().join("responses.json");
            let bytes = std::fs::read(&p).ok()?;
            let mtime = std::fs::metadata(&p).and_then(|m| m.modified()).ok()?;
            Some((p, (ft4cal::util::sha256_hex(&bytes), mtime)))
        })
        .collect();
    out.sort();
    out
}

/// Wait until no process has its working directory under `dir` (LIGGGHTS
/// stages run in their run directory), at most `limit`; SIGKILL whatever is
/// left then. Returns how many were left.
fn wait_for_quiet(dir: &Path, limit: Duration) -> usize {
    let Ok(dir) = dir.canonicalize() else { return 0 };
    let working = || -> Vec<libc::pid_t> {
        let Ok(procs) = std::fs::read_dir("/proc") else { return Vec::new() };
        procs
            .flatten()
            .filter_map(|e| {
                let pid: libc::pid_t = e.file_name().to_string_lossy().parse().ok()?;
                let cwd = std::fs::read_link(e.path().join("cwd")).ok()?;
                cwd.starts_with(&dir).then_some(pid)
            })
            .collect()
    };
    let t = Instant::now();
    loop {
        let left = working();
        if left.is_empty() {
            return 0;
        }
        if t.elapsed() >= limit {
            for pid in &left {
                // SAFETY: kill takes plain integers.
                unsafe { libc::kill(*pid, libc::SIGKILL) };
            }
            std::thread::sleep(Duration::from_millis(500));
            return left.len();
        }
        std::thread::sleep(Duration::from_millis(50));
    }
}

fn print_summary(r: &Report) {
    println!("kill trials of {} ({} signal, seed {}, --jobs {})", r.study.display(), format!("{:?}", r.signal).to_uppercase(), r.seed, r.jobs);
    if let Some(t) = r.reference_wall_s {
        println!("  reference sweep       {t:.0} s uninterrupted");
    }
    println!("  trials                {} signals, {} interrupted a running sweep; {:.0} s in all with the final resume", r.kills, r.interrupted, r.trials_wall_s);
    println!("  rounds                {} sweeps run to their end through the kills", r.rounds);
    println!("  points                {} per sweep, {} finished in all (of {})", r.points, r.finished, r.points * r.rounds);
    println!("  lost                  {}", r.lost);
    println!("  redone                {}", r.redone);
    println!("  duplicated            {}", r.duplicated);
    println!("  corrupt               {}", r.corrupt);
    println!("  status vs reference   {} different", r.status_mismatches);
    println!("  values vs reference   {} different (exact)", r.value_mismatches);
    for p in &r.problems {
        println!("  problem: {p}");
    }
    println!("{}", if r.passed { "PASSED" } else { "FAILED" });
}
