//! Small helpers shared by every module: atomic file writes, SHA-256.

use std::io::Write;
use std::path::Path;

/// Lower-case hex SHA-256 of `bytes`.
pub fn sha256_hex(bytes: &[u8]) -> String {
    use sha2::{Digest, Sha256};
    Sha256::digest(bytes).iter().map(|b| format!("{b:02x}")).collect()
}

/// Write `bytes` to `path` atomically: the data goes to a temporary file in
/// the same directory, is flushed to disk, and is then renamed over `path`.
/// A reader never sees a half-written file; an interrupted write leaves the
/// old file (or none) in place.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    std::fs::create_dir_all(dir)?;
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    let tmp = dir.join(format!(".{name}.tmp.{}", std::process::id()));
    {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
    }
    std::fs::rename(&tmp, path)
}

/// Bytes an unprivileged writer may still use on the file system of `path`
/// (`statvfs`: available blocks × fragment size); `None` when it cannot be
/// asked.
pub fn free_bytes(path: &Path) -> Option<u64> {
    use std::os::unix::ffi::OsStrExt;
    let c = std::ffi::CString::new(path.as_os_str().as_bytes()).ok()?;
    // SAFETY: `c` is a NUL-terminated path and `st` a plain struct that
    // statvfs fills; nothing else is touched.
    unsafe {
        let mut st: libc::statvfs = std::mem::zeroed();
        (libc::statvfs(c.as_ptr(), &mut st) == 0).then(|| st.f_bavail as u64 * st.f_frsize as u64)
    }
}

/// Is `name` a temporary of [`write_atomic`] (`.NAME.tmp.PID`)? Returns the
/// writer's process id.
pub fn temporary_writer(name: &str) -> Option<u32> {
    let rest = name.strip_prefix('.')?;
    let (stem, pid) = rest.rsplit_once(".tmp.")?;
    if stem.is_empty() {
        return None;
    }
    pid.parse().ok()
}

/// Every temporary of [`write_atomic`] under `dir`, `depth` levels down.
pub fn temporaries(dir: &Path, depth: usize) -> Vec<std::path::PathBuf> {
    let mut found = Vec::new();
    let Ok(entries) = std::fs::read_dir(dir) else { return found };
    for e in entries.flatten() {
        let path = e.path();
        match e.file_type() {
            Ok(t) if t.is_dir() && depth > 0 => found.extend(temporaries(&path, depth - 1)),
            Ok(t) if t.is_file() && temporary_writer(&e.file_name().to_string_lossy()).is_some() => found.push(path),
            _ => {}
        }
    }
    found.sort();
    found
}

/// Remove the temporaries under `dir` (`depth` levels down) that a killed
/// writer left: those whose process is gone, or is this one (a reused
/// process id; this process has written nothing there yet). A live
/// writer's file is left alone. Returns what was removed.
pub fn remove_stale_temporaries(dir: &Path, depth: usize) -> Vec<std::path::PathBuf> {
    let me = std::process::id();
    let alive = |pid: u32| pid != me && Path::new(&format!("/proc/{pid}")).exists();
    temporaries(dir, depth)
        .into_iter()
        .filter(|p| temporary_writer(&p.file_name().unwrap_or_default().to_string_lossy()).is_some_and(|pid| !alive(pid)))
        .filter(|p| std::fs::remove_file(p).is_ok())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stale_temporaries_are_found_and_only_dead_writers_removed() {
        assert_eq!(temporary_writer(".results.csv.tmp.4711"), Some(4711));
        assert_eq!(temporary_writer("results.csv"), None);
        assert_eq!(temporary_writer(".tmp.5"), None);
        assert_eq!(temporary_writer(".a.tmp.x"), None);
        let dir = tempfile::tempdir().unwrap();
        let deep = dir.path().join("runs/run-001");
        std::fs::create_dir_all(&deep).unwrap();
        // pid 1 is alive (init); u32::MAX - 1 is not a process.
        let live = dir.path().join(".design.json.tmp.1");
        let dead = deep.join(format!(".responses.json.tmp.{}", u32::MAX - 1));
        let mine = dir.path().join(format!(".results.csv.tmp.{}", std::process::id()));
        for p in [&live, &dead, &mine] {
            std::fs::write(p, b"x").unwrap();
        }
        assert_eq!(temporaries(dir.path(), 0), vec![live.clone(), mine.clone()]);
        assert_eq!(temporaries(dir.path(), 2).len(), 3);
        let mut removed = remove_stale_temporaries(dir.path(), 2);
        removed.sort();
        let mut want = vec![mine.clone(), dead.clone()];
        want.sort();
        assert_eq!(removed, want);
        assert!(live.exists() && !dead.exists() && !mine.exists());
    }

    #[test]
    fn free_bytes_of_a_real_directory_and_of_none() {
        let dir = tempfile::tempdir().unwrap();
        assert!(free_bytes(dir.path()).is_some_and(|b| b > 0));
        assert_eq!(free_bytes(&dir.path().join("no/such/dir")), None);
    }

    #[test]
    fn atomic_write_replaces_and_leaves_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.json");
        write_atomic(&p, b"one").unwrap();
        write_atomic(&p, b"two").unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "two");
        let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(names.len(), 1, "temporary file left behind");
    }
}

/// [`sig`] to 4 digits, or "–" for a missing value (tables and reports).
pub fn sig_or_dash(x: Option<f64>) -> String {
    x.map_or("–".into(), |v| sig(v, 4))
}

/// `x` with `digits` significant digits, in plain or exponent notation
/// (whichever a person reads more easily), e.g. `0.01235`, `2.5e7`.
pub fn sig(x: f64, digits: usize) -> String {
    if x == 0.0 {
        return "0".to_string();
    }
    if !x.is_finite() {
        return format!("{x}");
    }
    let mag = x.abs().log10().floor() as i32;
    if (-4..6).contains(&mag) {
        let decimals = (digits as i32 - 1 - mag).max(0) as usize;
        let s = format!("{x:.decimals$}");
        if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s }
    } else {
        let s = format!("{:.*e}", digits.saturating_sub(1), x);
        match s.split_once('e') {
            Some((m, e)) if m.contains('.') => format!("{}e{e}", m.trim_end_matches('0').trim_end_matches('.')),
            _ => s,
        }
    }
}

#[cfg(test)]
mod sig_tests {
    use super::sig;

    #[test]
    fn significant_digits() {
        assert_eq!(sig(0.0123456, 4), "0.01235");
        assert_eq!(sig(2.5e7, 4), "2.5e7");
        assert_eq!(sig(1.61, 4), "1.61");
        assert_eq!(sig(-350.0, 3), "-350");
        assert_eq!(sig(1e-9, 3), "1e-9");
        assert_eq!(sig(-0.0, 3), "0");
    }
}
