//! Errors of model construction.

use thiserror::Error;

/// What went wrong while reading or validating a model.
///
/// Every variant names the offending field with its dotted path (`structure.chord`), so a
/// user can find it in the file.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ModelError {
    /// The text is not valid JSON, or a field has the wrong type or is unknown.
    #[error("{path}: {message}")]
    Parse {
        /// Dotted path of the field where parsing stopped (`.` for the document itself).
        path: String,
        /// The parser's description of the problem.
        message: String,
    },
    /// A field parsed but its value is not allowed.
    #[error("{field} {problem}")]
    Invalid {
        /// Dotted path of the field.
        field: String,
        /// What is wrong, e.g. `must be > 0, got -1`.
        problem: String,
    },
    /// A numerical step of model construction failed (singular mass matrix, ...).
    #[error("{what}: {detail}")]
    Numerical {
        /// The step that failed.
        what: &'static str,
        /// Details.
        detail: String,
    },
}

impl ModelError {
    /// Shorthand for [`ModelError::Invalid`].
    pub fn invalid(field: impl Into<String>, problem: impl Into<String>) -> Self {
        ModelError::Invalid {
            field: field.into(),
            problem: problem.into(),
        }
    }
}
