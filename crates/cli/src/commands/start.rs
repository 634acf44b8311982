//! The LCO start of `freeplay continue` and `freeplay boundary` (`--from-run U,A0` or
//! `--from-df A_OVER_S`) and their `A:B` / `A,B` number pairs.

use anyhow::Result;
use freeplay_core::continuation::{df_start, ContinuationError, Start};
use freeplay_core::{Airfoil, ModelSpec};

use super::flutter::QEvaluationArg;
use crate::input::{read_model, InputError};

/// The start options of `continue` and `boundary`.
#[derive(Debug, clap::Args)]
pub struct StartArgs {
    /// Start from the periodic orbit the time response at airspeed U (m/s) from α₀/s = A0
    /// settles on (the default 2-s record), e.g. `180,5`; with the nonlinearity on a flap
    /// hinge, A0 is β₀/s, the flap's initial angle over its half-gap.
    #[arg(
        long,
        required_unless_present = "from_df",
        conflicts_with = "from_df",
        allow_hyphen_values = true
    )]
    pub from_run: Option<String>,
    /// Start from the describing-function LCO of amplitude A/s (> 1) at its DF speed,
    /// stable or unstable: its first harmonic corrected by Newton's method, e.g. `1.5`
    /// (with two nonlinearities the multi-input DF's, A/s the classified one's; where
    /// Newton fails on its harmonic, the orbit the time response from it settles on:
    /// `df_start` in the JSON).
    #[arg(long, allow_negative_numbers = true)]
    pub from_df: Option<f64>,
    /// `--from-df`: how the describing function's Q(k) is evaluated: interpolated from a
    /// table (the default), or directly at every k (refused with `--from-run`, which has
    /// no describing function).
    #[arg(
        long,
        value_enum,
        default_value = "interpolated",
        conflicts_with = "from_run"
    )]
    pub q_evaluation: QEvaluationArg,
}

/// Two finite numbers separated by `sep`; the error names the option `name`.
pub(crate) fn pair(name: &str, text: &str, sep: char) -> Result<(f64, f64), InputError> {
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

/// The start of `--from-run` (text `U,A0`) or `--from-df` (A/s) on `airfoil`.
pub(crate) fn start(args: &StartArgs, airfoil: &Airfoil) -> Result<Start> {
    Ok(match (args.from_run.as_deref(), args.from_df) {
        (Some(text), _) => {
            let (velocity, a0_ratio) = pair("--from-run", text, ',')?;
            if !(velocity > 0.0 && a0_ratio > 0.0) {
                return Err(InputError(format!(
                    "--from-run: airspeed and α₀/s must be > 0, got {velocity},{a0_ratio}"
                ))
                .into());
            }
            Start::Run { velocity, a0_ratio }
        }
        (None, Some(a)) => {
            if !(a.is_finite() && a > 1.0) {
                return Err(InputError(format!(
                    "--from-df: A/s must be a finite number > 1 (A/s <= 1 stays inside the gap), got {a}"
                ))
                .into());
            }
            Start::Df(
                df_start(airfoil, a, &args.q_evaluation.table()).map_err(|e| match e {
                    // A start that could not be built is the user's choice of start (exit 2),
                    // naming the option; numerical failures are not.
                    ContinuationError::NoOrbit(why) => {
                        anyhow::Error::new(InputError(format!("--from-df: {why}")))
                    }
                    other => other.into(),
                })?,
            )
        }
        (None, None) => unreachable!("clap requires --from-run or --from-df"),
    })
}

/// The model of `freeplay COMMAND` and its airfoil: read, with one freeplay law that has a
/// limit cycle to continue (or, with `several` (`continue`), up to two nonlinearities,
/// the classified one's law so), and `output` (the option `option`) a directory or
/// nothing yet.
pub(crate) fn freeplay_model(
    model: &std::path::Path,
    command: &str,
    output: Option<&std::path::Path>,
    option: &str,
    several: bool,
) -> Result<(ModelSpec, Airfoil)> {
    let spec = read_model(model)?;
    let count = spec.nonlinearity_list().len();
    if several && count > 2 {
        return Err(InputError(format!(
            "{}: nonlinearities has {count} entries: freeplay {command} takes one or two",
            model.display()
        ))
        .into());
    }
    if !several {
        spec.require_one_nonlinearity(&format!("freeplay {command}"))?;
    }
    if let Some(why) = freeplay_core::continuation::linear_law(&spec) {
        return Err(InputError(format!("{}: {why}", model.display())).into());
    }
    if let Some(dir) = output.filter(|d| d.exists() && !d.is_dir()) {
        return Err(InputError(format!(
            "{option}: {} exists and is not a directory",
            dir.display()
        ))
        .into());
    }
    if let Some(dir) = output {
        crate::input::check_output_parent(dir)?;
    }
    let airfoil = super::flutter::airfoil(model, &spec)?;
    Ok((spec, airfoil))
}
