//! `freeplay study` (being built).

use anyhow::Result;

/// Arguments of `freeplay study`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Not built yet.
pub fn run(_args: &Args) -> Result<()> {
    anyhow::bail!("freeplay study is not built yet")
}
