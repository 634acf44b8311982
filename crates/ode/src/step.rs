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
    ///
    /// At θ = 0 and θ = 1 the step's own end points are returned exactly.
    pub fn state_at(&self, theta: f64) -> SVector<f64, N> {
        if theta == 0.0 {
            return self.x0;
        }
        if theta == 1.0 {
            return self.x1;
        }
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

    /// Time derivative of the interpolant at `t0 + θh` (exactly `k1`, `k9` at θ = 0, 1).
    pub fn derivative_at(&self, theta: f64) -> SVector<f64, N> {
        if theta == 0.0 {
            return self.k[0];
        }
        if theta == 1.0 {
            return self.k[8];
        }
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

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use nalgebra::{Matrix4, Vector2, Vector4};

    /// Damped 2-DOF oscillator: M = I, K = [[2,-1],[-1,2]], C = 0.05 K; ẋ = A x.
    pub(crate) fn a_matrix() -> Matrix4<f64> {
        let (k11, k12, c) = (2.0, -1.0, 0.05);
        Matrix4::new(
            0.0,
            0.0,
            1.0,
            0.0, //
            0.0,
            0.0,
            0.0,
            1.0, //
            -k11,
            -k12,
            -c * k11,
            -c * k12, //
            -k12,
            -k11,
            -c * k12,
            -c * k11,
        )
    }

    fn x0() -> Vector4<f64> {
        Vector4::new(1.0, 0.0, 0.0, 0.5)
    }

    /// Nonlinear test problem with exact solution (Hopf normal form):
    /// ẋ = −y + x(1 − r²), ẏ = x + y(1 − r²); r(t) = (1 + (1/r0² − 1) e^{−2t})^{−1/2},
    /// phase φ(t) = φ0 + t.
    fn hopf(_t: f64, z: &Vector2<f64>) -> Vector2<f64> {
        let q = 1.0 - z.norm_squared();
        Vector2::new(-z[1] + z[0] * q, z[0] + z[1] * q)
    }

    fn hopf_exact(t: f64) -> Vector2<f64> {
        // z(0) = (0.5, 0): r0 = 0.5, φ0 = 0.
        let r = 1.0 / (1.0 + 3.0 * (-2.0 * t).exp()).sqrt();
        Vector2::new(r * t.cos(), r * t.sin())
    }

    /// Fixed-step integration over `[0, t]` with `n` steps of `f` from `z0`; returns the
    /// final state.
    fn fixed<const N: usize, F>(f: F, z0: SVector<f64, N>, n: usize, t: f64) -> SVector<f64, N>
    where
        F: Fn(f64, &SVector<f64, N>) -> SVector<f64, N> + Copy,
    {
        let h = t / n as f64;
        let mut x = z0;
        let mut k1 = f(0.0, &x);
        for i in 0..n {
            let s = rk_step(f, i as f64 * h, &x, &k1, h);
            x = s.x1;
            k1 = s.k[8];
        }
        x
    }

    fn slope(hs: &[f64], es: &[f64]) -> Vec<f64> {
        hs.windows(2)
            .zip(es.windows(2))
            .map(|(h, e)| (e[0] / e[1]).ln() / (h[0] / h[1]).ln())
            .collect()
    }

    #[test]
    fn fixed_step_global_order_is_six() {
        // Nonlinear problem, t = 5, h = 5/n for n = 10..80 (errors 1e-5 … 2e-12, above the
        // rounding floor). This pair's principal (order-7 tree) error coefficients are tiny
        // (≤ 1e-6, exact check), so at every h measurable in f64 the h⁷, h⁸ terms still
        // contribute and the slope *decreases towards* 6 (observed 7.7, 7.5, 6.9). We assert
        // 5.7 < slope < 8, a decreasing trend, and the last slope < 7.2; the clean 6 ± 0.3
        // is asserted on the quadrature problem below.
        let ns = [10usize, 20, 40, 80];
        let hs: Vec<f64> = ns.iter().map(|&n| 5.0 / n as f64).collect();
        let z0 = Vector2::new(0.5, 0.0);
        let es: Vec<f64> = ns
            .iter()
            .map(|&n| (fixed(hopf, z0, n, 5.0) - hopf_exact(5.0)).amax())
            .collect();
        let p = slope(&hs, &es);
        eprintln!("hopf fixed-step errors {es:?}, observed orders {p:?}");
        assert!(p.iter().all(|&pi| pi > 5.7 && pi < 8.0), "orders {p:?}");
        assert!(
            p.windows(2).all(|w| w[1] < w[0]) && p[2] < 7.2,
            "orders {p:?}"
        );
    }

    #[test]
    fn fixed_step_order_six_on_isolated_error_term() {
        // ẏ = 7 t⁶ (y = t⁷): every condition except Σ b c⁶ = 1/7 is irrelevant or exact, so
        // the global error is exactly T·h⁶·7!/6!·(Σ b c⁶ − 1/7) with Σ b c⁶ − 1/7 = −8.1e-7:
        // slope 6 up to rounding; brief: 6 ± 0.3.
        let f = |t: f64, _y: &SVector<f64, 1>| SVector::<f64, 1>::new(7.0 * t.powi(6));
        // T = 1 (y = 1, rounding ~1e-16), n = 1..8: errors 1e-7 … 1e-12.
        let ns = [1usize, 2, 4, 8];
        let hs: Vec<f64> = ns.iter().map(|&n| 1.0 / n as f64).collect();
        let es: Vec<f64> = ns
            .iter()
            .map(|&n| (fixed(f, SVector::<f64, 1>::zeros(), n, 1.0)[0] - 1.0).abs())
            .collect();
        let p = slope(&hs, &es);
        eprintln!("quadrature t^6 errors {es:?}, observed orders {p:?}");
        for &pi in &p {
            assert!((pi - 6.0).abs() < 0.3, "orders {p:?}");
        }
    }

    #[test]
    fn fixed_step_linear_system_converges_at_least_sixth_order() {
        // On linear problems only the "tall" trees matter; for this pair b·A⁶·1 = (1 −
        // 0.0018)/7! (exact rational check), so the h⁶ error term is ~500x smaller than
        // usual and the observed slope at practical h is pre-asymptotic (measured 7.11, 6.98
        // for n = 20 → 40 → 80). Against the matrix exponential we assert what the nonlinear
        // problem above asserts: 5.7 < slope < 8, decreasing towards 6, the last < 7.2.
        let a = a_matrix();
        let f = move |_t: f64, x: &Vector4<f64>| a * x;
        let ns = [20usize, 40, 80];
        let hs: Vec<f64> = ns.iter().map(|&n| 10.0 / n as f64).collect();
        let exact = (a * 10.0).exp() * x0();
        let es: Vec<f64> = ns
            .iter()
            .map(|&n| (fixed(f, x0(), n, 10.0) - exact).amax())
            .collect();
        let p = slope(&hs, &es);
        eprintln!("linear fixed-step errors {es:?}, observed orders {p:?}");
        assert!(p.iter().all(|&pi| pi > 5.7 && pi < 8.0), "orders {p:?}");
        assert!(
            p.windows(2).all(|w| w[1] < w[0]) && p[p.len() - 1] < 7.2,
            "orders {p:?}"
        );
    }

    #[test]
    fn dense_output_local_order_is_seven() {
        // One step of size h from the exact state at t = 0.3 of the nonlinear problem; the
        // 6th-order continuous extension has local error O(h^7) at every interior θ.
        // Max over θ ∈ {0.1, …, 0.9}; h = 0.4 … 0.05. As for the step, the leading
        // coefficients are small and the slope decreases towards 7 (observed 8.2, 8.1, 7.7):
        // we assert 6.7 < slope < 8.6 with a decreasing trend.
        let t0 = 0.3;
        let z0 = hopf_exact(t0);
        let hs = [0.4, 0.2, 0.1, 0.05];
        let mut es = Vec::new();
        for &h in &hs {
            let mut s = rk_step(hopf, t0, &z0, &hopf(t0, &z0), h);
            s.extend_dense(hopf);
            let mut e = 0.0f64;
            for j in 1..10 {
                let th = j as f64 / 10.0;
                e = e.max((s.state_at(th) - hopf_exact(t0 + th * h)).amax());
            }
            es.push(e);
        }
        let p = slope(&hs, &es);
        eprintln!("dense local errors {es:?}, observed orders {p:?}");
        assert!(p.iter().all(|&pi| pi > 6.7 && pi < 8.6), "orders {p:?}");
        assert!(p.windows(2).all(|w| w[1] < w[0]), "orders {p:?}");
        // Isolated term: ẏ = 7t⁶ has interpolant error h⁷·7·(Σ b_i(θ) c_i⁶ − θ⁷/7) exactly;
        // local slope 7 ± 0.3.
        let f = |t: f64, _y: &SVector<f64, 1>| SVector::<f64, 1>::new(7.0 * t.powi(6));
        let mut eq = Vec::new();
        for &h in &hs {
            let y0 = SVector::<f64, 1>::zeros();
            let mut s = rk_step(f, 0.0, &y0, &f(0.0, &y0), h);
            s.extend_dense(f);
            let th: f64 = 0.5;
            eq.push((s.state_at(th)[0] - (th * h).powi(7)).abs());
        }
        let pq = slope(&hs, &eq);
        eprintln!("dense quadrature errors {eq:?}, observed orders {pq:?}");
        for &pi in &pq {
            assert!((pi - 7.0).abs() < 0.3, "orders {pq:?}");
        }
        // The cubic Hermite fallback (no extra stages) is far less accurate.
        let s = rk_step(hopf, t0, &z0, &hopf(t0, &z0), 0.1);
        let herm = (s.state_at(0.5) - hopf_exact(t0 + 0.05)).amax();
        assert!(herm > 1e3 * es[2], "hermite {herm:e} vs dense {:e}", es[2]);
    }

    #[test]
    fn dense_output_reproduces_step_end_and_derivative() {
        let a = a_matrix();
        let f = |_t: f64, x: &Vector4<f64>| a * x;
        let mut s = rk_step(f, 0.0, &x0(), &f(0.0, &x0()), 0.3);
        s.extend_dense(f);
        // The polynomial itself (evaluated just inside the ends) joins the end points to the
        // rounding of its weights (b_i(1) − b_i ≈ 1e-12 for coefficients up to 1e5).
        let d1 = (s.state_at(1.0 - 1e-15) - s.x1).amax();
        let d0 = (s.state_at(1e-15) - s.x0).amax();
        eprintln!("|x(θ→1) − x1| = {d1:e}, |x(θ→0) − x0| = {d0:e}");
        assert!(d1 < 1e-11 && d0 < 1e-11);
        assert!((s.derivative_at(1e-15) - s.k[0]).amax() < 1e-9);
        assert!((s.derivative_at(1.0 - 1e-15) - s.k[8]).amax() < 1e-9);
    }
}
