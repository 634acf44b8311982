//! The exact transition of an affine system over a fixed time.

use nalgebra::{DMatrix, SMatrix, SVector};

/// `x(τ) = Φ x(0) + Γ` for `ẋ = A x + b` over a fixed `τ`:
/// `exp(τ [[A, b], [0, 0]]) = [[Φ, Γ], [0, 1]]` (Higham's scaling and squaring with a
/// degree-13 Padé approximant, nalgebra's `exp`). `Φ` is boxed: a 108-state matrix is 93 kB.
#[derive(Debug, Clone, PartialEq)]
pub struct Transition<const N: usize> {
    /// `Φ(τ) = e^{Aτ}`.
    pub phi: Box<SMatrix<f64, N, N>>,
    /// `Γ(τ) = ∫₀^τ e^{Aσ} b dσ`.
    pub gamma: SVector<f64, N>,
}

impl<const N: usize> Transition<N> {
    /// The transition of `ẋ = a x + b` over `tau` (s).
    pub fn new(a: &SMatrix<f64, N, N>, b: &SVector<f64, N>, tau: f64) -> Transition<N> {
        let mut m = DMatrix::<f64>::zeros(N + 1, N + 1);
        m.view_mut((0, 0), (N, N)).copy_from(&(a * tau));
        m.view_mut((0, N), (N, 1)).copy_from(&(b * tau));
        let e = m.exp();
        let mut phi = Box::new(SMatrix::<f64, N, N>::zeros());
        phi.copy_from(&e.view((0, 0), (N, N)));
        let mut gamma = SVector::<f64, N>::zeros();
        gamma.copy_from(&e.view((0, N), (N, 1)));
        Transition { phi, gamma }
    }

    /// `Φ x + Γ`.
    #[inline]
    pub fn apply(&self, x: &SVector<f64, N>) -> SVector<f64, N> {
        self.phi.as_ref() * x + self.gamma
    }

    /// `Φ v` (a tangent vector).
    #[inline]
    pub fn apply_linear(&self, v: &SVector<f64, N>) -> SVector<f64, N> {
        self.phi.as_ref() * v
    }
}

/// `x(τ)` of `ẋ = a x + b` from `x` by its Taylor series of degree `degree`
/// (`x + Σ_{k=1}^{K} τ^k/k! A^{k−1}(A x + b)`, Horner form, `K` products with `A`).
/// Exact to round-off when `ρ(A)·τ ≤ 1/2` and `K ≥ 16`; `b = 0` gives the tangent map.
pub fn taylor<const N: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SVector<f64, N>,
    x: &SVector<f64, N>,
    tau: f64,
    degree: usize,
) -> SVector<f64, N> {
    if tau == 0.0 {
        return *x;
    }
    let f = a * x + b;
    let mut s = f;
    for k in (2..=degree).rev() {
        s = f + (a * s) * (tau / k as f64);
    }
    x + s * tau
}

/// The homogeneous part of [`taylor`]: `Σ_{k=0}^{K} τ^k/k! A^k v`.
pub fn taylor_linear<const N: usize>(
    a: &SMatrix<f64, N, N>,
    v: &SVector<f64, N>,
    tau: f64,
    degree: usize,
) -> SVector<f64, N> {
    taylor(a, &SVector::zeros(), v, tau, degree)
}
