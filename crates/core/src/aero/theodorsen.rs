//! Theodorsen's unsteady thin-airfoil theory for a rigid section.
//!
//! Lift (positive up) and moment about the EA (positive nose up) for plunge `h` (positive
//! down) and pitch `α` (nose up), EA at `a` semichords aft of mid-chord (Bisplinghoff,
//! Ashley & Halfman §5-6; Hodges & Pierce eq. 5.316 with `h` down):
//!
//! `L = πρb²(ḧ + Uα̇ − baα̈) + 2πρUb·C(k)·[ḣ + Uα + b(½ − a)α̇]`
//!
//! `M = πρb²[baḧ − Ub(½ − a)α̇ − b²(⅛ + a²)α̈] + 2πρUb²(a + ½)·C(k)·[ḣ + Uα + b(½ − a)α̇]`

use std::f64::consts::PI;

use nalgebra::Matrix2;
use num_complex::Complex64;

use crate::model::LiftDeficiency;

/// Theodorsen's lift-deficiency function `C(k) = H₁⁽²⁾(k) / (H₁⁽²⁾(k) + i H₀⁽²⁾(k))` with
/// `H_n⁽²⁾ = J_n − iY_n` (Bessel functions from `puruspe`). `C(0) = 1`.
pub fn theodorsen_function(k: f64) -> Complex64 {
    if k == 0.0 {
        return Complex64::new(1.0, 0.0);
    }
    let h1 = Complex64::new(puruspe::Jn(1, k), -puruspe::Yn(1, k));
    let h0 = Complex64::new(puruspe::Jn(0, k), -puruspe::Yn(0, k));
    h1 / (h1 + Complex64::i() * h0)
}

/// Lag roots of R. T. Jones' two-term approximation of `C(k)` (and of Wagner's function).
pub const JONES_LAG_ROOTS: [f64; 2] = [0.0455, 0.3];
/// Coefficients of R. T. Jones' approximation: `C(k) ≈ 1 − Σ c_m·ik/(ik + β_m)`.
pub const JONES_COEFFICIENTS: [f64; 2] = [0.165, 0.335];

/// R. T. Jones' approximation `C(k) ≈ 1 − 0.165·ik/(ik + 0.0455) − 0.335·ik/(ik + 0.3)`.
pub fn jones_function(k: f64) -> Complex64 {
    let ik = Complex64::new(0.0, k);
    let mut c = Complex64::new(1.0, 0.0);
    for (coefficient, beta) in JONES_COEFFICIENTS.iter().zip(JONES_LAG_ROOTS) {
        c -= *coefficient * ik / (ik + beta);
    }
    c
}

/// `C(k)` of the chosen kind.
pub fn lift_deficiency(kind: LiftDeficiency, k: f64) -> Complex64 {
    match kind {
        LiftDeficiency::Exact => theodorsen_function(k),
        LiftDeficiency::Jones => jones_function(k),
    }
}

/// The 2×2 aerodynamic matrix `Q(k)` of a rigid section in DOFs `[h (m, down), α (rad,
/// nose up)]`: generalized forces `[−L, M] = q·Q·[h, α]`, per metre span.
///
/// `semichord` b in m, `a_h` the EA aft of mid-chord in semichords. Independent of ρ and U
/// at fixed k (both sides scale with ρU²).
pub fn section_matrix(semichord: f64, a_h: f64, k: f64, c: Complex64) -> Matrix2<Complex64> {
    // Work with U = 1, ρ = 1 so q = 1/2 and ω = k/b.
    let b = semichord;
    let a = a_h;
    let omega = k / b;
    let iw = Complex64::new(0.0, omega);
    let iw2 = iw * iw;
    let rho = 1.0;
    let u = 1.0;
    let q = 0.5 * rho * u * u;
    // Columns: unit h, unit α.
    let mut out = Matrix2::zeros();
    for (col, (h, alpha)) in [(1.0, 0.0), (0.0, 1.0)].into_iter().enumerate() {
        let h = Complex64::new(h, 0.0);
        let alpha = Complex64::new(alpha, 0.0);
        let downwash = iw * h + u * alpha + b * (0.5 - a) * iw * alpha;
        let lift = PI * rho * b * b * (iw2 * h + u * iw * alpha - b * a * iw2 * alpha)
            + 2.0 * PI * rho * u * b * c * downwash;
        let moment = PI
            * rho
            * b
            * b
            * (b * a * iw2 * h
                - u * b * (0.5 - a) * iw * alpha
                - b * b * (0.125 + a * a) * iw2 * alpha)
            + 2.0 * PI * rho * u * b * b * (a + 0.5) * c * downwash;
        out[(0, col)] = -lift / q;
        out[(1, col)] = moment / q;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aero::SectionCoefficients;

    /// Theodorsen (1935, NACA Report 496) C(k) = F + iG as tabulated to 5 decimals (e.g.
    /// Bisplinghoff, Ashley & Halfman, *Aeroelasticity*, 1955, ch. 5): 1e-5 is the
    /// rounding of the table.
    #[test]
    fn theodorsen_function_matches_table() {
        for (k, re, im) in [
            (0.1, 0.83192, -0.17230),
            (0.3, 0.66497, -0.17932),
            (1.0, 0.53944, -0.10027),
        ] {
            let c = theodorsen_function(k);
            assert!(
                (c.re - re).abs() < 1e-5 && (c.im - im).abs() < 1e-5,
                "k={k}: {c}"
            );
        }
        // Limits: C → 1 as k → 0, C → 1/2 as k → ∞ (asymptotics: 1/2 + O(1/k)).
        assert!((theodorsen_function(1e-6) - 1.0).norm() < 1e-4);
        assert!((theodorsen_function(1e4) - 0.5).norm() < 1e-4);
    }

    /// Jones' approximation is within 0.02 of the exact C(k) (its known accuracy, a few
    /// percent) and exact at k = 0.
    #[test]
    fn jones_is_close_to_exact() {
        assert_eq!(jones_function(0.0), Complex64::new(1.0, 0.0));
        for i in 1..100 {
            let k = i as f64 * 0.02;
            assert!(
                (jones_function(k) - theodorsen_function(k)).norm() < 0.02,
                "k={k}"
            );
        }
    }

    /// Steady limit: c_l,α = 2π, c_m,α = π(a_h + ½) about the EA (lift at the quarter chord),
    /// to round-off; plunge gives no steady load.
    #[test]
    fn steady_limit() {
        for a_h in [-0.5, -0.25, 0.0, 0.3] {
            let q = section_matrix(0.078, a_h, 0.0, Complex64::new(1.0, 0.0));
            let s = SectionCoefficients::from_section_matrix(&q, 0.078);
            assert!((s.cl_alpha - Complex64::new(2.0 * PI, 0.0)).norm() < 1e-12);
            assert!((s.cm_alpha - Complex64::new(PI * (a_h + 0.5), 0.0)).norm() < 1e-12);
            assert!(s.cl_h.norm() < 1e-12 && s.cm_h.norm() < 1e-12);
        }
    }

    /// The same theory in the independent notation of Smilg & Wasserman (1942), as printed
    /// by Bisplinghoff, Ashley & Halfman (1955, §5-6): with L_h = 1 − 2iC/k,
    /// L_α = ½ − i(1 + 2C)/k − 2C/k², M_h = ½, M_α = ⅜ − i/k,
    /// `L = −πρb³ω²{L_h h/b + [L_α − L_h(½ + a)]α}`,
    /// `M = πρb⁴ω²{[M_h − L_h(½ + a)]h/b + [M_α − (L_α + M_h)(½ + a) + L_h(½ + a)²]α}`.
    /// Every coefficient enters differently (the a-dependence is the rigid-body transfer of
    /// the mid-chord loads, the k-dependence explicit), so agreement of the full 2×2 matrix
    /// to round-off (measured ≤ 4e-16 relative; bound 1e-12) checks the whole expression,
    /// not only its signs. k from 0.01 (the 1/k² terms dominate) to 3, a_h from −0.5 to 0.3.
    #[test]
    fn matches_smilg_wasserman_coefficients() {
        let b = 0.078;
        let i = Complex64::i();
        let mut worst = 0.0f64;
        for a in [-0.5, -0.25, 0.0, 0.3] {
            for k in [0.01, 0.05, 0.3, 1.2, 3.0] {
                let c = theodorsen_function(k);
                let q = section_matrix(b, a, k, c);
                let l_h = 1.0 - 2.0 * i * c / k;
                let l_a = 0.5 - i * (1.0 + 2.0 * c) / k - 2.0 * c / (k * k);
                let (m_h, m_a) = (Complex64::new(0.5, 0.0), 0.375 - i / k);
                let e = 0.5 + a;
                // ρ = U = 1 as in `section_matrix`: ω = k/b, q = ½; unit h is h/b = 1/b.
                let w2 = (k / b) * (k / b);
                let lift = |hb: f64, alpha: f64| {
                    -PI * b.powi(3) * w2 * (l_h * hb + (l_a - l_h * e) * alpha)
                };
                let moment = |hb: f64, alpha: f64| {
                    PI * b.powi(4)
                        * w2
                        * ((m_h - l_h * e) * hb + (m_a - (l_a + m_h) * e + l_h * e * e) * alpha)
                };
                let expected = Matrix2::new(
                    -lift(1.0 / b, 0.0) / 0.5,
                    -lift(0.0, 1.0) / 0.5,
                    moment(1.0 / b, 0.0) / 0.5,
                    moment(0.0, 1.0) / 0.5,
                );
                let scale = expected.iter().map(|z| z.norm()).fold(0.0, f64::max);
                let err = (q - expected).iter().map(|z| z.norm()).fold(0.0, f64::max) / scale;
                worst = worst.max(err);
                assert!(err < 1e-12, "a {a} k {k}: {q} vs {expected}");
            }
        }
        eprintln!("Smilg–Wasserman form: worst relative difference {worst:.1e}");
    }
}
