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
    assert!(have_program(name), "`{name}` is not on PATH: run scripts/test.sh, which installs it (LIGGGHTS through liggghts/install.sh, headless Chromium through scripts/apt-ensure.sh)");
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

/// `responses.json` or any JSON file, parsed (panics with the path).
pub fn read_json(p: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))).unwrap()
}

/// `ft4cal run --runner liggghts --scene SCENE --out OUT`, ready for more
/// arguments.
pub fn run_liggghts(scene: &std::path::Path, out: &std::path::Path) -> assert_cmd::Command {
    let mut c = ft4cal();
    c.args(["run", "--runner", "liggghts", "--scene"]).arg(scene).arg("--out").arg(out);
    c
}

/// A scene file `scene.toml` written into `dir` (relative paths resolve against it).
pub fn scene_file(dir: &std::path::Path, text: &str) -> PathBuf {
    let p = dir.join("scene.toml");
    std::fs::write(&p, text).unwrap();
    p
}

/// The plugin driver built by `liggghts/install.sh`; a missing driver fails.
pub fn driver() -> PathBuf {
    let path = repo("liggghts/build/liggghts-ft4");
    assert!(
        path.is_file(),
        "plugin driver {} is missing: run liggghts/install.sh (or liggghts/build-plugins.sh) first",
        path.display()
    );
    path
}

/// The first lines of every hand-written LIGGGHTS test deck (granular
/// atoms, fixed boundaries, SI units).
pub const DECK_HEADER: &str = "atom_style granular\natom_modify map array\nboundary f f f\nnewton off\ncommunicate single vel yes\nunits si\n";
