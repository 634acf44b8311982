//! The `modes_used` key of the JSON outputs that depend on the modal reduction: the number
//! of fictitious-mass modes of a flexible model's basis (its `reduction.modes`, or the
//! count chosen for `"converged"`), added after the output's own keys. Absent for the
//! models that keep every DOF (rigid strip, typical sections), whose JSON is unchanged.
//! The count and the key are the core's ([`freeplay_core::convergence::modes_used_at`],
//! [`freeplay_core::convergence::WithModesUsed`]), shared with the Python package.

use anyhow::Result;
use freeplay_core::convergence::WithModesUsed;
use serde::Serialize;

/// `value` as one line of JSON (its keys in their order), with `modes_used` last when
/// given.
pub fn line<T: Serialize>(value: &T, modes_used: Option<usize>) -> Result<String> {
    Ok(serde_json::to_string(&WithModesUsed::new(
        value, modes_used,
    ))?)
}

/// `value` as a JSON value (keys sorted when printed), with `modes_used` when given.
pub fn sorted<T: Serialize>(value: &T, modes_used: Option<usize>) -> Result<serde_json::Value> {
    Ok(serde_json::to_value(WithModesUsed::new(value, modes_used))?)
}

/// The `modes_used` of `spec` analysed at `order`
/// ([`freeplay_core::convergence::modes_used_at`]).
pub fn of_model(
    spec: &freeplay_core::ModelSpec,
    order: crate::commands::flutter::OrderArg,
) -> Result<Option<usize>, freeplay_core::ModelError> {
    freeplay_core::convergence::modes_used_at(spec, order.into())
}
