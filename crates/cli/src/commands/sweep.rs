//! `freeplay sweep` (being built).

use anyhow::Result;

/// Arguments of `freeplay sweep`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Not built yet.
pub fn run(_args: &Args) -> Result<()> {
    anyhow::bail!("freeplay sweep is not built yet")
}
