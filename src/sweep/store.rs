//! The on-disk run store of a sweep directory.

use super::SweepError;
use crate::doe::design_file::DesignDoc;
use crate::engine::RunRecord;
use crate::responses::ResponseKey;
use crate::util::write_atomic;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// State of one design point on disk.
#[derive(Debug)]
pub enum PointState {
    /// No directory yet.
    New,
    /// A directory without a readable `responses.json`: an interrupted run.
    Interrupted,
    /// `responses.json` is present and parses.
    Finished(Box<RunRecord>),
}

/// A sweep directory bound to one design.
pub struct Store {
    pub dir: PathBuf,
    pub design: DesignDoc,
}

impl Store {
    /// Open (or create) the store. An existing `design.json` must describe
    /// the same design, else the study changed and mixing results would be
    /// wrong.
    pub fn open(dir: &Path, design: DesignDoc, scene_seed: u64) -> Result<Store, SweepError> {
        Store::open_keeping(dir, design, scene_seed, &BTreeSet::new())
    }

    /// [`Store::open`], leaving the run directories of `busy` runs as they
    /// are: their writers (Slurm tasks, maybe on other machines) are not
    /// this machine's processes.
    pub fn open_keeping(dir: &Path, design: DesignDoc, scene_seed: u64, busy: &BTreeSet<usize>) -> Result<Store, SweepError> {
        // A killed sweep may have left a write half done: its temporary
        // (never the file it was replacing) goes: in DIR, DIR/slurm/, and in
        // each run's directory down to its stages' files, DIR/runs/run-001/STAGE/.
        crate::util::remove_stale_temporaries(dir, 1);
        for r in design.runs.iter().filter(|r| !busy.contains(&r.run)) {
            crate::util::remove_stale_temporaries(&Store::run_dir(dir, r.run), 1);
        }
        let path = dir.join("design.json");
        let write = |design: &DesignDoc| -> Result<(), SweepError> {
            let json = serde_json::to_string_pretty(design).map_err(|e| SweepError::Store { path: path.clone(), message: e.to_string() })?;
            write_atomic(&path, json.as_bytes()).map_err(|e| SweepError::Io { path: path.clone(), source: e })
        };
        if path.exists() {
            let text = std::fs::read_to_string(&path).map_err(|e| SweepError::Io { path: path.clone(), source: e })?;
            let old: DesignDoc = serde_json::from_str(&text).map_err(|e| SweepError::Store { path: path.clone(), message: format!("not a design document ({e})") })?;
            if !old.is_prefix_of(&design, scene_seed) {
                return Err(SweepError::Store {
                    path,
                    message: "this directory holds a sweep of a different design (factors, ranges, runs, replicates or seeds changed, and its runs are not the first runs of the new design); use a new --out directory or remove this one".into(),
                });
            }
            if old != design {
                // An augmented design (a fold-over appended): its first runs
                // are the finished ones, which are kept.
                write(&design)?;
            }
        } else {
            write(&design)?;
        }
        Ok(Store { dir: dir.to_path_buf(), design })
    }

    pub fn run_dir(dir: &Path, run: usize) -> PathBuf {
        dir.join("runs").join(format!("run-{run:03}"))
    }

    /// State of point `run` in the store at `dir`.
    pub fn peek(dir: &Path, run: usize) -> PointState {
        let d = Store::run_dir(dir, run);
        if !d.exists() {
            return PointState::New;
        }
        match std::fs::read_to_string(d.join("responses.json")).ok().and_then(|t| serde_json::from_str::<RunRecord>(&t).ok()) {
            Some(o) => PointState::Finished(Box::new(o)),
            None => PointState::Interrupted,
        }
    }

    pub fn state(&self, run: usize) -> PointState {
        Store::peek(&self.dir, run)
    }

    /// The working directory for point `run`. An interrupted attempt's
    /// files stay: the stages it finished carry a `stage.json` that the run
    /// checks against their decks and reuses
    /// ([`crate::engine::RunOptions::reuse_stages`]); everything else is run
    /// again and overwritten.
    pub fn prepare(&self, run: usize) -> Result<PathBuf, SweepError> {
        let d = Store::run_dir(&self.dir, run);
        std::fs::create_dir_all(&d).map_err(|e| SweepError::Io { path: d.clone(), source: e })?;
        Ok(d)
    }

    /// Rebuild `results.csv` from the finished points, atomically (not
    /// written when unchanged).
    /// Columns: `run`, factors (physical), every response key, `status`
    /// (`ok`, `failed`, `pending`), `replicate`, `seed`, then `wall_time_s`,
    /// `particles`, `max_overlap_d` (the deepest overlap of any stage / d_min),
    /// `message`.
    pub fn write_results(&self) -> Result<(), SweepError> {
        let path = self.dir.join("results.csv");
        let err = |m: String| SweepError::Store { path: path.clone(), message: m };
        let mut w = csv::Writer::from_writer(Vec::new());
        let mut header: Vec<String> = vec!["run".into()];
        header.extend(self.design.factors.iter().cloned());
        header.extend(ResponseKey::ALL.iter().map(|k| k.as_str().to_string()));
        header.extend(["status", "replicate", "seed", "wall_time_s", "particles", "max_overlap_d", "message"].map(String::from));
        w.write_record(&header).map_err(|e| err(e.to_string()))?;
        for r in &self.design.runs {
            let mut row = vec![r.run.to_string()];
            row.extend(self.design.factors.iter().map(|f| r.physical.get(f).map_or(String::new(), |v| v.to_string())));
            let replicate_and_seed = [r.replicate.to_string(), r.seed.map_or(String::new(), |s| s.to_string())];
            match self.state(r.run) {
                PointState::Finished(o) => {
                    row.extend(ResponseKey::ALL.iter().map(|k| o.responses.get(k).map_or(String::new(), |v| v.to_string())));
                    row.push(if o.is_complete() { "ok".into() } else { "failed".into() });
                    row.extend(replicate_and_seed);
                    row.push(format!("{:.1}", o.provenance.wall_time_s));
                    row.push(o.provenance.particle_count.to_string());
                    row.push(o.worst_overlap_d().map_or(String::new(), |(d, _)| format!("{d:.3e}")));
                    row.push(o.failures.iter().map(|f| format!("{}: {} {}", f.stage, f.kind, f.message)).collect::<Vec<_>>().join("; "));
                }
                _ => {
                    row.extend(ResponseKey::ALL.iter().map(|_| String::new()));
                    row.push("pending".to_string());
                    row.extend(replicate_and_seed);
                    row.extend([String::new(), String::new(), String::new(), String::new()]);
                }
            }
            w.write_record(&row).map_err(|e| err(e.to_string()))?;
        }
        let bytes = w.into_inner().map_err(|e| err(e.to_string()))?;
        // Unchanged: leave the file alone (a finished sweep on read-only
        // media resumes without writing).
        if std::fs::read(&path).is_ok_and(|old| old == bytes) {
            return Ok(());
        }
        write_atomic(&path, &bytes).map_err(|e| SweepError::Io { path: path.clone(), source: e })
    }

    /// Append `session` to `DIR/sweep.json` (atomically; an unreadable
    /// file is kept aside as `sweep.json.unreadable`, not overwritten).
    pub fn record_session(&self, session: Session) -> Result<(), SweepError> {
        let path = self.dir.join(SESSIONS_FILE);
        let io = |e| SweepError::Io { path: path.clone(), source: e };
        let mut log: SessionLog = match std::fs::read_to_string(&path) {
            Ok(text) => match serde_json::from_str(&text) {
                Ok(log) => log,
                Err(_) => {
                    std::fs::rename(&path, path.with_extension("json.unreadable")).map_err(io)?;
                    SessionLog::default()
                }
            },
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => SessionLog::default(),
            Err(e) => return Err(io(e)),
        };
        log.sessions.push(session);
        let json = serde_json::to_string_pretty(&log).expect("sessions serialize");
        write_atomic(&path, json.as_bytes()).map_err(io)
    }
}

/// The file of a sweep's local sessions.
pub const SESSIONS_FILE: &str = "sweep.json";

/// `DIR/sweep.json`: every local session of the sweep, oldest first.
#[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize)]
pub struct SessionLog {
    pub sessions: Vec<Session>,
}

/// One local session of a sweep (one `ft4cal sweep` that ran points).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Session {
    /// When it ended [s since the Unix epoch].
    pub ended_unix_s: u64,
    pub wall_time_s: f64,
    /// The core budget (`--jobs`).
    pub cores: usize,
    pub points_run: usize,
    /// Σ wall time × ranks over the stages the points ran (reused ones not counted) [core-s].
    pub busy_core_s: f64,
    /// busy_core_s / (wall_time_s × cores); `None` without wall time.
    pub utilisation: Option<f64>,
}

impl Session {
    pub fn new(wall_time_s: f64, cores: usize, points_run: usize, busy_core_s: f64) -> Session {
        let ended_unix_s = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_secs());
        let utilisation = crate::engine::output::utilisation(busy_core_s, wall_time_s, cores);
        Session { ended_unix_s, wall_time_s, cores, points_run, busy_core_s, utilisation }
    }
}
