//! A sweep spec's `continuation`, once the sweep is complete: its branches computed into
//! a staging directory and moved to `DIR/branches/` in one rename, so that a dataset
//! holds all of them or none.

use std::path::Path;

use freeplay_core::continuation::{df_lco, Start};

use super::{family, Request};
use crate::dataset::Record;
use crate::dataset::{branches_state, stage_table, BranchRow};
use crate::engine::Observer;
use crate::error::SweepError;
use crate::spec::Sweep;

/// What [`continue_into`] reports as it goes (to [`Observer::continuation`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ContinuationEvent<'a> {
    /// `table` already holds verified branches: kept, nothing computed.
    Kept {
        /// `DIR/branches`.
        table: &'a Path,
    },
    /// `table` is damaged (`why`): removed, computed again.
    Damaged {
        /// `DIR/branches`.
        table: &'a Path,
        /// What does not verify.
        why: &'a str,
    },
    /// The family of one start is continued.
    Family {
        /// The start's field, `continuation.from_run[0]`.
        field: &'a str,
        /// Points of its first branch.
        points: usize,
        /// The first branch's lowest airspeed, m/s.
        lowest_speed: Option<f64>,
        /// Branch files written for it.
        files: usize,
    },
    /// Every family is in `table`.
    Done {
        /// Branch files in all.
        branches: usize,
        /// `DIR/branches`.
        table: &'a Path,
    },
}

/// The spec's `continuation` into `out/branches/` (nothing without one). A dataset whose
/// branches verify keeps them; damaged ones (a part that does not verify, or branches of
/// another model) are removed and computed again. A start that fails names its field
/// (`continuation.from_df[1]: …`).
pub fn continue_into(out: &Path, sweep: &Sweep, observer: &dyn Observer) -> Result<(), SweepError> {
    let Some(c) = &sweep.spec.continuation else {
        return Ok(());
    };
    let target = out.join(BranchRow::TABLE);
    let state = branches_state(out, sweep)?;
    let damaged = |why: &str| {
        observer.continuation(&ContinuationEvent::Damaged {
            table: &target,
            why,
        })
    };
    let computed = stage_table(out, BranchRow::TABLE, state, damaged, |tmp| {
        let airfoil = &sweep.airfoil;
        let speed_range = Some(c.speed_range_or(&sweep.velocities));
        let mut starts = Vec::new();
        for (i, [velocity, a0_ratio]) in c.from_run.iter().enumerate() {
            let start = Start::Run {
                velocity: *velocity,
                a0_ratio: *a0_ratio,
            };
            starts.push((format!("continuation.from_run[{i}]"), start));
        }
        for (i, a) in c.from_df.iter().enumerate() {
            let field = format!("continuation.from_df[{i}]");
            let df = df_lco(airfoil, *a).map_err(|error| SweepError::ContinuationStart {
                field: field.clone(),
                error,
            })?;
            starts.push((field, Start::Df(df)));
        }
        let mut branches = 0;
        for (field, start) in starts {
            let found = family(&Request {
                spec: &sweep.model,
                airfoil,
                start,
                speed_range,
                max_points: c.max_points,
                follow_period_doubling: c.follow_period_doubling,
                output: Some(tmp),
                branch: None,
            })
            .map_err(|source| SweepError::Continuation {
                field: field.clone(),
                source: Box::new(source),
            })?;
            branches += found.written.len();
            observer.continuation(&ContinuationEvent::Family {
                field: &field,
                points: found.family.branch.points.len(),
                lowest_speed: found.family.branch.lowest_speed(),
                files: found.written.len(),
            });
        }
        Ok(branches)
    })?;
    let Some(branches) = computed else {
        observer.continuation(&ContinuationEvent::Kept { table: &target });
        return Ok(());
    };
    observer.continuation(&ContinuationEvent::Done {
        branches,
        table: &target,
    });
    Ok(())
}
