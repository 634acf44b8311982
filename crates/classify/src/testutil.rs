//! Test-only helpers: fixed-step RK4, reference systems, seeded noise.

use crate::lyapunov::Flow;
use crate::rng::SplitMix64;

/// Uniform grid from `t0` to `t1` (inclusive within rounding) with step `dt`.
pub fn uniform_grid(t0: f64, t1: f64, dt: f64) -> Vec<f64> {
    let n = ((t1 - t0) / dt).round() as usize;
    (0..=n).map(|i| t0 + i as f64 * dt).collect()
}

/// Add seeded Gaussian noise of standard deviation `sigma`.
pub fn add_noise(y: &mut [f64], sigma: f64, seed: u64) {
    let mut r = SplitMix64::new(seed);
    for v in y.iter_mut() {
        *v += sigma * r.normal();
    }
}

/// A vector field ẋ = f(t, x).
pub trait Field {
    fn dim(&self) -> usize;
    fn f(&self, t: f64, x: &[f64], dx: &mut [f64]);
}

/// One classical RK4 step.
pub fn rk4_step<F: Field>(sys: &F, t: f64, x: &mut [f64], h: f64) {
    let n = x.len();
    let mut k1 = vec![0.0; n];
    let mut k2 = vec![0.0; n];
    let mut k3 = vec![0.0; n];
    let mut k4 = vec![0.0; n];
    let mut tmp = vec![0.0; n];
    sys.f(t, x, &mut k1);
    for i in 0..n {
        tmp[i] = x[i] + 0.5 * h * k1[i];
    }
    sys.f(t + 0.5 * h, &tmp, &mut k2);
    for i in 0..n {
        tmp[i] = x[i] + 0.5 * h * k2[i];
    }
    sys.f(t + 0.5 * h, &tmp, &mut k3);
    for i in 0..n {
        tmp[i] = x[i] + h * k3[i];
    }
    sys.f(t + h, &tmp, &mut k4);
    for i in 0..n {
        x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
}

/// Integrate from t = 0 with step `h` for `steps` steps, recording component `comp`
/// every `every` steps (including t = 0). Returns (t, y, final state).
pub fn integrate<F: Field>(
    sys: &F,
    x0: &[f64],
    h: f64,
    steps: usize,
    every: usize,
    comp: usize,
) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut x = x0.to_vec();
    let mut ts = vec![0.0];
    let mut ys = vec![x[comp]];
    for s in 0..steps {
        let t = s as f64 * h;
        rk4_step(sys, t, &mut x, h);
        if (s + 1) % every == 0 {
            ts.push((s + 1) as f64 * h);
            ys.push(x[comp]);
        }
    }
    (ts, ys, x)
}

/// Adapter: any [`Field`] integrated by RK4 is a [`Flow`].
pub struct Rk4Flow<F: Field>(pub F);

impl<F: Field> Flow for Rk4Flow<F> {
    fn dim(&self) -> usize {
        self.0.dim()
    }
    fn advance(&mut self, t: f64, state: &mut [f64], dt: f64) {
        rk4_step(&self.0, t, state, dt);
    }
}

pub struct Lorenz;
impl Field for Lorenz {
    fn dim(&self) -> usize {
        3
    }
    fn f(&self, _t: f64, x: &[f64], dx: &mut [f64]) {
        let (s, r, b) = (10.0, 28.0, 8.0 / 3.0);
        dx[0] = s * (x[1] - x[0]);
        dx[1] = x[0] * (r - x[2]) - x[1];
        dx[2] = x[0] * x[1] - b * x[2];
    }
}

/// Van der Pol ẍ − μ(1 − x²)ẋ + x = 0.
pub struct VanDerPol(pub f64);
impl Field for VanDerPol {
    fn dim(&self) -> usize {
        2
    }
    fn f(&self, _t: f64, x: &[f64], dx: &mut [f64]) {
        dx[0] = x[1];
        dx[1] = self.0 * (1.0 - x[0] * x[0]) * x[1] - x[0];
    }
}

/// Linear oscillator ẍ + 2ζωẋ + ω²(x − x_eq) = 0.
pub struct Linear {
    pub zeta: f64,
    pub omega: f64,
    pub x_eq: f64,
}
impl Field for Linear {
    fn dim(&self) -> usize {
        2
    }
    fn f(&self, _t: f64, x: &[f64], dx: &mut [f64]) {
        dx[0] = x[1];
        dx[1] = -2.0 * self.zeta * self.omega * x[1] - self.omega * self.omega * (x[0] - self.x_eq);
    }
}

/// Forced Duffing ẍ + δẋ + αx + βx³ = γ cos ωt.
pub struct Duffing {
    pub delta: f64,
    pub alpha: f64,
    pub beta: f64,
    pub gamma: f64,
    pub omega: f64,
}
impl Field for Duffing {
    fn dim(&self) -> usize {
        2
    }
    fn f(&self, t: f64, x: &[f64], dx: &mut [f64]) {
        dx[0] = x[1];
        dx[1] = self.gamma * (self.omega * t).cos()
            - self.delta * x[1]
            - self.alpha * x[0]
            - self.beta * x[0].powi(3);
    }
}
