//! `freeplay continue MODEL.json (--from-run U,A0 | --from-df A_OVER_S) [--speed-range
//! LO:HI] [--max-points N] [--follow-period-doubling] [--out DIR [--branch N]] [--json]`:
//! limit-cycle branches by continuation.

use std::path::PathBuf;

use anyhow::Result;
use freeplay_core::continuation::{several_nonlinearities, Branch, ContinuationOptions, Family};
use freeplay_core::model::NonlinearDof;
use freeplay_sweep::continuation::{family, Continued, Request};

use super::start::{freeplay_model, pair, start, StartArgs};
use crate::input::InputError;

/// Arguments of `freeplay continue`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The model file (JSON); it must have one nonlinearity (a "freeplay" on pitch, or one
    /// "nonlinearities" entry, e.g. on a flap hinge) or two "nonlinearities" entries (each
    /// segment's signature then has one letter per nonlinearity, the classified one first;
    /// `--from-df` starts from the multi-input describing function).
    pub model: PathBuf,
    /// Where the branch starts.
    #[command(flatten)]
    pub start: StartArgs,
    /// Airspeed range of the branch, m/s, `LO:HI` (default 0.5·U:1.5·U, U the start's).
    #[arg(long)]
    pub speed_range: Option<String>,
    /// Points per direction at most.
    #[arg(long, default_value_t = ContinuationOptions::default().max_points)]
    pub max_points: usize,
    /// Write the branch to `DIR/branches/part-NNNNN.parquet` (one row per point).
    #[arg(long = "out", short = 'o', value_name = "DIR", alias = "output")]
    pub output: Option<PathBuf>,
    /// The branch number NNNNN with `--out` (default: one more than the highest
    /// already in `DIR/branches/`, so that several families share one dataset); an existing
    /// file of that number is replaced.
    #[arg(long, requires = "output")]
    pub branch: Option<u32>,
    /// At every period doubling found (a Floquet multiplier through −1, refined), switch to
    /// the branch of period-2T orbits born there and continue it too: branch N+1, N+2, …
    /// after the first one's N (in `--out`, where an existing file of such a number is
    /// replaced, and in the JSON's `points`).
    #[arg(long)]
    pub follow_period_doubling: bool,
    /// Print one JSON object on stdout instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// Continue the LCO family through the starting orbit both ways in airspeed.
pub fn run(args: &Args) -> Result<()> {
    let (spec, airfoil) = freeplay_model(
        &args.model,
        "continue",
        args.output.as_deref(),
        "--out",
        true,
    )?;
    if several_nonlinearities(&airfoil) && args.follow_period_doubling {
        return Err(InputError(
            "--follow-period-doubling: the model has several nonlinearities, whose period doublings are reported but not switched onto".into(),
        )
        .into());
    }
    let start = start(&args.start, &airfoil)?;
    let speed_range = match &args.speed_range {
        Some(text) => Some(pair("--speed-range", text, ':')?),
        None => None,
    };
    let spinner = crate::spinner::Spinner::start("continuing the LCO family");
    let found = family(&Request {
        spec: &spec,
        airfoil: &airfoil,
        start,
        speed_range,
        max_points: args.max_points,
        follow_period_doubling: args.follow_period_doubling,
        output: args.output.as_deref(),
        branch: args.branch,
    })?;
    drop(spinner);
    let first = found.first_number();
    if args.json {
        let output = found.written.first().map(|w| w.1.display().to_string());
        return crate::print_sorted_json(&crate::modes_used::sorted(
            &found.family.report(first, output),
            airfoil.modes_used(),
        )?);
    }
    let Continued { family, written } = &found;
    print_table(&family.branch);
    for (i, d) in family.doubled.iter().enumerate() {
        println!(
            "\nbranch {}: the period-doubled branch born at {:.4} m/s",
            Family::number(first, i + 1),
            d.born
        );
        print_table(&d.branch);
    }
    for (number, path) in written {
        println!("branch {number}: {}", path.display());
    }
    Ok(())
}

/// The human-readable table of `branch`, its bifurcations, lowest speed and stops.
fn print_table(branch: &Branch) {
    // The switching output's symbol: α for pitch, β for a flap hinge.
    let x = match branch.points.first().map(|p| p.summary.dof) {
        Some(NonlinearDof::Flap) => "β",
        Some(NonlinearDof::Plunge) => "h",
        _ => "α",
    };
    println!("point  U (m/s)   max|{x}|/s  f (Hz)    stable  max|μ|    signature");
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
            "{} at {:.4} m/s, max|{x}|/s {:.4}",
            b.kind, b.velocity, b.pitch_amplitude_ratio
        );
    }
    if let Some(low) = branch.lowest_speed() {
        println!("lowest LCO speed on the branch: {low:.4} m/s");
    }
    for s in &branch.stops {
        println!("stopped {s}");
    }
}
