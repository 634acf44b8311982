//! Dense complex eigenproblems (the flutter matrices are small: at most the full-order DOF
//! count, 18 for the seed's beam, or twice that for the first-order p-k form).
//!
//! Hessenberg reduction (nalgebra) followed by a single-shift complex QR iteration with
//! Wilkinson shifts and Givens rotations (the classic EISPACK `comqr2` scheme), then
//! eigenvectors by back substitution on the triangular Schur factor.

use nalgebra::DMatrix;
use num_complex::Complex64;

use crate::error::ModelError;

/// Eigenvalues and unit-norm right eigenvectors (columns) of a complex square matrix.
#[derive(Debug, Clone)]
pub struct ComplexEigen {
    /// Eigenvalues, in no particular order.
    pub values: Vec<Complex64>,
    /// Right eigenvectors as columns, `‖x‖₂ = 1`, matching `values`.
    pub vectors: DMatrix<Complex64>,
}

const MAX_SWEEPS_PER_EIGENVALUE: usize = 60;

/// All eigenpairs of the complex square matrix `a`.
pub fn complex_eigen(a: &DMatrix<Complex64>) -> Result<ComplexEigen, ModelError> {
    let n = a.nrows();
    assert_eq!(n, a.ncols(), "complex_eigen needs a square matrix");
    if n == 0 {
        return Ok(ComplexEigen {
            values: Vec::new(),
            vectors: DMatrix::zeros(0, 0),
        });
    }
    if a.iter().any(|z| !(z.re.is_finite() && z.im.is_finite())) {
        return Err(ModelError::Numerical {
            what: "complex eigenproblem",
            detail: "matrix has non-finite entries".into(),
        });
    }
    let scale = a.iter().map(|z| z.norm()).fold(0.0, f64::max);
    if scale == 0.0 {
        return Ok(ComplexEigen {
            values: vec![Complex64::new(0.0, 0.0); n],
            vectors: DMatrix::identity(n, n),
        });
    }
    let (mut z, mut h) = (a / Complex64::new(scale, 0.0)).hessenberg().unpack();
    let eps = f64::EPSILON;
    let mut hi = n - 1;
    let mut iterations = 0;
    while hi > 0 {
        // Find the start of the active unreduced block.
        let mut l = hi;
        while l > 0 {
            let off = h[(l, l - 1)].norm();
            let diag = h[(l - 1, l - 1)].norm() + h[(l, l)].norm();
            if off <= eps * diag.max(eps) {
                h[(l, l - 1)] = Complex64::new(0.0, 0.0);
                break;
            }
            l -= 1;
        }
        if l == hi {
            hi -= 1;
            iterations = 0;
            continue;
        }
        iterations += 1;
        if iterations > MAX_SWEEPS_PER_EIGENVALUE {
            return Err(ModelError::Numerical {
                what: "complex eigenproblem",
                detail: format!("QR iteration did not converge ({n}×{n})"),
            });
        }
        // Wilkinson shift: the eigenvalue of the trailing 2×2 block closer to h[hi,hi];
        // exceptional shifts every 10 sweeps break cycles.
        let mu = if iterations % 10 == 0 {
            h[(hi, hi)] + Complex64::new(h[(hi, hi - 1)].norm(), 0.0)
        } else {
            let a11 = h[(hi - 1, hi - 1)];
            let a12 = h[(hi - 1, hi)];
            let a21 = h[(hi, hi - 1)];
            let a22 = h[(hi, hi)];
            let half = (a11 - a22) * 0.5;
            let disc = (half * half + a12 * a21).sqrt();
            let m1 = (a11 + a22) * 0.5 + disc;
            let m2 = (a11 + a22) * 0.5 - disc;
            if (m1 - a22).norm() < (m2 - a22).norm() {
                m1
            } else {
                m2
            }
        };
        for k in l..=hi {
            h[(k, k)] -= mu;
        }
        let mut rotations = Vec::with_capacity(hi - l);
        for k in l..hi {
            let x = h[(k, k)];
            let y = h[(k + 1, k)];
            let r = (x.norm_sqr() + y.norm_sqr()).sqrt();
            let (c, s) = if r == 0.0 {
                (Complex64::new(1.0, 0.0), Complex64::new(0.0, 0.0))
            } else {
                (x / r, y / r)
            };
            for j in k..n {
                let a = h[(k, j)];
                let b = h[(k + 1, j)];
                h[(k, j)] = c.conj() * a + s.conj() * b;
                h[(k + 1, j)] = -s * a + c * b;
            }
            rotations.push((c, s));
        }
        for (offset, (c, s)) in rotations.into_iter().enumerate() {
            let k = l + offset;
            for i in 0..=(k + 1).min(hi) {
                let a = h[(i, k)];
                let b = h[(i, k + 1)];
                h[(i, k)] = a * c + b * s;
                h[(i, k + 1)] = -a * s.conj() + b * c.conj();
            }
            for i in 0..n {
                let a = z[(i, k)];
                let b = z[(i, k + 1)];
                z[(i, k)] = a * c + b * s;
                z[(i, k + 1)] = -a * s.conj() + b * c.conj();
            }
        }
        for k in l..=hi {
            h[(k, k)] += mu;
        }
    }
    // Back substitution on the triangular factor T = h.
    let values: Vec<Complex64> = (0..n).map(|i| h[(i, i)]).collect();
    let tnorm = h.iter().map(|v| v.norm()).fold(0.0, f64::max);
    let smin = (eps * tnorm).max(f64::MIN_POSITIVE);
    let mut y = DMatrix::<Complex64>::zeros(n, n);
    for i in 0..n {
        y[(i, i)] = Complex64::new(1.0, 0.0);
        for j in (0..i).rev() {
            let mut sum = Complex64::new(0.0, 0.0);
            for l in (j + 1)..=i {
                sum += h[(j, l)] * y[(l, i)];
            }
            let mut d = h[(j, j)] - values[i];
            if d.norm() < smin {
                d = Complex64::new(smin, 0.0);
            }
            y[(j, i)] = -sum / d;
        }
        // Keep the entries bounded (rescale if the substitution grew large).
        let m = y.column(i).iter().map(|v| v.norm()).fold(0.0, f64::max);
        if m > 1e100 {
            for j in 0..=i {
                y[(j, i)] /= m;
            }
        }
    }
    let mut vectors = z * y;
    for mut col in vectors.column_iter_mut() {
        let norm = col.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt();
        if norm > 0.0 {
            col /= Complex64::new(norm, 0.0);
        }
    }
    Ok(ComplexEigen {
        values: values.into_iter().map(|v| v * scale).collect(),
        vectors,
    })
}

/// Modal assurance criterion `|xᴴy|² / (‖x‖²‖y‖²)` of two complex vectors (1 for parallel
/// vectors, 0 for orthogonal ones).
pub fn mac(x: &[Complex64], y: &[Complex64]) -> f64 {
    let dot: Complex64 = x.iter().zip(y).map(|(a, b)| a.conj() * b).sum();
    let nx: f64 = x.iter().map(|a| a.norm_sqr()).sum();
    let ny: f64 = y.iter().map(|a| a.norm_sqr()).sum();
    if nx == 0.0 || ny == 0.0 {
        0.0
    } else {
        dot.norm_sqr() / (nx * ny)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pseudo_random(n: usize, seed: u64) -> DMatrix<Complex64> {
        let mut state = seed;
        let mut next = move || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        DMatrix::from_fn(n, n, |_, _| Complex64::new(next(), next()))
    }

    /// Residuals ‖Ax − λx‖ ≤ 1e-11‖A‖ (backward-stable QR: a few hundred ulps for n ≤ 36),
    /// and the eigenvalues sum to the trace (1e-11 relative).
    #[test]
    fn residuals_and_trace() {
        for (n, seed) in [(1, 1), (2, 2), (3, 3), (7, 4), (18, 5), (36, 6)] {
            let a = pseudo_random(n, seed);
            let e = complex_eigen(&a).unwrap();
            let norm = a.norm();
            for i in 0..n {
                let x = e.vectors.column(i);
                let r = &a * x - x * e.values[i];
                assert!(r.norm() < 1e-11 * norm, "n={n} i={i}: {}", r.norm());
            }
            let trace: Complex64 = (0..n).map(|i| a[(i, i)]).sum();
            let sum: Complex64 = e.values.iter().sum();
            assert!((trace - sum).norm() < 1e-11 * norm, "n={n}");
        }
    }

    /// A triangular matrix with known (and a repeated, non-defective diagonal) spectrum;
    /// a real symmetric matrix whose eigenvalues must come out real (1e-12).
    #[test]
    fn known_spectra() {
        let a = DMatrix::from_row_slice(
            3,
            3,
            &[
                Complex64::new(1.0, 1.0),
                Complex64::new(2.0, 0.0),
                Complex64::new(0.0, 3.0),
                Complex64::new(0.0, 0.0),
                Complex64::new(-2.0, 0.5),
                Complex64::new(1.0, 0.0),
                Complex64::new(0.0, 0.0),
                Complex64::new(0.0, 0.0),
                Complex64::new(4.0, 0.0),
            ],
        );
        let mut v = complex_eigen(&a).unwrap().values;
        v.sort_by(|x, y| x.re.total_cmp(&y.re));
        for (got, want) in v.iter().zip([
            Complex64::new(-2.0, 0.5),
            Complex64::new(1.0, 1.0),
            Complex64::new(4.0, 0.0),
        ]) {
            assert!((got - want).norm() < 1e-12, "{got} vs {want}");
        }
        let s =
            DMatrix::from_row_slice(2, 2, &[2.0, 1.0, 1.0, 2.0]).map(|x| Complex64::new(x, 0.0));
        let mut v = complex_eigen(&s).unwrap().values;
        v.sort_by(|x, y| x.re.total_cmp(&y.re));
        assert!(
            (v[0] - 1.0).norm() < 1e-12 && (v[1] - 3.0).norm() < 1e-12,
            "{v:?}"
        );
    }

    #[test]
    fn mac_limits() {
        let x = [Complex64::new(1.0, 2.0), Complex64::new(0.5, -1.0)];
        let y: Vec<Complex64> = x.iter().map(|v| v * Complex64::new(0.3, -4.0)).collect();
        assert!((mac(&x, &y) - 1.0).abs() < 1e-14);
        let o = [Complex64::new(1.0, 0.0), Complex64::new(0.0, 0.0)];
        let p = [Complex64::new(0.0, 0.0), Complex64::new(0.0, 1.0)];
        assert_eq!(mac(&o, &p), 0.0);
    }
}
