//! `freeplay classify` (being built).

use anyhow::Result;

/// Arguments of `freeplay classify`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Not built yet.
pub fn run(_args: &Args) -> Result<()> {
    anyhow::bail!("freeplay classify is not built yet")
}
