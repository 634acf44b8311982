//! Steady part: horseshoe vortex (vortex-lattice) influence with Prandtl–Glauert stretching.
//!
//! A box of chord Δx carrying the pressure jump Δc_p = (p_lower − p_upper)/q has the
//! bound circulation Γ = Δc_p·U·Δx/2 (Kutta–Joukowski, ρUΓ = Δp·Δx). Its horseshoe is the
//! filament (+∞, y1) → (x_d, y1) → (x_d, y2) → (+∞, y2), which for Γ > 0 carries positive
//! lift. The linearised compressible problem maps to the incompressible one by stretching
//! x by 1/β, β = √(1 − M²), leaving y, z, the normalwash and Γ unchanged; so
//!
//! D0_ij = (Δx_j / 2) · ŵ_ij,
//!
//! where ŵ_ij is the exact Biot–Savart **upward** velocity per unit Γ at collocation point i
//! from horseshoe j in the stretched coordinates. This equals
//! −(Δx_j/8π)∫ K10/(y0²) dη with Landahl's steady numerator K10 = −1 − x0/R (the kernel
//! form gives downwash; see `crate::influence`), which the tests check.

use std::f64::consts::PI;

/// Upward velocity per unit circulation at `(px, py, 0)` induced by the planar horseshoe
/// with bound segment from `(xd, y1)` to `(xd, y2)` and trailing legs to `x = +∞`,
/// evaluated after stretching all x-differences by `1/beta`.
///
/// Positive circulation (lift up) gives downwash (negative value) behind the bound vortex.
/// The point must not lie on the filament.
#[inline]
pub fn horseshoe_upwash(px: f64, py: f64, xd: f64, y1: f64, y2: f64, beta: f64) -> f64 {
    let dx = (px - xd) / beta;
    let a = py - y1; // lateral offset from the inboard leg
    let b = py - y2; // lateral offset from the outboard leg
    let r1 = (dx * dx + a * a).sqrt();
    let r2 = (dx * dx + b * b).sqrt();
    // bound segment y1 -> y2 (direction +y): w = −(1/4π dx)·(a/r1 − b/r2)
    let bound = -(a / r1 - b / r2) / dx;
    // semi-infinite leg leaving (xd, y) towards +x: w = (1/4π dy)(1 + dx/r);
    // the inboard leg comes in from +∞, hence its minus sign.
    let inboard = -(1.0 + dx / r1) / a;
    let outboard = (1.0 + dx / r2) / b;
    (bound + inboard + outboard) / (4.0 * PI)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn far_behind_is_two_trailing_vortices() {
        // Far downstream the horseshoe is two semi-infinite... fully developed trailing
        // vortices at ±e: w = −2·Γ/(2π e) = −1/(π e) per unit Γ (Γ > 0 gives downwash).
        let e = 0.5;
        let w = horseshoe_upwash(1e6, 0.0, 0.0, -e, e, 1.0);
        assert!((w + 1.0 / (PI * e)).abs() < 1e-6, "{w}");
    }

    #[test]
    fn wide_horseshoe_is_2d_vortex() {
        // A very wide horseshoe seen from its centre line at distance d behind the bound
        // vortex: 2D point vortex, w = −Γ/(2π d). Tolerance: the legs at ±1e4 contribute
        // O(1/e) ~ 1e-4 relative.
        let d = 0.3;
        let w = horseshoe_upwash(d, 0.0, 0.0, -1e4, 1e4, 1.0);
        let exact = -1.0 / (2.0 * PI * d);
        assert!((w / exact - 1.0).abs() < 1e-4, "{w} vs {exact}");
        // Ahead of the vortex the 2D upwash is +Γ/(2π d) (legs cancel the far-field).
        let w_ahead = horseshoe_upwash(-d, 0.0, 0.0, -1e4, 1e4, 1.0);
        assert!((w_ahead / (-exact) - 1.0).abs() < 1e-4, "{w_ahead}");
    }
}
