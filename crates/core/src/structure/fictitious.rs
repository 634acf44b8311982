//! The fictitious-mass modal basis (Karpel 1994; seed §2.2, eqs. 3–6).
//!
//! 1. Nominal stiffness `K₀`: the pitch spring removed (the freeplay's slack state).
//! 2. A large fictitious inertia `I_f` on the pitch DOF: solve `K₀φ = ω²(M + M_f)φ`, keep
//!    the `n` lowest modes `φ_f` (one is the zero-frequency rigid pitch mode). On a
//!    flexible strip with a hinge `M_f` has a second one on the other spring's DOF
//!    ([`StructuralModel::fictitious_dofs`]: the hinge's `β`, or pitch when the hinge
//!    switches), each the same multiple of its DOF's inertia.
//! 3. Remove `M_f` in those coordinates: `φ_fᵀK₀φ_f ξ = ω² φ_fᵀMφ_f ξ`, `φ_b = φ_f ξ`
//!    (mass-normalized: `φ_bᵀMφ_b = I`, `φ_bᵀK₀φ_b = diag(ω_b²)`).
//! 4. The pitch spring re-enters as the generalized force `φ_αᵀ f(α)`, `α = φ_α·ū`, with
//!    `φ_α` the pitch-DOF row of `φ_b`.

use nalgebra::{DMatrix, DVector};

use super::eigen::generalized_symmetric_eigen;
use super::model::StructuralModel;
use crate::error::ModelError;

/// The basic-case basis `φ_b` of the fictitious-mass method.
#[derive(Debug, Clone)]
pub struct FictitiousMassBasis {
    /// `φ_b`: `dofs × n`, mass-normalized.
    pub shapes: DMatrix<f64>,
    /// Basic-case (pitch spring removed) frequencies `ω_b`, rad/s, ascending.
    pub nominal_frequencies: Vec<f64>,
    /// The fictitious inertia on the switched spring's DOF, kg·m² per metre span (a flexible
    /// strip with a hinge has one more, [`StructuralModel::fictitious_dofs`]).
    pub fictitious_inertia: f64,
    /// `φ_α`: the pitch-DOF row of `φ_b` (α = φ_α·ū, rad per unit modal coordinate).
    pub pitch_row: DVector<f64>,
    /// The plunge-DOF row of `φ_b` (h = φ_h·ū, m per unit modal coordinate).
    pub plunge_row: DVector<f64>,
    /// The switched spring's DOF row of `φ_b` ([`StructuralModel::switched`]): `pitch_row`
    /// unless the nonlinearity is on a flap hinge (then `β = φ_β·ū`).
    pub switched_row: DVector<f64>,
}

impl FictitiousMassBasis {
    /// Build the basis with `modes` fictitious-mass modes (clamped to the model's DOF count)
    /// and fictitious inertia `fictitious_inertia_ratio · I_α` on the pitch DOF.
    pub fn new(
        model: &StructuralModel,
        modes: usize,
        fictitious_inertia_ratio: f64,
    ) -> Result<FictitiousMassBasis, ModelError> {
        if !(fictitious_inertia_ratio.is_finite() && fictitious_inertia_ratio > 0.0) {
            return Err(ModelError::invalid(
                "reduction.fictitious_inertia_ratio",
                format!("must be > 0, got {fictitious_inertia_ratio}"),
            ));
        }
        let n = modes.min(model.dofs());
        let spring = &model.switched;
        let fictitious_inertia = fictitious_inertia_ratio * spring.inertia;
        let mut augmented = model.mass.clone();
        for (dof, inertia) in model.fictitious_dofs() {
            augmented[(dof, dof)] += fictitious_inertia_ratio * inertia;
        }
        let fictitious = generalized_symmetric_eigen(&model.nominal_stiffness, &augmented)?;
        let phi_f = fictitious.shapes.columns(0, n).into_owned();
        let gm = phi_f.transpose() * &model.mass * &phi_f;
        let gk = phi_f.transpose() * &model.nominal_stiffness * &phi_f;
        let gm = (&gm + gm.transpose()) * 0.5;
        let gk = (&gk + gk.transpose()) * 0.5;
        let basic = generalized_symmetric_eigen(&gk, &gm)?;
        let shapes = &phi_f * &basic.shapes;
        let pitch_row = shapes.row(model.pitch_dof).transpose();
        let plunge_row = shapes.row(model.plunge_dof).transpose();
        let switched_row = shapes.row(spring.dof).transpose();
        Ok(FictitiousMassBasis {
            shapes,
            nominal_frequencies: basic.frequencies,
            fictitious_inertia,
            pitch_row,
            plunge_row,
            switched_row,
        })
    }

    /// Number of modal coordinates.
    pub fn len(&self) -> usize {
        self.shapes.ncols()
    }

    /// Always false: a basis has at least one mode.
    pub fn is_empty(&self) -> bool {
        self.shapes.ncols() == 0
    }

    /// Generalized mass `GM = φ_bᵀMφ_b` (the identity up to round-off).
    pub fn generalized_mass(&self, model: &StructuralModel) -> DMatrix<f64> {
        self.shapes.transpose() * &model.mass * &self.shapes
    }

    /// Generalized nominal stiffness `GK₀ = φ_bᵀK₀φ_b` (pitch spring removed).
    pub fn generalized_nominal_stiffness(&self, model: &StructuralModel) -> DMatrix<f64> {
        self.shapes.transpose() * &model.nominal_stiffness * &self.shapes
    }

    /// Generalized linear stiffness with the (switched) pitch spring restored,
    /// `GK = GK₀ + K_α φ_αᵀφ_α` (the linear model, `s = 0`; `K_β φ_βᵀφ_β` with the
    /// nonlinearity on a flap hinge).
    pub fn generalized_linear_stiffness(&self, model: &StructuralModel) -> DMatrix<f64> {
        self.generalized_nominal_stiffness(model)
            + &self.switched_row * self.switched_row.transpose() * model.switched.stiffness
    }

    /// Natural frequencies (rad/s) of the reduced linear model (pitch spring restored).
    pub fn linear_frequencies(&self, model: &StructuralModel) -> Result<Vec<f64>, ModelError> {
        Ok(generalized_symmetric_eigen(
            &self.generalized_linear_stiffness(model),
            &self.generalized_mass(model),
        )?
        .frequencies)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::structure::model::tests::seed_spec;

    fn seed(ka: f64) -> StructuralModel {
        StructuralModel::from_spec(&seed_spec("flexible", ka)).unwrap()
    }

    /// The basic-case frequencies, all four, do not depend on the fictitious inertia over
    /// four decades (10² to 10⁶ × I_α) to 0.1 % (measured: 0.03 % for the
    /// fourth, the Ritz-tail mode, 10⁻⁶ for the others; below 10² × I_α the fourth mode moves
    /// by 0.3 %, so the default is 10³).
    #[test]
    fn basic_case_insensitive_to_fictitious_inertia() {
        let model = seed(2400.0);
        let reference = FictitiousMassBasis::new(&model, 4, 1e3).unwrap();
        for ratio in [1e2, 1e4, 1e5, 1e6] {
            let b = FictitiousMassBasis::new(&model, 4, ratio).unwrap();
            // Mode 0 is the zero-frequency rigid pitch mode: compare it absolutely.
            assert!(b.nominal_frequencies[0] < 1e-3 * reference.nominal_frequencies[1]);
            for j in 1..4 {
                let rel = (b.nominal_frequencies[j] - reference.nominal_frequencies[j]).abs()
                    / reference.nominal_frequencies[j];
                assert!(rel < 1e-3, "ratio {ratio} mode {j}: {rel}");
            }
        }
    }

    /// The basic case reproduces the full nominal model's lowest frequencies (Rayleigh–Ritz:
    /// from above): the plunge-like mode to 1e-4 (measured 1.2e-5), first bending to 0.2 %
    /// (measured 0.12 %); the fourth basis mode is a fictitious-mass tail mode, not compared.
    #[test]
    fn basic_case_matches_full_nominal_model() {
        let model = seed(2400.0);
        let full = generalized_symmetric_eigen(&model.nominal_stiffness, &model.mass).unwrap();
        let b = FictitiousMassBasis::new(&model, 4, 1e3).unwrap();
        for (j, tolerance) in [(1, 1e-4), (2, 2e-3)] {
            let rel = (b.nominal_frequencies[j] - full.frequencies[j]) / full.frequencies[j];
            assert!((-1e-12..tolerance).contains(&rel), "mode {j}: {rel}");
        }
        let gm = b.generalized_mass(&model);
        assert!((gm - DMatrix::identity(4, 4)).norm() < 1e-10);
    }

    /// With the pitch spring restored the 4-mode reduced model reproduces the full model's
    /// three lowest frequencies, both stiffnesses: the two section modes to 1e-5 and 1e-4
    /// (measured 3e-7 to 3e-5), first bending to 0.2 % (measured 0.11 %). The fourth is
    /// the Ritz tail. `freeplay modes` prints both sets.
    #[test]
    fn reduced_linear_model_matches_full_model() {
        for ka in [800.0, 2400.0] {
            let model = seed(ka);
            let full = model.linear_modes().unwrap();
            let b = FictitiousMassBasis::new(&model, 4, 1e3).unwrap();
            let reduced = b.linear_frequencies(&model).unwrap();
            for (j, tolerance) in [(0, 1e-5), (1, 1e-4), (2, 2e-3)] {
                let rel = (reduced[j] - full.frequencies[j]) / full.frequencies[j];
                // Rayleigh–Ritz: the reduced frequencies are upper bounds.
                assert!(
                    (-1e-9..tolerance).contains(&rel),
                    "K_α={ka} mode {j}: {rel}"
                );
            }
        }
    }

    /// For a 2-DOF model the basis spans the whole space: exact frequencies (1e-10).
    #[test]
    fn two_dof_basis_is_exact() {
        let model = StructuralModel::from_spec(&seed_spec("rigid", 800.0)).unwrap();
        let b = FictitiousMassBasis::new(&model, 4, 100.0).unwrap();
        assert_eq!(b.len(), 2);
        let full = model.linear_modes().unwrap();
        let reduced = b.linear_frequencies(&model).unwrap();
        for (r, f) in reduced.iter().zip(&full.frequencies) {
            assert!((r - f).abs() < 1e-10 * f);
        }
    }
}
