//! The one launcher of every LIGGGHTS process (stages, crosscheck
//! scenarios, plugin tests): unbuffered output to a screen file, its own
//! process group, a time-out, SIGTERM when ft4cal dies, wall time.

use std::os::unix::process::CommandExt;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

/// How to start one LIGGGHTS stage.
#[derive(Debug, Clone)]
pub struct Launch {
    /// `liggghts` or the plugin driver.
    pub program: PathBuf,
    /// MPI launcher, used when `ranks > 1`.
    pub mpirun: PathBuf,
    pub ranks: usize,
    /// Working directory (the stage folder).
    pub dir: PathBuf,
    /// Arguments after the program, e.g. `-in in.deck -log log.lammps`.
    pub args: Vec<String>,
    pub timeout: Duration,
}

impl Launch {
    /// Run deck file `deck` (inside `dir`) with the log in [`LOG`], commands echoed to it.
    pub fn deck(program: PathBuf, mpirun: PathBuf, ranks: usize, dir: PathBuf, deck: &str, timeout: Duration) -> Launch {
        let args = ["-in", deck, "-log", LOG, "-echo", "log"].map(String::from).to_vec();
        Launch { program, mpirun, ranks, dir, args, timeout }
    }
}

/// How a process ended.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// Exit status; `None` when killed for the time-out.
    pub status: Option<ExitStatus>,
    pub timed_out: bool,
    pub wall_s: f64,
    /// Screen capture (stdout and stderr) and the LIGGGHTS log.
    pub screen: PathBuf,
    pub log: PathBuf,
}

/// Screen capture file name in the stage folder.
pub const SCREEN: &str = "screen.txt";
/// LIGGGHTS log file name in the stage folder (`-log`, commands echoed).
pub const LOG: &str = "log.lammps";

/// Is `name` an executable path or found on PATH?
pub fn find_program(name: &Path) -> Option<PathBuf> {
    if name.components().count() > 1 {
        return name.is_file().then(|| name.to_path_buf());
    }
    std::env::var_os("PATH").and_then(|p| {
        std::env::split_paths(&p).map(|d| d.join(name)).find(|c| c.is_file())
    })
}

/// A running stage.
pub struct Running {
    child: Child,
    started: Instant,
    launch: Launch,
}

/// The launcher's words before the program: `srun --ntasks=N
/// --kill-on-bad-exit=1` for Slurm's srun (inside an allocation), else
/// OpenMPI's `mpirun -np N [--allow-run-as-root] --oversubscribe`.
fn mpi_launch_args(mpirun: &Path, ranks: usize) -> Vec<String> {
    let launcher = mpirun.to_string_lossy().into_owned();
    if mpirun.file_name().is_some_and(|n| n == "srun") {
        return vec![launcher, format!("--ntasks={ranks}"), "--kill-on-bad-exit=1".into()];
    }
    let mut argv = vec![launcher, "-np".to_string(), ranks.to_string()];
    if nix_is_root() {
        argv.push("--allow-run-as-root".into());
    }
    argv.push("--oversubscribe".into());
    argv
}

/// Start a process: `[mpirun -np N] [stdbuf -o0 -e0] program args…`
/// with stdout and stderr to `screen.txt` in its directory, in its own
/// process group (so a time-out kills MPI ranks too).
pub fn spawn(launch: &Launch) -> std::io::Result<Running> {
    // stdbuf or mpirun would start and then fail to find the program: say so here.
    if find_program(&launch.program).is_none() {
        return Err(std::io::Error::new(std::io::ErrorKind::NotFound, format!("program {} not found", launch.program.display())));
    }
    let screen = std::fs::File::create(launch.dir.join(SCREEN))?;
    let screen_err = screen.try_clone()?;
    let mut argv: Vec<String> = Vec::new();
    if launch.ranks > 1 {
        argv.extend(mpi_launch_args(&launch.mpirun, launch.ranks));
    }
    // Unbuffered output: MPI_Abort would otherwise lose the ERROR line.
    if find_program(Path::new("stdbuf")).is_some() {
        argv.extend(["stdbuf", "-o0", "-e0"].map(String::from));
    }
    argv.push(launch.program.to_string_lossy().into_owned());
    argv.extend(launch.args.iter().cloned());
    let mut cmd = Command::new(&argv[0]);
    cmd.args(&argv[1..])
        .current_dir(&launch.dir)
        .stdin(Stdio::null())
        .stdout(Stdio::from(screen))
        .stderr(Stdio::from(screen_err))
        .process_group(0);
    // The stage runs in its own process group (so a time-out can stop it and
    // its MPI ranks), which a Ctrl-C or kill of ft4cal no longer reaches: ask
    // the kernel to send SIGTERM when the spawning thread dies, so an
    // interrupted ft4cal never leaves LIGGGHTS running in a sweep directory.
    // A parent killed between the fork and the prctl sends nothing (a kill
    // trial at 0.4 s left two fills running): the child checks that its
    // parent is still the one that forked it, and gives up otherwise.
    let parent = std::process::id() as libc::pid_t;
    // SAFETY: `prctl` and `getppid` are async-signal-safe and touch no memory of ours.
    unsafe {
        cmd.pre_exec(move || {
            if libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGTERM as libc::c_ulong, 0, 0, 0) != 0 {
                return Err(std::io::Error::last_os_error());
            }
            if libc::getppid() != parent {
                return Err(std::io::Error::other("ft4cal exited before the stage started"));
            }
            Ok(())
        });
    }
    let child = cmd.spawn()?;
    Ok(Running { child, started: Instant::now(), launch: launch.clone() })
}

/// Send `sig` to the process group led by `pid` if `pid` leads its own
/// group, else to `pid` alone. `pid` must be positive.
fn signal_own_group(pid: libc::pid_t, sig: libc::c_int) {
    if pid <= 0 {
        return;
    }
    // SAFETY: getpgid and kill take plain integers and have no memory effects.
    unsafe {
        if libc::getpgid(pid) == pid {
            libc::kill(-pid, sig);
        } else {
            libc::kill(pid, sig);
        }
    }
}

/// Is the effective user root? (OpenMPI refuses root without a flag.) Read
/// from `/proc/self/status` (`Uid: real effective …`).
fn nix_is_root() -> bool {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| s.lines().find(|l| l.starts_with("Uid:")).map(|l| l.split_whitespace().nth(2) == Some("0")))
        .unwrap_or(false)
}

/// Start `launch` and wait until it ends or times out.
pub fn run_to_end(launch: &Launch) -> std::io::Result<Outcome> {
    let mut r = spawn(launch)?;
    loop {
        if let Some(o) = r.poll()? {
            return Ok(o);
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

impl Running {
    /// Non-blocking: `Some(outcome)` once the process has ended (or was
    /// killed for exceeding its time-out).
    pub fn poll(&mut self) -> std::io::Result<Option<Outcome>> {
        let wall_s = self.started.elapsed().as_secs_f64();
        if let Some(status) = self.child.try_wait()? {
            return Ok(Some(self.outcome(Some(status), false, wall_s)));
        }
        if self.started.elapsed() > self.launch.timeout {
            self.kill_group();
            let _ = self.child.wait();
            return Ok(Some(self.outcome(None, true, wall_s)));
        }
        Ok(None)
    }

    /// Terminate the stage's process group (SIGTERM, then SIGKILL after
    /// 2 s). The group is signalled only if it really is the child's own
    /// group (pgid == pid, set at spawn); otherwise only the child is
    /// signalled, so no other process can ever be hit.
    pub fn kill_group(&mut self) {
        let pid = self.child.id() as libc::pid_t;
        signal_own_group(pid, libc::SIGTERM);
        let deadline = Instant::now() + Duration::from_secs(2);
        while Instant::now() < deadline {
            if let Ok(Some(_)) = self.child.try_wait() {
                return;
            }
            std::thread::sleep(Duration::from_millis(50));
        }
        signal_own_group(pid, libc::SIGKILL);
        let _ = self.child.kill();
    }

    fn outcome(&self, status: Option<ExitStatus>, timed_out: bool, wall_s: f64) -> Outcome {
        Outcome {
            status,
            timed_out,
            wall_s,
            screen: self.launch.dir.join(SCREEN),
            log: self.launch.dir.join(LOG),
        }
    }
}

impl Drop for Running {
    fn drop(&mut self) {
        if let Ok(None) = self.child.try_wait() {
            self.kill_group();
            let _ = self.child.wait();
        }
    }
}
