//! `freeplay modes MODEL.json [--json]`.

use std::path::PathBuf;

use anyhow::Result;
use freeplay_core::structure::{NaturalFrequencies, StructuralModel};

use crate::input::read_model;

/// Arguments of `freeplay modes`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The model file (JSON).
    pub model: PathBuf,
    /// Print one JSON object on stdout instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// Print the natural frequencies of the full-order linear model, the uncoupled ones (seed
/// eq. 22) and those of the fictitious-mass reduced model with the pitch spring restored.
pub fn run(args: &Args) -> Result<()> {
    let spec = read_model(&args.model)?;
    let model = StructuralModel::from_spec(&spec)?;
    let modes = freeplay_core::convergence::modes_for(&spec, &model)?;
    let f = NaturalFrequencies::new(&model, modes, &spec.reduction)?;
    if args.json {
        println!("{}", serde_json::to_string(&f)?);
        return Ok(());
    }
    println!(
        "model: {} ({:?}, {} DOF)",
        args.model.display(),
        f.kind,
        f.dofs
    );
    println!(
        "uncoupled: pitch {:.2} Hz, plunge {:.2} Hz, bending {}; ω_α/ω_h = {:.4}",
        f.uncoupled_hz.pitch,
        f.uncoupled_hz.plunge,
        f.uncoupled_hz
            .bending
            .map_or("—".to_string(), |b| format!("{b:.2} Hz")),
        f.frequency_ratio
    );
    println!(
        "{:>4}  {:>14}  {:>18}  {:>10}  {:>18}",
        "mode", "full (Hz)", "reduced (Hz)", "rel. diff", "basic case (Hz)"
    );
    for (i, full) in f.full_hz.iter().enumerate() {
        let reduced = f.reduced_model_hz.get(i);
        let basic = f.basic_case_hz.get(i);
        println!(
            "{:>4}  {:>14.3}  {:>18}  {:>10}  {:>18}",
            i + 1,
            full,
            reduced.map_or(String::new(), |r| format!("{r:.3}")),
            reduced.map_or(String::new(), |r| format!("{:.2e}", (r - full) / full)),
            basic.map_or(String::new(), |b| format!("{b:.3}")),
        );
    }
    Ok(())
}
