//! `ft4cal report`: rewrite a calibration directory's report.html from its files.

use crate::cli::ReportArgs;

pub fn run(a: &ReportArgs) -> anyhow::Result<()> {
    let p = ft4cal::report::html::write_report(&a.dir)?;
    println!("{}", p.display());
    Ok(())
}
