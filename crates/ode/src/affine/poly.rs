//! The scalar Taylor polynomial of the switching output `α(τ)` about a point.

use super::flow::TAYLOR_DEGREE;

/// `α(τ) = Σ_{k=0}^{K} a_k τ^k` (coefficients already divided by `k!`).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Poly {
    pub a: [f64; TAYLOR_DEGREE + 1],
}

impl Poly {
    /// `α(τ)`.
    #[inline]
    pub fn value(&self, tau: f64) -> f64 {
        let mut s = 0.0;
        for &c in self.a.iter().rev() {
            s = s * tau + c;
        }
        s
    }

    /// `α̇(τ)`.
    #[inline]
    pub fn rate(&self, tau: f64) -> f64 {
        let mut s = 0.0;
        for k in (1..self.a.len()).rev() {
            s = s * tau + k as f64 * self.a[k];
        }
        s
    }

    /// `α̈(τ)`.
    #[inline]
    pub fn curvature(&self, tau: f64) -> f64 {
        let mut s = 0.0;
        for k in (2..self.a.len()).rev() {
            s = s * tau + (k * (k - 1)) as f64 * self.a[k];
        }
        s
    }

    /// The `k`-th derivative at `τ = 0`, `k! a_k`.
    pub fn derivative_at_zero(&self, k: usize) -> f64 {
        let factorial: f64 = (1..=k).map(|i| i as f64).product();
        factorial * self.a[k]
    }
}

/// Non-negative sign class: crossings are changes from `≥ 0` to `< 0` (and back).
#[inline]
pub(crate) fn class(v: f64) -> bool {
    v >= 0.0
}
