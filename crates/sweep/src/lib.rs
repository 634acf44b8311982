//! # freeplay-sweep
//!
//! The parallel sweep engine of freeplay: stability parameter maps (class of the response
//! over a velocity × α₀/s grid) and bifurcation diagrams (α/s at α̇ = 0 after the transient
//! against velocity), written as a Parquet dataset that DuckDB, polars and
//! `pyarrow.dataset` read as a whole.
//!
//! - [`spec`]: sweep specs (`sweeps/*.json`), validated with the field named in errors.
//! - [`plan`]: grid points → tasks → chunks, and `--shard K/N`'s deterministic subset.
//! - [`engine`]: the run: resume scan, one aerodynamic fit and one state-space system per
//!   velocity shared by all its points, a local rayon pool pulling tasks in order, each
//!   point isolated (`catch_unwind`) so a failure becomes a `status = "failed"` row.
//! - [`dataset`]: the one owner of the Parquet files: the layout, one row type per table
//!   (map, bifurcation, branches, run) with its columns, the atomic writes, the reader, the
//!   resume scan.
//! - [`mod@estimate`]: the run-time estimate of `--dry-run` from a few timed points.
//! - [`continuation`]: limit-cycle families continued and written into `DIR/branches/`
//!   (`freeplay continue`, a spec's `continuation`).
//! - [`status`]: what a dataset directory holds (chunks done, missing, damaged; counts;
//!   failed points) and finalizing it with `_SUCCESS` (`--status`, `--finalize`).
//! - [`slurm`]: the job-array, finalize and submit scripts of `--emit-sbatch`.
//!
//! Rows depend on the spec only: the same for any thread count, shard count or resume
//! history, except `elapsed_s`.
//!
//! ```no_run
//! use freeplay_sweep::{run, RunOptions, Shard, Silent, Sweep};
//! let sweep = Sweep::load("sweeps/ci.json".as_ref()).unwrap();
//! let options = RunOptions {
//!     out: "results/ci".into(),
//!     threads: 2,
//!     resume: false,
//!     shard: Shard::default(),
//!     faults: Default::default(),
//! };
//! let summary = run(&sweep, &options, &Silent).unwrap();
//! println!("{} points, {}", summary.points_computed, summary.counts);
//! ```
//!
//! ## Test hook
//! The fault-isolation tests make chosen points fail ([`faults`]): the binary reads them
//! from the environment variable `FREEPLAY_TEST_FAULTS`; a spec has no such field.

pub mod boundary;
pub mod check_modes;
pub mod compare;
pub mod continuation;
pub mod dataset;
pub mod engine;
pub mod error;
pub mod estimate;
pub mod faults;
pub mod plan;
pub mod slurm;
pub mod spec;
pub mod status;

pub use compare::{
    compare_datasets, compare_maps, read_verified_map, CompareOptions, Comparison, PointChange,
};
pub use dataset::{
    read_bifurcation, read_map, BifurcationRow, BifurcationTable, Counts, FailedPoint, MapRow,
    MapTable, Status, Table,
};
pub use engine::{run, Observer, RunOptions, Silent, StartInfo, Summary};
pub use error::SweepError;
pub use estimate::{estimate, Estimate};
pub use faults::Faults;
pub use plan::{Branch, Shard, ShardError};
pub use spec::{Follow, Kind, Sweep, SweepSpec};
pub use status::{
    check_readable, finalize, inspect, sweep_of_dataset, sweep_of_dir, DatasetStatus,
};

/// The program version written into every chunk file.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
