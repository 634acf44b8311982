//! The `modes_used` key of the JSON outputs that depend on the modal reduction: the number
//! of fictitious-mass modes of a flexible model's basis (its `reduction.modes`, or the
//! count chosen for `"converged"`), added after the output's own keys. Absent for the
//! models that keep every DOF (rigid strip, typical sections), whose JSON is unchanged.

use anyhow::Result;
use serde::Serialize;

/// `value` with `modes_used` after its own keys.
#[derive(Serialize)]
struct WithModes<'a, T: Serialize> {
    #[serde(flatten)]
    value: &'a T,
    modes_used: usize,
}

/// `value` as one line of JSON (its keys in their order), with `modes_used` last when
/// given.
pub fn line<T: Serialize>(value: &T, modes_used: Option<usize>) -> Result<String> {
    Ok(match modes_used {
        None => serde_json::to_string(value)?,
        Some(modes_used) => serde_json::to_string(&WithModes { value, modes_used })?,
    })
}

/// `value` as a JSON value (keys sorted when printed), with `modes_used` when given.
pub fn sorted<T: Serialize>(value: &T, modes_used: Option<usize>) -> Result<serde_json::Value> {
    let mut json = serde_json::to_value(value)?;
    if let (Some(n), Some(map)) = (modes_used, json.as_object_mut()) {
        map.insert("modes_used".into(), n.into());
    }
    Ok(json)
}

/// The `modes_used` of `spec` analysed at `order`: its fictitious-mass modes
/// ([`freeplay_core::convergence::modes_used`]), every DOF at the full order; `None` for
/// the models that keep every DOF anyway.
pub fn of_model(
    spec: &freeplay_core::ModelSpec,
    order: crate::commands::flutter::OrderArg,
) -> Result<Option<usize>, freeplay_core::ModelError> {
    use crate::commands::flutter::OrderArg;
    let Some(n) = freeplay_core::convergence::modes_used(spec)? else {
        return Ok(None);
    };
    Ok(Some(match order {
        OrderArg::Reduced => n,
        OrderArg::Full => freeplay_core::structure::StructuralModel::from_spec(spec)?.dofs(),
    }))
}
