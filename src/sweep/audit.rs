//! Consistency audit of a sweep directory: does `results.csv` say what the
//! `runs/` tree holds? Used by the kill trials (`ft4cal-kill-trials`) after
//! every interrupted and resumed sweep, and usable on any sweep directory.
//!
//! A directory passes when
//! - `design.json` and `results.csv` parse;
//! - every design run has exactly one row of `results.csv`, and no row names
//!   a run outside the design;
//! - a finished point (its `responses.json` parses) has status `ok` or
//!   `failed` as its record says, and every response cell equals the
//!   record's value as written (`f64` to string, exactly);
//! - an unfinished point has status `pending` and no values;
//! - no `responses.json` is present but unreadable, no run directory lies
//!   outside the design, and no temporary of an atomic write is left.
//!
//! A kill may leave two states that the next sweep repairs, which the audit
//! lists apart: a finished point still `pending` in `results.csv`, and a
//! temporary. Anything else it reports is a defect.

use super::store::{PointState, Store};
use crate::doe::design_file::DesignDoc;
use crate::responses::ResponseKey;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// What the audit found. [`Audit::problems`] empty means consistent.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Audit {
    /// Design runs.
    pub runs: usize,
    /// Points whose `responses.json` parses.
    pub finished: usize,
    /// Points without one (not run yet, or interrupted).
    pub pending: usize,
    /// Status of each design run as `results.csv` gives it.
    pub statuses: BTreeMap<usize, String>,
    /// Response cells of each design run, as written (`""` when empty).
    pub values: BTreeMap<usize, BTreeMap<String, String>>,
    /// Finished points that `results.csv` still calls `pending`: the state
    /// between a point's `responses.json` and the rewrite of
    /// `results.csv`, which a kill may freeze and the next sweep repairs.
    pub stale_rows: Vec<usize>,
    /// Temporaries of interrupted atomic writes (the next sweep removes them).
    pub temporaries: Vec<PathBuf>,
    /// Every other inconsistency, one sentence each: never acceptable.
    pub problems: Vec<String>,
}

impl Audit {
    /// Consistent as a finished sweep must be: no problem, no stale row, no
    /// temporary.
    pub fn is_clean(&self) -> bool {
        self.problems.is_empty() && self.stale_rows.is_empty() && self.temporaries.is_empty()
    }

    /// Every finding, problems first, one sentence each.
    pub fn findings(&self) -> Vec<String> {
        let mut all = self.problems.clone();
        all.extend(self.stale_rows.iter().map(|r| format!("run {r}: finished, but results.csv still says pending")));
        all.extend(self.temporaries.iter().map(|t| format!("{}: a temporary of an interrupted write was left", t.display())));
        all
    }
}

/// Audit the sweep directory `dir`.
pub fn audit(dir: &Path) -> Audit {
    let mut a = Audit::default();
    let design_path = dir.join("design.json");
    let design: DesignDoc = match std::fs::read_to_string(&design_path).map_err(|e| e.to_string()).and_then(|t| serde_json::from_str(&t).map_err(|e| e.to_string())) {
        Ok(d) => d,
        Err(e) => {
            a.problems.push(format!("{}: {e}", design_path.display()));
            return a;
        }
    };
    a.runs = design.runs.len();
    let rows = match read_results(&dir.join("results.csv")) {
        Ok(r) => r,
        Err(e) => {
            a.problems.push(e);
            return a;
        }
    };
    let mut seen: BTreeMap<usize, usize> = BTreeMap::new();
    for (run, _) in &rows {
        *seen.entry(*run).or_default() += 1;
    }
    let in_design: Vec<usize> = design.runs.iter().map(|r| r.run).collect();
    for (run, n) in &seen {
        if !in_design.contains(run) {
            a.problems.push(format!("results.csv has a row for run {run}, which the design does not hold"));
        } else if *n > 1 {
            a.problems.push(format!("results.csv has {n} rows for run {run}"));
        }
    }
    for &run in &in_design {
        let Some((_, row)) = rows.iter().find(|(r, _)| *r == run) else {
            a.problems.push(format!("results.csv has no row for run {run}"));
            continue;
        };
        let status = row.get("status").cloned().unwrap_or_default();
        let values: BTreeMap<String, String> = ResponseKey::ALL.iter().map(|k| (k.as_str().to_string(), row.get(k.as_str()).cloned().unwrap_or_default())).collect();
        let responses = Store::run_dir(dir, run).join("responses.json");
        match Store::peek(dir, run) {
            PointState::Finished(o) => {
                a.finished += 1;
                let want = if o.is_complete() { "ok" } else { "failed" };
                if status == "pending" && values.values().all(String::is_empty) {
                    a.stale_rows.push(run);
                } else if status != want {
                    a.problems.push(format!("run {run}: results.csv says `{status}`, its responses.json says `{want}`"));
                }
                for k in ResponseKey::ALL.iter().filter(|_| status != "pending") {
                    let want = o.responses.get(k).map_or(String::new(), |v| v.to_string());
                    if values[k.as_str()] != want {
                        a.problems.push(format!("run {run}: {} is `{}` in results.csv, `{want}` in responses.json", k.as_str(), values[k.as_str()]));
                    }
                }
            }
            _ => {
                a.pending += 1;
                if responses.exists() {
                    a.problems.push(format!("{}: present but not a run record (corrupt)", responses.display()));
                }
                if status != "pending" || values.values().any(|v| !v.is_empty()) {
                    a.problems.push(format!("run {run}: not finished, but results.csv says `{status}` with values"));
                }
            }
        }
        a.statuses.insert(run, status);
        a.values.insert(run, values);
    }
    for extra in run_dirs(dir).into_iter().filter(|(run, _)| !in_design.contains(run)) {
        a.problems.push(format!("{}: a run directory outside the design", extra.1.display()));
    }
    a.temporaries = crate::util::temporaries(dir, 3);
    a
}

/// One row of `results.csv`: its run and column → cell.
type Row = (usize, BTreeMap<String, String>);

/// `results.csv` as rows.
fn read_results(path: &Path) -> Result<Vec<Row>, String> {
    let mut r = csv::Reader::from_path(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let header: Vec<String> = r.headers().map_err(|e| format!("{}: {e}", path.display()))?.iter().map(String::from).collect();
    let mut rows = Vec::new();
    for (i, rec) in r.records().enumerate() {
        let rec = rec.map_err(|e| format!("{}: row {}: {e}", path.display(), i + 2))?;
        let row: BTreeMap<String, String> = header.iter().cloned().zip(rec.iter().map(String::from)).collect();
        let run = row.get("run").and_then(|v| v.parse().ok()).ok_or_else(|| format!("{}: row {}: no run number", path.display(), i + 2))?;
        rows.push((run, row));
    }
    Ok(rows)
}

/// The `runs/run-NNN` directories present.
fn run_dirs(dir: &Path) -> Vec<(usize, PathBuf)> {
    let Ok(entries) = std::fs::read_dir(dir.join("runs")) else { return Vec::new() };
    entries
        .flatten()
        .filter_map(|e| {
            let name = e.file_name().to_string_lossy().to_string();
            let run = name.strip_prefix("run-")?.parse().ok()?;
            Some((run, e.path()))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Study;
    use crate::doe::design_file::DesignDoc;

    /// A sweep directory of the quick study with no run finished: design.json
    /// and the all-pending results.csv the store writes.
    fn pending_sweep(dir: &Path) -> Store {
        let study = Study::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/studies/quick.toml")).unwrap();
        let store = Store::open(dir, DesignDoc::new(&study.design), 1).unwrap();
        store.write_results().unwrap();
        store
    }

    #[test]
    fn a_fresh_store_is_consistent_and_each_fault_is_named() {
        let dir = tempfile::tempdir().unwrap();
        let store = pending_sweep(dir.path());
        let a = audit(dir.path());
        assert!(a.problems.is_empty(), "{:?}", a.problems);
        assert_eq!((a.runs, a.finished, a.pending), (store.design.runs.len(), 0, store.design.runs.len()));
        // A corrupt record, a stray run directory and a left temporary.
        let d = Store::run_dir(dir.path(), 1);
        std::fs::create_dir_all(&d).unwrap();
        std::fs::write(d.join("responses.json"), "{\"status\":").unwrap();
        std::fs::create_dir_all(Store::run_dir(dir.path(), 999)).unwrap();
        std::fs::write(dir.path().join(format!(".results.csv.tmp.{}", u32::MAX - 1)), "x").unwrap();
        let a = audit(dir.path());
        assert_eq!(a.problems.len(), 2, "{:?}", a.problems);
        assert!(a.problems[0].contains("corrupt") && a.problems[1].contains("outside the design"), "{:?}", a.problems);
        assert_eq!(a.temporaries.len(), 1);
        assert!(!a.is_clean() && a.findings().len() == 3);
        // A duplicated row.
        let csv = std::fs::read_to_string(dir.path().join("results.csv")).unwrap();
        let second = csv.lines().nth(1).unwrap().to_string();
        std::fs::write(dir.path().join("results.csv"), format!("{csv}{second}\n")).unwrap();
        assert!(audit(dir.path()).problems.iter().any(|p| p.contains("2 rows for run 1")));
    }
}
