//! Small helpers shared by the integration tests.
#![allow(dead_code)]

use std::path::PathBuf;

/// The `ft4cal` binary under test.
pub fn ft4cal() -> assert_cmd::Command {
    assert_cmd::Command::cargo_bin("ft4cal").expect("ft4cal binary")
}

/// Path of a file in the repository.
pub fn repo(path: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(path)
}

/// Is a program on PATH (e.g. `liggghts`)?
/// Fail (never skip) when `name` is missing: the LIGGGHTS tests must run.
pub fn require_program(name: &str) {
    assert!(have_program(name), "`{name}` is not on PATH: run liggghts/install.sh (CI does)");
}

pub fn have_program(name: &str) -> bool {
    std::env::var_os("PATH")
        .map(|p| std::env::split_paths(&p).any(|d| d.join(name).is_file()))
        .unwrap_or(false)
}

/// Modification time of `p` (panics with the path when it cannot be read).
pub fn mtime(p: &std::path::Path) -> std::time::SystemTime {
    std::fs::metadata(p).and_then(|m| m.modified()).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}
