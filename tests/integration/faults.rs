//! Faults a user meets (issue 12), each with real LIGGGHTS, real files and
//! real processes: its message, and nothing lost. The kill trials
//! (`ft4cal-kill-trials`) run here in their short form: SIGKILL three
//! times, then Ctrl-C (SIGINT to the process group) twice.

use crate::helpers::{ft4cal, read_json, repo, require_program, run_liggghts, scene_file};
use ft4cal::sweep::audit::audit;
use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

/// `ft4cal sweep` of `study` into `out` on `jobs` cores, quiet.
fn sweep(study: &str, out: &Path, jobs: usize) -> assert_cmd::Command {
    let mut c = ft4cal();
    c.args(["sweep", "--study", repo(study).to_str().unwrap(), "--runner", "liggghts", "--jobs", &jobs.to_string(), "--quiet", "--out"]).arg(out);
    c.timeout(Duration::from_secs(1200));
    c
}

/// Processes whose working directory lies under `dir`, with their command name.
fn processes_in(dir: &Path) -> Vec<(libc::pid_t, String)> {
    let Ok(dir) = dir.canonicalize() else { return Vec::new() };
    std::fs::read_dir("/proc")
        .unwrap()
        .flatten()
        .filter_map(|e| {
            let pid = e.file_name().to_string_lossy().parse().ok()?;
            let cwd = std::fs::read_link(e.path().join("cwd")).ok()?;
            let comm = std::fs::read_to_string(e.path().join("comm")).ok()?;
            cwd.starts_with(&dir).then(|| (pid, comm.trim().to_string()))
        })
        .collect()
}

/// A tmpfs of `size` mounted at `dir` for the test's length (needs root,
/// which .ci/run has; the test fails, never skips, without it).
struct Tmpfs(PathBuf);

impl Tmpfs {
    fn mount(dir: &Path, size: &str) -> Tmpfs {
        std::fs::create_dir_all(dir).unwrap();
        let ok = Command::new("mount").args(["-t", "tmpfs", "-o", &format!("size={size}"), "tmpfs"]).arg(dir).status().is_ok_and(|s| s.success());
        assert!(ok, "cannot mount a tmpfs at {}: the full-disk and read-only tests need root (as in .ci/run)", dir.display());
        Tmpfs(dir.to_path_buf())
    }

    fn remount(&self, options: &str) {
        assert!(Command::new("mount").args(["-o", &format!("remount,{options}")]).arg(&self.0).status().unwrap().success(), "remount,{options} failed");
    }
}

impl Drop for Tmpfs {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg("-l").arg(&self.0).status();
    }
}

/// One sweep through three faults, each with its message and nothing lost:
/// 1. a full disk (a small tmpfs as the sweep directory): the sweep stops
///    with the system's words and the path; what it had written still
///    reads, and no point is recorded from cut-short outputs;
/// 2. with room again, the resume, in which LIGGGHTS is killed from outside
///    (SIGKILL to the stage alone): that point is recorded as
///    `interrupted`, naming the signal, the sweep goes on with the other;
///    a plain resume runs the interrupted point again (it says nothing of
///    its parameters) and ends with every point ok;
/// 3. the finished sweep on read-only media: a resume has nothing to write
///    and succeeds, `fit` reads it; a model or a sweep written there is
///    refused with the path and the reason, changing nothing.
#[test]
fn a_sweep_through_a_full_disk_a_killed_liggghts_and_read_only_media_loses_nothing() {
    require_program("liggghts");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sweep");
    let disk = Tmpfs::mount(&out, FULL_DISK_SIZE);
    let study = "tests/data/faults/study.toml";

    // 1. The full disk.
    let o = sweep(study, &out, 1).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "the sweep succeeded on a {FULL_DISK_SIZE} disk:\n{err}");
    assert!(err.contains("No space left on device") && err.contains(&out.display().to_string()) && !err.contains("panicked"), "{err}");
    let a = audit(&out);
    assert!(a.problems.is_empty() && a.runs == 2 && a.finished == 0, "{:?} ({} finished)", a.findings(), a.finished);

    // 2. Room again; LIGGGHTS killed in point 1.
    disk.remount("size=256m");
    let mut child = Command::new(assert_cmd::cargo::cargo_bin("ft4cal"))
        .args(["sweep", "--study", repo(study).to_str().unwrap(), "--runner", "liggghts", "--jobs", "1", "--quiet", "--out"])
        .arg(&out)
        .stderr(std::process::Stdio::piped())
        .process_group(0)
        .spawn()
        .unwrap();
    let run1 = out.join("runs/run-001");
    let t0 = Instant::now();
    let pid = loop {
        // Stock LIGGGHTS, or the plugin driver an SJKR2 scene runs on.
        if let Some((pid, _)) = processes_in(&run1).into_iter().find(|(_, c)| c == "liggghts" || c == "liggghts-ft4") {
            break pid;
        }
        assert!(t0.elapsed() < Duration::from_secs(300), "no LIGGGHTS started in run-001");
        assert!(child.try_wait().unwrap().is_none(), "the sweep ended before its first stage ran");
        std::thread::sleep(Duration::from_millis(50));
    };
    std::thread::sleep(Duration::from_millis(500));
    // SAFETY: kill takes plain integers; pid is the LIGGGHTS process found above.
    assert_eq!(unsafe { libc::kill(pid, libc::SIGKILL) }, 0);
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("2 points, 0 already finished, 2 run now, 1 failed"), "{err}");
    let r = read_json(&run1.join("responses.json"));
    assert_eq!(r["status"], "failed");
    assert_eq!(r["failures"][0]["kind"], "interrupted", "{}", r["failures"]);
    let message = r["failures"][0]["message"].as_str().unwrap();
    assert!(message.contains("signal 9 (SIGKILL) from outside ft4cal"), "{message}");
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    assert!(csv.lines().nth(1).unwrap().contains("interrupted"), "{csv}");
    assert!(audit(&out).is_clean(), "{:?}", audit(&out).findings());
    let o = sweep(study, &out, 1).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success() && err.contains("2 points, 1 already finished, 1 run now, 0 failed"), "{err}");
    let a = audit(&out);
    assert!(a.is_clean() && a.finished == 2 && a.statuses.values().all(|s| s == "ok"), "{:?} {:?}", a.findings(), a.statuses);
    let results = std::fs::read(out.join("results.csv")).unwrap();

    // 3. Read-only.
    disk.remount("ro");
    let o = sweep(study, &out, 1).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success() && err.contains("2 points, 2 already finished, 0 run now"), "a finished sweep on read-only media: {err}");
    let model = dir.path().join("model.json");
    ft4cal().args(["fit", "--results"]).arg(&out).arg("--out").arg(&model).assert().success();
    let inside = out.join("model.json");
    let o = ft4cal().args(["fit", "--results"]).arg(&out).arg("--out").arg(&inside).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && err.contains("Read-only file system") && err.contains(&inside.display().to_string()) && !err.contains("panicked"), "{err}");
    let another = out.join("another");
    let o = sweep(study, &another, 1).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && err.contains("Read-only file system") && err.contains(&another.display().to_string()) && !err.contains("panicked"), "{err}");
    assert_eq!(std::fs::read(out.join("results.csv")).unwrap(), results, "the read-only sweep changed");
    drop(disk);
}

/// Room for design.json and results.csv but not for a fill's outputs.
const FULL_DISK_SIZE: &str = "256k";

/// A plugin driver that exits at once, without a word: the stage fails as
/// a crash with the exit code, and nothing is reported as a result.
#[test]
fn a_plugin_driver_that_exits_at_once_is_reported() {
    require_program("liggghts");
    let dir = tempfile::tempdir().unwrap();
    let driver = dir.path().join("exits-at-once");
    std::fs::write(&driver, "#!/bin/sh\nexit 3\n").unwrap();
    std::fs::set_permissions(&driver, std::os::unix::fs::PermissionsExt::from_mode(0o755)).unwrap();
    let scene = scene_file(
        dir.path(),
        "tests = [\"wallfric\"]\n[cohesion]\nmodel = \"sjkr3\"\ncohesion_energy_density = 5000\nbond_number = 2000\n[conditioning]\ncycles = 0\n[numerics]\nparticles = 300\n[engine]\ndriver = \"./exits-at-once\"\n",
    );
    let r = failed_run(&scene, &dir.path().join("run"));
    assert_eq!(r["failures"][0]["stage"], "fill");
    assert_eq!(r["failures"][0]["kind"], "crash", "{}", r["failures"]);
    assert!(r["failures"][0]["message"].as_str().unwrap().contains("exited with code 3"), "{}", r["failures"]);
}

/// `ft4cal run` of `scene` into `out`, which must fail without a panic and
/// leave a failed record with no response; returns the record.
fn failed_run(scene: &Path, out: &Path) -> serde_json::Value {
    let o = run_liggghts(scene, out).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && !err.contains("panicked"), "{err}");
    let r = read_json(&out.join("responses.json"));
    assert_eq!(r["status"], "failed");
    assert!(r["responses"].as_object().unwrap().is_empty(), "{r}");
    r
}

/// A deck that blows up (a time step 3x the Rayleigh limit, allowed on
/// purpose): the stage fails as lost atoms or NaN, with LIGGGHTS' words,
/// and no response is made from it.
#[test]
fn a_deck_that_blows_up_is_reported_as_such() {
    require_program("liggghts");
    let dir = tempfile::tempdir().unwrap();
    let scene = scene_file(dir.path(), "tests = [\"compress\"]\n[conditioning]\ncycles = 0\n[numerics]\nparticles = 300\nmax_dt_fraction = 5.0\ndt_fraction = 3.0\ncheck_dt_limits = false\n");
    let r = failed_run(&scene, &dir.path().join("run"));
    let kind = r["failures"][0]["kind"].as_str().unwrap();
    assert!(kind == "lost_atoms" || kind == "nan", "{}", r["failures"]);
}

/// The kill trials in short: 3 SIGKILLs of the whole sweep at seeded random
/// moments, then 2 Ctrl-Cs, each followed by a resume; the end state must
/// equal the uninterrupted reference cell for cell, with nothing lost,
/// redone, duplicated, corrupt or left behind (`validation/kill-trials/`
/// has the N = 20 run).
#[test]
fn kill_trials_in_short_lose_and_redo_nothing() {
    require_program("liggghts");
    let dir = tempfile::tempdir().unwrap();
    let trials = |out: &Path, extra: &[&str]| -> serde_json::Value {
        let o = Command::new(assert_cmd::cargo::cargo_bin("ft4cal-kill-trials"))
            .args(["--study", repo("tests/data/kill-trials/study.toml").to_str().unwrap(), "--jobs", "2", "--out"])
            .arg(out)
            .args(extra)
            .output()
            .unwrap();
        let text = format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
        assert!(o.status.success(), "{text}");
        read_json(&out.join("kill-trials.json"))
    };
    let kills = dir.path().join("kill");
    let r = trials(&kills, &["--kills", "3", "--seed", "7"]);
    let reference = kills.join("reference");
    let ints = dir.path().join("int");
    let max_delay = format!("{:.1}", r["reference_wall_s"].as_f64().unwrap());
    let i = trials(&ints, &["--kills", "2", "--seed", "8", "--signal", "int", "--max-delay-s", &max_delay, "--reference", reference.to_str().unwrap()]);
    for r in [&r, &i] {
        assert_eq!(r["passed"], true, "{r}");
        let rounds = r["rounds"].as_u64().unwrap();
        assert!(rounds >= 1, "{r}");
        assert_eq!((r["points"].as_u64(), r["finished"].as_u64()), (Some(4), Some(4 * rounds)), "{r}");
        for k in ["lost", "redone", "duplicated", "corrupt", "status_mismatches", "value_mismatches"] {
            assert_eq!(r[k], 0, "{k}: {r}");
        }
    }
    assert!(r["interrupted"].as_u64().unwrap() >= 1, "no kill landed in a running sweep: {r}");
}
