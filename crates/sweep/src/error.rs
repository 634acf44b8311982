//! Errors of the sweep engine.

use freeplay_core::FieldError;
use thiserror::Error;

/// What went wrong.
#[derive(Debug, Error)]
pub enum SweepError {
    /// Bad user input (spec, model, arguments, an output directory holding another sweep):
    /// the message names the field. Nothing has been written.
    #[error("{0}")]
    Input(String),
    /// A field of the sweep spec that is wrong, by its dotted path (`velocity.count`,
    /// `axes[0]`): bad input as [`SweepError::Input`].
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
        /// What is wrong in it ([`SweepError::Field`] or [`SweepError::Input`]).
        source: Box<SweepError>,
    },
    /// Another process holds the lock of the shard being computed (exit code 4 in the CLI).
    #[error("{0}")]
    Busy(String),
    /// Shared set-up (aerodynamic fit) failed.
    #[error("{0}")]
    Other(String),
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

    /// Whether this is bad input (exit code 2 in the CLI).
    pub fn is_input(&self) -> bool {
        match self {
            SweepError::InFile { source, .. } => source.is_input(),
            other => matches!(
                other,
                SweepError::Input(_) | SweepError::Field(_) | SweepError::Column { .. }
            ),
        }
    }
}
