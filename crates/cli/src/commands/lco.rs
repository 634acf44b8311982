//! `freeplay lco` (being built).

use anyhow::Result;

/// Arguments of `freeplay lco`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Not built yet.
pub fn run(_args: &Args) -> Result<()> {
    anyhow::bail!("freeplay lco is not built yet")
}
