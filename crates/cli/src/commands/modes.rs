//! `freeplay modes MODEL.json [--convergence] [--json]`.

use std::path::PathBuf;

use anyhow::Result;
use freeplay_core::aero::AeroModel;
use freeplay_core::convergence::{mode_convergence, truncates, ConvergenceOptions};
use freeplay_core::structure::{NaturalFrequencies, StructuralModel};
use freeplay_core::ModelSpec;

use crate::input::read_model;

/// Arguments of `freeplay modes`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The model file (JSON).
    pub model: PathBuf,
    /// Print one JSON object on stdout instead of a table.
    #[arg(long)]
    pub json: bool,
    /// The modal-convergence table instead: for 4, 6, 8, … fictitious-mass modes up to the
    /// full order, the state size, linear flutter speed and frequency, divergence speed,
    /// describing-function LCO speeds and the largest relative change from the previous
    /// count, up to the count `"converged"` chooses (`reduction.tolerance`).
    #[arg(long)]
    pub convergence: bool,
}

/// Print the natural frequencies of the full-order linear model, the uncoupled ones (seed
/// eq. 22) and those of the fictitious-mass reduced model with the pitch spring restored.
pub fn run(args: &Args) -> Result<()> {
    let spec = read_model(&args.model)?;
    let model = StructuralModel::from_spec(&spec)?;
    if args.convergence {
        return convergence(args, &spec, &model);
    }
    let modes = freeplay_core::convergence::modes_for(&spec, &model)?;
    let f = NaturalFrequencies::new(&model, modes, &spec.reduction)?;
    if args.json {
        let modes_used = freeplay_core::convergence::modes_used(&spec)?;
        println!("{}", crate::modes_used::line(&f, modes_used)?);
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

/// `--convergence`: the search of `"converged"` modes on `spec` (whatever its
/// `reduction.modes`), as a table or JSON; for a model that keeps every DOF, a note.
fn convergence(args: &Args, spec: &ModelSpec, model: &StructuralModel) -> Result<()> {
    let file_modes = serde_json::to_value(spec.reduction.modes)?;
    if !truncates(model.kind) {
        let note =
            "no fictitious-mass truncation: every DOF is kept, \"converged\" is the full order";
        if args.json {
            let json = serde_json::json!({
                "applicable": false,
                "full_order": model.dofs(),
                "modes_used": model.dofs(),
                "note": note,
            });
            println!("{json}");
        } else {
            println!(
                "model: {} ({:?}, {} DOF): {note}",
                args.model.display(),
                model.kind,
                model.dofs()
            );
        }
        return Ok(());
    }
    let aero = AeroModel::new(spec, model)?;
    let c = mode_convergence(spec, model, &aero, &ConvergenceOptions::of(spec))?;
    if args.json {
        let mut json = serde_json::to_value(&c)?;
        if let Some(map) = json.as_object_mut() {
            map.insert("applicable".into(), true.into());
            map.insert("file_modes".into(), file_modes);
        }
        println!("{json}");
        return Ok(());
    }
    println!(
        "model: {} ({:?}, {} DOF), reduction.modes {file_modes}: modal convergence to a relative change < {:e}",
        args.model.display(),
        model.kind,
        model.dofs(),
        c.tolerance
    );
    let ratios: Vec<String> = c.amplitude_ratios.iter().map(|r| format!("{r}")).collect();
    println!(
        "describing-function LCO speeds (m/s) at A/s = {}",
        ratios.join(", ")
    );
    let speed = |u: Option<f64>| u.map_or("—".to_string(), |u| format!("{u:.3}"));
    println!(
        "{:>5}  {:>5}  {:>10}  {:>10}  {:>10}  {:>10}  LCO speeds",
        "modes", "state", "U_F (m/s)", "f_F (Hz)", "U_D (m/s)", "change"
    );
    for step in &c.steps {
        let lco: Vec<String> = step.lco_speeds.iter().map(|u| speed(*u)).collect();
        println!(
            "{:>5}  {:>5}  {:>10}  {:>10}  {:>10}  {:>10}  {}{}",
            step.modes,
            step.state_size,
            speed(step.flutter_speed),
            speed(step.flutter_frequency_hz),
            speed(step.divergence_speed),
            step.change.map_or("—".to_string(), |d| format!("{d:.2e}")),
            lco.join(" "),
            step.changed_most
                .as_ref()
                .map_or(String::new(), |q| format!("  (most: {q})")),
        );
    }
    println!(
        "\"converged\": {} modes, state size {}{}",
        c.modes_used,
        c.state_size,
        if c.converged {
            format!(
                ", change at the last step {:.2e}",
                c.last_change.unwrap_or(0.0)
            )
        } else {
            " (the full order: no step converged before it)".to_string()
        }
    );
    Ok(())
}
