//! `freeplay flutter` (being built).

use anyhow::Result;

/// Arguments of `freeplay flutter`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Not built yet.
pub fn run(_args: &Args) -> Result<()> {
    anyhow::bail!("freeplay flutter is not built yet")
}
