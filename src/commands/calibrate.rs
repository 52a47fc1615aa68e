//! `ft4cal calibrate`: design → sweep → fit → invert → validation run → report
//! ([`ft4cal::calibrate`]); rerunning the same command resumes.

use crate::cli::CalibrateArgs;
use ft4cal::calibrate::CalibrateRequest;
use ft4cal::config::{Study, Targets};
use ft4cal::engine::Runner;
use ft4cal::progress::ProgressMode;
use ft4cal::sweep::{PointRunner, SweepOptions};

pub fn run(a: &CalibrateArgs) -> anyhow::Result<()> {
    let study = Study::load(&a.study)?;
    let targets = Targets::load(&a.targets)?;
    let runner = Runner::from(a.runner);
    let points = PointRunner { runner, options: super::run_options(&a.cores) };
    let opts = SweepOptions { jobs: a.cores.jobs.map(|j| j as usize), retry_failed: false, progress: ProgressMode::from_quiet(a.quiet), changed: a.changed.into(), executor: super::executor(&a.exec, &study)? };
    let say = |line: &str| eprintln!("{line}");
    let req = CalibrateRequest { study: &study, targets: &targets, targets_path: &a.targets, material: &a.material };
    let c = ft4cal::calibrate::calibrate(&req, &points, &opts, &a.out, &say)?;
    for f in &c.fit.fits {
        print!("{}", ft4cal::doe::fit_sweep::summary(f));
    }
    for w in &c.warnings {
        eprintln!("warning: {w}");
    }
    print!("{}", c.inversion_text);
    print!("\n{}", c.report);
    eprintln!("report: {} (and report.html); material for your decks: {}", a.out.join("report.md").display(), a.out.join("material.liggghts").display());
    Ok(())
}
