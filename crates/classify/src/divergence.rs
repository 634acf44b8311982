//! Largest Lyapunov exponent from a scalar series: divergence of nearest neighbours in
//! the delay embedding (Rosenstein, Collins & De Luca 1993; Kantz 1994), fitted on the
//! linear part of the divergence curve.
//!
//! For reference points i spread over the embedded series, the nearest neighbour j with
//! |i − j| > w (Theiler window) is found with a k-d tree; S(k) = ⟨ln ‖X_{i+k} − X_{j+k}‖⟩
//! over the pairs. For chaos S(k) rises linearly with slope λ·Δt until it saturates at
//! the attractor's size. The linear region is the longest window [a, b] before
//! saturation on which a straight line fits with an RMS residual ≤ [`LINEARITY`] of its
//! rise and the rise is ≥ [`MIN_RISE`] (at least a factor e of growth); without such a
//! window the estimate is declined, with the reason.

use serde::{Deserialize, Serialize};

use crate::embedding::{Embedded, Neighbours, Prepared};

/// Reference points whose neighbours are followed.
pub const REFERENCES: usize = 4000;
/// Largest RMS residual of the fitted line as a fraction of its rise.
pub const LINEARITY: f64 = 0.01;
/// Smallest rise of ln-divergence over the fitted window (a factor e).
pub const MIN_RISE: f64 = 1.0;

/// Largest Lyapunov exponent from the data, with the quality of its fit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DataLyapunov {
    /// Slope of the fitted line, per time unit; `None` when declined.
    pub exponent: Option<f64>,
    /// Why the estimate was declined (or "linear region found").
    pub note: String,
    /// Fit window start and end, in time units after the neighbours' start.
    pub fit_start: f64,
    /// See `fit_start`.
    pub fit_end: f64,
    /// R² of the line on the window.
    pub r_squared: f64,
    /// Rise of ⟨ln d⟩ over the window.
    pub rise: f64,
    /// Neighbour pairs followed.
    pub pairs: usize,
}

impl DataLyapunov {
    /// A declined estimate with its reason.
    pub fn declined(note: impl Into<String>, pairs: usize) -> Self {
        Self {
            exponent: None,
            note: note.into(),
            fit_start: 0.0,
            fit_end: 0.0,
            r_squared: 0.0,
            rise: 0.0,
            pairs,
        }
    }
}

/// Line fit on y[a..=b] (x = index): (slope, intercept, rms residual, r²).
fn fit(y: &[f64], a: usize, b: usize) -> (f64, f64, f64, f64) {
    let n = (b - a + 1) as f64;
    let (mut sx, mut sy, mut sxx, mut sxy) = (0.0, 0.0, 0.0, 0.0);
    for (k, &v) in y.iter().enumerate().take(b + 1).skip(a) {
        let x = k as f64;
        sx += x;
        sy += v;
        sxx += x * x;
        sxy += x * v;
    }
    let den = n * sxx - sx * sx;
    let slope = (n * sxy - sx * sy) / den;
    let icpt = (sy - slope * sx) / n;
    let my = sy / n;
    let (mut ss_res, mut ss_tot) = (0.0, 0.0);
    for (k, &v) in y.iter().enumerate().take(b + 1).skip(a) {
        let r = v - (icpt + slope * k as f64);
        ss_res += r * r;
        ss_tot += (v - my) * (v - my);
    }
    let r2 = if ss_tot > 0.0 {
        1.0 - ss_res / ss_tot
    } else {
        0.0
    };
    (slope, icpt, (ss_res / n).sqrt(), r2)
}

/// The mean log-divergence curve S(k), k = 0..=k_max, and the number of pairs.
pub(crate) fn divergence_curve(p: &Prepared, k_max: usize) -> (Vec<f64>, usize) {
    let e = &p.embedding;
    let (m, tau, w) = (e.dimension, e.delay_samples, e.theiler_window);
    let count = p.z.len().saturating_sub((m - 1) * tau);
    if count <= k_max + 2 * w + 2 {
        return (Vec::new(), 0);
    }
    let emb = Embedded::new(&p.z, m, tau, count);
    let usable = count - k_max;
    let nb = Neighbours::new(&emb, usable);
    let refs = REFERENCES.min(usable);
    let mut sum = vec![0.0; k_max + 1];
    let mut cnt = vec![0usize; k_max + 1];
    let mut pairs = 0;
    for r in 0..refs {
        let i = r * usable / refs;
        let Some(&(d0, j)) = nb.nearest(i, w, 1, false).first() else {
            continue;
        };
        if d0 <= 0.0 {
            continue;
        }
        pairs += 1;
        for k in 0..=k_max {
            let d: f64 = emb
                .point(i + k)
                .iter()
                .zip(emb.point(j + k))
                .map(|(a, b)| (a - b) * (a - b))
                .sum::<f64>()
                .sqrt();
            if d > 0.0 {
                sum[k] += d.ln();
                cnt[k] += 1;
            }
        }
    }
    let curve = sum
        .iter()
        .zip(&cnt)
        .map(|(s, &c)| if c > 0 { s / c as f64 } else { f64::NAN })
        .collect();
    (curve, pairs)
}

/// Fit the linear region of S(k) (sample step `dt`).
pub(crate) fn fit_linear_region(s: &[f64], dt: f64, min_len: usize, pairs: usize) -> DataLyapunov {
    let declined = |note: String| DataLyapunov::declined(note, pairs);
    if s.len() < min_len + 2 || s.iter().any(|v| !v.is_finite()) || pairs < 50 {
        return declined(format!(
            "declined: too few neighbour pairs ({pairs}) or too short a divergence curve"
        ));
    }
    // Saturation: the first k where S reaches 95 % of its rise to the plateau (the mean
    // of the last quarter); the linear region lies before it.
    let n = s.len();
    let plateau = s[3 * n / 4..].iter().sum::<f64>() / (n - 3 * n / 4) as f64;
    let total = plateau - s[0];
    if total < MIN_RISE {
        return declined(format!(
            "declined: no linear region (ln-divergence rises by only {total:.2} before saturating, need >= {MIN_RISE})"
        ));
    }
    let k_sat = s
        .iter()
        .position(|&v| v >= s[0] + 0.95 * total)
        .unwrap_or(n - 1)
        .max(min_len);
    let mut best: Option<(usize, usize, f64, f64, f64)> = None;
    let step = (k_sat / 60).max(1);
    let mut a = 0;
    while a + min_len <= k_sat {
        let mut b = k_sat;
        while b >= a + min_len {
            let len = b - a;
            if best.is_some_and(|bb| bb.1 - bb.0 >= len) {
                break;
            }
            let (slope, _, rms, r2) = fit(s, a, b);
            let rise = slope * len as f64;
            if rise >= MIN_RISE && rms <= LINEARITY * rise {
                best = Some((a, b, slope, r2, rise));
                break;
            }
            b -= step.min(b - a - min_len).max(1);
        }
        a += step;
    }
    match best {
        Some((a, b, slope, r2, rise)) => DataLyapunov {
            exponent: Some(slope / dt),
            note: format!(
                "linear region t in [{:.4}, {:.4}], R^2 {r2:.4}, rise {rise:.2}",
                a as f64 * dt,
                b as f64 * dt
            ),
            fit_start: a as f64 * dt,
            fit_end: b as f64 * dt,
            r_squared: r2,
            rise,
            pairs,
        },
        None => declined(format!(
            "declined: no linear region (no window of >= {min_len} steps rising >= {MIN_RISE} with RMS residual <= {LINEARITY} of its rise)"
        )),
    }
}

/// Largest Lyapunov exponent of the prepared series (per time unit).
pub(crate) fn data_lyapunov(p: &Prepared) -> DataLyapunov {
    let w = p.embedding.theiler_window;
    // Follow the neighbours over 20 mean periods (Rössler needs ~10 to saturate), at
    // least 40 steps (maps), at most a quarter of the series.
    let k_max = (20 * w).max(40).min(p.z.len() / 4);
    let (s, pairs) = divergence_curve(p, k_max);
    let min_len = (w / 2).max(4);
    fit_linear_region(&s, p.embedding.dt, min_len, pairs)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_fit_recovers_slope_and_declines_a_plateau() {
        // An exact line 0.1 k for k ≤ 50 then flat: the fit finds slope 0.1 (exact data,
        // rounding only) on a window ending at the knee.
        let s: Vec<f64> = (0..200).map(|k| 0.1 * (k.min(50) as f64)).collect();
        let f = fit_linear_region(&s, 0.5, 4, 100);
        let l = f.exponent.unwrap();
        assert!((l - 0.2).abs() < 1e-9, "{f:?}");
        assert!(f.fit_end <= 25.0 + 1e-9);
        let flat = vec![1.0; 200];
        assert!(fit_linear_region(&flat, 1.0, 4, 100).exponent.is_none());
    }
}
