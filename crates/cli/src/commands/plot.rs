//! `freeplay plot` (being built).

use anyhow::Result;

/// Arguments of `freeplay plot`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Not built yet.
pub fn run(_args: &Args) -> Result<()> {
    anyhow::bail!("freeplay plot is not built yet")
}
