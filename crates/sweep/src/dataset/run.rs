//! The time history of one run (`freeplay simulate --output RUN.parquet`): one file, one
//! row per sample, with the run's parameters as key–value metadata ([`super::keys::run`]).

use std::path::Path;

use super::column::{Column, Fields};
use super::table::{read_file, write_file, Record, Shape, Table};
use crate::error::SweepError;

/// One sample of a run: the time response's own sample type (time s, α rad nose up, α̇
/// rad/s, h m positive down, ḣ m/s, leading-edge displacement m), written as it is.
pub use freeplay_core::simulate::Sample as RunSample;

impl Record for RunSample {
    const TABLE: &'static str = "run";

    fn columns(_: &Shape) -> Vec<Column<RunSample>> {
        vec![
            Column::double("t", |s: &RunSample| s.t),
            Column::double("alpha", |s: &RunSample| s.alpha),
            Column::double("alpha_dot", |s: &RunSample| s.alpha_dot),
            Column::double("h", |s: &RunSample| s.h),
            Column::double("h_dot", |s: &RunSample| s.h_dot),
            Column::double("w_le", |s: &RunSample| s.w_le),
        ]
    }

    fn from_fields(row: &Fields<'_>, _: &Shape) -> Result<RunSample, SweepError> {
        Ok(RunSample {
            t: row.required_f64("t")?,
            alpha: row.required_f64("alpha")?,
            alpha_dot: row.required_f64("alpha_dot")?,
            h: row.required_f64("h")?,
            h_dot: row.required_f64("h_dot")?,
            // Absent in no file this program wrote; zero for a file without it.
            w_le: row.f64("w_le")?.unwrap_or(0.0),
        })
    }
}

/// Write a run's samples to `path` atomically, zstd, with the run's parameters as
/// key–value metadata (the keys of [`super::keys::run`]).
pub fn write_run(
    path: &Path,
    samples: &[RunSample],
    metadata: &[(String, String)],
) -> Result<(), SweepError> {
    write_file(path, samples, &Shape::default(), metadata)
}

/// Read a run file: its samples and metadata.
pub fn read_run(path: &Path) -> Result<Table<RunSample>, SweepError> {
    read_file(path)
}
