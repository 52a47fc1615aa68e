//! `ft4cal fit`.

use crate::cli::FitArgs;

pub fn run(_args: &FitArgs) -> anyhow::Result<()> {
    anyhow::bail!("`fit` is not implemented yet")
}
