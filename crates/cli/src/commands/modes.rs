//! `freeplay modes MODEL.json [--json]`.

use std::f64::consts::TAU;
use std::path::PathBuf;

use anyhow::Result;
use freeplay_core::structure::{FictitiousMassBasis, StructuralModel};
use serde_json::json;

use crate::input::{read_model, InputError};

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
    let model = StructuralModel::from_spec(&spec).map_err(|e| InputError(e.to_string()))?;
    let full = model.linear_modes()?;
    let basis = FictitiousMassBasis::new(
        &model,
        spec.reduction.modes,
        spec.reduction.fictitious_inertia_ratio,
    )?;
    let reduced = basis.linear_frequencies(&model)?;
    let uncoupled = model.uncoupled_frequencies();
    let hz = |w: f64| w / TAU;
    let full_hz: Vec<f64> = full.frequencies.iter().map(|&w| hz(w)).collect();
    let reduced_hz: Vec<f64> = reduced.iter().map(|&w| hz(w)).collect();
    let basic_hz: Vec<f64> = basis.nominal_frequencies.iter().map(|&w| hz(w)).collect();
    let ratio = uncoupled.pitch / uncoupled.plunge;
    if args.json {
        let out = json!({
            "frequencies_hz": full_hz,
            "uncoupled_hz": {
                "pitch": hz(uncoupled.pitch),
                "plunge": hz(uncoupled.plunge),
                "bending": uncoupled.bending.map(hz),
            },
            "frequency_ratio": ratio,
            "reduced_model_hz": reduced_hz,
            "basic_case_hz": basic_hz,
            "dofs": model.dofs(),
        });
        println!("{}", serde_json::to_string(&out)?);
        return Ok(());
    }
    println!(
        "model: {} ({:?}, {} DOF)",
        args.model.display(),
        model.kind,
        model.dofs()
    );
    println!(
        "uncoupled: pitch {:.2} Hz, plunge {:.2} Hz, bending {}; ω_α/ω_h = {ratio:.4}",
        hz(uncoupled.pitch),
        hz(uncoupled.plunge),
        uncoupled
            .bending
            .map_or("—".to_string(), |w| format!("{:.2} Hz", hz(w)))
    );
    println!(
        "{:>4}  {:>14}  {:>18}  {:>10}  {:>18}",
        "mode", "full (Hz)", "reduced (Hz)", "rel. diff", "basic case (Hz)"
    );
    for (i, f) in full_hz.iter().enumerate() {
        let reduced = reduced_hz.get(i);
        let basic = basic_hz.get(i);
        println!(
            "{:>4}  {:>14.3}  {:>18}  {:>10}  {:>18}",
            i + 1,
            f,
            reduced.map_or(String::new(), |r| format!("{r:.3}")),
            reduced.map_or(String::new(), |r| format!("{:.2e}", (r - f) / f)),
            basic.map_or(String::new(), |b| format!("{b:.3}")),
        );
    }
    Ok(())
}
