//! Envelope growth or decay: least-squares fit of ln(amplitude) against time, where the
//! amplitude of each half cycle is half the difference between consecutive extrema.

use serde::{Deserialize, Serialize};

use crate::poincare::Section;

/// Exponential fit of the oscillation envelope.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Envelope {
    /// Fitted exponential rate σ of the amplitude A(t) ∝ e^{σt} (per time unit).
    pub growth_rate: f64,
    /// σ × (time span of the fit): the fitted change of ln A over the record.
    pub log_change: f64,
    /// Coefficient of determination of the fit (1 = perfectly exponential).
    pub r_squared: f64,
    /// Number of half-cycle amplitudes used.
    pub points: usize,
}

/// Half-cycle amplitudes (t, |y_max − y_min|/2) from alternating consecutive extrema.
pub fn half_cycle_amplitudes(section: &Section) -> Vec<(f64, f64)> {
    let m = section.merged();
    m.windows(2)
        .filter(|w| w[0].1 != w[1].1)
        .map(|w| {
            (
                0.5 * (w[0].0.t + w[1].0.t),
                0.5 * (w[0].0.y - w[1].0.y).abs(),
            )
        })
        .filter(|&(_, a)| a > 0.0)
        .collect()
}

/// Fit ln A = a + σ t to the half-cycle amplitudes; `None` with fewer than 4 of them.
pub fn envelope(section: &Section) -> Option<Envelope> {
    let amps = half_cycle_amplitudes(section);
    let n = amps.len();
    if n < 4 {
        return None;
    }
    let nf = n as f64;
    let mt = amps.iter().map(|a| a.0).sum::<f64>() / nf;
    let ml = amps.iter().map(|a| a.1.ln()).sum::<f64>() / nf;
    let (mut stt, mut stl, mut sll) = (0.0, 0.0, 0.0);
    for &(t, a) in &amps {
        let (dt, dl) = (t - mt, a.ln() - ml);
        stt += dt * dt;
        stl += dt * dl;
        sll += dl * dl;
    }
    if stt <= 0.0 {
        return None;
    }
    let growth_rate = stl / stt;
    let r_squared = if sll > 0.0 {
        stl * stl / (stt * sll)
    } else {
        1.0
    };
    Some(Envelope {
        growth_rate,
        log_change: growth_rate * (amps[n - 1].0 - amps[0].0),
        r_squared,
        points: n,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testutil::uniform_grid;

    #[test]
    fn exponential_envelope_rate() {
        // y = e^{σt} sin(2t); extrema of this product sit slightly off the sine's, but the
        // envelope ratio between consecutive half-cycles is exactly e^{σπ/2}: σ is exact
        // up to interpolation error (< 1e-3 relative).
        for sigma in [-0.05, 0.03] {
            let t = uniform_grid(0.0, 60.0, 0.01);
            let y: Vec<f64> = t
                .iter()
                .map(|&t| (sigma * t).exp() * (2.0 * t).sin())
                .collect();
            let s = Section::from_samples(&t, &y, 0.02).unwrap();
            let e = envelope(&s).unwrap();
            assert!(
                (e.growth_rate - sigma).abs() < 1e-3 * sigma.abs().max(0.01),
                "{e:?}"
            );
            assert!(e.r_squared > 0.999);
        }
    }
}
