//! `ft4cal crosscheck`.

use crate::cli::CrosscheckArgs;

pub fn run(_args: &CrosscheckArgs) -> anyhow::Result<()> {
    anyhow::bail!("`crosscheck` is not implemented yet")
}
