//! `ft4cal design`.

use crate::cli::DesignArgs;

pub fn run(_args: &DesignArgs) -> anyhow::Result<()> {
    anyhow::bail!("`design` is not implemented yet")
}
