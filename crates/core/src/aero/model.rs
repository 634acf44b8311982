//! The aerodynamic model of a structure: one `Q(k)` interface over the methods.

use nalgebra::DMatrix;
use num_complex::Complex64;

use super::dlm::DlmSection;
use super::section::SectionCoefficients;
use super::theodorsen::{lift_deficiency, section_matrix};
use super::theodorsen_flap::flap_section_matrix;
use crate::error::ModelError;
use crate::model::{AeroMethod, LiftDeficiency, ModelSpec};
use crate::structure::{StructuralModel, StructureKind};

/// The aerodynamic operator of a model: `F = q·Q(k)·u` in the structure's DOFs.
#[derive(Debug, Clone)]
pub enum AeroModel {
    /// Theodorsen strip theory on a rigid section (2 DOF `[h, α]`).
    Theodorsen {
        /// Semichord b, m.
        semichord: f64,
        /// EA aft of mid-chord, semichords.
        a_h: f64,
        /// Exact or Jones' C(k).
        deficiency: LiftDeficiency,
    },
    /// Theodorsen's flap theory on a rigid section with a flap (3 DOF `[h, α, β]`).
    TheodorsenFlap {
        /// Semichord b, m.
        semichord: f64,
        /// EA aft of mid-chord, semichords.
        a_h: f64,
        /// Hinge line aft of mid-chord, semichords.
        hinge: f64,
        /// Exact or Jones' C(k).
        deficiency: LiftDeficiency,
    },
    /// Doublet lattice on a rectangular wing whose strips all move with z(x).
    Dlm {
        /// The lattice.
        section: DlmSection,
        /// EA position from the leading edge, m (for rigid-motion section coefficients).
        elastic_axis_x: f64,
    },
}

impl AeroModel {
    /// The aerodynamic model the spec asks for, on `structure`.
    pub fn new(spec: &ModelSpec, structure: &StructuralModel) -> Result<AeroModel, ModelError> {
        let b = 0.5 * structure.chord;
        if let Some(flap) = &structure.flap {
            if spec.aero.method == AeroMethod::Dlm {
                // The lattice's boxes aligned with the hinge line (`dlm_hinge`): the flap
                // mode of `structure.interpolation` is exact on every box.
                return Ok(AeroModel::Dlm {
                    section: DlmSection::with_hinge(structure.chord, &spec.aero, flap.hinge_x)?,
                    elastic_axis_x: structure.elastic_axis_x,
                });
            }
            if structure.kind == StructureKind::Flexible {
                return Err(ModelError::invalid(
                    "aero.method",
                    "\"theodorsen\" is rigid-section strip theory: use structure.kind \"rigid\" (the rigid strip with a flap) or aero.method \"dlm\"",
                ));
            }
            return Ok(AeroModel::TheodorsenFlap {
                semichord: b,
                a_h: structure.elastic_axis_x / b - 1.0,
                hinge: flap.hinge_x / b - 1.0,
                deficiency: spec.aero.lift_deficiency,
            });
        }
        match spec.aero.method {
            AeroMethod::Theodorsen => {
                if structure.kind == StructureKind::Flexible {
                    return Err(ModelError::invalid(
                        "aero.method",
                        "\"theodorsen\" is rigid-section strip theory: use structure.kind \"rigid\" or \"typical_section\", or aero.method \"dlm\"",
                    ));
                }
                Ok(AeroModel::Theodorsen {
                    semichord: b,
                    a_h: structure.elastic_axis_x / b - 1.0,
                    deficiency: spec.aero.lift_deficiency,
                })
            }
            AeroMethod::Dlm => Ok(AeroModel::Dlm {
                section: DlmSection::new(structure.chord, &spec.aero)?,
                elastic_axis_x: structure.elastic_axis_x,
            }),
        }
    }

    /// Semichord b, m.
    pub fn semichord(&self) -> f64 {
        match self {
            AeroModel::Theodorsen { semichord, .. } => *semichord,
            AeroModel::TheodorsenFlap { semichord, .. } => *semichord,
            AeroModel::Dlm { section, .. } => section.semichord,
        }
    }

    /// `Q(k)` in the full-order DOFs of `structure`.
    pub fn matrix(
        &self,
        structure: &StructuralModel,
        mach: f64,
        k: f64,
    ) -> Result<DMatrix<Complex64>, ModelError> {
        check_k(k)?;
        match self {
            AeroModel::Theodorsen {
                semichord,
                a_h,
                deficiency,
            } => {
                let q = section_matrix(*semichord, *a_h, k, lift_deficiency(*deficiency, k));
                Ok(DMatrix::from_fn(2, 2, |i, j| q[(i, j)]))
            }
            AeroModel::TheodorsenFlap {
                semichord,
                a_h,
                hinge,
                deficiency,
            } => {
                let c = lift_deficiency(*deficiency, k);
                let q = flap_section_matrix(*semichord, *a_h, *hinge, k, c);
                Ok(DMatrix::from_fn(3, 3, |i, j| q[(i, j)]))
            }
            AeroModel::Dlm { section, .. } => {
                section.matrix(mach, k, |x| structure.interpolation(x))
            }
        }
    }

    /// `Q̄(k) = φᵀ Q(k) φ` in a modal basis `φ` (columns, full-order DOFs).
    pub fn modal_matrix(
        &self,
        structure: &StructuralModel,
        basis: &DMatrix<f64>,
        mach: f64,
        k: f64,
    ) -> Result<DMatrix<Complex64>, ModelError> {
        let q = self.matrix(structure, mach, k)?;
        let phi = basis.map(|v| Complex64::new(v, 0.0));
        Ok(phi.transpose() * q * phi)
    }

    /// Section coefficients of rigid motion `z = h + (x − x_ea)α` at `k`.
    pub fn section_coefficients(
        &self,
        mach: f64,
        k: f64,
    ) -> Result<SectionCoefficients, ModelError> {
        check_k(k)?;
        let b = self.semichord();
        let q = match self {
            AeroModel::Theodorsen {
                semichord,
                a_h,
                deficiency,
            } => section_matrix(*semichord, *a_h, k, lift_deficiency(*deficiency, k)),
            AeroModel::TheodorsenFlap {
                semichord,
                a_h,
                deficiency,
                ..
            } => section_matrix(*semichord, *a_h, k, lift_deficiency(*deficiency, k)),
            AeroModel::Dlm {
                section,
                elastic_axis_x,
            } => {
                let x_ea = *elastic_axis_x;
                let q = section.matrix(mach, k, |x| (vec![1.0, x - x_ea], vec![0.0, 1.0]))?;
                nalgebra::Matrix2::from_fn(|i, j| q[(i, j)])
            }
        };
        Ok(SectionCoefficients::from_section_matrix(&q, b).at(k))
    }
}

fn check_k(k: f64) -> Result<(), ModelError> {
    if !(k.is_finite() && k >= 0.0) {
        return Err(ModelError::invalid(
            "reduced_frequency",
            format!("must be a finite number >= 0, got {k}"),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aero::theodorsen::theodorsen_function;
    use std::f64::consts::PI;

    fn rigid_spec(method: &str, aspect_ratio: f64, spanwise: usize) -> ModelSpec {
        ModelSpec::from_json(&format!(
            r#"{{"structure": {{"kind": "rigid", "chord": 0.156, "thickness": 0.002,
            "elastic_axis": 0.375, "density": 2700.0, "plunge_stiffness": 5.0e5,
            "pitch_stiffness": 2400.0}},
            "aero": {{"method": "{method}", "aspect_ratio": {aspect_ratio},
            "spanwise_boxes": {spanwise}}}}}"#
        ))
        .unwrap()
    }

    fn coefficients(method: &str, ar: f64, spanwise: usize, k: f64) -> SectionCoefficients {
        let spec = rigid_spec(method, ar, spanwise);
        let s = StructuralModel::from_spec(&spec).unwrap();
        AeroModel::new(&spec, &s)
            .unwrap()
            .section_coefficients(0.0, k)
            .unwrap()
    }

    /// At M = 0 the DLM mid-span section tends to Theodorsen as the aspect ratio grows
    /// (pitch about the EA and plunge, k ≤ 1, 10 chordwise boxes, spanwise box width = one
    /// chord). Measured relative differences of c_l,α / c_l,h:
    /// AR 20: 5.5 % (steady), 2.1/2.2 % (k = 0.1), 1.2/1.5 % (0.3), 1.0/1.5 % (0.5),
    /// 1.8/1.4 % (1); AR 100: 1.0 %, 0.8/0.9 %, 0.9/1.2 %, 0.9/1.4 %, 1.7/1.5 %.
    /// The finite-span deficit is of order 1/AR (lifting line), the rest is the chordwise
    /// discretization (≈ 1–2 % with 10 boxes at k ≤ 1), so AR 100 must be within
    /// 3/AR + 2 % and below AR 20 at every k. AR 500 is checked steady only (2.0e-3, within
    /// 1/AR plus 0.2 %): with box width = chord it has 2500 boxes, too slow for the unit
    /// tests, and wider boxes are not converged spanwise at k > 0.1 (docs/validation.md).
    #[test]
    fn dlm_tends_to_theodorsen_with_aspect_ratio() {
        let ks = [0.0, 0.1, 0.3, 0.5, 1.0];
        let errors = |ar: f64, spanwise: usize, ks: &[f64]| -> Vec<f64> {
            ks.iter()
                .map(|&k| {
                    let dlm = coefficients("dlm", ar, spanwise, k);
                    let th = coefficients("theodorsen", ar, spanwise, k);
                    let ea = (dlm.cl_alpha - th.cl_alpha).norm() / th.cl_alpha.norm();
                    let eh = if k > 0.0 {
                        (dlm.cl_h - th.cl_h).norm() / th.cl_h.norm()
                    } else {
                        0.0
                    };
                    ea.max(eh)
                })
                .collect()
        };
        let ar20 = errors(20.0, 20, &ks);
        let ar100 = errors(100.0, 100, &ks);
        for (i, k) in ks.iter().enumerate() {
            assert!(
                ar100[i] < ar20[i],
                "k {k}: AR 100 {} not below AR 20 {}",
                ar100[i],
                ar20[i]
            );
            assert!(ar100[i] < 3.0 / 100.0 + 0.02, "k {k}: AR 100 {}", ar100[i]);
        }
        // AR 20 steady: the mid-span loses 5.5 % of 2π (several per cent, as lifting-surface theory expects of a finite wing).
        assert!((0.04..0.07).contains(&ar20[0]), "{}", ar20[0]);
        let ar500 = errors(500.0, 250, &[0.0]);
        assert!(
            ar500[0] < ar100[0] && ar500[0] < 1.0 / 500.0 + 0.002,
            "{}",
            ar500[0]
        );
    }

    /// Box ↔ beam transfer: the flexible model's DLM matrix, restricted to rigid motions
    /// (exactly representable by Hermite elements), equals the rigid model's (1e-10
    /// relative: same lattice, same loads, interpolation exact on linear z).
    #[test]
    fn flexible_transfer_reduces_to_rigid() {
        let rigid_spec = rigid_spec("dlm", 20.0, 20);
        let rigid = StructuralModel::from_spec(&rigid_spec).unwrap();
        let mut flex_spec = rigid_spec.clone();
        if let crate::model::StructureSpec::Rigid(s) = &rigid_spec.structure {
            let mut s = s.clone();
            s.elements = Some(8);
            s.youngs_modulus = Some(71e9);
            flex_spec.structure = crate::model::StructureSpec::Flexible(s);
        }
        let flex = StructuralModel::from_spec(&flex_spec).unwrap();
        let mesh = flex.mesh.clone().unwrap();
        let mut t = DMatrix::zeros(flex.dofs(), 2);
        for i in 0..=mesh.elements {
            t[(2 * i, 0)] = 1.0;
            t[(2 * i, 1)] = mesh.node_position(i) - flex.elastic_axis_x;
            t[(2 * i + 1, 1)] = 1.0;
        }
        for k in [0.0, 0.4] {
            let qf = AeroModel::new(&flex_spec, &flex)
                .unwrap()
                .modal_matrix(&flex, &t, 0.2, k)
                .unwrap();
            let qr = AeroModel::new(&rigid_spec, &rigid)
                .unwrap()
                .matrix(&rigid, 0.2, k)
                .unwrap();
            assert!(
                (&qf - &qr).norm() < 1e-10 * qr.norm(),
                "k {k}: {qf} vs {qr}"
            );
        }
    }

    /// The sign trap (docs/physics.md): the real part of c_l,α falls with k at small k, as C(k)
    /// does (Re C: 1 → 0.83 at k = 0.1).
    #[test]
    fn dlm_real_lift_falls_with_k() {
        let k0 = coefficients("dlm", 20.0, 20, 0.0).cl_alpha;
        let k1 = coefficients("dlm", 20.0, 20, 0.1).cl_alpha;
        let k3 = coefficients("dlm", 20.0, 20, 0.3).cl_alpha;
        assert!(k0.re > k1.re && k1.re > k3.re, "{k0} {k1} {k3}");
        assert!(k0.im.abs() < 1e-12);
        assert!(k1.im < 0.0, "lag: Im c_l,α < 0 like Im C(k)");
        // Steady AR = 20 is below 2π by a few percent (finite span).
        assert!(k0.re < 2.0 * PI && k0.re > 0.9 * 2.0 * PI, "{k0}");
        let _ = theodorsen_function(0.1);
    }

    /// Linearity: Q for a combined motion equals the sum of its parts (1e-12 relative).
    #[test]
    fn modal_matrix_is_linear_in_the_basis() {
        let spec = rigid_spec("dlm", 20.0, 20);
        let s = StructuralModel::from_spec(&spec).unwrap();
        let aero = AeroModel::new(&spec, &s).unwrap();
        let q = aero.matrix(&s, 0.3, 0.4).unwrap();
        let combo = DMatrix::from_column_slice(2, 1, &[0.7, -1.3]);
        let qc = aero.modal_matrix(&s, &combo, 0.3, 0.4).unwrap();
        let c = combo.map(|v| Complex64::new(v, 0.0));
        let direct = c.transpose() * &q * &c;
        assert!((qc[(0, 0)] - direct[(0, 0)]).norm() < 1e-12 * direct[(0, 0)].norm());
    }
}
