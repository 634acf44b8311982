//! Options, error norm, PI step-size controller and initial step selection.

use nalgebra::SVector;

use crate::error::OdeError;

/// Integrator options. Build with [`Options::default`] or [`Options::new`], adjust fields or
/// use the `with_*` methods; every integration calls [`Options::validate`] first.
///
/// Step-size control is the PI controller of Gustafsson (as in Hairer & Wanner's DOPRI5):
/// `h_new = h · clamp(safety · err^(-beta1) · err_prev^(beta2), fac_min, fac_max)` where
/// `err` is the RMS error norm of the 5th-order embedded estimate scaled by
/// `atol + rtol·max(|x_n|, |x_{n+1}|)`. Defaults: `beta1 = 0.7/6`, `beta2 = 0.4/6`
/// (exponent order 6 = embedded order + 1), `safety = 0.9`, `fac_min = 0.2`, `fac_max = 10`;
/// after a rejection the step is not allowed to grow.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Relative tolerance (default 1e-8).
    pub rtol: f64,
    /// Absolute tolerance (default 1e-10).
    pub atol: f64,
    /// Initial step; `None` selects it with Hairer's algorithm (default `None`).
    pub h_init: Option<f64>,
    /// Largest step (default `f64::INFINITY`).
    pub max_step: f64,
    /// Smallest step before [`OdeError::StepSizeUnderflow`] (default 0: only the
    /// floating-point resolution `16 ε |t|` applies).
    pub min_step: f64,
    /// Maximum number of step attempts, accepted plus rejected (default 10 000 000).
    pub max_steps: usize,
    /// Safety factor (default 0.9).
    pub safety: f64,
    /// Smallest step-size ratio (default 0.2).
    pub fac_min: f64,
    /// Largest step-size ratio (default 10).
    pub fac_max: f64,
    /// Proportional exponent (default 0.7/6).
    pub beta1: f64,
    /// Integral (previous error) exponent (default 0.4/6).
    pub beta2: f64,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            rtol: 1e-8,
            atol: 1e-10,
            h_init: None,
            max_step: f64::INFINITY,
            min_step: 0.0,
            max_steps: 10_000_000,
            safety: 0.9,
            fac_min: 0.2,
            fac_max: 10.0,
            beta1: 0.7 / 6.0,
            beta2: 0.4 / 6.0,
        }
    }
}

impl Options {
    /// Default options with the given tolerances, validated.
    pub fn new(rtol: f64, atol: f64) -> Result<Self, OdeError> {
        let o = Self {
            rtol,
            atol,
            ..Self::default()
        };
        o.validate()?;
        Ok(o)
    }

    /// Set the maximum step.
    pub fn with_max_step(mut self, h: f64) -> Self {
        self.max_step = h;
        self
    }

    /// Set the minimum step.
    pub fn with_min_step(mut self, h: f64) -> Self {
        self.min_step = h;
        self
    }

    /// Set the initial step.
    pub fn with_h_init(mut self, h: f64) -> Self {
        self.h_init = Some(h);
        self
    }

    /// Set the maximum number of step attempts.
    pub fn with_max_steps(mut self, n: usize) -> Self {
        self.max_steps = n;
        self
    }

    /// Check ranges: `rtol ≥ 100 ε` (1e-14 is the practical floor) and finite, `atol ≥ 0`,
    /// positive max step, `0 ≤ min_step < max_step`, controller constants in range.
    pub fn validate(&self) -> Result<(), OdeError> {
        let bad = |m| Err(OdeError::InvalidOptions(m));
        if !(self.rtol.is_finite() && self.rtol >= 100.0 * f64::EPSILON) {
            return bad("rtol must be finite and >= 100 * f64::EPSILON");
        }
        if !(self.atol.is_finite() && self.atol >= 0.0) {
            return bad("atol must be finite and >= 0");
        }
        if self.max_step.is_nan() || self.max_step <= 0.0 {
            return bad("max_step must be > 0");
        }
        if !(self.min_step >= 0.0 && self.min_step < self.max_step) {
            return bad("min_step must satisfy 0 <= min_step < max_step");
        }
        if let Some(h) = self.h_init {
            if !(h.is_finite() && h > 0.0) {
                return bad("h_init must be finite and > 0");
            }
        }
        if self.max_steps == 0 {
            return bad("max_steps must be > 0");
        }
        if !(self.safety > 0.0 && self.safety <= 1.0) {
            return bad("safety must be in (0, 1]");
        }
        if !(self.fac_min > 0.0 && self.fac_min < 1.0 && self.fac_max > 1.0) {
            return bad("need 0 < fac_min < 1 < fac_max");
        }
        if !(self.beta1 > 0.0 && self.beta2 >= 0.0 && self.beta2 < self.beta1) {
            return bad("need beta1 > 0 and 0 <= beta2 < beta1");
        }
        Ok(())
    }

    /// RMS norm of `err` scaled by `atol + rtol·max(|x0|, |x1|)` (Hairer's norm).
    pub fn error_norm<const N: usize>(
        &self,
        err: &SVector<f64, N>,
        x0: &SVector<f64, N>,
        x1: &SVector<f64, N>,
    ) -> f64 {
        let mut s = 0.0;
        for i in 0..N {
            let sc = self.atol + self.rtol * x0[i].abs().max(x1[i].abs());
            let r = err[i] / sc;
            s += r * r;
        }
        (s / N.max(1) as f64).sqrt()
    }
}

/// PI step-size controller state (previous accepted error).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Controller {
    err_prev: f64,
}

impl Controller {
    pub(crate) fn new() -> Self {
        Self { err_prev: 1e-4 }
    }

    /// Step-size ratio for an error norm `err`; `accepted` iff `err <= 1`.
    pub(crate) fn ratio(&mut self, o: &Options, err: f64, after_reject: bool) -> (bool, f64) {
        if !err.is_finite() {
            return (false, o.fac_min);
        }
        if err <= 1.0 {
            let e = err.max(1e-10);
            let mut fac = o.safety * e.powf(-o.beta1) * self.err_prev.powf(o.beta2);
            fac = fac.clamp(o.fac_min, o.fac_max);
            if after_reject {
                fac = fac.min(1.0);
            }
            self.err_prev = err.max(1e-4);
            (true, fac)
        } else {
            // Rejection: pure I-control with the proportional exponent of order 6.
            let fac = (o.safety * err.powf(-1.0 / 6.0)).clamp(o.fac_min, 1.0);
            (false, fac)
        }
    }
}

/// Hairer's initial step (HNW I, II.4) for a method of order `p`, given `f0 = f(t0, x0)` and
/// a closure evaluating the field at `(t0 + h0, x0 + h0 f0)`.
pub(crate) fn initial_step<const N: usize, F>(
    o: &Options,
    t0: f64,
    x0: &SVector<f64, N>,
    f0: &SVector<f64, N>,
    p: u32,
    span: f64,
    mut f: F,
) -> f64
where
    F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
{
    // All norms are scaled by atol + rtol |x0|.
    let scale_x = |v: &SVector<f64, N>| o.error_norm(v, x0, x0);
    let d0 = scale_x(x0);
    let d1 = scale_x(f0);
    let mut h0 = if d0 < 1e-5 || d1 < 1e-5 {
        1e-6
    } else {
        0.01 * d0 / d1
    };
    h0 = h0.min(span).min(o.max_step);
    let x1 = x0 + f0 * h0;
    let f1 = f(t0 + h0, &x1);
    let d2 = scale_x(&(f1 - f0)) / h0;
    let dm = d1.max(d2);
    let h1 = if dm <= 1e-15 {
        (h0 * 1e-3).max(1e-6)
    } else {
        (0.01 / dm).powf(1.0 / (p as f64 + 1.0))
    };
    (100.0 * h0).min(h1).min(span).min(o.max_step)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn validation_rejects_bad_options() {
        assert!(Options::new(1e-8, 1e-10).is_ok());
        assert!(Options::new(0.0, 1e-10).is_err());
        assert!(Options::new(1e-8, -1.0).is_err());
        assert!(Options::new(f64::NAN, 1e-10).is_err());
        assert!(Options::default().with_max_step(0.0).validate().is_err());
        assert!(Options::default().with_h_init(-1.0).validate().is_err());
        assert!(Options::default()
            .with_max_step(1.0)
            .with_min_step(2.0)
            .validate()
            .is_err());
    }

    #[test]
    fn controller_shrinks_on_reject_and_grows_on_small_error() {
        let o = Options::default();
        let mut c = Controller::new();
        let (acc, f) = c.ratio(&o, 10.0, false);
        assert!(!acc && f < 1.0);
        let (acc, f) = c.ratio(&o, 1e-6, false);
        assert!(acc && f > 1.0);
        let (acc, f) = c.ratio(&o, 1e-6, true);
        assert!(acc && f <= 1.0);
        let (acc, _) = c.ratio(&o, f64::NAN, false);
        assert!(!acc);
    }
}
