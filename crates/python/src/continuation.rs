//! `Model.continue_lco`: a limit-cycle family by continuation, as `freeplay continue`
//! computes it: its `--json` report and the rows of its branch files.

use freeplay_core::continuation::{df_start, linear_law, ContinuationError, Family, Start};
use freeplay_core::flutter::{AeroTable, QEvaluation};
use freeplay_core::{Airfoil, ModelSpec};
use freeplay_sweep::continuation::ContinueError;
use freeplay_sweep::dataset::{BranchMetadata, BranchRow};

use crate::error::Error;

/// Where the family starts, as the user gave it.
#[derive(Debug, Clone, Copy)]
pub enum From {
    /// The orbit the response at (U m/s, α₀/s) settles on.
    Run(f64, f64),
    /// The describing-function LCO of amplitude A/s.
    Df(f64),
}

impl From {
    /// The start of the arguments `from_run` and `from_df`: exactly one must be given.
    pub fn given(from_run: Option<(f64, f64)>, from_df: Option<f64>) -> Result<From, Error> {
        match (from_run, from_df) {
            (Some((u, a0)), None) => Ok(From::Run(u, a0)),
            (None, Some(a)) => Ok(From::Df(a)),
            _ => Err(Error::input(
                None,
                "give exactly one of from_run=(U, A0), from_df=A",
            )),
        }
    }
}

/// A continuation to run.
#[derive(Debug, Clone, Copy)]
pub struct Request {
    /// The start.
    pub from: From,
    /// Airspeed range, m/s (default 0.5·U..1.5·U of the start's U).
    pub speed_range: Option<(f64, f64)>,
    /// Points per direction at most.
    pub max_points: usize,
    /// Switch onto the period-doubled branches and continue them too.
    pub follow_period_doubling: bool,
}

/// A continuation error: an option is the argument of that name, the model's errors are
/// the model's, a start without an orbit the start argument's; the rest runtime failures.
fn error(start: &str, e: ContinuationError) -> Error {
    match e {
        ContinuationError::Option { field, problem } => Error::argument(field, problem),
        ContinuationError::Model(m) => Error::model(None, m),
        ContinuationError::NoOrbit(why) => Error::argument(start, why),
        other => Error::Runtime(other.to_string()),
    }
}

/// The start of `from`, named `from_run`/`from_df` in messages, checked.
pub(crate) fn start(airfoil: &Airfoil, from: From) -> Result<(Start, &'static str), Error> {
    match from {
        From::Run(velocity, a0_ratio) => {
            if !(velocity.is_finite() && a0_ratio.is_finite() && velocity > 0.0 && a0_ratio > 0.0) {
                return Err(Error::argument(
                    "from_run",
                    format!("airspeed and α₀/s must be > 0, got ({velocity}, {a0_ratio})"),
                ));
            }
            Ok((Start::Run { velocity, a0_ratio }, "from_run"))
        }
        From::Df(a) => {
            if !(a.is_finite() && a > 1.0) {
                return Err(Error::argument(
                    "from_df",
                    format!(
                        "A/s must be a finite number > 1 (A/s <= 1 stays inside the gap), got {a}"
                    ),
                ));
            }
            // Q(k) evaluated as `freeplay continue --from-df` does by default (interpolated).
            let table = AeroTable::with_evaluation(QEvaluation::default());
            let df = df_start(airfoil, a, &table).map_err(|e| error("from_df", e))?;
            Ok((Start::Df(df), "from_df"))
        }
    }
}

/// Continue the family of `request` on `spec` (from `label`) both ways in airspeed, by the
/// library function `freeplay continue` calls ([`freeplay_sweep::continuation::family`],
/// nothing written); its errors named by this package's arguments (`from_run`,
/// `speed_range`, `max_points` …).
pub fn continue_family(spec: &ModelSpec, label: &str, request: &Request) -> Result<Family, Error> {
    if let Some(why) = linear_law(spec) {
        return Err(Error::input(Some("freeplay"), format!("{label}: {why}")));
    }
    let airfoil = Airfoil::new(spec).map_err(|e| Error::model(Some(label), e))?;
    let (start, name) = start(&airfoil, request.from)?;
    let found = freeplay_sweep::continuation::family(&freeplay_sweep::continuation::Request {
        spec,
        airfoil: &airfoil,
        start,
        speed_range: request.speed_range,
        max_points: request.max_points,
        follow_period_doubling: request.follow_period_doubling,
        output: None,
        branch: None,
    })
    .map_err(|e| match e {
        ContinueError::Options(e) => error(name, e),
        ContinueError::OutsideRange {
            velocity, range, ..
        } => Error::argument(
            name,
            format!(
                "the start's {velocity} m/s lies outside speed_range ({}, {})",
                range.0, range.1
            ),
        ),
        ContinueError::Model(m) => Error::model(None, m),
        ContinueError::NoOrbit { why, .. } => Error::argument(name, why),
        ContinueError::Continuation(e) => error(name, e),
        other => Error::Runtime(other.to_string()),
    })?;
    Ok(found.family)
}

/// A file's key–value metadata.
pub type Metadata = Vec<(String, String)>;

/// The rows of the family's branch files, the first branch numbered 0 and the doubled
/// ones 1, 2, … (as `continue --out` numbers them in an empty directory), and the first
/// file's metadata.
pub fn branch_rows(spec: &ModelSpec, family: &Family) -> Result<(Vec<BranchRow>, Metadata), Error> {
    let branches = std::iter::once(&family.branch).chain(family.doubled.iter().map(|d| &d.branch));
    let rows = branches
        .enumerate()
        .flat_map(|(i, b)| {
            let number = Family::number(0, i);
            b.points.iter().map(move |p| BranchRow::new(number, p))
        })
        .collect();
    let runtime = |e: serde_json::Error| Error::Runtime(e.to_string());
    let metadata = BranchMetadata {
        model_json: serde_json::to_string(spec).map_err(runtime)?,
        continuation_json: serde_json::to_value(family.summary())
            .map_err(runtime)?
            .to_string(),
    };
    Ok((rows, metadata.pairs()))
}
