//! `ft4cal sweep` with real LIGGGHTS on the smoke study: killed mid-way,
//! resumed, rerun when finished, then fitted; the same study as a Slurm job
//! array on the test cluster of scripts/slurm-local.sh, ft4cal killed and
//! resumed, agreeing with the local executor's results.

use crate::helpers::{ft4cal, mtime, read_json, repo, require_program};
use std::os::unix::process::CommandExt;
use std::path::Path;
use std::time::{Duration, Instant};

fn sweep_args(out: &Path) -> Vec<String> {
    ["sweep", "--study", repo("examples/studies/smoke.toml").to_str().unwrap(), "--runner", "liggghts", "--out", out.to_str().unwrap(), "--jobs", "2", "--quiet"]
        .map(String::from)
        .to_vec()
}

fn slurm_args(out: &Path) -> Vec<String> {
    let mut a = sweep_args(out);
    a.retain(|w| w != "--jobs" && w != "2");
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

/// Start `ft4cal ARGS` in its own process group and kill the group (ft4cal
/// and the LIGGGHTS it started; not Slurm's tasks, which slurmd started)
/// once point 1 has finished. Returns the points finished by then.
fn kill_after_first_point(args: &[String], out: &Path) -> Vec<usize> {
    let first = out.join("runs/run-001/responses.json");
    let bin = assert_cmd::cargo::cargo_bin("ft4cal");
    let mut child = std::process::Command::new(&bin).args(args).process_group(0).spawn().unwrap();
    let t0 = Instant::now();
    while !first.exists() {
        assert!(t0.elapsed() < Duration::from_secs(900), "first point did not finish in 15 min");
        if let Some(status) = child.try_wait().unwrap() {
            panic!("sweep ended before the first point finished: {status}");
        }
        std::thread::sleep(Duration::from_millis(200));
    }
    std::thread::sleep(Duration::from_secs(2)); // let point 2 start, so the kill interrupts it
    // SAFETY: the child leads its own process group (process_group(0)), so
    // -pid names exactly ft4cal and what it started in that group.
    let pgid = child.id() as libc::pid_t;
    assert!(pgid > 0);
    assert_eq!(unsafe { libc::kill(-pgid, libc::SIGKILL) }, 0, "kill failed");
    let status = child.wait().unwrap();
    assert!(!status.success(), "the sweep was not killed: {status}");
    let done: Vec<usize> = (1..=5).filter(|r| out.join(format!("runs/run-{r:03}/responses.json")).exists()).collect();
    eprintln!("killed after {:.0} s with points {done:?} finished", t0.elapsed().as_secs_f64());
    assert!(done.len() < 5, "the kill came too late to interrupt anything");
    done
}

/// The response columns of `DIR/results.csv`, row by row.
fn responses(out: &Path) -> Vec<Vec<String>> {
    let mut rdr = csv::Reader::from_path(out.join("results.csv")).unwrap();
    let h = rdr.headers().unwrap().clone();
    let cols: Vec<usize> = ft4cal::responses::ResponseKey::ALL.iter().map(|k| h.iter().position(|c| c == k.as_str()).unwrap()).collect();
    rdr.records().map(|r| r.unwrap()).map(|r| cols.iter().map(|&c| r[c].to_string()).collect()).collect()
}

#[test]
fn smoke_study_sweep_survives_a_kill_resumes_and_fits_locally_and_on_slurm() {
    require_program("liggghts");
    require_slurm();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sweep");
    let first = out.join("runs/run-001/responses.json");

    // 1. Start the sweep; kill ft4cal and its LIGGGHTS children once the
    //    first point is done.
    let done = kill_after_first_point(&sweep_args(&out), &out);
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    assert_eq!(csv.lines().filter(|l| l.contains(",pending,")).count(), 5 - done.len(), "unfinished points must be pending:\n{csv}");
    let first_written = mtime(&first);

    // 2. Resume: only unfinished points run; the finished one is untouched.
    let o = ft4cal().args(sweep_args(&out)).timeout(Duration::from_secs(2400)).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    let expect = format!("5 points, {} already finished, {} run now", done.len(), 5 - done.len());
    assert!(err.contains(&expect), "expected `{expect}` in:\n{err}");
    assert_eq!(mtime(&first), first_written, "the finished point was redone");

    // 3. Physical sense: all ok, the wall friction angle rises with the
    //    particle-wall friction (runs 2, 4 at 0.30 vs 1, 3 at 0.02).
    let mut rdr = csv::Reader::from_path(out.join("results.csv")).unwrap();
    let h = rdr.headers().unwrap().clone();
    let col = |n: &str| h.iter().position(|c| c == n).unwrap();
    let rows: Vec<csv::StringRecord> = rdr.records().map(|r| r.unwrap()).collect();
    assert_eq!(rows.len(), 5);
    for r in &rows {
        assert_eq!(&r[col("status")], "ok", "run {} failed: {}", &r[col("run")], &r[col("message")]);
    }
    let angle = |i: usize| rows[i][col("wall_friction_angle")].parse::<f64>().unwrap();
    for (lo, hi) in [(0, 1), (2, 3)] {
        assert!(angle(hi) > angle(lo), "wall friction angle {} at μw=0.30 vs {} at μw=0.02", angle(hi), angle(lo));
    }
    for i in 0..5 {
        assert!(angle(i) > 0.0 && angle(i) < 45.0, "angle {}", angle(i));
    }

    // 4. A finished sweep rerun changes nothing.
    let before = std::fs::read(out.join("results.csv")).unwrap();
    let o = ft4cal().args(sweep_args(&out)).output().unwrap();
    assert!(String::from_utf8_lossy(&o.stderr).contains("5 already finished, 0 run now"));
    assert_eq!(std::fs::read(out.join("results.csv")).unwrap(), before);

    // 5. fit reads the sweep directory.
    let model = out.join("model.json");
    let o = ft4cal().args(["fit", "--results", out.to_str().unwrap(), "--out", model.to_str().unwrap()]).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let m = ft4cal::doe::model::Model::load(&model).unwrap();
    let e = m.equation("wall_friction_angle").expect("fitted wall friction angle");
    let w = ft4cal::doe::model::parse_term("wall_friction", &m.names()).unwrap();
    assert!(e.terms.iter().any(|(t, c)| *t == w && *c > 0.0), "wall friction effect must be positive: {e:?}");

    // 6. Slurm, 2 tasks at once. Killing ft4cal leaves the array running;
    //    the same command finds it by its stored id and waits for it
    //    without submitting again.
    let sout = dir.path().join("slurm-sweep");
    let t0 = Instant::now();
    let done = kill_after_first_point(&slurm_args(&sout), &sout);
    let manifest = read_json(&sout.join("slurm/manifest.json"));
    let subs = manifest["submissions"].as_array().unwrap();
    assert_eq!(subs.len(), 1, "{manifest}");
    let id = subs[0]["job_id"].as_str().expect("a job id").to_string();
    assert_eq!(subs[0]["array"], "1-5%2");
    let queue = std::process::Command::new("squeue").args(["-h", "-r", "-j", &id, "-o", "%K %T"]).output().unwrap();
    let queue = String::from_utf8_lossy(&queue.stdout);
    eprintln!("squeue after the kill:\n{queue}");
    for r in (1..=5).filter(|r| !done.contains(r)) {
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
    for r in 1..=5 {
        let exit = std::fs::read_to_string(sout.join(format!("runs/run-{r:03}/slurm-exit"))).unwrap();
        assert_eq!(exit.trim(), format!("0 {id}"), "run {r}");
        assert!(sout.join(format!("slurm/logs/{id}_{r}.out")).exists(), "run {r}'s log");
    }

    // 7. Same seeds, same decks, one rank: the same responses as the local
    //    executor, to the last digit; and the local executor takes the
    //    Slurm points as its own finished ones (same provenance keys).
    assert_eq!(responses(&sout), responses(&out));
    let o = ft4cal().args(sweep_args(&sout)).output().unwrap();
    assert!(String::from_utf8_lossy(&o.stderr).contains("5 already finished, 0 run now"), "{}", String::from_utf8_lossy(&o.stderr));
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
    assert_eq!(cancelled, 5, "every point cancelled, with its state:\n{err}");
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    assert_eq!(csv.lines().filter(|l| l.contains(",pending,")).count(), 5, "{csv}");
}
