//! Power spectrum (Hann window, rustfft) and spectral features: dominant frequency,
//! harmonic structure, incommensurate lines and broadband fraction.

use rustfft::num_complex::Complex;
use serde::{Deserialize, Serialize};

use crate::error::{require, validate_signal, ClassifyError};

/// One-sided power spectrum of a mean-free, Hann-windowed signal.
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrum {
    /// Bin spacing in cycles per time unit (Hz if `t` is in seconds).
    pub df: f64,
    /// Power in bins 0..=N/2 (bin k is frequency k·df).
    pub power: Vec<f64>,
}

/// Resample `y(t)` onto a uniform grid with as many samples as the input (linear
/// interpolation); returns the grid step and the values. A grid that is already uniform
/// (relative step variation < 1e-9) is returned unchanged.
pub fn resample_uniform(t: &[f64], y: &[f64]) -> (f64, Vec<f64>) {
    let n = t.len();
    let dt = (t[n - 1] - t[0]) / (n - 1) as f64;
    let uniform = t
        .windows(2)
        .all(|w| ((w[1] - w[0]) - dt).abs() <= 1e-9 * dt);
    if uniform {
        return (dt, y.to_vec());
    }
    let mut out = Vec::with_capacity(n);
    let mut j = 0;
    for i in 0..n {
        let ti = t[0] + i as f64 * dt;
        while j + 2 < n && t[j + 1] < ti {
            j += 1;
        }
        let f = ((ti - t[j]) / (t[j + 1] - t[j])).clamp(0.0, 1.0);
        out.push(y[j] + f * (y[j + 1] - y[j]));
    }
    (dt, out)
}

impl Spectrum {
    /// Compute the spectrum of a sampled signal (non-uniform steps are resampled first).
    pub fn new(t: &[f64], y: &[f64]) -> Result<Self, ClassifyError> {
        validate_signal(t, y, 8)?;
        let (dt, u) = resample_uniform(t, y);
        let n = u.len();
        let mean = u.iter().sum::<f64>() / n as f64;
        let window = crate::fft::hann(n);
        let mut buf: Vec<Complex<f64>> = u
            .iter()
            .zip(window.iter())
            .map(|(v, w)| Complex::new((v - mean) * w, 0.0))
            .collect();
        crate::fft::forward(n).process(&mut buf);
        let power = buf[..=n / 2].iter().map(|c| c.norm_sqr()).collect();
        Ok(Self {
            df: 1.0 / (n as f64 * dt),
            power,
        })
    }
}

/// A spectral line.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SpectralPeak {
    /// Interpolated frequency (cycles per time unit).
    pub frequency: f64,
    /// Power of the peak bin relative to the strongest peak.
    pub relative_power: f64,
}

/// Settings for [`spectral_features`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpectrumOptions {
    /// Number of strongest local maxima counted as lines for the broadband fraction.
    pub n_peaks: usize,
    /// Half-width (bins) of a line: Hann main lobe is ±2 bins; we use 3.
    pub peak_halfwidth: usize,
    /// A line is "strong" if its power exceeds this fraction of the strongest one.
    pub strong_fraction: f64,
    /// Largest denominator q for a ratio f/f₀ = p/q to count as commensurate.
    pub max_denominator: usize,
}

impl Default for SpectrumOptions {
    fn default() -> Self {
        Self {
            n_peaks: 16,
            peak_halfwidth: 3,
            strong_fraction: 0.01,
            max_denominator: 8,
        }
    }
}

impl SpectrumOptions {
    /// Check every field; returns `self` unchanged when valid.
    pub fn validated(self) -> Result<Self, ClassifyError> {
        require(self.n_peaks >= 1, "n_peaks", || {
            format!("must be at least 1, got {}", self.n_peaks)
        })?;
        require(self.peak_halfwidth >= 1, "peak_halfwidth", || {
            format!("must be at least 1, got {}", self.peak_halfwidth)
        })?;
        require(
            self.strong_fraction > 0.0 && self.strong_fraction < 1.0,
            "strong_fraction",
            || format!("must be in (0, 1), got {}", self.strong_fraction),
        )?;
        require(self.max_denominator >= 1, "max_denominator", || {
            format!("must be at least 1, got {}", self.max_denominator)
        })?;
        Ok(self)
    }
}

/// Spectral features of a response.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpectralFeatures {
    /// Frequency of the strongest line (Gaussian interpolation on the log power).
    pub dominant_frequency: f64,
    /// Strong lines (power ≥ `strong_fraction` of the strongest), strongest first.
    pub strong_peaks: Vec<SpectralPeak>,
    /// Strong lines whose ratio to the dominant one is not p/q with q ≤ `max_denominator`.
    pub incommensurate: Vec<SpectralPeak>,
    /// Fraction of the (non-DC) energy outside the `n_peaks` strongest lines ± half-width.
    pub broadband_fraction: f64,
}

/// Interpolated peak position (in bins) by a parabola through the log power.
fn interpolate(p: &[f64], k: usize) -> f64 {
    if k == 0 || k + 1 >= p.len() {
        return k as f64;
    }
    let (a, b, c) = (
        p[k - 1].max(1e-300).ln(),
        p[k].max(1e-300).ln(),
        p[k + 1].max(1e-300).ln(),
    );
    let den = a - 2.0 * b + c;
    if den >= 0.0 {
        return k as f64;
    }
    k as f64 + (0.5 * (a - c) / den).clamp(-0.5, 0.5)
}

/// Extract the spectral features.
pub fn spectral_features(
    spec: &Spectrum,
    opts: &SpectrumOptions,
) -> Result<SpectralFeatures, ClassifyError> {
    let opts = opts.clone().validated()?;
    let p = &spec.power;
    let hw = opts.peak_halfwidth;
    // Bins 0..hw are the DC lobe (the mean was removed; the window leaves a little there).
    let first = hw.min(p.len().saturating_sub(1));
    let total: f64 = p[first..].iter().sum();
    // The Nyquist bin (the last) counts as a line when it exceeds its neighbour: a
    // period-2 map sampled every iteration has all its power there.
    let last = p.len().saturating_sub(1);
    let mut maxima: Vec<usize> = (first.max(1)..=last)
        .filter(|&k| p[k] > 0.0 && p[k] >= p[k - 1] && (k == last || p[k] > p[k + 1]))
        .collect();
    maxima.sort_by(|&a, &b| p[b].total_cmp(&p[a]));
    // Keep separated lines only (a weaker maximum within a stronger line's lobe is leakage).
    let mut lines: Vec<usize> = Vec::new();
    for k in maxima {
        if lines.iter().all(|&l| l.abs_diff(k) > hw) {
            lines.push(k);
            if lines.len() == opts.n_peaks {
                break;
            }
        }
    }
    if lines.is_empty() || total <= 0.0 {
        return Ok(SpectralFeatures {
            dominant_frequency: 0.0,
            strong_peaks: vec![],
            incommensurate: vec![],
            broadband_fraction: 0.0,
        });
    }
    let mut covered = vec![false; p.len()];
    for &k in &lines {
        for c in covered
            .iter_mut()
            .take((k + hw + 1).min(p.len()))
            .skip(k.saturating_sub(hw))
        {
            *c = true;
        }
    }
    let in_lines: f64 = (first..p.len()).filter(|&k| covered[k]).map(|k| p[k]).sum();
    let pmax = p[lines[0]];
    let strong_peaks: Vec<SpectralPeak> = lines
        .iter()
        .filter(|&&k| p[k] >= opts.strong_fraction * pmax)
        .map(|&k| SpectralPeak {
            frequency: interpolate(p, k) * spec.df,
            relative_power: p[k] / pmax,
        })
        .collect();
    let f0 = strong_peaks[0].frequency;
    // Interpolated line positions are good to a small fraction of a bin; allow half a bin
    // of error on each frequency in the ratio.
    let tol = 0.5 * spec.df / f0;
    let incommensurate = strong_peaks[1..]
        .iter()
        .filter(|pk| {
            let r = pk.frequency / f0;
            !(1..=opts.max_denominator).any(|q| {
                let pq = (r * q as f64).round() / q as f64;
                (r - pq).abs() <= tol * (1.0 + r)
            })
        })
        .copied()
        .collect();
    Ok(SpectralFeatures {
        dominant_frequency: f0,
        strong_peaks,
        incommensurate,
        broadband_fraction: (1.0 - in_lines / total).max(0.0),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testutil::{add_noise, uniform_grid};

    #[test]
    fn dominant_frequency_and_harmonics() {
        // 0.37 Hz plus its 3rd harmonic, 400 s at 20 Hz: df = 0.0025; interpolation is
        // good to ~0.05 bin → 1.25e-4, we check 5e-4.
        let t = uniform_grid(0.0, 400.0, 0.05);
        let y: Vec<f64> = t
            .iter()
            .map(|&t| {
                (std::f64::consts::TAU * 0.37 * t).sin()
                    + 0.3 * (std::f64::consts::TAU * 1.11 * t).sin()
            })
            .collect();
        let f = spectral_features(&Spectrum::new(&t, &y).unwrap(), &Default::default()).unwrap();
        assert!((f.dominant_frequency - 0.37).abs() < 5e-4, "{f:?}");
        assert_eq!(f.strong_peaks.len(), 2);
        assert!(f.incommensurate.is_empty());
        assert!(f.broadband_fraction < 1e-3, "{f:?}");
    }

    #[test]
    fn two_tone_is_incommensurate_and_noise_is_broadband() {
        let t = uniform_grid(0.0, 2000.0, 0.1);
        let y: Vec<f64> = t
            .iter()
            .map(|&t| t.sin() + 0.7 * (2f64.sqrt() * t).sin())
            .collect();
        let f = spectral_features(&Spectrum::new(&t, &y).unwrap(), &Default::default()).unwrap();
        assert_eq!(f.incommensurate.len(), 1, "{f:?}");
        assert!((f.incommensurate[0].frequency - 2f64.sqrt() / std::f64::consts::TAU).abs() < 1e-3);
        let mut w = vec![0.0; t.len()];
        add_noise(&mut w, 1.0, 11);
        let f = spectral_features(&Spectrum::new(&t, &w).unwrap(), &Default::default()).unwrap();
        // White noise: 16 lines × 7 bins out of 10 000 bins hold ~1-2% of the energy.
        assert!(f.broadband_fraction > 0.9, "{f:?}");
    }

    #[test]
    fn nonuniform_input_is_resampled() {
        let mut t: Vec<f64> = vec![0.0];
        for k in 1..20000 {
            t.push(t[k - 1] + if k % 2 == 0 { 0.03 } else { 0.07 });
        }
        let y: Vec<f64> = t
            .iter()
            .map(|&t| (std::f64::consts::TAU * 0.5 * t).cos())
            .collect();
        let f = spectral_features(&Spectrum::new(&t, &y).unwrap(), &Default::default()).unwrap();
        assert!((f.dominant_frequency - 0.5).abs() < 1e-3, "{f:?}");
        // Linear interpolation at ≥ 20 points per period leaves < 1% distortion energy.
        assert!(f.broadband_fraction < 0.01, "{f:?}");
    }
}
