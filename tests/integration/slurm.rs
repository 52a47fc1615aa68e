//! The Slurm executor on the real single-node Slurm of
//! scripts/slurm-local.sh (scripts/test.sh starts it): a small study as
//! one job array, ft4cal killed and resumed without resubmitting, the same
//! responses as a local run; `--emit-only`, a hand submission and `scancel`.
//! The study is the kill trials' (4 wall-friction points at 300 particles),
//! not the smoke study (5 at 600): what is tested is the executor. Measured
//! 2026-12-24: the array test took 196 s alone on the smoke study, both
//! tests 107 s side by side on this one.

use crate::helpers::{ft4cal, read_json, require_program};
use crate::sweep::{kill_after_first_point, sweep_args_of};
use std::path::Path;
use std::time::{Duration, Instant};

/// The study of these tests, and its number of points.
const STUDY: &str = "tests/data/kill-trials/study.toml";
const POINTS: usize = 4;

fn sweep_args(out: &Path) -> Vec<String> {
    sweep_args_of(STUDY, out)
}

fn slurm_args(out: &Path) -> Vec<String> {
    let mut a = sweep_args(out);
    // Drop the local executor's `--jobs N`, the flag and its value only.
    if let Some(at) = a.iter().position(|w| w == "--jobs") {
        a.drain(at..at + 2);
    }
    a.extend(["--executor", "slurm", "--array-limit", "2", "--poll-interval", "1"].map(String::from));
    a
}

/// The test cluster answers (scripts/test.sh starts it).
fn require_slurm() {
    require_program("sbatch");
    let up = std::process::Command::new("sinfo")
        .args(["-h", "-o", "%t"])
        .output()
        .is_ok_and(|o| String::from_utf8_lossy(&o.stdout).lines().any(|l| matches!(l.trim(), "idle" | "mix" | "alloc")));
    assert!(up, "no Slurm node is up (`sinfo -h -o %t` shows none idle, mix or alloc): run scripts/slurm-local.sh start (scripts/test.sh does)");
}

#[test]
fn a_study_as_a_slurm_array_survives_a_kill_of_ft4cal_and_agrees_with_a_local_run() {
    require_program("liggghts");
    require_slurm();
    let dir = tempfile::tempdir().unwrap();
    // 1. Slurm, 2 tasks at once. Killing ft4cal leaves the array running;
    //    the same command finds it by its job name and waits for it
    //    without submitting again.
    let sout = dir.path().join("slurm-sweep");
    let t0 = Instant::now();
    let done = kill_after_first_point(&slurm_args(&sout), &sout, POINTS);
    let manifest = read_json(&sout.join("slurm/manifest.json"));
    let subs = manifest["submissions"].as_array().unwrap();
    assert_eq!(subs.len(), 1, "{manifest}");
    let id = subs[0]["job_id"].as_str().expect("a job id").to_string();
    assert_eq!(subs[0]["array"], format!("1-{POINTS}%2"));
    let queue = std::process::Command::new("squeue").args(["-h", "-r", "-j", &id, "-o", "%K %T"]).output().unwrap();
    let queue = String::from_utf8_lossy(&queue.stdout);
    eprintln!("squeue after the kill:\n{queue}");
    for r in (1..=POINTS).filter(|r| !done.contains(r)) {
        // A task may have finished between the kill and squeue: then its point has results.
        let listed = queue.lines().any(|l| l.split_whitespace().next() == Some(&r.to_string()));
        let finished = sout.join(format!("runs/run-{r:03}/responses.json")).exists();
        assert!(listed || finished, "point {r}'s task must still be queued or running after ft4cal was killed:\n{queue}");
    }
    let o = ft4cal().args(slurm_args(&sout)).timeout(Duration::from_secs(2400)).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    eprintln!("slurm sweep: {:.0} s from submission to results", t0.elapsed().as_secs_f64());
    assert!(err.contains(&format!("waited for Slurm array {id}")), "{err}");
    assert!(!err.contains("submitted Slurm array"), "resubmitted:\n{err}");
    assert_eq!(read_json(&sout.join("slurm/manifest.json"))["submissions"].as_array().unwrap().len(), 1);
    for r in 1..=POINTS {
        let exit = std::fs::read_to_string(sout.join(format!("runs/run-{r:03}/slurm-exit"))).unwrap();
        assert_eq!(exit.trim(), format!("0 {id}"), "run {r}");
        assert!(sout.join(format!("slurm/logs/{id}_{r}.out")).exists(), "run {r}'s log");
    }

    // 2. The local executor takes the Slurm points as its own finished
    //    ones (same provenance keys), and point 1 run here, afresh, gives
    //    the same responses to the last digit (same seed, decks, one rank).
    let o = ft4cal().args(sweep_args(&sout)).output().unwrap();
    assert!(String::from_utf8_lossy(&o.stderr).contains(&format!("{POINTS} already finished, 0 run now")), "{}", String::from_utf8_lossy(&o.stderr));
    let local = dir.path().join("local-point-1");
    let study = crate::helpers::repo(STUDY);
    let o = ft4cal().args(["run", "--study", study.to_str().unwrap(), "--point", "1", "--runner", "liggghts", "--out", local.to_str().unwrap(), "--quiet"]).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let here = read_json(&local.join("responses.json"));
    let there = read_json(&sout.join("runs/run-001/responses.json"));
    assert!(here["responses"].as_object().is_some_and(|r| !r.is_empty()), "{here}");
    assert_eq!(here["responses"], there["responses"], "point 1 locally against point 1 through Slurm");
    assert_eq!(here["provenance"]["key"], there["provenance"]["key"]);
}

/// `--emit-only` writes the script and submits nothing; an array submitted
/// by hand is found by its job name; `scancel` is reported with its state,
/// and the points stay pending for the next run.
#[test]
fn slurm_emit_only_hand_submission_and_cancel_are_reported() {
    require_program("liggghts");
    require_slurm();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sweep");
    let mut args = slurm_args(&out);
    args.extend(["--sbatch=--comment=ft4cal-test".to_string(), "--time".into(), "10:00".into()]);
    let emit = [args.clone(), vec!["--emit-only".to_string()]].concat();
    let o = ft4cal().args(&emit).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(err.contains("nothing submitted"), "{err}");
    let script = out.join("slurm/sweep.sbatch");
    let text = std::fs::read_to_string(&script).unwrap();
    assert!(text.contains("#SBATCH --comment=ft4cal-test\n") && text.contains("#SBATCH --time=10:00\n"), "{text}");
    let manifest = read_json(&out.join("slurm/manifest.json"));
    assert!(manifest["submissions"][0]["job_id"].is_null(), "{manifest}");
    let name = manifest["job_name"].as_str().unwrap().to_string();
    let queued = std::process::Command::new("squeue").args(["-h", "--name", &name]).output().unwrap();
    assert!(queued.stdout.is_empty(), "--emit-only submitted something");

    // By hand, as a user would; then the sweep waits for it.
    let sub = std::process::Command::new("sbatch").args(["--parsable"]).arg(&script).output().unwrap();
    assert!(sub.status.success(), "{}", String::from_utf8_lossy(&sub.stderr));
    let id = String::from_utf8_lossy(&sub.stdout).trim().to_string();
    let child = std::process::Command::new(assert_cmd::cargo::cargo_bin("ft4cal")).args(&args).stderr(std::process::Stdio::piped()).spawn().unwrap();
    let t0 = Instant::now();
    loop {
        let q = std::process::Command::new("squeue").args(["-h", "-r", "-j", &id, "-o", "%T"]).output().unwrap();
        if String::from_utf8_lossy(&q.stdout).contains("RUNNING") {
            break;
        }
        assert!(t0.elapsed() < Duration::from_secs(120), "no task started in 2 min");
        std::thread::sleep(Duration::from_millis(300));
    }
    std::thread::sleep(Duration::from_secs(2));
    assert!(std::process::Command::new("scancel").arg(&id).status().unwrap().success());
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(err.contains(&format!("waited for Slurm array {id}")), "the hand-submitted array was not found:\n{err}");
    assert!(!err.contains("submitted Slurm array"), "{err}");
    let cancelled = err.lines().filter(|l| l.contains("has no results") && l.contains("CANCELLED")).count();
    assert_eq!(cancelled, POINTS, "every point cancelled, with its state:\n{err}");
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    assert_eq!(csv.lines().filter(|l| l.contains(",pending,")).count(), POINTS, "{csv}");
}
