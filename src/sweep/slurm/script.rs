//! The batch script of a sweep's job array (`templates/slurm/array.sbatch.tera`).

use std::path::Path;

const TEMPLATE: &str = include_str!("../../../templates/slurm/array.sbatch.tera");

/// How an array task starts a stage's MPI ranks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MpiLauncher {
    /// `mpirun -np N` (OpenMPI finds the Slurm allocation itself).
    #[default]
    Mpirun,
    /// `srun --ntasks=N` inside the allocation (the cluster's MPI must
    /// support srun's PMI).
    Srun,
}

impl MpiLauncher {
    pub fn as_str(&self) -> &'static str {
        match self {
            MpiLauncher::Mpirun => "mpirun",
            MpiLauncher::Srun => "srun",
        }
    }
}

/// Everything one batch script says.
#[derive(Debug, Clone)]
pub struct ScriptInputs<'a> {
    pub job_name: &'a str,
    /// The `--array` list (run numbers, `%K` limit included).
    pub array: &'a str,
    pub runs: &'a [usize],
    /// Absolute paths.
    pub out: &'a Path,
    pub study: &'a Path,
    pub ft4cal: &'a Path,
    pub script: &'a Path,
    pub runner: &'a str,
    /// MPI ranks per stage = `--ntasks` per array task.
    pub ranks: usize,
    pub partition: Option<&'a str>,
    pub time: Option<&'a str>,
    /// Extra `#SBATCH` arguments, one line each (`--account=abc`).
    pub extra: &'a [String],
    pub launcher: MpiLauncher,
    /// The command that collects the results.
    pub collect: &'a str,
}

/// `s` as one word of a POSIX shell: in single quotes, each `'` as `'\''`.
pub fn shell_quote(s: &str) -> String {
    if !s.is_empty()
        && s.bytes()
            .all(|b| b.is_ascii_alphanumeric() || b"/._-+=:,@".contains(&b))
    {
        return s.to_string();
    }
    format!("'{}'", s.replace('\'', r"'\''"))
}

/// Render the script.
pub fn render(i: &ScriptInputs) -> String {
    let path = |p: &Path| p.to_string_lossy().into_owned();
    let mut ctx = tera::Context::new();
    ctx.insert("job_name", i.job_name);
    ctx.insert("array", i.array);
    ctx.insert("runs", i.runs);
    ctx.insert("out", &path(i.out));
    ctx.insert("out_q", &shell_quote(&path(i.out)));
    ctx.insert("study", &path(i.study));
    ctx.insert("study_q", &shell_quote(&path(i.study)));
    ctx.insert("ft4cal_q", &shell_quote(&path(i.ft4cal)));
    ctx.insert("script", &shell_quote(&path(i.script)));
    ctx.insert("runner", i.runner);
    ctx.insert("ranks", &i.ranks);
    ctx.insert("partition", &i.partition);
    ctx.insert("time", &i.time);
    ctx.insert("extra", i.extra);
    ctx.insert("launcher", i.launcher.as_str());
    ctx.insert("collect", i.collect);
    // The file names the executor reads back, from one place.
    ctx.insert("responses", crate::pipeline::RESPONSES_FILE);
    ctx.insert("previous", super::PREVIOUS_RESPONSES);
    ctx.insert("exit_file", super::EXIT_FILE);
    ctx.insert("version", env!("CARGO_PKG_VERSION"));
    tera::Tera::one_off(TEMPLATE, &ctx, false).expect("the batch script template renders")
}

/// What a `#SBATCH` line cannot carry: a path with white space or `%`
/// (Slurm's file-name patterns), or a line break in an extra argument.
pub fn check_sbatch_text(what: &str, text: &str, is_path: bool) -> Result<(), String> {
    let bad = if is_path {
        text.chars().any(|c| c.is_whitespace() || c == '%')
    } else {
        text.contains(['\n', '\r']) || text.trim().is_empty()
    };
    if bad {
        let accepted = if is_path {
            "a path without white space or `%`"
        } else {
            "one non-empty line, e.g. `--account=abc`"
        };
        return Err(format!(
            "{what} {text:?} cannot go on an #SBATCH line: give {accepted}"
        ));
    }
    Ok(())
}

/// `#SBATCH` options the executor sets itself and finds its tasks by:
/// an extra line may not set them.
const RESERVED: &[(&str, &str)] = &[("--job-name", "-J"), ("--array", "-a"), ("--output", "-o"), ("--error", "-e"), ("--ntasks", "-n")];

/// Refuse an extra `#SBATCH` argument that sets a reserved option.
pub fn check_not_reserved(line: &str) -> Result<(), String> {
    let word = line.split_whitespace().next().unwrap_or("");
    let name = word.split('=').next().unwrap_or("");
    for (long, short) in RESERVED {
        if name == *long || name == *short || (word.starts_with(short) && word.len() > 2 && !word.starts_with("--")) {
            return Err(format!(
                "the extra #SBATCH argument {line:?} sets {long}, which ft4cal sets itself (the job name finds the sweep's tasks, the array maps tasks to points, the output holds their logs, --ranks gives the tasks); accepted: any other sbatch option, e.g. --account=dem"
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quoting_keeps_plain_words_and_protects_the_rest() {
        assert_eq!(shell_quote("/work/a-b_1.toml"), "/work/a-b_1.toml");
        assert_eq!(shell_quote("/my dir/it's"), r"'/my dir/it'\''s'");
        assert_eq!(shell_quote(""), "''");
    }

    #[test]
    fn the_script_carries_the_array_the_options_and_the_point_command() {
        let extra = vec!["--account=dem".to_string(), "--qos=short".to_string()];
        let s = render(&ScriptInputs {
            job_name: "ft4cal-abc",
            array: "1-3,5%2",
            runs: &[1, 2, 3, 5],
            out: Path::new("/w/sweep"),
            study: Path::new("/w/study one.toml"),
            ft4cal: Path::new("/usr/bin/ft4cal"),
            script: Path::new("/w/sweep/slurm/sweep.sbatch"),
            runner: "liggghts",
            ranks: 2,
            partition: Some("short"),
            time: None,
            extra: &extra,
            launcher: MpiLauncher::Srun,
            collect: "ft4cal sweep …",
        });
        for want in [
            "#SBATCH --job-name=ft4cal-abc\n",
            "#SBATCH --array=1-3,5%2\n",
            "#SBATCH --ntasks=2\n",
            "#SBATCH --partition=short\n",
            "#SBATCH --account=dem\n#SBATCH --qos=short\n",
            "#SBATCH --output=/w/sweep/slurm/logs/%A_%a.out\n",
            "export FT4CAL_MPIRUN=srun\n",
            "/usr/bin/ft4cal run --study '/w/study one.toml' --point \"$SLURM_ARRAY_TASK_ID\" --runner liggghts",
        ] {
            assert!(s.contains(want), "missing {want:?} in\n{s}");
        }
        assert!(!s.contains("--time"), "no time limit was given:\n{s}");
        assert!(s.starts_with("#!/bin/bash\n"));
        // The #SBATCH block is contiguous: sbatch stops reading at the first command.
        let lines: Vec<&str> = s.lines().collect();
        let first = lines.iter().position(|l| l.starts_with("#SBATCH")).unwrap();
        let last = lines
            .iter()
            .rposition(|l| l.starts_with("#SBATCH"))
            .unwrap();
        assert!(lines[first..=last].iter().all(|l| l.starts_with("#SBATCH")));
    }

    #[test]
    fn sbatch_lines_refuse_what_they_cannot_carry() {
        assert!(check_sbatch_text("the sweep directory", "/w/my sweep", true).is_err());
        assert!(check_sbatch_text("the sweep directory", "/w/100%", true).is_err());
        assert!(check_sbatch_text("the sweep directory", "/w/sweep", true).is_ok());
        assert!(check_sbatch_text("--sbatch", "--account=a\n--qos=b", false).is_err());
        assert!(check_sbatch_text("--sbatch", "--account=a", false).is_ok());
        for taken in ["--job-name=x", "-J x", "--array=1-3", "--output=/tmp/o", "-o/tmp/o", "--ntasks=4"] {
            assert!(check_not_reserved(taken).is_err(), "{taken}");
        }
        for free in ["--account=dem", "--qos=short", "--mem=4G", "--exclusive", "--constraint=avx2"] {
            assert!(check_not_reserved(free).is_ok(), "{free}");
        }
    }
}
