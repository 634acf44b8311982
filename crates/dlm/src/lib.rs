//! Doublet-lattice unsteady aerodynamics for planar lifting surfaces (no structural
//! knowledge, no I/O).
//!
//! Convention (see [`influence`]): `w/U = D(M, k)·Δc_p` with `w` the **upward** normalwash
//! at the collocation points, `Δc_p = (p_lower − p_upper)/q` (positive lift),
//! harmonic motion `e^{iωt}`, reduced frequency `k = ω b_ref/U`.
//!
//! References: Albano & Rodden, AIAA J. 7(2), 1969; Rodden, Taylor & McIntosh,
//! J. Aircraft 35(5), 1998 (quartic kernel); NASTRAN-95 `mis/tker.f` (kernel integrals with
//! Laschka's and Desmarais' approximations); Blair, WL-TR-92-3028 (benchmark).

pub mod error;
pub mod geometry;
pub mod influence;
pub mod kernel;
pub mod loads;
pub mod vlm;

pub use error::DlmError;
pub use geometry::{Lattice, Panel, RectangularWing};
pub use influence::{influence_matrix, DlmOptions, KernelApproximation, SteadyPart};
pub use kernel::IntegralApproximation;
pub use loads::{
    normalwash_from_downward_deflection, solve, strip_section_coefficients, SectionCoefficients,
};

#[cfg(test)]
mod validation;
