//! `ft4cal run`.

use crate::cli::RunArgs;

pub fn run(_args: &RunArgs) -> anyhow::Result<()> {
    anyhow::bail!("`run` is not implemented yet")
}
