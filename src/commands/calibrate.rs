//! `ft4cal calibrate`.

use crate::cli::CalibrateArgs;

pub fn run(_args: &CalibrateArgs) -> anyhow::Result<()> {
    anyhow::bail!("`calibrate` is not implemented yet")
}
