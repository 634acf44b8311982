//! Aerodynamic influence matrix D(M, k) of the doublet-lattice method.
//!
//! # Convention
//!
//! `w_i / U = Σ_j D_ij Δc_p,j`, where
//! - `w_i` is the **upward** normalwash (fluid velocity in +z) required at collocation
//!   point i (three-quarter chord, box mid-span). For a surface displacement z_up(x, y)·e^{iωt}
//!   (positive up), `w/U = ∂z_up/∂x + i (k/b_ref) z_up`;
//! - `Δc_p,j = (p_lower − p_upper)/q` on box j, positive for lift up, q = ρU²/2;
//! - harmonic time dependence e^{iωt}, reduced frequency `k = ω b_ref / U`.
//!
//! `D = D0 + D1`: D0 is the steady horseshoe vortex lattice (see [`crate::vlm`]); D1 is the
//! oscillatory increment
//!
//! `D1_ij = −(Δx_j / 8π) ∫_{−e}^{e} P1(η) / (ȳ − η)² dη`, P1 = K1 e^{−iωx0/U} − K10,
//!
//! with Landahl's numerator K1 (see [`crate::kernel`]). The leading minus sign is the
//! "sign trap": the kernel form with K10 = −1 − x0/R gives downwash, the opposite of the
//! upward normalwash used here and by the horseshoe part. The numerator is approximated
//! across each doublet line by a quartic (Rodden, Taylor & McIntosh 1998, J. Aircraft 35(5),
//! 720–727) or the original parabola (Albano & Rodden 1969, AIAA J. 7(2), 279–285), and the
//! 1/(ȳ − η)² integral is done exactly (Mangler finite part on the sending box's own strip).
//!
//! Alternatively ([`SteadyPart::Kernel`]) the whole numerator K1e^{−iωx0/U} is approximated
//! and no horseshoe is used; this is the formulation of Blair's worked example
//! (WL-TR-92-3028), whose box pressures are reproduced to 4 digits with the parabolic
//! approximation and Laschka's integral (see the `validation` tests). The two steady
//! discretisations differ by a few per cent on coarse lattices and converge together.
//! With the conventions above Blair's example comes out with its published sign.

use nalgebra::DMatrix;
use num_complex::Complex64;
use rayon::prelude::*;
use std::f64::consts::PI;

use crate::error::DlmError;
use crate::geometry::{Lattice, Panel};
use crate::kernel::{kernel_numerator, IntegralApproximation};
use crate::samples::{plan_for, SamplePlan, MAX_MEMO_USES, XI};
use crate::vlm::horseshoe_upwash;

/// Polynomial approximation of the incremental kernel numerator across a doublet line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum KernelApproximation {
    /// Quartic through η = −e, −e/2, 0, e/2, e (Rodden, Taylor & McIntosh 1998).
    #[default]
    Quartic,
    /// Parabola through η = −e, 0, e (Albano & Rodden 1969).
    Parabolic,
}

/// How the steady (k = 0) part of the kernel is discretised.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SteadyPart {
    /// Exact horseshoe vortex lattice D0 plus the polynomial-approximated increment
    /// K1e^{−iωx0/U} − K10 (Rodden, Giesing & Kálmán 1972; NASTRAN; RTM 1998). k = 0 gives
    /// exactly the vortex lattice.
    #[default]
    VortexLattice,
    /// The whole numerator K1e^{−iωx0/U} (steady part included) approximated by the
    /// polynomial across each doublet line, no horseshoe (original Albano & Rodden 1969
    /// formulation as worked through by Blair, WL-TR-92-3028; reproduces Blair's example
    /// with [`KernelApproximation::Parabolic`] and Laschka's approximation).
    Kernel,
}

/// Flow and method options for [`influence_matrix`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DlmOptions {
    /// Free-stream Mach number, 0 ≤ M < 1.
    pub mach: f64,
    /// Reduced frequency k = ω b_ref / U ≥ 0.
    pub reduced_frequency: f64,
    /// Reference semichord b_ref (length); `None` means half the lattice's reference chord.
    pub reference_semichord: Option<f64>,
    /// Numerator approximation across each doublet line.
    pub kernel: KernelApproximation,
    /// Exponential approximation used for the kernel integral I1.
    pub integral: IntegralApproximation,
    /// Add the mirror image (y → −y) of every box: symmetric motion of a half-wing lattice.
    pub symmetry: bool,
    /// Discretisation of the steady part.
    pub steady: SteadyPart,
}

impl Default for DlmOptions {
    /// M = 0, k = 0, b_ref = c/2, quartic kernel, Laschka, symmetric.
    fn default() -> Self {
        Self {
            mach: 0.0,
            reduced_frequency: 0.0,
            reference_semichord: None,
            kernel: KernelApproximation::Quartic,
            integral: IntegralApproximation::Laschka,
            symmetry: true,
            steady: SteadyPart::VortexLattice,
        }
    }
}

impl DlmOptions {
    /// Validated constructor with the other fields at their defaults.
    pub fn new(mach: f64, reduced_frequency: f64) -> Result<Self, DlmError> {
        let o = Self {
            mach,
            reduced_frequency,
            ..Self::default()
        };
        o.validate()?;
        Ok(o)
    }

    /// Check M ∈ [0, 1), k ≥ 0 finite, b_ref > 0 finite.
    pub fn validate(&self) -> Result<(), DlmError> {
        if !(self.mach >= 0.0 && self.mach < 1.0) {
            return Err(DlmError::InvalidMach { mach: self.mach });
        }
        let k = self.reduced_frequency;
        if !(k.is_finite() && k >= 0.0) {
            return Err(DlmError::InvalidReducedFrequency { k });
        }
        if let Some(b) = self.reference_semichord {
            if !(b.is_finite() && b > 0.0) {
                return Err(DlmError::InvalidLength {
                    field: "reference_semichord",
                    value: b,
                });
            }
        }
        Ok(())
    }

    /// Same options with another kernel approximation.
    pub fn with_kernel(mut self, kernel: KernelApproximation) -> Self {
        self.kernel = kernel;
        self
    }
    /// Same options with another integral approximation.
    pub fn with_integral(mut self, integral: IntegralApproximation) -> Self {
        self.integral = integral;
        self
    }
    /// Same options with symmetry on or off.
    pub fn with_symmetry(mut self, symmetry: bool) -> Self {
        self.symmetry = symmetry;
        self
    }
    /// Same options with another steady-part discretisation.
    pub fn with_steady(mut self, steady: SteadyPart) -> Self {
        self.steady = steady;
        self
    }
    /// Same options with an explicit reference semichord.
    pub fn with_reference_semichord(mut self, b: f64) -> Self {
        self.reference_semichord = Some(b);
        self
    }
}

/// Precomputed per-call constants.
struct Ctx {
    mach: f64,
    beta: f64,
    omega_over_u: f64,
    kernel: KernelApproximation,
    integral: IntegralApproximation,
    /// Subtract K10 from the numerator (steady part by the vortex lattice).
    incremental: bool,
}

/// ∫_{−1}^{1} ξⁿ/(y − ξ)² dξ for n = 0..4 (finite part for |y| < 1).
#[inline]
fn moments(y: f64) -> [f64; 5] {
    if y.abs() < 3.0 {
        // Recurrences Q_n = L_{n−1} + y Q_{n−1}, L_m = ∫ξ^{m−1} + y L_{m−1}.
        let l0 = ((1.0 - y) / (1.0 + y)).abs().ln();
        let q0 = -2.0 / (1.0 - y * y);
        let q1 = l0 + y * q0;
        let l1 = 2.0 + y * l0;
        let q2 = l1 + y * q1;
        let l2 = y * l1;
        let q3 = l2 + y * q2;
        let l3 = 2.0 / 3.0 + y * l2;
        let q4 = l3 + y * q3;
        [q0, q1, q2, q3, q4]
    } else {
        // Far from the line: 8-point Gauss–Legendre, error ~ (y + √(y²−1))^{−16} < 1e-12,
        // avoiding the cancellation of the recurrences.
        const X: [f64; 4] = [
            0.183_434_642_495_649_8,
            0.525_532_409_916_329,
            0.796_666_477_413_626_7,
            0.960_289_856_497_536_3,
        ];
        const W: [f64; 4] = [
            0.362_683_783_378_362,
            0.313_706_645_877_887_3,
            0.222_381_034_453_374_5,
            0.101_228_536_290_376_3,
        ];
        let mut q = [0.0; 5];
        for (&x, &w) in X.iter().zip(W.iter()) {
            for xi in [x, -x] {
                let g = w / ((y - xi) * (y - xi));
                let mut p = 1.0;
                for qn in q.iter_mut() {
                    *qn += g * p;
                    p *= xi;
                }
            }
        }
        q
    }
}

/// The numerator approximated across the doublet lines at `(x0, r)`: `K1e^{−iωx0/U} − K10`
/// (incremental) or `K1e^{−iωx0/U}` ([`SteadyPart::Kernel`]).
#[inline]
fn numerator(x0: f64, r: f64, ctx: &Ctx) -> Complex64 {
    let (k, k10) = kernel_numerator(x0, r, ctx.omega_over_u, ctx.mach, ctx.integral);
    if ctx.incremental {
        k - k10
    } else {
        k
    }
}

/// Number of numerator samples across one doublet line.
fn sample_points(kernel: KernelApproximation) -> usize {
    match kernel {
        KernelApproximation::Parabolic => 3,
        KernelApproximation::Quartic => 5,
    }
}

/// The arguments `(x0, r)` at which the doublet line centred at `(xd, ym)` with semiwidth
/// `e` samples the numerator for the point `(px, py)` (`r = e·|ȳ/e − ξ|`, ξ in
/// [`XI`] order), as [`increment_integral`] computes them.
#[inline]
fn sample_arguments(
    (px, py): (f64, f64),
    xd: f64,
    ym: f64,
    e: f64,
    points: usize,
) -> impl Iterator<Item = (f64, f64)> {
    let x0 = px - xd;
    let yb = (py - ym) / e;
    XI[..points].iter().map(move |xi| (x0, e * (yb - xi).abs()))
}

/// Every numerator argument of the assembly, entry by entry in column-major order (the
/// sending box's own line, then its image if `symmetry`).
fn lattice_arguments(
    panels: &[Panel],
    symmetry: bool,
    points: usize,
) -> impl Iterator<Item = (f64, f64)> + '_ {
    let n = panels.len();
    (0..n * n).flat_map(move |idx| {
        let (r, s) = (&panels[idx % n], &panels[idx / n]);
        let p = (r.x_colloc(), r.y_mid());
        let (xd, e) = (s.x_doublet(), s.semiwidth());
        let image = symmetry.then(|| sample_arguments(p, xd, -s.y_mid(), e, points));
        sample_arguments(p, xd, s.y_mid(), e, points).chain(image.into_iter().flatten())
    })
}

/// Kernel-integral part (increment, or whole kernel for [`SteadyPart::Kernel`]) of the
/// influence of the doublet line centred at `(xd, ym)` with semiwidth `e` on the point
/// `(px, py)`, without the factor −Δx/8π; `sample(j, x0, r)` is the numerator at the
/// `j`-th point of [`XI`], `(x0, r)`.
#[inline]
fn increment_integral<S>(
    px: f64,
    py: f64,
    xd: f64,
    ym: f64,
    e: f64,
    ctx: &Ctx,
    sample: &S,
) -> Complex64
where
    S: Fn(usize, f64, f64) -> Complex64,
{
    let x0 = px - xd;
    let yb = (py - ym) / e;
    line_integral(&moments(yb), e, ctx, |j| {
        sample(j, x0, e * (yb - XI[j]).abs())
    })
}

/// The line integral of [`increment_integral`] from the line's moments `q` (of
/// [`moments`] at `ȳ/e`) and its numerator samples `p(j)` at the points of [`XI`].
#[inline]
fn line_integral<P>(q: &[f64; 5], e: f64, ctx: &Ctx, p: P) -> Complex64
where
    P: Fn(usize) -> Complex64,
{
    let f0 = p(0);
    let fm1 = p(1);
    let fp1 = p(2);
    let e1 = 0.5 * (fp1 + fm1);
    let o1 = 0.5 * (fp1 - fm1);
    let c = match ctx.kernel {
        KernelApproximation::Parabolic => [
            f0,
            o1,
            e1 - f0,
            Complex64::new(0.0, 0.0),
            Complex64::new(0.0, 0.0),
        ],
        KernelApproximation::Quartic => {
            let fmh = p(3);
            let fph = p(4);
            let eh = 0.5 * (fph + fmh);
            let oh = 0.5 * (fph - fmh);
            let c4 = (4.0 / 3.0) * ((e1 - f0) - 4.0 * (eh - f0));
            let c2 = (e1 - f0) - c4;
            let c3 = (4.0 / 3.0) * (o1 - 2.0 * oh);
            let c1 = o1 - c3;
            [f0, c1, c2, c3, c4]
        }
    };
    // ∫_{−e}^{e} P(η)/(ȳ − η)² dη = (1/e) Σ c_n Q_n(ȳ/e)
    let mut s = Complex64::new(0.0, 0.0);
    for (cn, qn) in c.iter().zip(q.iter()) {
        s += cn * *qn;
    }
    s / e
}

/// Influence of sending box `s` (and its image if `symmetry`) at collocation point of `r`;
/// `sample(u, x0, r)` is the numerator at its `u`-th use of this entry (the own line's
/// points, then the image's).
#[inline]
fn entry<S>(r: &Panel, s: &Panel, symmetry: bool, ctx: &Ctx, sample: &S) -> Complex64
where
    S: Fn(usize, f64, f64) -> Complex64,
{
    let (px, py) = (r.x_colloc(), r.y_mid());
    let xd = s.x_doublet();
    let mut d = Complex64::new(0.0, 0.0);
    if ctx.incremental {
        d.re = steady_part(r, s, symmetry, ctx);
    }
    if needs_kernel(ctx) {
        let e = s.semiwidth();
        let mut inc = increment_integral(px, py, xd, s.y_mid(), e, ctx, sample);
        if symmetry {
            let points = sample_points(ctx.kernel);
            let image = |j: usize, x0: f64, r: f64| sample(points + j, x0, r);
            inc += increment_integral(px, py, xd, -s.y_mid(), e, ctx, &image);
        }
        d -= inc * (s.chord / (8.0 * PI));
    }
    d
}

/// The steady horseshoe part `Δx/2 · w0` of the influence of `s` (and its image if
/// `symmetry`) at the collocation point of `r`.
#[inline]
fn steady_part(r: &Panel, s: &Panel, symmetry: bool, ctx: &Ctx) -> f64 {
    let (px, py) = (r.x_colloc(), r.y_mid());
    let xd = s.x_doublet();
    let mut w0 = horseshoe_upwash(px, py, xd, s.y1, s.y2, ctx.beta);
    if symmetry {
        w0 += horseshoe_upwash(px, py, xd, -s.y2, -s.y1, ctx.beta);
    }
    0.5 * s.chord * w0
}

/// [`entry`] `idx` (column-major) from what does not depend on `k`: its steady part
/// `steady` (with [`SteadyPart::VortexLattice`]) and its lines' `moments` (own, then the
/// image's), with `sample(u)` the numerator at its `u`-th use. The same operations on the
/// same values as [`entry`]: the same bits.
#[inline]
fn cached_entry<S>(
    s: &Panel,
    symmetry: bool,
    ctx: &Ctx,
    steady: f64,
    moments: &[[f64; 5]],
    sample: &S,
) -> Complex64
where
    S: Fn(usize) -> Complex64,
{
    let mut d = Complex64::new(0.0, 0.0);
    if ctx.incremental {
        d.re = steady;
    }
    if needs_kernel(ctx) {
        let e = s.semiwidth();
        let mut inc = line_integral(&moments[0], e, ctx, sample);
        if symmetry {
            let points = sample_points(ctx.kernel);
            inc += line_integral(&moments[1], e, ctx, |j| sample(points + j));
        }
        d -= inc * (s.chord / (8.0 * PI));
    }
    d
}

/// Every line's moments of the assembly, entry by entry in column-major order (the
/// sending box's own line, then its image if `symmetry`), as [`increment_integral`]
/// computes them.
fn lattice_moments(panels: &[Panel], symmetry: bool) -> Vec<[f64; 5]> {
    let n = panels.len();
    (0..n * n)
        .into_par_iter()
        .flat_map_iter(|idx| {
            let (r, s) = (&panels[idx % n], &panels[idx / n]);
            let py = r.y_mid();
            let e = s.semiwidth();
            let own = moments((py - s.y_mid()) / e);
            let image = symmetry.then(|| moments((py - -s.y_mid()) / e));
            std::iter::once(own).chain(image)
        })
        .collect()
}

/// Whether the kernel integral enters (an oscillatory increment, or the kernel form).
fn needs_kernel(ctx: &Ctx) -> bool {
    ctx.omega_over_u > 0.0 || !ctx.incremental
}

fn context(lattice: &Lattice, opts: &DlmOptions) -> Result<Ctx, DlmError> {
    opts.validate()?;
    let b_ref = opts
        .reference_semichord
        .unwrap_or(0.5 * lattice.reference_chord());
    Ok(Ctx {
        mach: opts.mach,
        beta: (1.0 - opts.mach * opts.mach).sqrt(),
        omega_over_u: opts.reduced_frequency / b_ref,
        kernel: opts.kernel,
        integral: opts.integral,
        incremental: opts.steady == SteadyPart::VortexLattice,
    })
}

/// Every entry `entry(r, s)` in column-major order, in parallel (rayon): each entry is a
/// pure function of its two boxes, so every entry has the same bits as sequentially.
/// `sample(idx, u, x0, r)` is the numerator at the `u`-th use of entry `idx`.
fn assemble<S>(panels: &[Panel], symmetry: bool, ctx: &Ctx, sample: &S) -> DMatrix<Complex64>
where
    S: Fn(usize, usize, f64, f64) -> Complex64 + Sync,
{
    let n = panels.len();
    let entries: Vec<Complex64> = (0..n * n)
        .into_par_iter()
        .map(|idx| {
            let sample = |u: usize, x0: f64, r: f64| sample(idx, u, x0, r);
            entry(&panels[idx % n], &panels[idx / n], symmetry, ctx, &sample)
        })
        .collect();
    DMatrix::from_vec(n, n, entries)
}

/// Aerodynamic influence matrix D (n × n, n = boxes), `w_i/U = Σ_j D_ij Δc_p,j`.
///
/// See the module documentation for the sign conventions. With the default
/// [`SteadyPart::VortexLattice`], `k = 0` gives exactly the steady vortex lattice (the
/// oscillatory increment is skipped).
///
/// The kernel numerator is evaluated once per distinct argument (bit for bit) and reused
/// across the box pairs that share it (a plan built once per lattice, up to `2²²` sample
/// uses; larger lattices evaluate every use). What does not depend on `k` is kept with
/// the plan: every doublet line's moments (geometry only) and the steady horseshoe part
/// of every entry (per Mach number), so an evaluation at a new `k` computes the numerator
/// samples, their polynomial coefficients and one dot product per line. The result has the
/// same bits as [`influence_matrix_direct`].
pub fn influence_matrix(
    lattice: &Lattice,
    opts: &DlmOptions,
) -> Result<DMatrix<Complex64>, DlmError> {
    let ctx = context(lattice, opts)?;
    let panels = lattice.panels();
    let n = panels.len();
    let images = if opts.symmetry { 2 } else { 1 };
    let points = sample_points(opts.kernel);
    let uses = n.saturating_mul(n).saturating_mul(images * points);
    if uses > MAX_MEMO_USES {
        return Ok(assemble(panels, opts.symmetry, &ctx, &|_, _, x0, r| {
            numerator(x0, r, &ctx)
        }));
    }
    let plan = plan_for(panels, opts.symmetry, points, || {
        SamplePlan::new(
            lattice_arguments(panels, opts.symmetry, points),
            lattice_moments(panels, opts.symmetry),
        )
    });
    let steady = ctx.incremental.then(|| {
        plan.steady(ctx.beta.to_bits(), || {
            (0..n * n)
                .into_par_iter()
                .map(|idx| steady_part(&panels[idx % n], &panels[idx / n], opts.symmetry, &ctx))
                .collect()
        })
    });
    let values = if needs_kernel(&ctx) {
        plan.evaluate(|x0, r| numerator(x0, r, &ctx))
    } else {
        Vec::new()
    };
    let per_entry = images * points;
    let entries: Vec<Complex64> = (0..n * n)
        .into_par_iter()
        .map(|idx| {
            let uses = &plan.index[idx * per_entry..(idx + 1) * per_entry];
            cached_entry(
                &panels[idx / n],
                opts.symmetry,
                &ctx,
                steady.as_ref().map_or(0.0, |v| v[idx]),
                &plan.moments[idx * images..(idx + 1) * images],
                &|u: usize| values[uses[u] as usize],
            )
        })
        .collect();
    Ok(DMatrix::from_vec(n, n, entries))
}

/// [`influence_matrix`] evaluating the kernel numerator at every use (no memo): the
/// reference its memo is checked against, and the old path of the `influence` bench.
pub fn influence_matrix_direct(
    lattice: &Lattice,
    opts: &DlmOptions,
) -> Result<DMatrix<Complex64>, DlmError> {
    let ctx = context(lattice, opts)?;
    Ok(assemble(
        lattice.panels(),
        opts.symmetry,
        &ctx,
        &|_, _, x0, r| numerator(x0, r, &ctx),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::RectangularWing;

    #[test]
    fn moments_closed_form_matches_quadrature_at_switch() {
        // Both branches at y = 3 (closed form at 2.999999, Gauss at 3.0): agreement to 1e-9
        // shows neither the recurrence cancellation nor the quadrature error matter there.
        let a = moments(3.0 - 1e-9);
        let b = moments(3.0);
        for n in 0..5 {
            assert!((a[n] - b[n]).abs() < 1e-9, "n={n}: {} vs {}", a[n], b[n]);
        }
        // Finite part at the centre: Q0 = −2, Q2 = 2, Q4 = 2/3.
        let c = moments(0.0);
        assert!((c[0] + 2.0).abs() < 1e-15 && (c[2] - 2.0).abs() < 1e-15);
        assert!((c[4] - 2.0 / 3.0).abs() < 1e-15 && c[1].abs() < 1e-15);
    }

    #[test]
    fn steady_kernel_form_is_minus_vlm() {
        // The sign trap: (Δx/8π)∫K10/(ȳ−η)² dη (kernel form, K10 = −1 − x0/R) equals −D0
        // (the horseshoe upwash), checked off-strip with a fine midpoint rule (the integrand
        // is smooth there; 2000 points give ~1e-7 relative). Box at the origin, e = 0.5,
        // Δx = 1, M = 0.5.
        let beta = (1.0f64 - 0.25).sqrt();
        for &(px, py) in &[(2.0, 3.0), (-1.0, 2.0), (5.0, -4.0), (0.5, 1.7)] {
            let e = 0.5;
            let yb = py / e;
            let k10 = |xi: f64| {
                let x0: f64 = px;
                let r = e * (yb - xi);
                -1.0 - x0 / (x0 * x0 + beta * beta * r * r).sqrt()
            };
            // Integrate K10/(y−η)² with 2000-point midpoint rule (smooth off-strip).
            let n = 2000;
            let mut s = 0.0;
            for i in 0..n {
                let xi = -1.0 + (i as f64 + 0.5) * 2.0 / n as f64;
                s += k10(xi) / (e * (yb - xi)).powi(2) * (2.0 * e / n as f64);
            }
            let kernel_form = s / (8.0 * PI);
            let vlm = 0.5 * horseshoe_upwash(px, py, 0.0, -e, e, beta);
            assert!(
                (kernel_form + vlm).abs() < 1e-6 * vlm.abs().max(1e-3),
                "{kernel_form} vs {vlm}"
            );
        }
    }

    #[test]
    fn polynomial_line_integral_matches_quadrature_off_strip() {
        // Off the sending strip the integrand P1/(ȳ−η)² is smooth, so a 4000-point midpoint
        // rule (~1e-7) is a reference for the fitted-polynomial integral. The quartic must
        // match to 1e-4 relative (fit error of a smooth numerator over one box, ωe/U = 0.5);
        // the parabola to 1e-2.
        let ctx = |kernel| Ctx {
            mach: 0.5,
            beta: (0.75f64).sqrt(),
            omega_over_u: 1.0,
            kernel,
            integral: IntegralApproximation::Desmarais,
            incremental: true,
        };
        let e = 0.5;
        for &(px, py) in &[(0.75, 1.5), (2.0, 3.0), (-1.0, 1.2), (0.3, 6.0)] {
            let yb: f64 = py / e;
            let n = 4000;
            let mut reference = Complex64::new(0.0, 0.0);
            for i in 0..n {
                let xi = -1.0 + (i as f64 + 0.5) * 2.0 / n as f64;
                let r = e * (yb - xi).abs();
                let p = crate::kernel::incremental_numerator(
                    px,
                    r,
                    1.0,
                    0.5,
                    IntegralApproximation::Desmarais,
                );
                reference += p / (r * r) * (2.0 * e / n as f64);
            }
            for (kernel, tol) in [
                (KernelApproximation::Quartic, 1e-4),
                (KernelApproximation::Parabolic, 1e-2),
            ] {
                let c = ctx(kernel);
                let v =
                    increment_integral(px, py, 0.0, 0.0, e, &c, &|_, x0, r| numerator(x0, r, &c));
                let err = (v - reference).norm() / reference.norm();
                assert!(
                    err < tol,
                    "{kernel:?} at ({px}, {py}): {v} vs {reference}, rel {err:.2e}"
                );
            }
        }
    }

    /// The memo of numerator samples is exact: the memoized assembly has the same bits as
    /// evaluating every sample (half and full lattices, both kernels, both steady parts,
    /// M = 0 to 0.8, k = 0 to 2), and the same bits on one thread as on two.
    #[test]
    fn memoized_assembly_is_bit_identical_to_direct() {
        let half = RectangularWing::new(0.156, 1.56, 10, 10)
            .unwrap()
            .half_lattice()
            .unwrap();
        let full = RectangularWing::new(1.0, 3.0, 4, 3)
            .unwrap()
            .full_lattice()
            .unwrap();
        let bits = |d: &DMatrix<Complex64>| -> Vec<(u64, u64)> {
            d.iter().map(|c| (c.re.to_bits(), c.im.to_bits())).collect()
        };
        for (lattice, symmetry) in [(&half, true), (&full, false)] {
            for (mach, k) in [(0.0, 0.0), (0.0, 0.4), (0.5, 1.3), (0.8, 2.0)] {
                for kernel in [KernelApproximation::Quartic, KernelApproximation::Parabolic] {
                    for steady in [SteadyPart::VortexLattice, SteadyPart::Kernel] {
                        let o = DlmOptions::new(mach, k)
                            .unwrap()
                            .with_reference_semichord(0.078)
                            .with_symmetry(symmetry)
                            .with_kernel(kernel)
                            .with_steady(steady);
                        let memo = influence_matrix(lattice, &o).unwrap();
                        let direct = influence_matrix_direct(lattice, &o).unwrap();
                        assert_eq!(
                            bits(&memo),
                            bits(&direct),
                            "{mach} {k} {kernel:?} {steady:?}"
                        );
                    }
                }
            }
        }
        let o = DlmOptions::new(0.3, 0.7).unwrap();
        let on = |threads: usize| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| influence_matrix(&half, &o).unwrap())
        };
        assert_eq!(bits(&on(1)), bits(&on(2)));
    }

    /// What the memo saves on the seed's lattice (chord 0.156 m, AR 20, 10 × 10 half-wing
    /// boxes, symmetric, quartic): 9 073 distinct numerator arguments of 100 000 uses
    /// (counted independently by replaying the geometry's float operations in Python).
    #[test]
    fn seed_lattice_has_9073_distinct_samples() {
        let lattice = RectangularWing::new(0.156, 1.56, 10, 10)
            .unwrap()
            .half_lattice()
            .unwrap();
        let arguments: Vec<_> = lattice_arguments(lattice.panels(), true, 5).collect();
        assert_eq!(arguments.len(), 100_000);
        let plan = SamplePlan::new(arguments.into_iter(), Vec::new());
        assert_eq!(plan.distinct.len(), 9073);
    }
}
