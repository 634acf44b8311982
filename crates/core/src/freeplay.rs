//! The freeplay (dead-zone) restoring moment and its describing function.
//!
//! Seed eq. (1): `f(α) = K_α(α − s)` for `α > s`, `0` for `|α| ≤ s`, `K_α(α + s)` for
//! `α < −s`, with `s` the half-gap (rad) and `K_α` the pitch stiffness (N·m/rad per metre
//! span).

/// Freeplay restoring moment `f(α)` (N·m per metre span), seed eq. (1).
pub fn restoring_moment(pitch_stiffness: f64, gap: f64, alpha: f64) -> f64 {
    if alpha > gap {
        pitch_stiffness * (alpha - gap)
    } else if alpha < -gap {
        pitch_stiffness * (alpha + gap)
    } else {
        0.0
    }
}

/// Describing function of the freeplay, `N(A)/K_α`, for a harmonic pitch motion of amplitude
/// `A` and half-gap `s`:
///
/// `N(A)/K_α = 0` for `A ≤ s`, else `1 − (2/π)[asin(s/A) + (s/A)·√(1 − s²/A²)]`.
///
/// This equals the seed's eq. (2), `(1/π)[π − 2a − sin 2a]` with `a = asin(s/A)` (the seed
/// prints `2 sin 2a`, a typo). Argument: the amplitude ratio `A/s`.
pub fn describing_function(amplitude_ratio: f64) -> f64 {
    if amplitude_ratio <= 1.0 {
        return 0.0;
    }
    let r = 1.0 / amplitude_ratio;
    1.0 - (2.0 / std::f64::consts::PI) * (r.asin() + r * (1.0 - r * r).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The closed-form describing function of a dead zone (Gelb & Vander Velde, *Multiple-
    /// Input Describing Functions*, 1968; for freeplay, Lee, Price & Wong 1999),
    /// N/K_α = 1 − (2/π)[asin(s/A) + (s/A)√(1 − (s/A)²)], evaluated by hand to 4 decimals;
    /// a 1e-4 tolerance is half a unit in the last printed digit plus rounding.
    #[test]
    fn describing_function_matches_tabulated_values() {
        for (ratio, expected) in [
            (1.5, 0.2191),
            (2.0, 0.3910),
            (3.0, 0.5836),
            (5.0, 0.7471),
            (10.0, 0.8729),
        ] {
            let n = describing_function(ratio);
            assert!(
                (n - expected).abs() < 1e-4,
                "A/s={ratio}: {n} vs {expected}"
            );
        }
    }

    /// The seed's form (1/π)(π − 2a − sin 2a) is the same function (to rounding, 1e-14).
    #[test]
    fn describing_function_equals_seed_form() {
        for i in 1..200 {
            let ratio = 1.0 + i as f64 * 0.05;
            let a = (1.0 / ratio).asin();
            let seed = (std::f64::consts::PI - 2.0 * a - (2.0 * a).sin()) / std::f64::consts::PI;
            assert!((describing_function(ratio) - seed).abs() < 1e-14);
        }
        assert_eq!(describing_function(0.5), 0.0);
        assert!((describing_function(1e9) - 1.0).abs() < 1e-8);
    }

    /// The describing function is the first Fourier coefficient of f(A sin θ): check by
    /// quadrature (2000-point midpoint rule on a piecewise-smooth integrand: error ~1e-6).
    #[test]
    fn describing_function_is_first_harmonic_gain() {
        for ratio in [1.2, 2.5, 7.0] {
            let n = 20000;
            let mut sum = 0.0;
            for j in 0..n {
                let th = (j as f64 + 0.5) * std::f64::consts::TAU / n as f64;
                sum += restoring_moment(1.0, 1.0, ratio * th.sin()) * th.sin();
            }
            let gain = sum * (std::f64::consts::TAU / n as f64) / std::f64::consts::PI / ratio;
            assert!((gain - describing_function(ratio)).abs() < 1e-6, "{ratio}");
        }
    }
}
