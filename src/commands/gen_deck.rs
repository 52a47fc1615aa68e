//! `ft4cal gen-deck`.

use crate::cli::GenDeckArgs;

pub fn run(_args: &GenDeckArgs) -> anyhow::Result<()> {
    anyhow::bail!("`gen-deck` is not implemented yet")
}
