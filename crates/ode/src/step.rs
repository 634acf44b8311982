//! One Verner 6(5) step and its dense output.

use nalgebra::SVector;

use crate::tableau::{grouped_weights, A, C, DENSE_STAGES, E, STEP_STAGES};

/// Result of one step `t0 → t0 + h`: the new state, the embedded error estimate and the
/// stages (the last three only after [`RkStep::extend_dense`]). Lives on the stack.
#[derive(Debug, Clone)]
pub struct RkStep<const N: usize> {
    /// Start time.
    pub t0: f64,
    /// Step size.
    pub h: f64,
    /// State at `t0`.
    pub x0: SVector<f64, N>,
    /// 6th-order state at `t0 + h`.
    pub x1: SVector<f64, N>,
    /// Error estimate `h Σ (b̂_i − b_i) k_i` (5th-order minus 6th-order solution).
    pub err: SVector<f64, N>,
    /// Stage derivatives `k_i = f(t0 + c_i h, Y_i)`; `k[8] = f(t0 + h, x1)` (FSAL).
    pub k: [SVector<f64, N>; DENSE_STAGES],
    /// Whether stages 10–12 (the 6th-order interpolant) have been computed.
    pub dense: bool,
}

#[inline]
fn stage_state<const N: usize>(
    x0: &SVector<f64, N>,
    h: f64,
    k: &[SVector<f64, N>; DENSE_STAGES],
    i: usize,
) -> SVector<f64, N> {
    let mut y = *x0;
    for (j, kj) in k.iter().enumerate().take(i) {
        let a = A[i][j];
        if a != 0.0 {
            y.axpy(h * a, kj, 1.0);
        }
    }
    y
}

/// Take one step of size `h` from `(t0, x0)` given `k1 = f(t0, x0)`. Performs 8 evaluations
/// of `f` (stages 2–9; stage 9 is the FSAL derivative at the new point).
pub fn rk_step<const N: usize, F>(
    mut f: F,
    t0: f64,
    x0: &SVector<f64, N>,
    k1: &SVector<f64, N>,
    h: f64,
) -> RkStep<N>
where
    F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
{
    let mut k = [SVector::<f64, N>::zeros(); DENSE_STAGES];
    k[0] = *k1;
    for i in 1..STEP_STAGES - 1 {
        let y = stage_state(x0, h, &k, i);
        k[i] = f(t0 + C[i] * h, &y);
    }
    // Row 9 of A is the 6th-order weight vector: Y_9 = x1.
    let x1 = stage_state(x0, h, &k, STEP_STAGES - 1);
    k[STEP_STAGES - 1] = f(t0 + h, &x1);
    let mut err = SVector::<f64, N>::zeros();
    for (e, kj) in E.iter().zip(k.iter()) {
        if *e != 0.0 {
            err.axpy(h * e, kj, 1.0);
        }
    }
    RkStep {
        t0,
        h,
        x0: *x0,
        x1,
        err,
        k,
        dense: false,
    }
}

impl<const N: usize> RkStep<N> {
    /// Compute stages 10–12 of the 6th-order interpolant (3 evaluations of `f`, which must be
    /// the same vector field used for the step). Idempotent.
    #[allow(clippy::needless_range_loop)]
    pub fn extend_dense<F>(&mut self, mut f: F)
    where
        F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>,
    {
        if self.dense {
            return;
        }
        for i in STEP_STAGES..DENSE_STAGES {
            let y = stage_state(&self.x0, self.h, &self.k, i);
            self.k[i] = f(self.t0 + C[i] * self.h, &y);
        }
        self.dense = true;
    }

    /// End time `t0 + h`.
    pub fn t1(&self) -> f64 {
        self.t0 + self.h
    }

    /// Interpolated state at `t0 + θh`: the 6th-order continuous extension when
    /// [`extend_dense`](Self::extend_dense) has been called, else the cubic Hermite
    /// interpolant (order 3) through `(x0, k1)` and `(x1, k9)`.
    pub fn state_at(&self, theta: f64) -> SVector<f64, N> {
        if self.dense {
            let mut x = self.x0;
            x += self.combine(theta, false) * self.h;
            x
        } else {
            let (t, h) = (theta, self.h);
            let h00 = (1.0 + 2.0 * t) * (1.0 - t) * (1.0 - t);
            let h10 = t * (1.0 - t) * (1.0 - t);
            let h01 = t * t * (3.0 - 2.0 * t);
            let h11 = t * t * (t - 1.0);
            self.x0 * h00 + self.k[0] * (h * h10) + self.x1 * h01 + self.k[8] * (h * h11)
        }
    }

    /// Time derivative of the interpolant at `t0 + θh`.
    pub fn derivative_at(&self, theta: f64) -> SVector<f64, N> {
        if self.dense {
            self.combine(theta, true)
        } else {
            let (t, h) = (theta, self.h);
            let d00 = 6.0 * t * (t - 1.0) / h;
            let d10 = (1.0 - t) * (1.0 - 3.0 * t);
            let d01 = -d00;
            let d11 = t * (3.0 * t - 2.0);
            self.x0 * d00 + self.k[0] * d10 + self.x1 * d01 + self.k[8] * d11
        }
    }

    /// `Σ b_i(θ) k_i` (or with `b_i'`), with stages 7/8 grouped (see [`crate::tableau::R78`]).
    fn combine(&self, theta: f64, derivative: bool) -> SVector<f64, N> {
        let w = grouped_weights(theta, derivative);
        let mut d = SVector::<f64, N>::zeros();
        for (i, (wi, ki)) in w.iter().zip(self.k.iter()).enumerate() {
            if *wi == 0.0 {
                continue;
            }
            if i == 6 {
                d.axpy(*wi, &(ki - self.k[7]), 1.0);
            } else {
                d.axpy(*wi, ki, 1.0);
            }
        }
        d
    }

    /// θ of time `t` within the step.
    pub fn theta(&self, t: f64) -> f64 {
        if self.h == 0.0 {
            0.0
        } else {
            (t - self.t0) / self.h
        }
    }
}
