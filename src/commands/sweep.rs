//! `ft4cal sweep`.

use crate::cli::SweepArgs;

pub fn run(_args: &SweepArgs) -> anyhow::Result<()> {
    anyhow::bail!("`sweep` is not implemented yet")
}
