//! Modal convergence of the fictitious-mass basis: `reduction.modes = "converged"`.
//!
//! The flexible strip's structure has `2·(elements + 1)` DOFs; the time-domain and
//! frequency-domain models keep `n` fictitious-mass modes of them ([`crate::structure::FictitiousMassBasis`]).
//! The seed keeps 4; the count that reproduces the full-order model depends on the model.
//! The search raises `n` over [`mode_sequence`] (`first`, `first + step`, … up to 16, then
//! half as large again each step, and the full order) and at each count computes the quantities a user reads off the linear and the
//! describing-function analyses:
//!
//! - the linear flutter speed and frequency (V-g, [`crate::flutter::vg()`]) and the static
//!   divergence speed ([`crate::flutter::divergence()`]), pitch spring `K_α` in place;
//! - the describing-function LCO speed curve: the flutter speed with the pitch spring
//!   `N(A/s)·K_α` at each amplitude ratio of [`ConvergenceOptions::amplitude_ratios`],
//!   `N` the slack symmetric gap's describing function
//!   ([`crate::freeplay::describing_function`]). These linearized systems do not depend on
//!   the model's gap (only on `A/s`), so the choice is one per airfoil: a sweep over the
//!   freeplay shares it.
//!
//! The change at step `i` is the largest relative change `|x_i − x_{i−1}|/|x_i|` of those
//! quantities from the previous count (a quantity found at one count and not at the other
//! counts as a change of 1; one found at neither, 0). The chosen count is the first whose
//! change is below the tolerance (`reduction.tolerance`, default 1e-3): it agrees with the
//! next smaller count to the tolerance, and is the larger of the two. A step at which no
//! quantity is found at both counts (no flutter, divergence or DF LCO speed in range)
//! measured nothing and does not converge ([`NOTHING_MEASURED`]). When no step converges
//! the full order is chosen (it has no truncation), with `converged: false`. The rigid strip and the typical sections keep every
//! DOF already (2 or 3 of them): there is nothing to converge and no search.
//!
//! The search is run once per model: [`cached`] keeps each result for the process, keyed
//! by the model without its freeplay (the key of [`crate::family::ModelFamily`]'s
//! airfoils), so that every airfoil built from the model, at every sweep point, shares it.

use std::collections::HashMap;
use std::sync::{Arc, Mutex, OnceLock};

use rayon::prelude::*;
use serde::Serialize;

use crate::aero::AeroModel;
use crate::error::ModelError;
use crate::flutter::{divergence, vg, AeroTable, FlutterSystem, Order, VgOptions};
use crate::model::ModelSpec;
use crate::structure::{StructuralModel, StructureKind};
use crate::Airfoil;

/// The `changed_most` of a step at which no quantity (flutter, divergence, DF LCO speed)
/// is found at both counts: its `change` is `null` and it does not converge.
pub const NOTHING_MEASURED: &str = "nothing measured at both counts";

/// Options of the search ([`mode_convergence`]).
#[derive(Debug, Clone, PartialEq)]
pub struct ConvergenceOptions {
    /// Stop at the first count whose largest relative change from the previous count is
    /// below this. Default 1e-3 (the default of `reduction.tolerance`).
    pub tolerance: f64,
    /// The first count tried. Default 4 (the seed's).
    pub first: usize,
    /// The increment of the count. Default 2.
    pub step: usize,
    /// The amplitude ratios `A/s` of the describing-function LCO speed curve. Default the
    /// amplitudes of `freeplay lco`: 1.2, 1.5, 2, 2.5, 3, 5, 10 (`N/K_α` from 0.08 to 0.87).
    pub amplitude_ratios: Vec<f64>,
    /// The V-g analysis of every flutter speed.
    pub vg: VgOptions,
}

impl Default for ConvergenceOptions {
    fn default() -> Self {
        ConvergenceOptions {
            tolerance: 1e-3,
            first: 4,
            step: 2,
            amplitude_ratios: vec![1.2, 1.5, 2.0, 2.5, 3.0, 5.0, 10.0],
            vg: VgOptions::default(),
        }
    }
}

impl ConvergenceOptions {
    /// The default options with the tolerance of `spec.reduction.tolerance`.
    pub fn of(spec: &ModelSpec) -> ConvergenceOptions {
        ConvergenceOptions {
            tolerance: spec.reduction.tolerance,
            ..ConvergenceOptions::default()
        }
    }
}

/// The quantities at one count of the search.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ConvergenceStep {
    /// Fictitious-mass modes kept.
    pub modes: usize,
    /// Size of the time-domain state `(2 + lag_roots)·modes`.
    pub state_size: usize,
    /// Linear flutter speed, m/s (`null`: none in the V-g range).
    pub flutter_speed: Option<f64>,
    /// Linear flutter frequency, Hz.
    pub flutter_frequency_hz: Option<f64>,
    /// Static divergence speed, m/s.
    pub divergence_speed: Option<f64>,
    /// Describing-function LCO speed at each amplitude ratio, m/s.
    pub lco_speeds: Vec<Option<f64>>,
    /// Largest relative change from the previous count (`null` at the first, and when no
    /// quantity is found at both counts).
    pub change: Option<f64>,
    /// The quantity of that largest change (`flutter_speed`, `lco_speed A/s = 1.2`, …;
    /// [`NOTHING_MEASURED`] when none is found at both counts).
    pub changed_most: Option<String>,
}

impl ConvergenceStep {
    /// The quantities, named, in a fixed order.
    fn quantities(&self, ratios: &[f64]) -> Vec<(String, Option<f64>)> {
        let mut q = vec![
            ("flutter_speed".to_string(), self.flutter_speed),
            ("flutter_frequency".to_string(), self.flutter_frequency_hz),
            ("divergence_speed".to_string(), self.divergence_speed),
        ];
        q.extend(
            ratios
                .iter()
                .zip(&self.lco_speeds)
                .map(|(r, u)| (format!("lco_speed A/s = {r}"), *u)),
        );
        q
    }

    /// The largest relative change of `self`'s quantities from `previous`'s, and its name;
    /// `None` when no quantity is found at both counts (nothing measured: not converged).
    fn change_from(&self, previous: &ConvergenceStep, ratios: &[f64]) -> Option<(f64, String)> {
        let mut worst = (0.0, String::new());
        let mut measured = false;
        for ((name, now), (_, before)) in self
            .quantities(ratios)
            .into_iter()
            .zip(previous.quantities(ratios))
        {
            let change = match (now, before) {
                (Some(a), Some(b)) => {
                    measured = true;
                    (a - b).abs() / a.abs()
                }
                (None, None) => 0.0,
                _ => 1.0,
            };
            if change > worst.0 || worst.1.is_empty() {
                worst = (change, name);
            }
        }
        // A quantity found at one count only is a change of 1 (not converged) anyway.
        (measured || worst.0 > 0.0).then_some(worst)
    }
}

/// The result of the search. Serialized as `freeplay modes --convergence --json` prints
/// it (`steps`, `modes_used`, `state_size`, `full_order`, `converged`, `last_change`,
/// `tolerance`, `amplitude_ratios`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModeConvergence {
    /// The tolerance of the search.
    pub tolerance: f64,
    /// The amplitude ratios of the LCO speed curve.
    pub amplitude_ratios: Vec<f64>,
    /// One step per count tried, in order.
    pub steps: Vec<ConvergenceStep>,
    /// The count chosen.
    pub modes_used: usize,
    /// The state size at the chosen count.
    pub state_size: usize,
    /// The full order (the structure's DOFs).
    pub full_order: usize,
    /// Whether a step's change fell below the tolerance (false: the full order was reached
    /// first, and is chosen).
    pub converged: bool,
    /// The change at the last step (`null` with one step).
    pub last_change: Option<f64>,
}

/// The count up to which [`mode_sequence`] grows by `step`; above it, by half the count.
pub const LINEAR_UP_TO: usize = 16;

/// The counts tried for a structure of `dofs` DOFs: `first`, `first + step`, … up to
/// [`LINEAR_UP_TO`], then each half as large again as the one before (rounded up), below
/// `dofs`, then `dofs`: 4, 6, 8, …, 18 for the seed's 8 beam elements; 4, 6, …, 16, 24,
/// 36, 54, 81, 122, 183, 275, 402 for 200 elements (about `log₁.₅(dofs/16)` steps above 16,
/// not `dofs/2`).
pub fn mode_sequence(dofs: usize, first: usize, step: usize) -> Vec<usize> {
    let step = step.max(1);
    let mut counts = Vec::new();
    let mut n = first.max(1);
    while n < dofs {
        counts.push(n);
        n = if n < LINEAR_UP_TO {
            n + step
        } else {
            n + n.div_ceil(2)
        };
    }
    counts.push(dofs);
    counts
}

/// Whether `kind` has a fictitious-mass truncation to converge (the flexible strip only).
pub fn truncates(kind: StructureKind) -> bool {
    kind == StructureKind::Flexible
}

/// The number of fictitious-mass modes `spec` asks for on `structure`: its count, or for
/// `"converged"` the count chosen by [`cached`] (building the aerodynamics for the search)
/// where the structure truncates, else every DOF.
pub fn modes_for(spec: &ModelSpec, structure: &StructuralModel) -> Result<usize, ModelError> {
    match spec.reduction.modes.count() {
        Some(n) => Ok(n),
        None if truncates(structure.kind) => {
            let aero = AeroModel::new(spec, structure)?;
            Ok(cached(spec, structure, &aero)?.modes_used)
        }
        None => Ok(structure.dofs()),
    }
}

/// The `modes_used` of the JSON outputs: the fictitious-mass modes of `spec`'s airfoil
/// where the structure truncates (the flexible strip; [`modes_for`], clamped to the DOFs),
/// `None` for the kinds that keep every DOF.
pub fn modes_used(spec: &ModelSpec) -> Result<Option<usize>, ModelError> {
    let structure = StructuralModel::from_spec(spec)?;
    if !truncates(structure.kind) {
        return Ok(None);
    }
    Ok(Some(modes_for(spec, &structure)?.min(structure.dofs())))
}

/// The `modes_used` of an output of `spec` analysed at `order` (the key the CLI and the
/// Python package add to the flexible strip's JSON of `modes`, `flutter`, `lco`, `study`,
/// `simulate`, `continue`, `boundary`): [`modes_used`] for the reduced model, every DOF for
/// the full order; `None` for the kinds that keep every DOF.
pub fn modes_used_at(spec: &ModelSpec, order: Order) -> Result<Option<usize>, ModelError> {
    let Some(n) = modes_used(spec)? else {
        return Ok(None);
    };
    Ok(Some(match order {
        Order::Reduced => n,
        Order::Full => StructuralModel::from_spec(spec)?.dofs(),
    }))
}

/// An output with the `modes_used` key after its own keys when `modes_used` is given
/// (absent for the models that keep every DOF, whose JSON is then unchanged): what the
/// CLI prints and the Python package returns.
#[derive(Debug, Serialize)]
pub struct WithModesUsed<'a, T: Serialize> {
    /// The output.
    #[serde(flatten)]
    pub value: &'a T,
    /// Its fictitious-mass modes ([`modes_used_at`], [`Airfoil::modes_used_at`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub modes_used: Option<usize>,
}

impl<'a, T: Serialize> WithModesUsed<'a, T> {
    /// `value` with `modes_used` when given.
    pub fn new(value: &'a T, modes_used: Option<usize>) -> Self {
        WithModesUsed { value, modes_used }
    }
}

/// `spec` with `"converged"` modes replaced by the count chosen for it (unchanged when it
/// gives a count, or keeps every DOF): the one count of a family of models derived from
/// `spec` (a study's or a sweep's values of a model field), resolved once for the base
/// model so that every member has the same basis.
pub fn pinned(spec: &ModelSpec) -> Result<ModelSpec, ModelError> {
    let mut pinned = spec.clone();
    if spec.reduction.modes.is_converged() {
        if let Some(n) = modes_used(spec)? {
            pinned.reduction.modes = crate::model::ModeCount::Count(n);
        }
    }
    Ok(pinned)
}

/// The quantities of one count.
fn step_at(
    airfoil: &Airfoil,
    table: &AeroTable,
    options: &ConvergenceOptions,
) -> Result<ConvergenceStep, ModelError> {
    let linear = FlutterSystem::new(airfoil, Order::Reduced);
    let flutter = vg(&linear, table, &options.vg)?.flutter;
    let divergence = divergence(&linear, table)?;
    // The amplitudes in parallel; each a pure function of its amplitude (the table only
    // caches Q(k)), and the first error in amplitude order is the one reported.
    let lco_speeds = options
        .amplitude_ratios
        .par_iter()
        .map(|&r| {
            let n = crate::freeplay::describing_function(r);
            let system = FlutterSystem::with_pitch_stiffness_factor(airfoil, Order::Reduced, n);
            Ok(vg(&system, table, &options.vg)?.flutter.map(|f| f.speed))
        })
        .collect::<Vec<Result<_, ModelError>>>()
        .into_iter()
        .collect::<Result<Vec<_>, _>>()?;
    let modes = airfoil.basis.len();
    Ok(ConvergenceStep {
        modes,
        state_size: (2 + airfoil.spec.reduction.lag_roots) * modes,
        flutter_speed: flutter.map(|f| f.speed),
        flutter_frequency_hz: flutter.map(|f| f.frequency_hz),
        divergence_speed: divergence.map(|d| d.speed),
        lco_speeds,
        change: None,
        changed_most: None,
    })
}

/// The search over [`mode_sequence`] of the model `spec` (its `structure` and `aero`
/// already built), see the [module docs](self).
pub fn mode_convergence(
    spec: &ModelSpec,
    structure: &StructuralModel,
    aero: &AeroModel,
    options: &ConvergenceOptions,
) -> Result<ModeConvergence, ModelError> {
    let table = AeroTable::new();
    let mut steps: Vec<ConvergenceStep> = Vec::new();
    let mut converged = false;
    for n in mode_sequence(structure.dofs(), options.first, options.step) {
        let airfoil = Airfoil::assemble(spec, structure.clone(), aero.clone(), n, None)?;
        let mut step = step_at(&airfoil, &table, options)?;
        if let Some(previous) = steps.last() {
            match step.change_from(previous, &options.amplitude_ratios) {
                Some((change, name)) => {
                    step.change = Some(change);
                    step.changed_most = Some(name);
                    converged = change < options.tolerance;
                }
                None => step.changed_most = Some(NOTHING_MEASURED.to_string()),
            }
        }
        steps.push(step);
        if converged {
            break;
        }
    }
    let last = steps.last().expect("the sequence ends with the full order");
    Ok(ModeConvergence {
        tolerance: options.tolerance,
        amplitude_ratios: options.amplitude_ratios.clone(),
        modes_used: last.modes,
        state_size: last.state_size,
        full_order: structure.dofs(),
        converged,
        last_change: last.change,
        steps: steps.clone(),
    })
}

type Slot = Arc<OnceLock<Result<Arc<ModeConvergence>, ModelError>>>;

/// The process-wide results of [`cached`].
fn results() -> &'static Mutex<HashMap<String, Slot>> {
    static RESULTS: OnceLock<Mutex<HashMap<String, Slot>>> = OnceLock::new();
    RESULTS.get_or_init(Default::default)
}

/// [`mode_convergence`] with the default options and `spec`'s tolerance, run once per
/// model for the process (keyed by the model without its freeplay, which the search does
/// not depend on); two threads asking for the same model wait for one search.
pub fn cached(
    spec: &ModelSpec,
    structure: &StructuralModel,
    aero: &AeroModel,
) -> Result<Arc<ModeConvergence>, ModelError> {
    let key = crate::family::key_without(spec, &["freeplay"]);
    let slot = results()
        .lock()
        .expect("mode convergence lock")
        .entry(key)
        .or_default()
        .clone();
    slot.get_or_init(|| {
        mode_convergence(spec, structure, aero, &ConvergenceOptions::of(spec)).map(Arc::new)
    })
    .clone()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The counts of the seed's beam (18 DOFs) and of small structures.
    #[test]
    fn the_sequence_ends_with_the_full_order() {
        assert_eq!(mode_sequence(18, 4, 2), vec![4, 6, 8, 10, 12, 14, 16, 18]);
        assert_eq!(mode_sequence(9, 4, 2), vec![4, 6, 8, 9]);
        assert_eq!(mode_sequence(2, 4, 2), vec![2]);
        assert_eq!(mode_sequence(4, 4, 2), vec![4]);
        assert_eq!(
            mode_sequence(402, 4, 2),
            vec![4, 6, 8, 10, 12, 14, 16, 24, 36, 54, 81, 122, 183, 275, 402]
        );
    }
}
