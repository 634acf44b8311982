//! The assembled airfoil: structure, fictitious-mass basis and aerodynamics of one model.

use std::sync::Arc;

use nalgebra::DMatrix;
use num_complex::Complex64;

use crate::aero::rfa::{default_reduced_frequencies, RationalApproximation, RfaOptions};
use crate::aero::AeroModel;
use crate::convergence::ModeConvergence;
use crate::error::ModelError;
use crate::flutter::AeroTable;
use crate::model::{LiftDeficiency, MachSpec, ModeCount, ModelSpec};
use crate::structure::{FictitiousMassBasis, StructuralModel};

/// Everything built from one model file.
#[derive(Debug, Clone)]
pub struct Airfoil {
    /// The validated model file.
    pub spec: ModelSpec,
    /// Full-order structure.
    pub structure: StructuralModel,
    /// Fictitious-mass basis φ_b (`reduction.modes` modes, or the count chosen for
    /// `"converged"`).
    pub basis: FictitiousMassBasis,
    /// Aerodynamics.
    pub aero: AeroModel,
    /// The modal-convergence search that chose the basis's count, when `reduction.modes`
    /// is `"converged"` on a model with a fictitious-mass truncation (the flexible strip;
    /// [`crate::convergence`]).
    pub convergence: Option<Arc<ModeConvergence>>,
}

impl Airfoil {
    /// Build and validate. With `reduction.modes = "converged"` on a flexible strip the
    /// count is chosen by [`crate::convergence::cached`] (searched once per model for
    /// the process); on the other kinds, which keep every DOF, it is their DOF count.
    pub fn new(spec: &ModelSpec) -> Result<Airfoil, ModelError> {
        let structure = StructuralModel::from_spec(spec)?;
        let aero = AeroModel::new(spec, &structure)?;
        let (modes, convergence) = match spec.reduction.modes {
            ModeCount::Count(n) => (n, None),
            ModeCount::Converged if crate::convergence::truncates(structure.kind) => {
                let c = crate::convergence::cached(spec, &structure, &aero)?;
                (c.modes_used, Some(c))
            }
            ModeCount::Converged => (structure.dofs(), None),
        };
        Airfoil::assemble(spec, structure, aero, modes, convergence)
    }

    /// The airfoil of `spec` on the already built `structure` and `aero` with a basis of
    /// `modes` fictitious-mass modes (clamped to the DOF count).
    pub(crate) fn assemble(
        spec: &ModelSpec,
        structure: StructuralModel,
        aero: AeroModel,
        modes: usize,
        convergence: Option<Arc<ModeConvergence>>,
    ) -> Result<Airfoil, ModelError> {
        let basis =
            FictitiousMassBasis::new(&structure, modes, spec.reduction.fictitious_inertia_ratio)?;
        Ok(Airfoil {
            spec: spec.clone(),
            structure,
            basis,
            aero,
            convergence,
        })
    }

    /// The same airfoil with `modes` fictitious-mass modes (clamped to the DOF count; the
    /// spec's `reduction.modes` set to it), e.g. to check a result against twice the modes.
    pub fn with_modes(&self, modes: usize) -> Result<Airfoil, ModelError> {
        let mut spec = self.spec.clone();
        spec.reduction.modes = ModeCount::Count(modes);
        Airfoil::assemble(
            &spec,
            self.structure.clone(),
            self.aero.clone(),
            modes,
            None,
        )
    }

    /// The number of fictitious-mass modes used where the model truncates its structure
    /// (the flexible strip), `None` for the kinds that keep every DOF: the `modes_used` of
    /// the JSON outputs.
    pub fn modes_used(&self) -> Option<usize> {
        crate::convergence::truncates(self.structure.kind).then(|| self.basis.len())
    }

    /// [`Airfoil::modes_used`] of an analysis at `order`: every DOF for the full order.
    pub fn modes_used_at(&self, order: crate::flutter::Order) -> Option<usize> {
        self.modes_used().map(|n| match order {
            crate::flutter::Order::Reduced => n,
            crate::flutter::Order::Full => self.structure.dofs(),
        })
    }

    /// The same airfoil with a complete basis (every DOF kept: the full-order model, no
    /// modal truncation), for validation of the reduced model (seed Fig. 8).
    pub fn full_order(&self) -> Result<Airfoil, ModelError> {
        let basis = FictitiousMassBasis::new(
            &self.structure,
            self.structure.dofs(),
            self.spec.reduction.fictitious_inertia_ratio,
        )?;
        Ok(Airfoil {
            basis,
            ..self.clone()
        })
    }

    /// The Mach number at airspeed `speed` (m/s): the fixed value, or `U/a` when matched.
    pub fn mach_at(&self, speed: f64) -> f64 {
        match self.spec.aero.mach {
            MachSpec::Fixed(m) => m,
            MachSpec::Matched(_) => speed / self.spec.aero.speed_of_sound,
        }
    }

    /// Generalized aerodynamic matrix `Q̄(k) = φ_bᵀ Q(k) φ_b` in the fictitious-mass basis.
    pub fn modal_aero(&self, mach: f64, k: f64) -> Result<DMatrix<Complex64>, ModelError> {
        self.aero
            .modal_matrix(&self.structure, &self.basis.shapes, mach, k)
    }

    /// The reduced frequencies of the RFA fit: `reduction.reduced_frequencies` or the
    /// default grid.
    pub fn rfa_grid(&self) -> Vec<f64> {
        self.spec
            .reduction
            .reduced_frequencies
            .clone()
            .unwrap_or_else(default_reduced_frequencies)
    }

    /// The lag roots that make the Roger form exact, where there are some: Theodorsen's
    /// flap theory with Jones' `C(k)` and `reduction.lag_roots = 2` is a rational function of
    /// `ik` with Jones' poles (`C·(a + b·ik)` splits into polynomial and lag terms), so the
    /// fit with those lags is the time-domain form with two aerodynamic states that Conner
    /// et al. (1997) use. `None` for every other model (optimized lags, as before).
    pub fn exact_lags(&self) -> Option<Vec<f64>> {
        let jones = matches!(
            self.aero,
            AeroModel::TheodorsenFlap {
                deficiency: LiftDeficiency::Jones,
                ..
            }
        );
        (jones && self.spec.reduction.lag_roots == 2)
            .then(|| crate::aero::theodorsen::JONES_LAG_ROOTS.to_vec())
    }

    /// Roger approximation of `Q̄(k)` at Mach `mach` with `reduction.lag_roots` optimized lags.
    pub fn fit_rfa(&self, mach: f64) -> Result<RationalApproximation, ModelError> {
        self.fit_rfa_with(mach, &AeroTable::new())
    }

    /// [`Airfoil::fit_rfa`] with the full-order `Q(k)` taken from (and added to) `table`, so
    /// that airfoils of one aerodynamic geometry (other stiffness, mass or damping) share
    /// the lattice solutions. The result is the same bit for bit.
    pub fn fit_rfa_with(
        &self,
        mach: f64,
        table: &AeroTable,
    ) -> Result<RationalApproximation, ModelError> {
        let mut grid = self.rfa_grid();
        if grid.first() != Some(&0.0) {
            grid.insert(0, 0.0);
        }
        // The grid's Q(k) in parallel up front (the same bits as on demand).
        table.prefetch(self, mach, &grid)?;
        let phi = self.basis.shapes.map(|v| Complex64::new(v, 0.0));
        let data = grid
            .iter()
            .map(|&k| {
                let q = table.full_matrix(self, mach, k)?;
                Ok((k, phi.transpose() * q * &phi))
            })
            .collect::<Result<Vec<_>, ModelError>>()?;
        let mut options = RfaOptions {
            lag_roots: self.spec.reduction.lag_roots,
            ..RfaOptions::default()
        };
        if let Some(lags) = self.exact_lags() {
            options.initial_lags = Some(lags);
            options.optimize = false;
        }
        Ok(RationalApproximation::fit(&data, &options)?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// On the seed model's DLM data (rigid and flexible, K_α = 2400, 4 modes, 4 lags) the
    /// optimized lags beat the initial guess. Max relative error per element (elements
    /// below 1e-3 of the largest are measured against that floor), measured: rigid
    /// 7.1e-3 → 1.29e-3, flexible 1.4e-2 → 2.41e-3. Bounds 1.5× the measured optimum
    /// (2e-3, 3.6e-3: the fit is deterministic, the margin is for the simplex path under
    /// other floating-point environments) and an improvement of at least 3× over the
    /// initial lags (measured 5.5×, 6.0×); the unoptimized fit fails both.
    #[test]
    fn rfa_on_seed_dlm_data() {
        for (kind, bound) in [("rigid", 2e-3), ("flexible", 3.6e-3)] {
            let text = std::fs::read_to_string(format!(
                "{}/../../sweeps/models/{kind}-ka2400.json",
                env!("CARGO_MANIFEST_DIR")
            ))
            .unwrap();
            let airfoil = Airfoil::new(&ModelSpec::from_json(&text).unwrap()).unwrap();
            let rfa = airfoil.fit_rfa(0.0).unwrap();
            eprintln!(
                "{kind}: RFA initial {:.3e} → optimized {:.3e}, lags {:?}",
                rfa.initial_max_relative_error, rfa.max_relative_error, rfa.lag_roots
            );
            assert!(3.0 * rfa.max_relative_error < rfa.initial_max_relative_error);
            let k_max = *airfoil.rfa_grid().last().unwrap();
            assert!(rfa
                .lag_roots
                .iter()
                .all(|&b| (1e-3..=3.0 * k_max).contains(&b)));
            assert!(
                rfa.max_relative_error < bound,
                "{kind}: {}",
                rfa.max_relative_error
            );
        }
    }
}
