//! The Neimark–Sacker curve's defining system: the shooting equations `F(z, U, p) = 0` and
//! a complex pair of multipliers `e^{±iθ}` of the monodromy `M` on the unit circle, its
//! eigenvector `v = v_r + i v_i` and angle `θ` extra unknowns at the end,
//! `y = [ẑ, U/U₀, p/p_s, v_r, v_i, θ]` (`m + 2n + 3`). The `2n + 2` appended equations are
//!
//! ```text
//! M v_r − cos θ v_r + sin θ v_i = 0,      M v_i − sin θ v_r − cos θ v_i = 0,
//! a_rᵀ v_r + a_iᵀ v_i − 1 = 0,             a_rᵀ v_i − a_iᵀ v_r = 0,
//! ```
//!
//! the real and imaginary parts of `M v = e^{iθ} v` and of the normalisation
//! `conj(a)ᵀ v = 1`, `a = a_r + i a_i` fixed: the eigenvector located at the start (its
//! phase and size pinned so the pair `(v, θ)` is isolated). `M` is the monodromy of the
//! segment flows, as the period doubling's (`doubling.rs`): `∂M/∂τ_k` analytic, the
//! airspeed and parameter derivatives by central differences (δU = 1e-6 U, δp = 1e-6 p_s);
//! the eigen-equations are linear in `v` and their `θ` column is `(sin θ v_r + cos θ v_i,
//! −cos θ v_r + sin θ v_i)`. The fixed `a` is carried in the [`Border`] (`b = a_r`,
//! `c = a_i`), unchanged from point to point.

use nalgebra::{Complex, DMatrix, DVector};

use super::super::orbit::{system_at, Orbit};
use super::super::ContinuationError;
use super::doubling::shifted_monodromy;
use super::fold::{shooting, Border, FoldSystem, Layout};
use super::model::ParameterModel;

/// `M` of the orbit at `y`, the system at its airspeed + `du` and parameter + `dp`, and,
/// when asked, `∂M/∂τ_k`.
fn monodromy_at(
    model: &ParameterModel,
    layout: &Layout,
    y: &DVector<f64>,
    (du, dp): (f64, f64),
    durations: bool,
) -> Result<(DMatrix<f64>, Vec<DMatrix<f64>>), ContinuationError> {
    let (orbit, p) = layout.orbit(y);
    let (airfoil, rfa) = model.at(p + dp)?;
    let ss = system_at(&airfoil, &rfa, orbit.velocity + du)?;
    let (mut m, by_duration) = shifted_monodromy(&ss, &orbit, durations);
    for i in 0..m.nrows() {
        m[(i, i)] -= 1.0;
    }
    Ok((m, by_duration))
}

/// The state size `n` of the layout's orbit.
fn state_size(layout: &Layout) -> usize {
    layout.template.starts[0].len()
}

/// `v_r`, `v_i` and `θ` of `y`.
pub(crate) fn eigen_unknowns(
    layout: &Layout,
    y: &DVector<f64>,
) -> (DVector<f64>, DVector<f64>, f64) {
    let (q, n) = (layout.m() + 2, state_size(layout));
    (
        y.rows(q, n).into_owned(),
        y.rows(q + n, n).into_owned(),
        y[q + 2 * n],
    )
}

/// The complex pair of `orbit`'s multipliers on `m` nearest the unit circle (upper half
/// plane) and its unit eigenvector, the null vector of `M − μI` by a complex SVD; `None`
/// without a complex pair.
pub(crate) fn complex_pair(m: &DMatrix<f64>) -> Option<(Complex<f64>, DVector<Complex<f64>>)> {
    let mu = m
        .complex_eigenvalues()
        .iter()
        .copied()
        .filter(|z| z.im > 1e-9 * z.norm())
        .min_by(|a, b| (a.norm() - 1.0).abs().total_cmp(&(b.norm() - 1.0).abs()))?;
    let n = m.nrows();
    let shifted = DMatrix::from_fn(n, n, |i, j| {
        Complex::new(m[(i, j)], 0.0) - if i == j { mu } else { Complex::new(0.0, 0.0) }
    });
    let svd = shifted.svd(false, true);
    let i = svd.singular_values.imin();
    let v = svd.v_t?.row(i).adjoint();
    let norm = v.norm();
    (norm > 0.0 && norm.is_finite()).then(|| (mu, v / Complex::new(norm, 0.0)))
}

/// `y` of `orbit` at `p` with the eigen-unknowns of the pair `(μ, v)` appended, and the
/// border holding `a = v` (so `conj(a)ᵀ v = 1`).
pub(crate) fn torus_point(
    layout: &Layout,
    orbit: &Orbit,
    p: f64,
    (mu, v): (Complex<f64>, DVector<Complex<f64>>),
) -> (DVector<f64>, Border) {
    let base = layout.point(orbit, p);
    let (q, n) = (base.len(), v.len());
    let mut y = DVector::zeros(q + 2 * n + 1);
    y.rows_mut(0, q).copy_from(&base);
    let re = v.map(|z| z.re);
    let im = v.map(|z| z.im);
    y.rows_mut(q, n).copy_from(&re);
    y.rows_mut(q + n, n).copy_from(&im);
    y[q + 2 * n] = mu.arg();
    (y, Border { b: re, c: im })
}

/// `|μ| − 1` of the multiplier nearest `e^{iθ}` at `y` (the point's test function).
pub(crate) fn modulus_residual(
    model: &ParameterModel,
    layout: &Layout,
    y: &DVector<f64>,
) -> Result<f64, ContinuationError> {
    let (m, _) = monodromy_at(model, layout, y, (0.0, 0.0), false)?;
    let theta = eigen_unknowns(layout, y).2;
    let target = Complex::from_polar(1.0, theta);
    Ok(m.complex_eigenvalues()
        .iter()
        .min_by(|a, b| (*a - target).norm().total_cmp(&(*b - target).norm()))
        .map_or(f64::NAN, |z| z.norm() - 1.0))
}

/// The Neimark–Sacker system at `y`: `[F/D; e; normalisation]` (`m + 2n + 2`), its
/// Jacobian (`(m + 2n + 2) × (m + 2n + 3)`) and `border` (the reference `a`) unchanged.
pub(crate) fn torus_system(
    model: &ParameterModel,
    layout: &Layout,
    border: &Border,
    y: &DVector<f64>,
) -> Result<Option<FoldSystem>, ContinuationError> {
    let m = layout.m();
    let n = state_size(layout);
    let (r, j) = shooting(model, layout, y)?;
    let (vr, vi, theta) = eigen_unknowns(layout, y);
    let (c, s) = (theta.cos(), theta.sin());
    let (mono, by_duration) = monodromy_at(model, layout, y, (0.0, 0.0), true)?;
    let rows = m + 2 * n + 2;
    let mut value = DVector::zeros(rows);
    value.rows_mut(0, m).copy_from(&r);
    let e1 = &mono * &vr - &vr * c + &vi * s;
    let e2 = &mono * &vi - &vr * s - &vi * c;
    value.rows_mut(m, n).copy_from(&e1);
    value.rows_mut(m + n, n).copy_from(&e2);
    let (ar, ai) = (&border.b, &border.c);
    value[m + 2 * n] = ar.dot(&vr) + ai.dot(&vi) - 1.0;
    value[m + 2 * n + 1] = ar.dot(&vi) - ai.dot(&vr);
    let mut full = DMatrix::zeros(rows, rows + 1);
    full.view_mut((0, 0), (m, m + 2)).copy_from(&j);
    // The orbit unknowns' columns of the eigen-equations: M's derivatives applied to v.
    let mut put = |column: usize, dm: &DMatrix<f64>, factor: f64| {
        full.view_mut((m, column), (n, 1))
            .copy_from(&(dm * &vr * factor));
        full.view_mut((m + n, column), (n, 1))
            .copy_from(&(dm * &vi * factor));
    };
    let segments = layout.template.segments.len();
    for (k, d) in by_duration.iter().enumerate() {
        let i = segments * n + k;
        put(i, d, layout.sc.factor(i));
    }
    let du = 1e-6 * layout.orbit(y).0.velocity;
    let dm = (monodromy_at(model, layout, y, (du, 0.0), false)?.0
        - monodromy_at(model, layout, y, (-du, 0.0), false)?.0)
        / (2.0 * du);
    put(m, &dm, layout.sc.factor(m));
    let dp = 1e-6 * layout.p_scale;
    let dm = (monodromy_at(model, layout, y, (0.0, dp), false)?.0
        - monodromy_at(model, layout, y, (0.0, -dp), false)?.0)
        / (2.0 * dp);
    put(m + 1, &dm, layout.p_scale);
    // The eigen-unknowns' columns.
    let q = m + 2;
    let mut shifted = mono.clone();
    for i in 0..n {
        shifted[(i, i)] -= c;
        full[(m + i, q + n + i)] = s;
        full[(m + n + i, q + i)] = -s;
    }
    full.view_mut((m, q), (n, n)).copy_from(&shifted);
    full.view_mut((m + n, q + n), (n, n)).copy_from(&shifted);
    let by_angle_1 = &vr * s + &vi * c;
    let by_angle_2 = &vi * s - &vr * c;
    full.view_mut((m, q + 2 * n), (n, 1)).copy_from(&by_angle_1);
    full.view_mut((m + n, q + 2 * n), (n, 1))
        .copy_from(&by_angle_2);
    for i in 0..n {
        full[(m + 2 * n, q + i)] = ar[i];
        full[(m + 2 * n, q + n + i)] = ai[i];
        full[(m + 2 * n + 1, q + i)] = -ai[i];
        full[(m + 2 * n + 1, q + n + i)] = ar[i];
    }
    Ok(Some((value, full, border.clone())))
}
