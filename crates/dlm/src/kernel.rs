//! Planar oscillatory kernel of the doublet-lattice method and its integrals I1, I2.
//!
//! Landahl's kernel for a doublet at the origin and a receiving point at streamwise offset
//! x0 and lateral offset r1 (planar, so T1 = 1 and the T2 term vanishes) is
//! `K = e^{−iωx0/U} K1 / r1²` with (Rodden, Giesing & Kálmán 1972; Rodden, Taylor &
//! McIntosh 1998, J. Aircraft 35(5))
//!
//! - β² = 1 − M², R = √(x0² + β² r1²), k1 = ω r1/U, u1 = (M R − x0)/(β² r1),
//! - K1 = −I1(u1, k1) − (M r1/R) e^{−i k1 u1}/√(1 + u1²),
//! - steady value K10 = −1 − x0/R,
//! - I1 = ∫_{u1}^{∞} e^{−i k1 u}(1 + u²)^{−3/2} du, I2 = ∫_{u1}^{∞} e^{−i k1 u}(1 + u²)^{−5/2} du.
//!
//! The integrals are evaluated, for u1 ≥ 0, by integration by parts with the exponential
//! approximation 1 − u/√(1 + u²) ≈ Σ a_n e^{−p_n u} (Laschka 1963, p_n = 0.372·n, n = 1..11;
//! Desmarais 1982, p_n = b·2ⁿ, n = 1..12) as in NASTRAN-95 `mis/tker.f`:
//!
//! - I1 = e^{−ik1u1}[f(u1) − i k1 S1],
//! - 3 I2 = e^{−ik1u1}[(2 + i k1 u1) f(u1) − u1/(1 + u1²)^{3/2} − i k1 S1 + k1² S2],
//! - f(u) = 1 − u/√(1+u²), S1 = Σ a_n e^{−p_n u1}/s_n, S2 = Σ a_n e^{−p_n u1}(s_n u1 + 1)/s_n²,
//!   s_n = p_n + i k1;
//!
//! and for u1 < 0 by the reflection I(u1) = 2 Re I(0) − Re I(−u1) + i Im I(−u1).
//! Harmonic time dependence is e^{iωt}.

use num_complex::Complex64;

/// Exponential approximation of 1 − u/√(1 + u²) used for the kernel integrals.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum IntegralApproximation {
    /// Laschka (1963): 11 terms, exponents 0.372·n. The NASTRAN default. Its error
    /// grows for |u1| ≳ 10 (up to ~4e-3 in I1), i.e. near-streamwise box pairs.
    #[default]
    Laschka,
    /// Desmarais (1982): 12 terms, exponents b·2ⁿ, b = 0.009054814793; accurate to
    /// ~3e-4 in I1 and I2 for all u1.
    Desmarais,
}

/// Laschka coefficients a_1..a_11 (exponent c·n, c = 0.372).
pub const LASCHKA_A: [f64; 11] = [
    0.24186198, -2.7918027, 24.991079, -111.59196, 271.43549, -305.75288, -41.183630, 545.98537,
    -644.78155, 328.72755, -64.279511,
];
/// Laschka exponent scale c.
pub const LASCHKA_C: f64 = 0.372;
/// Desmarais coefficients a_1..a_12 (exponent b·2ⁿ).
pub const DESMARAIS_A: [f64; 12] = [
    0.000319759140,
    -0.000055461471,
    0.002726074362,
    0.005749551566,
    0.031455895072,
    0.106031126212,
    0.406838011567,
    0.798112357155,
    -0.417749229098,
    0.077480713894,
    -0.012677284771,
    0.001787032960,
];
/// Desmarais exponent scale b.
pub const DESMARAIS_B: f64 = 0.009054814793;

/// f(u) = 1 − u/√(1 + u²), written without cancellation for large u.
#[inline]
fn f_exact(u: f64) -> f64 {
    let s = (1.0 + u * u).sqrt();
    if u > 0.0 {
        1.0 / (s * (s + u))
    } else {
        1.0 - u / s
    }
}

/// Sums S1 = Σ a_n e^{−p_n u}/s_n and (if `want_s2`) S2 = Σ a_n e^{−p_n u}(s_n u + 1)/s_n².
#[inline]
fn exp_sums(
    u: f64,
    k1: f64,
    approx: IntegralApproximation,
    want_s2: bool,
) -> (Complex64, Complex64) {
    let mut s1 = Complex64::new(0.0, 0.0);
    let mut s2 = Complex64::new(0.0, 0.0);
    let mut term = |a: f64, p: f64, e: f64| {
        // 1/s = (p − i k1)/(p² + k1²)
        let den = p * p + k1 * k1;
        let inv = Complex64::new(p / den, -k1 / den);
        let ae = a * e;
        s1 += inv * ae;
        if want_s2 {
            s2 += inv * inv * ae * Complex64::new(p * u + 1.0, k1 * u);
        }
    };
    match approx {
        IntegralApproximation::Laschka => {
            let q = (-LASCHKA_C * u).exp();
            let mut e = q;
            for (n, &a) in LASCHKA_A.iter().enumerate() {
                term(a, LASCHKA_C * (n + 1) as f64, e);
                e *= q;
            }
        }
        IntegralApproximation::Desmarais => {
            let mut p = DESMARAIS_B * 2.0;
            let mut e = (-p * u).exp();
            for &a in DESMARAIS_A.iter() {
                term(a, p, e);
                p *= 2.0;
                e *= e;
            }
        }
    }
    (s1, s2)
}

#[inline]
fn i1_nonneg(u: f64, k1: f64, approx: IntegralApproximation) -> Complex64 {
    let (s1, _) = exp_sums(u, k1, approx, false);
    let phase = Complex64::from_polar(1.0, -k1 * u);
    phase * (Complex64::new(f_exact(u), 0.0) - Complex64::new(0.0, k1) * s1)
}

#[inline]
fn i2_nonneg(u: f64, k1: f64, approx: IntegralApproximation) -> Complex64 {
    let (s1, s2) = exp_sums(u, k1, approx, true);
    let phase = Complex64::from_polar(1.0, -k1 * u);
    let g = 1.0 + u * u;
    let three_i2 = Complex64::new(2.0, k1 * u) * f_exact(u)
        - u / (g * g.sqrt())
        - Complex64::new(0.0, k1) * s1
        + k1 * k1 * s2;
    phase * three_i2 / 3.0
}

#[inline]
fn reflect(
    u: f64,
    k1: f64,
    approx: IntegralApproximation,
    g: fn(f64, f64, IntegralApproximation) -> Complex64,
) -> Complex64 {
    if u >= 0.0 {
        g(u, k1, approx)
    } else {
        let at0 = g(0.0, k1, approx);
        let at = g(-u, k1, approx);
        Complex64::new(2.0 * at0.re - at.re, at.im)
    }
}

/// I1(u1, k1) = ∫_{u1}^{∞} e^{−i k1 u}(1 + u²)^{−3/2} du (exponential approximation).
pub fn integral_i1(u1: f64, k1: f64, approx: IntegralApproximation) -> Complex64 {
    reflect(u1, k1, approx, i1_nonneg)
}

/// I2(u1, k1) = ∫_{u1}^{∞} e^{−i k1 u}(1 + u²)^{−5/2} du (exponential approximation).
/// Needed only for non-planar configurations; provided for completeness and tested.
pub fn integral_i2(u1: f64, k1: f64, approx: IntegralApproximation) -> Complex64 {
    reflect(u1, k1, approx, i2_nonneg)
}

/// Planar kernel numerator: returns `(K1·e^{−iωx0/U}, K10)` (Landahl/Rodden sign: the
/// kernel form (Δx/8π)∫K/r1² dη gives the **downwash**). The incremental numerator of the
/// doublet-lattice method is P1 = K1·e^{−iωx0/U} − K10.
///
/// `x0` streamwise offset receiving − sending (> 0 downstream), `r1 ≥ 0` lateral offset,
/// `omega_over_u` = ω/U (1/length), `mach` in [0, 1). At r1 → 0 the limits are used:
/// (−2e^{−iωx0/U}, −2) for x0 > 0 and (0, 0) for x0 < 0.
#[inline]
pub fn kernel_numerator(
    x0: f64,
    r1: f64,
    omega_over_u: f64,
    mach: f64,
    approx: IntegralApproximation,
) -> (Complex64, f64) {
    let phase0 = Complex64::from_polar(1.0, -omega_over_u * x0);
    if r1 <= 1e-12 * x0.abs() {
        return if x0 > 0.0 {
            (-2.0 * phase0, -2.0)
        } else {
            (Complex64::new(0.0, 0.0), 0.0)
        };
    }
    let beta2 = 1.0 - mach * mach;
    let big_r = (x0 * x0 + beta2 * r1 * r1).sqrt();
    let k10 = -1.0 - x0 / big_r;
    let u1 = (mach * big_r - x0) / (beta2 * r1);
    let k1 = omega_over_u * r1;
    let i1 = integral_i1(u1, k1, approx);
    let k1_kernel = if mach > 0.0 {
        -i1 - Complex64::from_polar(mach * r1 / (big_r * (1.0 + u1 * u1).sqrt()), -k1 * u1)
    } else {
        -i1
    };
    (k1_kernel * phase0, k10)
}

/// Incremental numerator P1 = K1·e^{−iωx0/U} − K10 (see [`kernel_numerator`]).
#[inline]
pub fn incremental_numerator(
    x0: f64,
    r1: f64,
    omega_over_u: f64,
    mach: f64,
    approx: IntegralApproximation,
) -> Complex64 {
    let (k, k10) = kernel_numerator(x0, r1, omega_over_u, mach, approx);
    k - k10
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reference I_n by composite Simpson on [u1, u1 + L] plus the asymptotic tail.
    fn quad(u1: f64, k1: f64, power: f64) -> Complex64 {
        let upper = 400.0_f64.max(u1 + 400.0);
        let n = 800_000;
        let h = (upper - u1) / n as f64;
        let g = |u: f64| Complex64::from_polar((1.0 + u * u).powf(-power), -k1 * u);
        let mut s = g(u1) + g(upper);
        for i in 1..n {
            let w = if i % 2 == 1 { 4.0 } else { 2.0 };
            s += w * g(u1 + i as f64 * h);
        }
        s * h / 3.0
    }

    #[test]
    fn coefficient_sums_fit_f_at_zero() {
        // f(0) = 1; both published tables reproduce it to 2e-5 (their fitting error).
        let sl: f64 = LASCHKA_A.iter().sum();
        let sd: f64 = DESMARAIS_A.iter().sum();
        assert!(
            (sl - 1.0).abs() < 2e-5 && (sd - 1.0).abs() < 2e-5,
            "{sl} {sd}"
        );
    }

    #[test]
    fn integrals_match_quadrature() {
        // The exponential fits of f(u) decay too fast at large u (Laschka's slowest
        // exponent is 0.372, Desmarais' 0.018), so the k1·∫f e^{−ik1u} term is off by up
        // to ~k1·∫_{|u1|}^∞ du/(2u²) for k1|u1| ~ 1: measured worst 3.9e-3 for Laschka's
        // I1 (u1 = −20, k1 = 3), 2.5e-4 for Desmarais. I2 has the extra k1²·∫u f e^{−ik1u}
        // term, which multiplies Laschka's far-field error by ~k1·u1: up to 2.3e-2 at
        // |u1| = 15–20, k1 = 3 (I2 only matters for non-planar surfaces). The quadrature
        // reference is accurate to ~1e-7.
        let mut worst = [0.0f64; 2];
        for &u1 in &[-20.0, -3.0, -0.5, 0.0, 0.4, 2.0, 15.0] {
            for &k1 in &[0.0, 0.1, 1.0, 3.0] {
                let q1 = quad(u1, k1, 1.5);
                let q2 = quad(u1, k1, 2.5);
                for approx in [
                    IntegralApproximation::Laschka,
                    IntegralApproximation::Desmarais,
                ] {
                    let a1 = integral_i1(u1, k1, approx);
                    let a2 = integral_i2(u1, k1, approx);
                    // (I1 tol, I2 tol): see the comment above.
                    let (t1, t2) = match approx {
                        IntegralApproximation::Laschka => (5e-3, 3e-2),
                        IntegralApproximation::Desmarais => (5e-4, 5e-4),
                    };
                    let (e1, e2) = ((a1 - q1).norm(), (a2 - q2).norm());
                    worst[approx as usize] = worst[approx as usize].max(e1);
                    assert!(e1 < t1, "I1 {approx:?} u1={u1} k1={k1}: {a1} vs {q1}");
                    assert!(e2 < t2, "I2 {approx:?} u1={u1} k1={k1}: {a2} vs {q2}");
                }
            }
        }
        eprintln!(
            "worst |I1 - quadrature|: Laschka {:.2e}, Desmarais {:.2e}",
            worst[0], worst[1]
        );
    }
}
