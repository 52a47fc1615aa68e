//! Slurm's command-line tools as the executor uses them: `sbatch --parsable`
//! submits, `squeue` lists the tasks of the sweep's arrays (queued, running,
//! and ended within the cluster's `MinJobAge`), `sacct` tells how ended
//! tasks ended when the cluster keeps accounting.
//!
//! The array task id of every task is its design point's run number, so a
//! task found by the sweep's job name says which point it runs, whoever
//! submitted it.

use std::path::Path;
use std::process::Command;

/// Why a Slurm command failed.
#[derive(Debug, thiserror::Error)]
pub enum SlurmError {
    #[error(
        "`{program}` was not found on PATH: the Slurm executor needs Slurm's client commands (Debian: slurm-client; on this machine scripts/slurm-local.sh start sets up a test cluster)"
    )]
    Missing { program: String },
    #[error("`{command}` failed ({status}): {stderr}")]
    Failed {
        command: String,
        status: String,
        stderr: String,
    },
    #[error("`{command}` printed what is not a job id: {output:?}")]
    BadJobId { command: String, output: String },
}

/// Job state codes (squeue(1), "JOB STATE CODES") after which a task does
/// no more work.
const ENDED: &[&str] = &[
    "BOOT_FAIL",
    "CANCELLED",
    "COMPLETED",
    "DEADLINE",
    "FAILED",
    "NODE_FAIL",
    "OUT_OF_MEMORY",
    "PREEMPTED",
    "REVOKED",
    "SPECIAL_EXIT",
    "TIMEOUT",
];

/// One array task as `squeue` or `sacct` shows it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Task {
    /// The array's job id (`%F`).
    pub job_id: String,
    /// The array task id = the design point's run number.
    pub run: usize,
    /// Slurm's state code, e.g. `PENDING`, `RUNNING`, `COMPLETED`, `CANCELLED`.
    pub state: String,
    /// Why it waits (`%r`), e.g. `Resources`; `None` is Slurm's "no reason".
    pub reason: String,
}

impl Task {
    /// Still queued or running (any state not in [`ENDED`]).
    pub fn is_active(&self) -> bool {
        !ENDED.contains(&self.state.as_str())
    }
}

fn run(program: &str, args: &[&str]) -> Result<std::process::Output, SlurmError> {
    Command::new(program)
        .args(args)
        .output()
        .map_err(|e| match e.kind() {
            std::io::ErrorKind::NotFound => SlurmError::Missing {
                program: program.into(),
            },
            _ => SlurmError::Failed {
                command: program.into(),
                status: e.to_string(),
                stderr: String::new(),
            },
        })
}

fn failed(program: &str, args: &[&str], out: &std::process::Output) -> SlurmError {
    SlurmError::Failed {
        command: format!("{program} {}", args.join(" ")),
        status: out.status.to_string(),
        stderr: String::from_utf8_lossy(&out.stderr).trim().to_string(),
    }
}

/// Submit `script` with `sbatch --parsable`; returns the job id.
pub fn submit(script: &Path) -> Result<String, SlurmError> {
    let path = script.to_string_lossy();
    let args = ["--parsable", path.as_ref()];
    let out = run("sbatch", &args)?;
    if !out.status.success() {
        return Err(failed("sbatch", &args, &out));
    }
    let text = String::from_utf8_lossy(&out.stdout);
    parse_job_id(&text).ok_or_else(|| SlurmError::BadJobId {
        command: format!("sbatch {}", args.join(" ")),
        output: text.trim().to_string(),
    })
}

/// `sbatch --parsable` prints `JOBID` or `JOBID;CLUSTER`.
pub fn parse_job_id(text: &str) -> Option<String> {
    let id = text.trim().split(';').next()?.trim();
    (!id.is_empty() && id.bytes().all(|b| b.is_ascii_digit())).then(|| id.to_string())
}

/// Every task of this user's jobs named `name`, one line per task (`-r`),
/// ended ones included while Slurm still remembers them (`-t all`).
pub fn tasks_named(name: &str) -> Result<Vec<Task>, SlurmError> {
    let args = [
        "--me",
        "--noheader",
        "--array",
        "--states=all",
        &format!("--name={name}"),
        "--format=%F|%K|%T|%r",
    ];
    let out = run("squeue", &args)?;
    if !out.status.success() {
        return Err(failed("squeue", &args, &out));
    }
    Ok(parse_squeue(&String::from_utf8_lossy(&out.stdout)))
}

/// Lines `JOBID|TASK|STATE|REASON`; lines whose task is not a number (a
/// job that is not an array) are not the sweep's and are left out.
pub fn parse_squeue(text: &str) -> Vec<Task> {
    text.lines()
        .filter_map(|l| {
            let mut f = l.trim().split('|');
            let job_id = f.next()?.trim().to_string();
            let run = f.next()?.trim().parse().ok()?;
            let state = f.next()?.trim().to_string();
            let reason = f.next().unwrap_or("").trim().to_string();
            Some(Task {
                job_id,
                run,
                state,
                reason,
            })
        })
        .collect()
}

/// How the tasks of array `job_id` ended, from accounting; `Ok(None)` when
/// the cluster keeps none (`sacct` says the accounting storage is
/// disabled, or it is not installed).
pub fn accounting(job_id: &str) -> Result<Option<Vec<Task>>, SlurmError> {
    let args = [
        "--noheader",
        "--parsable2",
        "--allocations",
        "--jobs",
        job_id,
        "--format=JobID,State,ExitCode",
    ];
    let out = match run("sacct", &args) {
        Err(SlurmError::Missing { .. }) => return Ok(None),
        other => other?,
    };
    let stderr = String::from_utf8_lossy(&out.stderr);
    if !out.status.success() {
        if stderr
            .to_lowercase()
            .contains("accounting storage is disabled")
        {
            return Ok(None);
        }
        return Err(failed("sacct", &args, &out));
    }
    Ok(Some(parse_sacct(&String::from_utf8_lossy(&out.stdout))))
}

/// Lines `JOBID_TASK|STATE[ by UID]|EXIT:SIGNAL`; pending ranges
/// (`12_[3-5]`) are left out.
pub fn parse_sacct(text: &str) -> Vec<Task> {
    text.lines()
        .filter_map(|l| {
            let mut f = l.trim().split('|');
            let (job_id, task) = f.next()?.split_once('_')?;
            let run = task.parse().ok()?;
            let state = f.next()?.split_whitespace().next()?.to_string();
            let reason = f
                .next()
                .map(|e| format!("exit code {e}"))
                .unwrap_or_default();
            Some(Task {
                job_id: job_id.to_string(),
                run,
                state,
                reason,
            })
        })
        .collect()
}

/// The `--array` list of `runs` (sorted, distinct): ranges `a-b` joined by
/// commas, with `%limit` when given.
pub fn array_spec(runs: &[usize], limit: Option<usize>) -> String {
    let mut parts: Vec<String> = Vec::new();
    let mut i = 0;
    while i < runs.len() {
        let mut j = i;
        while j + 1 < runs.len() && runs[j + 1] == runs[j] + 1 {
            j += 1;
        }
        parts.push(if j > i {
            format!("{}-{}", runs[i], runs[j])
        } else {
            runs[i].to_string()
        });
        i = j + 1;
    }
    let mut s = parts.join(",");
    if let Some(k) = limit {
        s.push_str(&format!("%{k}"));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn squeue_lines_become_tasks_and_ended_states_are_not_active() {
        let t = parse_squeue(
            "12|3|PENDING|Resources\n12|5|RUNNING|None\n12|9|CANCELLED|None\n13|N/A|RUNNING|None\n",
        );
        assert_eq!(t.len(), 3);
        assert_eq!(
            t[0],
            Task {
                job_id: "12".into(),
                run: 3,
                state: "PENDING".into(),
                reason: "Resources".into()
            }
        );
        assert!(t[0].is_active() && t[1].is_active() && !t[2].is_active());
    }

    #[test]
    fn sacct_lines_become_tasks_without_pending_ranges() {
        let t = parse_sacct("12_3|COMPLETED|0:0\n12_5|CANCELLED by 0|0:15\n12_[7-9]|PENDING|0:0\n");
        assert_eq!(t.len(), 2);
        assert_eq!(
            (t[1].run, t[1].state.as_str(), t[1].reason.as_str()),
            (5, "CANCELLED", "exit code 0:15")
        );
    }

    #[test]
    fn job_ids_and_array_lists() {
        assert_eq!(parse_job_id("4711\n").as_deref(), Some("4711"));
        assert_eq!(parse_job_id("4711;cluster\n").as_deref(), Some("4711"));
        assert_eq!(parse_job_id("Submitted batch job 4711"), None);
        assert_eq!(array_spec(&[1, 2, 3, 5, 7, 8], Some(2)), "1-3,5,7-8%2");
        assert_eq!(array_spec(&[4], None), "4");
    }
}
