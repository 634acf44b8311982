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

/// Rössler ẋ = −y − z, ẏ = x + a y, ż = b + z (x − c) (Rössler 1976).
pub struct Rossler {
    pub a: f64,
    pub b: f64,
    pub c: f64,
}
impl Field for Rossler {
    fn dim(&self) -> usize {
        3
    }
    fn f(&self, _t: f64, x: &[f64], dx: &mut [f64]) {
        dx[0] = -x[1] - x[2];
        dx[1] = x[0] + self.a * x[1];
        dx[2] = self.b + x[2] * (x[0] - self.c);
    }
}

/// Chua's circuit, dimensionless (Matsumoto, Chua & Komuro 1985; Chua, Komuro & Matsumoto
/// 1986): ẋ = α(y − x − f(x)), ẏ = x − y + z, ż = −βy,
/// f(x) = m1 x + (m0 − m1)(|x + 1| − |x − 1|)/2; α = 15.6, β = 28, m0 = −8/7, m1 = −5/7
/// give the double scroll.
pub struct Chua;
impl Field for Chua {
    fn dim(&self) -> usize {
        3
    }
    fn f(&self, _t: f64, x: &[f64], dx: &mut [f64]) {
        let (alpha, beta, m0, m1) = (15.6, 28.0, -8.0 / 7.0, -5.0 / 7.0);
        let f = m1 * x[0] + 0.5 * (m0 - m1) * ((x[0] + 1.0).abs() - (x[0] - 1.0).abs());
        dx[0] = alpha * (x[1] - x[0] - f);
        dx[1] = x[0] - x[1] + x[2];
        dx[2] = -beta * x[1];
    }
}

/// Mackey–Glass ẋ = β x(t−τ)/(1 + x(t−τ)^10) − γ x, β = 0.2, γ = 0.1 (Mackey & Glass
/// 1977), integrated by RK4 with step `h` (τ/h an integer; the delayed value at half steps
/// is the mean of its neighbours) from the constant history x = 0.5; sampled every `every`
/// steps from t = 0 to `t_end`.
pub fn mackey_glass(tau: f64, h: f64, t_end: f64, every: usize) -> (Vec<f64>, Vec<f64>) {
    let d = (tau / h).round() as usize;
    let steps = (t_end / h).round() as usize;
    let f = |x: f64, xd: f64| 0.2 * xd / (1.0 + xd.powi(10)) - 0.1 * x;
    let mut hist = vec![0.5; d + 1];
    let mut x = 0.5;
    let (mut ts, mut ys) = (vec![0.0], vec![x]);
    for s in 0..steps {
        let x0 = hist[hist.len() - 1 - d];
        let x1 = hist[hist.len() - d];
        let xm = 0.5 * (x0 + x1);
        let k1 = f(x, x0);
        let k2 = f(x + 0.5 * h * k1, xm);
        let k3 = f(x + 0.5 * h * k2, xm);
        let k4 = f(x + h * k3, x1);
        x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        hist.push(x);
        if (s + 1) % every == 0 {
            ts.push((s + 1) as f64 * h);
            ys.push(x);
        }
    }
    (ts, ys)
}

/// `n` iterates of x of the Hénon map (a = 1.4, b = 0.3 unless given) after 1000
/// discarded, every `every`-th kept.
pub fn henon(a: f64, b: f64, n: usize, every: usize) -> Vec<f64> {
    let (mut x, mut y) = (0.1, 0.1);
    let mut out = Vec::with_capacity(n);
    let mut i = 0;
    while out.len() < n {
        let xn = 1.0 - a * x * x + y;
        y = b * x;
        x = xn;
        i += 1;
        if i > 1000 && i % every == 0 {
            out.push(x);
        }
    }
    out
}

/// `n` iterates of the logistic map x ↦ r x (1 − x) after 1000 discarded, every
/// `every`-th kept.
pub fn logistic(r: f64, n: usize, every: usize) -> Vec<f64> {
    let mut x = 0.3;
    let mut out = Vec::with_capacity(n);
    let mut i = 0;
    while out.len() < n {
        x = r * x * (1.0 - x);
        i += 1;
        if i > 1000 && i % every == 0 {
            out.push(x);
        }
    }
    out
}

/// AR(1) x_k = φ x_{k−1} + e_k, e_k ~ N(0, 1), after 1000 discarded.
pub fn ar1(phi: f64, n: usize, seed: u64) -> Vec<f64> {
    let mut r = SplitMix64::new(seed);
    let mut x = 0.0;
    for _ in 0..1000 {
        x = phi * x + r.normal();
    }
    (0..n)
        .map(|_| {
            x = phi * x + r.normal();
            x
        })
        .collect()
}

/// Noise-driven damped oscillator ẍ + 2ζωẋ + ω²x = ξ(t), white ξ of unit intensity,
/// Euler–Maruyama with step `h`, sampled every `every` steps for `n` samples.
pub fn noisy_oscillator(
    zeta: f64,
    omega: f64,
    h: f64,
    n: usize,
    every: usize,
    seed: u64,
) -> Vec<f64> {
    let mut r = SplitMix64::new(seed);
    let (mut x, mut v) = (0.0, 0.0);
    let sq = h.sqrt();
    let mut out = Vec::with_capacity(n);
    let mut s = 0usize;
    while out.len() < n {
        let a = -2.0 * zeta * omega * v - omega * omega * x;
        x += h * v;
        v += h * a + sq * r.normal();
        s += 1;
        if s > 10_000 && s % every == 0 {
            out.push(x);
        }
    }
    out
}
