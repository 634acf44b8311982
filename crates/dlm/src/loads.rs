//! Solving for pressures, building normalwash, and strip (section) loads.

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

use crate::error::DlmError;
use crate::geometry::Lattice;

/// Solve `D·Δc_p = w/U` for the box pressure coefficients by LU with partial pivoting.
///
/// `w_over_u` is the upward normalwash over U at the collocation points (dimensionless);
/// the result is Δc_p = (p_lower − p_upper)/q per box.
pub fn solve(
    d: &DMatrix<Complex64>,
    w_over_u: &DVector<Complex64>,
) -> Result<DVector<Complex64>, DlmError> {
    let n = d.nrows();
    if d.ncols() != n {
        return Err(DlmError::DimensionMismatch {
            what: "influence matrix columns",
            expected: n,
            found: d.ncols(),
        });
    }
    if w_over_u.len() != n {
        return Err(DlmError::DimensionMismatch {
            what: "normalwash vector",
            expected: n,
            found: w_over_u.len(),
        });
    }
    d.clone()
        .lu()
        .solve(w_over_u)
        .filter(|x| x.iter().all(|v| v.re.is_finite() && v.im.is_finite()))
        .ok_or(DlmError::SingularMatrix { size: n })
}

/// Upward normalwash over U at the collocation points for a harmonic surface displacement
/// given in the project's convention, **positive down**: `z_down(x, y)·e^{iωt}`.
///
/// `deflection(x, y)` returns `(z_down, ∂z_down/∂x)` (complex amplitudes, length units and
/// per-length). With z_up = −z_down: `w/U = −∂z_down/∂x − i (k/b_ref) z_down`.
pub fn normalwash_from_downward_deflection<F>(
    lattice: &Lattice,
    reduced_frequency: f64,
    reference_semichord: f64,
    mut deflection: F,
) -> DVector<Complex64>
where
    F: FnMut(f64, f64) -> (Complex64, Complex64),
{
    let ik_b = Complex64::new(0.0, reduced_frequency / reference_semichord);
    DVector::from_iterator(
        lattice.len(),
        lattice.panels().iter().map(|p| {
            let (z, dz) = deflection(p.x_colloc(), p.y_mid());
            -dz - ik_b * z
        }),
    )
}

/// Section coefficients of one chordwise strip.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionCoefficients {
    /// c_l = L'/(q c) = (1/c) Σ Δc_p,j Δx_j, lift positive up (complex amplitude).
    pub cl: Complex64,
    /// c_m = M'/(q c²) = −(1/c²) Σ Δc_p,j Δx_j (x_d,j − x_ref), nose up positive, loads acting
    /// at the doublet lines (box quarter chords).
    pub cm: Complex64,
}

/// Sectional lift and moment (about `x_ref`) of strip `strip`, non-dimensionalised with the
/// local strip chord c = Σ Δx_j.
pub fn strip_section_coefficients(
    lattice: &Lattice,
    dcp: &DVector<Complex64>,
    strip: usize,
    x_ref: f64,
) -> Result<SectionCoefficients, DlmError> {
    if dcp.len() != lattice.len() {
        return Err(DlmError::DimensionMismatch {
            what: "pressure vector",
            expected: lattice.len(),
            found: dcp.len(),
        });
    }
    let range = lattice.strip_range(strip)?;
    let panels = &lattice.panels()[range.clone()];
    let c: f64 = panels.iter().map(|p| p.chord).sum();
    let mut cl = Complex64::new(0.0, 0.0);
    let mut cm = Complex64::new(0.0, 0.0);
    for (p, v) in panels.iter().zip(dcp.as_slice()[range].iter()) {
        cl += v * p.chord;
        cm -= v * p.chord * (p.x_doublet() - x_ref);
    }
    Ok(SectionCoefficients {
        cl: cl / c,
        cm: cm / (c * c),
    })
}
