//! `ft4cal sweep` with real LIGGGHTS on the smoke study: killed mid-way,
//! resumed, rerun when finished, then fitted. The Slurm executor's tests
//! are in `cluster.rs`.

use crate::helpers::{ft4cal, mtime, read_json, repo, require_program};
use std::os::unix::process::CommandExt;
use std::path::Path;
use std::time::{Duration, Instant};

/// The smoke study, 5 points.
pub const SMOKE_STUDY: &str = "examples/studies/smoke.toml";

/// `ft4cal sweep` of the study at `study` (relative to the repository) into `out` on 2 cores, quiet.
pub fn sweep_args_of(study: &str, out: &Path) -> Vec<String> {
    ["sweep", "--study", repo(study).to_str().unwrap(), "--runner", "liggghts", "--out", out.to_str().unwrap(), "--jobs", "2", "--quiet"]
        .map(String::from)
        .to_vec()
}

pub fn sweep_args(out: &Path) -> Vec<String> {
    sweep_args_of(SMOKE_STUDY, out)
}

/// Start `ft4cal ARGS` in its own process group and kill the group (ft4cal
/// and the LIGGGHTS it started; not Slurm's tasks, which slurmd started)
/// once point 1 of `points` has finished. Returns the points finished by then.
pub fn kill_after_first_point(args: &[String], out: &Path, points: usize) -> Vec<usize> {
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
    let done: Vec<usize> = (1..=points).filter(|r| out.join(format!("runs/run-{r:03}/responses.json")).exists()).collect();
    eprintln!("killed after {:.0} s with points {done:?} finished", t0.elapsed().as_secs_f64());
    assert!(done.len() < points, "the kill came too late to interrupt anything");
    done
}

#[test]
fn smoke_study_sweep_survives_a_kill_resumes_and_fits() {
    require_program("liggghts");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sweep");
    let first = out.join("runs/run-001/responses.json");

    // 1. Start the sweep; kill ft4cal and its LIGGGHTS children once the
    //    first point is done.
    let done = kill_after_first_point(&sweep_args(&out), &out, 5);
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
    // The session that ran them is logged with its utilisation (the
    // killed one ended before it could be).
    let log = read_json(&out.join("sweep.json"));
    let sessions = log["sessions"].as_array().unwrap();
    assert_eq!(sessions.len(), 1, "{log}");
    assert_eq!(sessions[0]["points_run"], 5 - done.len() as u64);
    assert_eq!(sessions[0]["cores"], 2);
    let u = sessions[0]["utilisation"].as_f64().unwrap();
    assert!(u > 0.0 && u <= 1.0 + 1e-9, "utilisation {u}");
    assert!(err.contains("the cores were busy"), "{err}");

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
}
