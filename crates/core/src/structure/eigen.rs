//! The generalized symmetric eigenproblem `K φ = ω² M φ`.

use nalgebra::DMatrix;

use crate::error::ModelError;

/// Natural modes: frequencies ascending (rad/s) and mass-normalized shapes (`φᵀMφ = I`).
#[derive(Debug, Clone)]
pub struct Modes {
    /// Natural circular frequencies ω, rad/s, ascending. A rigid-body mode has ω = 0
    /// (negative round-off eigenvalues are clamped to 0).
    pub frequencies: Vec<f64>,
    /// Mode shapes as columns, normalized to unit generalized mass; the sign is fixed so
    /// that the largest-magnitude entry of each column is positive.
    pub shapes: DMatrix<f64>,
}

/// Solve `K φ = ω² M φ` for symmetric `K` and symmetric positive-definite `M` by the
/// Cholesky reduction `L⁻¹ K L⁻ᵀ y = ω² y`, `φ = L⁻ᵀ y`, `M = L Lᵀ`.
pub fn generalized_symmetric_eigen(
    stiffness: &DMatrix<f64>,
    mass: &DMatrix<f64>,
) -> Result<Modes, ModelError> {
    let n = mass.nrows();
    let chol = mass
        .clone()
        .cholesky()
        .ok_or_else(|| ModelError::Numerical {
            what: "mass matrix",
            detail: "not positive definite".into(),
        })?;
    let l = chol.l();
    let l_inv = l
        .clone()
        .try_inverse()
        .ok_or_else(|| ModelError::Numerical {
            what: "mass matrix",
            detail: "Cholesky factor is singular".into(),
        })?;
    let mut a = &l_inv * stiffness * l_inv.transpose();
    a = (&a + a.transpose()) * 0.5;
    let eig = a.symmetric_eigen();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let back = l_inv.transpose();
    let mut shapes = DMatrix::zeros(n, n);
    let mut frequencies = Vec::with_capacity(n);
    for (col, &i) in order.iter().enumerate() {
        let mut phi = &back * eig.eigenvectors.column(i);
        let imax = phi.iamax();
        if phi[imax] < 0.0 {
            phi = -phi;
        }
        shapes.set_column(col, &phi);
        frequencies.push(eig.eigenvalues[i].max(0.0).sqrt());
    }
    Ok(Modes {
        frequencies,
        shapes,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 2-DOF spring–mass chain with a closed-form answer: m = diag(2, 1),
    /// K = [[3, −1], [−1, 1]] gives ω² = (5 ± √17)/4... checked against det(K − λM) = 0.
    #[test]
    fn two_dof_closed_form_and_normalization() {
        let m = DMatrix::from_row_slice(2, 2, &[2.0, 0.0, 0.0, 1.0]);
        let k = DMatrix::from_row_slice(2, 2, &[3.0, -1.0, -1.0, 1.0]);
        let modes = generalized_symmetric_eigen(&k, &m).unwrap();
        // det(K − λM) = 2λ² − 5λ + 2 = 0 → λ = 0.5, 2.
        assert!((modes.frequencies[0].powi(2) - 0.5).abs() < 1e-12);
        assert!((modes.frequencies[1].powi(2) - 2.0).abs() < 1e-12);
        let gm = modes.shapes.transpose() * &m * &modes.shapes;
        assert!((gm - DMatrix::identity(2, 2)).norm() < 1e-12);
    }
}
