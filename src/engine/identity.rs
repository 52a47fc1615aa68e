//! Provenance keys: what a result was computed from, hashed, so that no
//! reuse (a finished stage, a sweep point, a validation run) mixes results
//! of different inputs (docs/cli-and-files.md#provenance-keys).
//!
//! - A program is identified by the SHA-256 of its file and of the engine
//!   libraries it loads (those `ldd` resolves whose name contains
//!   `liggghts`, `lammps` or `ft4`: Debian's LIGGGHTS library, the plugin
//!   library), not by its path: rebuilding the plugin driver changes it.
//! - ft4cal is identified by its version and the SHA-256 of its own binary:
//!   a new build may extract responses differently.
//!
//! Hashes of files are cached per process by (path, size, mtime).

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::{Mutex, OnceLock};

/// A file as the caches know it: path, size, modification time.
type FileKey = (PathBuf, u64, std::time::SystemTime);

fn file_key(path: &Path) -> std::io::Result<FileKey> {
    let meta = std::fs::metadata(path)?;
    Ok((path.to_path_buf(), meta.len(), meta.modified()?))
}

/// SHA-256 of a file's bytes, cached by (path, size, modification time).
pub fn file_sha256(path: &Path) -> std::io::Result<String> {
    static CACHE: OnceLock<Mutex<BTreeMap<FileKey, String>>> = OnceLock::new();
    let key = file_key(path)?;
    let cache = CACHE.get_or_init(Default::default);
    if let Some(h) = cache.lock().unwrap_or_else(|p| p.into_inner()).get(&key) {
        return Ok(h.clone());
    }
    let h = crate::util::sha256_hex(&std::fs::read(path)?);
    cache.lock().unwrap_or_else(|p| p.into_inner()).insert(key, h.clone());
    Ok(h)
}

/// The program that runs the stages, by content.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ProgramIdentity {
    pub program_sha256: String,
    /// Engine library file name → SHA-256 (empty when `ldd` is missing or
    /// the program links none).
    pub libraries_sha256: BTreeMap<String, String>,
}

/// Library names that identify the engine.
const ENGINE_LIBRARIES: [&str; 3] = ["liggghts", "lammps", "ft4"];

impl ProgramIdentity {
    /// Hash `program` (a resolved path) and the engine libraries it loads.
    /// The libraries `ldd` lists are looked up once per program file (path,
    /// size, modification time) and process.
    pub fn of(program: &Path) -> std::io::Result<ProgramIdentity> {
        static LIBRARIES: OnceLock<Mutex<BTreeMap<FileKey, Vec<PathBuf>>>> = OnceLock::new();
        let program_sha256 = file_sha256(program)?;
        let key = file_key(program)?;
        let cache = LIBRARIES.get_or_init(Default::default);
        let known = cache.lock().unwrap_or_else(|p| p.into_inner()).get(&key).cloned();
        let libraries = match known {
            Some(l) => l,
            None => {
                let l = engine_libraries(program);
                cache.lock().unwrap_or_else(|p| p.into_inner()).insert(key, l.clone());
                l
            }
        };
        let mut libraries_sha256 = BTreeMap::new();
        for path in libraries {
            let name = path.file_name().map_or_else(|| path.display().to_string(), |n| n.to_string_lossy().into_owned());
            libraries_sha256.insert(name, file_sha256(&path)?);
        }
        Ok(ProgramIdentity { program_sha256, libraries_sha256 })
    }
}

/// The engine libraries `ldd` resolves for `program` (none when `ldd` is
/// missing or the program is a script).
fn engine_libraries(program: &Path) -> Vec<PathBuf> {
    let Ok(out) = std::process::Command::new("ldd").arg(program).output() else { return Vec::new() };
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter_map(|line| {
            // `libname.so => /path/libname.so (0x…)`
            let (name, rest) = line.trim().split_once(" => ")?;
            let path = rest.split_whitespace().next().filter(|p| p.starts_with('/'))?;
            ENGINE_LIBRARIES.iter().any(|k| name.contains(k)).then(|| PathBuf::from(path))
        })
        .collect()
}

/// ft4cal's version and the SHA-256 of the running binary (`unknown` when
/// it cannot be read).
pub fn ft4cal_identity() -> (&'static str, String) {
    static SHA: OnceLock<String> = OnceLock::new();
    let sha = SHA.get_or_init(|| std::env::current_exe().and_then(|p| file_sha256(&p)).unwrap_or_else(|_| "unknown".into()));
    (env!("CARGO_PKG_VERSION"), sha.clone())
}

/// Everything that can change a run's result. Its [`RunInputs::key`] is the
/// run's provenance key; [`RunInputs::differences`] names what changed.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct RunInputs {
    /// The resolved scene (after `[fixed]`, factors and seed), as canonical
    /// JSON with the file path left out.
    pub scene_sha256: String,
    /// Decks and meshes, in manifest order.
    pub decks_sha256: String,
    /// Tests run (after `--tests`).
    pub tests: Vec<String>,
    pub ranks: usize,
    pub ft4cal_version: String,
    pub ft4cal_sha256: String,
    #[serde(flatten)]
    pub program: ProgramIdentity,
}

impl RunInputs {
    /// SHA-256 over the inputs' canonical JSON.
    pub fn key(&self) -> String {
        crate::util::sha256_hex(serde_json::to_string(self).expect("inputs serialize").as_bytes())
    }

    /// What differs from `other`, in words (empty when nothing does).
    pub fn differences(&self, other: &RunInputs) -> Vec<&'static str> {
        let mut d = Vec::new();
        let mut check = |same: bool, what: &'static str| {
            if !same {
                d.push(what);
            }
        };
        check(self.scene_sha256 == other.scene_sha256, "the scene (parameters, [fixed], design point or seed)");
        check(self.decks_sha256 == other.decks_sha256, "the decks or meshes");
        check(self.tests == other.tests, "the tests");
        check(self.ranks == other.ranks, "the MPI ranks");
        check(self.ft4cal_version == other.ft4cal_version && self.ft4cal_sha256 == other.ft4cal_sha256, "the ft4cal binary");
        check(self.program.program_sha256 == other.program.program_sha256, "the LIGGGHTS program or plugin driver");
        check(self.program.libraries_sha256 == other.program.libraries_sha256, "the LIGGGHTS or plugin library");
        d
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn inputs() -> RunInputs {
        RunInputs {
            scene_sha256: "s".into(),
            decks_sha256: "d".into(),
            tests: vec!["compress".into()],
            ranks: 1,
            ft4cal_version: "0.1.0".into(),
            ft4cal_sha256: "f".into(),
            program: ProgramIdentity { program_sha256: "p".into(), libraries_sha256: [("libft4cohesion.so".to_string(), "l".to_string())].into() },
        }
    }

    #[test]
    fn every_input_changes_the_key_and_is_named() {
        let a = inputs();
        assert!(a.differences(&a).is_empty());
        type Change = fn(&mut RunInputs);
        let changes: [(Change, &str); 7] = [
            (|i| i.scene_sha256 = "s2".into(), "scene"),
            (|i| i.decks_sha256 = "d2".into(), "decks"),
            (|i| i.tests.push("shear".into()), "tests"),
            (|i| i.ranks = 2, "ranks"),
            (|i| i.ft4cal_sha256 = "f2".into(), "ft4cal binary"),
            (|i| i.program.program_sha256 = "p2".into(), "program"),
            (|i| i.program.libraries_sha256.clear(), "library"),
        ];
        for (change, named) in changes {
            let mut b = inputs();
            change(&mut b);
            assert_ne!(a.key(), b.key(), "{named}");
            let d = a.differences(&b);
            assert!(d.len() == 1 && d[0].contains(named), "{named}: {d:?}");
        }
    }

    /// A program is known by its bytes: the same bytes under another name
    /// have its hash, one changed byte does not.
    #[test]
    fn programs_are_identified_by_content() {
        let dir = tempfile::tempdir().unwrap();
        let (a, b) = (dir.path().join("a"), dir.path().join("b"));
        std::fs::write(&a, b"#!/bin/sh\nexec liggghts \"$@\"\n").unwrap();
        std::fs::write(&b, b"#!/bin/sh\nexec liggghts \"$@\"\n").unwrap();
        assert_eq!(ProgramIdentity::of(&a).unwrap().program_sha256, ProgramIdentity::of(&b).unwrap().program_sha256);
        std::fs::write(&b, b"#!/bin/sh\nexec liggghts  \"$@\"\n").unwrap();
        assert_ne!(ProgramIdentity::of(&a).unwrap().program_sha256, ProgramIdentity::of(&b).unwrap().program_sha256);
        assert!(ProgramIdentity::of(&dir.path().join("missing")).is_err());
    }
}
