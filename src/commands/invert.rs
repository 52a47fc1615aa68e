//! `ft4cal invert`.

use crate::cli::InvertArgs;

pub fn run(_args: &InvertArgs) -> anyhow::Result<()> {
    anyhow::bail!("`invert` is not implemented yet")
}
