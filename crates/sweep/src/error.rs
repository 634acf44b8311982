//! Errors of the sweep engine.

use std::path::PathBuf;

use freeplay_core::limits::LimitError;
use freeplay_core::{FieldError, ModelError};
use thiserror::Error;

/// What went wrong.
///
/// Each variant's text is the whole message (a source's text included), so a caller that
/// prints `to_string()` says everything. Which variants are bad input (exit code 2), a
/// runtime failure (1) or a busy shard (4) is decided by the CLI from the variant alone.
#[derive(Debug, Error)]
pub enum SweepError {
    /// An option of the caller out of range (`--tasks`, `--cpus-per-task`, `--out`,
    /// `--time`, the comparison's amplitude tolerance): bad input, `option problem`.
    /// Nothing has been written.
    #[error("{option} {problem}")]
    InvalidOption {
        /// The option, as the user wrote it (`--tasks`).
        option: String,
        /// What is wrong, starting with the value when it is shown.
        problem: String,
    },
    /// A field of a list the caller gives (the test hook's fault list): bad input,
    /// `field: problem`.
    #[error("{field}: {problem}")]
    InvalidField {
        /// The field (`FREEPLAY_TEST_FAULTS[2]`).
        field: String,
        /// What is wrong.
        problem: String,
    },
    /// A directory or file that is not a readable dataset of this program, or one damaged
    /// (a part file missing, of other axes, unparsable metadata, a damaged chunk or
    /// branch): bad input, `path: problem`.
    #[error("{}: {problem}", path.display())]
    NotADataset {
        /// The directory or file.
        path: PathBuf,
        /// What is wrong.
        problem: String,
    },
    /// A dataset directory that is not a directory: bad input.
    #[error("{} is not a directory", .0.display())]
    NotADirectory(PathBuf),
    /// A dataset directory without one readable chunk to tell its sweep: bad input.
    #[error("{} holds no readable chunk file (map/part-*.parquet); pass the sweep spec to see what is missing", .0.display())]
    NoChunks(PathBuf),
    /// An output directory that holds chunks of another sweep: bad input; nothing is
    /// written.
    #[error("{} holds chunks of another sweep ({}: {why}); use another --out or remove it", dir.display(), file.display())]
    ForeignChunks {
        /// The output directory.
        dir: PathBuf,
        /// The chunk file of the other sweep.
        file: PathBuf,
        /// What tells it apart.
        why: String,
    },
    /// A dataset to compare that is incomplete (without `--allow-incomplete`): bad input.
    #[error("{} is incomplete: {incomplete} of {total} chunks missing or damaged{} (see freeplay sweep --status {}); --allow-incomplete compares the points both datasets hold", dir.display(), if *branches_missing { ", its continuation's branches are not all there" } else { "" }, dir.display())]
    Incomplete {
        /// The dataset.
        dir: PathBuf,
        /// Chunks missing or damaged.
        incomplete: usize,
        /// Chunks of its sweep.
        total: usize,
        /// Whether its continuation's branches are missing or damaged too.
        branches_missing: bool,
    },
    /// Two maps compared whose grids differ (other axes, other points, or a point twice):
    /// bad input, the difference in words.
    #[error("{0}")]
    GridsDiffer(String),
    /// Two datasets that cannot be compared: bad input, the dataset, the baseline and why.
    #[error("cannot compare {} with {}: {source}", dataset.display(), baseline.display())]
    Compare {
        /// The dataset.
        dataset: PathBuf,
        /// The baseline.
        baseline: PathBuf,
        /// Why ([`SweepError::GridsDiffer`]).
        source: Box<SweepError>,
    },
    /// A dataset directory whose sweep neither its chunks nor the spec frozen by
    /// `--emit-sbatch` tell: bad input, both errors.
    #[error("{dataset}; and {frozen}")]
    NoSweep {
        /// Why the chunks do not tell it.
        dataset: Box<SweepError>,
        /// Why the frozen spec does not load.
        frozen: Box<SweepError>,
    },
    /// A branch file that does not verify (unreadable, empty, rows of another branch,
    /// another model): bad input, the file and why.
    #[error("{0}")]
    DamagedBranch(String),
    /// A branches directory whose highest branch number leaves no next one: bad input.
    #[error("{}: the highest branch number {highest} leaves no next one (at most {}); name one with --branch", table.display(), u32::MAX)]
    NoNextBranch {
        /// `DIR/branches`.
        table: PathBuf,
        /// Its highest part number.
        highest: usize,
    },
    /// The sweep spec file could not be read: bad input.
    #[error("cannot read sweep spec {}: {source}", file.display())]
    ReadSpec {
        /// The spec file.
        file: PathBuf,
        /// The error.
        source: std::io::Error,
    },
    /// Text after the spec's JSON value: bad input.
    #[error("text after the JSON value: {0}")]
    Trailing(#[source] serde_json::Error),
    /// The spec's `model` (file or inline object) is not a valid model, or its airfoil
    /// cannot be built: bad input, `model: <the model's error>`.
    #[error("model: {0}")]
    Model(#[from] ModelError),
    /// The spec asks for more than a resource limit allows: bad input.
    #[error(transparent)]
    Limit(#[from] LimitError),
    /// The first model's aerodynamic (Roger) fit failed before anything was written: a
    /// runtime failure of the whole sweep.
    #[error("aerodynamic fit failed: {0}")]
    Fit(#[source] ModelError),
    /// The worker thread pool could not be built: a runtime failure.
    #[error("thread pool: {0}")]
    ThreadPool(#[from] rayon::ThreadPoolBuildError),
    /// Serialising the resolved spec, model or axes to JSON failed (an internal error:
    /// these types always serialise).
    #[error(transparent)]
    Json(#[from] serde_json::Error),
    /// A field of the sweep spec that is wrong, by its dotted path (`velocity.count`,
    /// `axes[0]`): bad input.
    #[error(transparent)]
    Field(#[from] FieldError),
    /// Reading or writing the dataset failed.
    #[error("{context}: {source}")]
    Io {
        /// What was being done.
        context: String,
        /// The error.
        source: std::io::Error,
    },
    /// Writing or reading Parquet failed.
    #[error("{context}: {message}")]
    Parquet {
        /// What was being done.
        context: String,
        /// The error.
        message: String,
    },
    /// A column of a dataset file is missing, null or of another type (bad input: the file
    /// is not one this program wrote, or it was damaged).
    #[error("{}: column `{column}`: {problem}", file.display())]
    Column {
        /// The file.
        file: std::path::PathBuf,
        /// The column name.
        column: String,
        /// What is wrong with it.
        problem: String,
    },
    /// Bad input in a file (the sweep spec): the file and what is wrong in it, typed.
    #[error("{}: {source}", file.display())]
    InFile {
        /// The file.
        file: std::path::PathBuf,
        /// What is wrong in it (a [`SweepError::Field`], or another bad-input variant).
        source: Box<SweepError>,
    },
    /// Another process holds the lock of the shard being computed (exit code 4 in the CLI).
    #[error("{0}")]
    Busy(String),
    /// The resolved sweep's own model JSON does not parse back (an internal error).
    #[error("the sweep's model: {0}")]
    StoredModel(#[source] serde_json::Error),
    /// A dataset file being written does not match its table's schema (an internal error:
    /// `context` says which file and column).
    #[error("{0}")]
    Schema(String),
    /// A describing-function start of the spec's `continuation` could not be built (bad
    /// input): `continuation.from_df[1]: …`.
    #[error("{field}: {error}")]
    ContinuationStart {
        /// The start's field.
        field: String,
        /// Why.
        error: freeplay_core::continuation::ContinuationError,
    },
    /// A family of the spec's `continuation` failed: the start's field, then why (bad
    /// input or not as [`crate::continuation::ContinueError::is_input`] says).
    #[error("{field}: {source}")]
    Continuation {
        /// The start's field, `continuation.from_run[0]`.
        field: String,
        /// Why.
        source: Box<crate::continuation::ContinueError>,
    },
    /// A curve of the spec's `boundaries` failed: the entry's field, then why (bad input
    /// or not as [`crate::boundary::BoundaryRunError::is_input`] says).
    #[error("{field}: {source}")]
    Boundary {
        /// The entry's field, `boundaries[0]`.
        field: String,
        /// Why.
        source: Box<crate::boundary::BoundaryRunError>,
    },
    /// The spec frozen into `DIR/slurm/spec.json` resolves to another fingerprint than the
    /// sweep it was written from (an internal error).
    #[error("the frozen spec resolves to fingerprint {frozen} ≠ {given}")]
    FrozenSpec {
        /// The frozen spec's fingerprint.
        frozen: String,
        /// The given sweep's fingerprint.
        given: String,
    },
}

impl SweepError {
    /// A bad spec field: `field: message`.
    pub fn spec(field: &str, message: String) -> SweepError {
        SweepError::Field(FieldError::new(field, message))
    }

    /// An I/O error with context.
    pub fn io(context: impl Into<String>, source: std::io::Error) -> SweepError {
        SweepError::Io {
            context: context.into(),
            source,
        }
    }
}

impl SweepError {
    /// Whether this is bad input (exit code 2 in the CLI): decided by the variant alone,
    /// every variant listed (a new one must be placed here).
    pub fn is_input(&self) -> bool {
        match self {
            SweepError::InFile { source, .. } => source.is_input(),
            SweepError::Continuation { source, .. } => source.is_input(),
            SweepError::Boundary { source, .. } => source.is_input(),
            SweepError::Compare { source, .. } => source.is_input(),
            SweepError::InvalidOption { .. }
            | SweepError::InvalidField { .. }
            | SweepError::NotADataset { .. }
            | SweepError::NotADirectory(_)
            | SweepError::NoChunks(_)
            | SweepError::ForeignChunks { .. }
            | SweepError::Incomplete { .. }
            | SweepError::GridsDiffer(_)
            | SweepError::NoNextBranch { .. }
            | SweepError::DamagedBranch(_)
            | SweepError::NoSweep { .. }
            | SweepError::ReadSpec { .. }
            | SweepError::Trailing(_)
            | SweepError::Model(_)
            | SweepError::Limit(_)
            | SweepError::Field(_)
            | SweepError::Column { .. }
            | SweepError::ContinuationStart { .. } => true,
            SweepError::Fit(_)
            | SweepError::ThreadPool(_)
            | SweepError::Json(_)
            | SweepError::Io { .. }
            | SweepError::Parquet { .. }
            | SweepError::Busy(_)
            | SweepError::StoredModel(_)
            | SweepError::Schema(_)
            | SweepError::FrozenSpec { .. } => false,
        }
    }
}
