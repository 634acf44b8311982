//! The natural frequencies of a structural model as `freeplay modes` reports them: the
//! full-order linear model's, the uncoupled ones (seed eq. 22), the fictitious-mass
//! reduced model's with the pitch spring restored, and the basic case's (pitch spring
//! removed).

use std::f64::consts::TAU;

use serde::Serialize;

use super::{FictitiousMassBasis, StructuralModel, StructureKind};
use crate::error::ModelError;
use crate::model::ReductionSpec;

/// Uncoupled natural frequencies, Hz (see [`super::UncoupledFrequencies`] for the
/// definitions).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct UncoupledHz {
    /// `ω_α/2π`.
    pub pitch: f64,
    /// `ω_h/2π`.
    pub plunge: f64,
    /// First free–free bending frequency / 2π; `None` for 2-DOF kinds.
    pub bending: Option<f64>,
    /// `ω_β/2π` of a flap; absent (not serialized) without one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub flap: Option<f64>,
}

/// The natural frequencies of one model, Hz. Serialized with these field names (the
/// structure kind left out).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NaturalFrequencies {
    /// The structural idealisation.
    #[serde(skip)]
    pub kind: StructureKind,
    /// Full-order linear model, ascending.
    #[serde(rename = "frequencies_hz")]
    pub full_hz: Vec<f64>,
    /// Uncoupled pitch, plunge and bending frequencies.
    pub uncoupled_hz: UncoupledHz,
    /// Uncoupled `ω_α/ω_h`.
    pub frequency_ratio: f64,
    /// The fictitious-mass reduced model with the pitch spring restored.
    pub reduced_model_hz: Vec<f64>,
    /// The basic case (pitch spring removed) of the fictitious-mass basis.
    pub basic_case_hz: Vec<f64>,
    /// Degrees of freedom of the full-order model.
    pub dofs: usize,
}

impl NaturalFrequencies {
    /// The frequencies of `model` with the fictitious-mass basis of `modes` modes (e.g.
    /// [`crate::convergence::modes_for`]) and the fictitious inertia of `reduction`.
    pub fn new(
        model: &StructuralModel,
        modes: usize,
        reduction: &ReductionSpec,
    ) -> Result<NaturalFrequencies, ModelError> {
        let full = model.linear_modes()?;
        let basis = FictitiousMassBasis::new(model, modes, reduction.fictitious_inertia_ratio)?;
        let reduced = basis.linear_frequencies(model)?;
        let uncoupled = model.uncoupled_frequencies();
        let hz = |w: &f64| w / TAU;
        Ok(NaturalFrequencies {
            kind: model.kind,
            full_hz: full.frequencies.iter().map(hz).collect(),
            uncoupled_hz: UncoupledHz {
                pitch: hz(&uncoupled.pitch),
                plunge: hz(&uncoupled.plunge),
                bending: uncoupled.bending.as_ref().map(hz),
                flap: uncoupled.flap.as_ref().map(hz),
            },
            frequency_ratio: uncoupled.pitch / uncoupled.plunge,
            reduced_model_hz: reduced.iter().map(hz).collect(),
            basic_case_hz: basis.nominal_frequencies.iter().map(hz).collect(),
            dofs: model.dofs(),
        })
    }
}
