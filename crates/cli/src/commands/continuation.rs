//! `freeplay continue MODEL.json --from-run U,A0 [--speed-range LO:HI] [--max-points N]
//! [--json]`: limit-cycle branches by continuation.

use std::path::PathBuf;

use anyhow::Result;
use freeplay_core::continuation::{follow, orbit_from_run, ContinuationError, ContinuationOptions};
use freeplay_core::response::ResponseOptions;
use serde_json::json;

use super::flutter::airfoil;
use crate::input::{read_model, InputError};

/// Arguments of `freeplay continue`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The model file (JSON); it must have a "freeplay".
    pub model: PathBuf,
    /// Start from the periodic orbit the time response at airspeed U (m/s) from α₀/s = A0
    /// settles on (the default 2-s record), e.g. `180,5`.
    #[arg(long)]
    pub from_run: String,
    /// Airspeed range of the branch, m/s, `LO:HI` (default 0.5·U:1.5·U).
    #[arg(long)]
    pub speed_range: Option<String>,
    /// Points per direction at most.
    #[arg(long, default_value_t = 200)]
    pub max_points: usize,
    /// Print one JSON object on stdout instead of a table.
    #[arg(long)]
    pub json: bool,
}

fn pair(name: &str, text: &str, sep: char) -> Result<(f64, f64), InputError> {
    let bad = || {
        InputError(format!(
            "{name}: expected two numbers separated by `{sep}`, got `{text}`"
        ))
    };
    let (a, b) = text.split_once(sep).ok_or_else(bad)?;
    let a: f64 = a.trim().parse().map_err(|_| bad())?;
    let b: f64 = b.trim().parse().map_err(|_| bad())?;
    if !(a.is_finite() && b.is_finite()) {
        return Err(bad());
    }
    Ok((a, b))
}

/// Continue the LCO family through the starting orbit both ways in airspeed.
pub fn run(args: &Args) -> Result<()> {
    let spec = read_model(&args.model)?;
    if spec.freeplay.is_none() {
        return Err(InputError(format!(
            "{}: the model has no \"freeplay\" (continuation follows freeplay limit cycles)",
            args.model.display()
        ))
        .into());
    }
    let (u, a0) = pair("--from-run", &args.from_run, ',')?;
    if !(u > 0.0 && a0 > 0.0) {
        return Err(InputError(format!(
            "--from-run: airspeed and α₀/s must be > 0, got {u},{a0}"
        ))
        .into());
    }
    let speed_range = match &args.speed_range {
        Some(text) => pair("--speed-range", text, ':')?,
        None => (0.5 * u, 1.5 * u),
    };
    let options = ContinuationOptions {
        speed_range,
        max_points: args.max_points,
        ..ContinuationOptions::default()
    };
    options.validate().map_err(|e| {
        InputError(match e {
            ContinuationError::Option { field, problem } => {
                format!("--{}: {problem}", field.replace('_', "-"))
            }
            other => other.to_string(),
        })
    })?;
    if !(speed_range.0..=speed_range.1).contains(&u) {
        return Err(InputError(format!(
            "--from-run: {u} m/s lies outside --speed-range {}:{}",
            speed_range.0, speed_range.1
        ))
        .into());
    }
    let airfoil = airfoil(&args.model, &spec)?;
    let rfa = airfoil.fit_rfa(airfoil.mach_at(u))?;
    let start = orbit_from_run(&airfoil, &rfa, u, a0, &ResponseOptions::default()).map_err(
        |e| match e {
            ContinuationError::NoOrbit(why) => {
                anyhow::Error::new(InputError(format!("--from-run {u},{a0}: {why}")))
            }
            other => other.into(),
        },
    )?;
    let branch = follow(&airfoil, &rfa, &start, &options)?;
    if args.json {
        let points: Vec<_> = branch
            .points
            .iter()
            .map(|p| {
                let mut v = serde_json::to_value(p).expect("serialisable");
                v.as_object_mut().map(|o| o.remove("multipliers"));
                v
            })
            .collect();
        let out = json!({
            "points": points,
            "folds": branch.folds,
            "bifurcations": branch.bifurcations,
            "lowest_lco_speed": branch.lowest_speed(),
            "stops": branch.stops,
        });
        println!("{}", serde_json::to_string(&out)?);
        return Ok(());
    }
    println!("point  U (m/s)   max|α|/s  f (Hz)    stable  max|μ|    signature");
    for p in &branch.points {
        let s = &p.summary;
        println!(
            "{:5}  {:8.3}  {:8.4}  {:8.3}  {:6}  {:8.5}  {}{}",
            p.point,
            s.velocity,
            s.pitch_amplitude_ratio,
            s.frequency_hz,
            s.stable,
            s.max_multiplier_modulus,
            s.signature,
            p.bifurcation.map_or(String::new(), |b| format!("  <- {b}"))
        );
    }
    for b in &branch.bifurcations {
        println!(
            "{} at {:.4} m/s, max|α|/s {:.4}",
            b.kind, b.velocity, b.pitch_amplitude_ratio
        );
    }
    if let Some(low) = branch.lowest_speed() {
        println!("lowest LCO speed on the branch: {low:.4} m/s");
    }
    for s in &branch.stops {
        println!("stopped {s}");
    }
    Ok(())
}
