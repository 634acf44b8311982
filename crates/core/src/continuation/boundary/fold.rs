//! The fold's defining system: the shooting equations `F(z, U, p) = 0` and the test
//! function `g(z, U, p) = 0` of the bordered airspeed-free Jacobian,
//!
//! ```text
//! [ J_z  b ] [ v ]   [ 0 ]            [ J_zᵀ  c ] [ w ]   [ 0 ]
//! [ cᵀ   0 ] [ g ] = [ 1 ],           [ bᵀ    0 ] [ h ] = [ 1 ],
//! ```
//!
//! `J_z = ∂F/∂z` in the scaled unknowns (rows over the state scale), `b`, `c` the left and
//! right null vectors of `J_z` at the last accepted point. `g = 0` exactly where `J_z` is
//! singular (the bordered matrix stays regular at a simple fold), so a zero of `g` on the
//! family is a fold in airspeed: the tangent `(v, 0)` has no airspeed component. Its
//! gradient is `∇g = −wᵀ (∂J/∂y) v`, and by the symmetry of second derivatives
//! `(∂J/∂y)·v` is the derivative of the whole Jacobian `[J_z, F_U, F_p]` along `(v, 0, 0)`:
//! one central difference of the Jacobian gives every component.

use nalgebra::{DMatrix, DVector};

use super::super::arclength::Scaling;
use super::super::orbit::{residual, system_at, Orbit};
use super::super::ContinuationError;
use super::model::ParameterModel;

/// The unknowns of a boundary point `y = [ẑ, U/U₀, p/p_s]`, their meaning, and the
/// condition the curve follows.
#[derive(Clone)]
pub(crate) struct Layout {
    /// The family's segment regions (the orbit the unknowns fill in).
    pub(crate) template: Orbit,
    /// The orbit's scaling (states, durations, airspeed).
    pub(crate) sc: Scaling,
    /// The parameter's scale.
    pub(crate) p_scale: f64,
    /// The defining condition appended to the shooting equations.
    pub(crate) condition: super::BifurcationKind,
    /// The contact a grazing curve holds (its extremum's time is the extra unknown at the
    /// end of `y`); `None` for the other kinds.
    pub(crate) graze: Option<super::graze::Graze>,
}

impl Layout {
    /// The number of shooting unknowns `m` (`y` has `m + 2`, a grazing curve's `m + 3`).
    pub(crate) fn m(&self) -> usize {
        self.template.unknowns().len()
    }
    /// `y` of `orbit` at parameter `p`.
    pub(crate) fn point(&self, orbit: &Orbit, p: f64) -> DVector<f64> {
        let w = self.sc.scaled(orbit);
        let m = w.len();
        let mut y = DVector::zeros(m + 1);
        y.rows_mut(0, m).copy_from(&w);
        y[m] = p / self.p_scale;
        y
    }
    /// The orbit and parameter of `y`.
    pub(crate) fn orbit(&self, y: &DVector<f64>) -> (Orbit, f64) {
        let m = self.m();
        let w = y.rows(0, m + 1).into_owned();
        (self.sc.orbit(&self.template, &w), y[m + 1] * self.p_scale)
    }
}

/// The scaled shooting residual `F / D` and Jacobian `[∂F/∂ẑ, ∂F/∂Û, ∂F/∂p̂] / D`, the
/// airspeed and parameter columns by central differences (δU = 1e-6 U, δp = 1e-6 p_s).
pub(crate) fn shooting(
    model: &ParameterModel,
    layout: &Layout,
    y: &DVector<f64>,
) -> Result<(DVector<f64>, DMatrix<f64>), ContinuationError> {
    let (orbit, p) = layout.orbit(y);
    let sc = &layout.sc;
    let at = |u: f64, p: f64, jacobian: bool| {
        let (airfoil, rfa) = model.at(p)?;
        let ss = system_at(&airfoil, &rfa, u)?;
        let mut o = orbit.clone();
        o.velocity = u;
        Ok::<_, ContinuationError>(residual(&ss, &o, jacobian))
    };
    let (r, j) = at(orbit.velocity, p, true)?;
    let j = j.expect("asked for the Jacobian");
    let m = r.len();
    let d = sc.factor(0);
    let mut full = DMatrix::zeros(m, m + 2);
    for c in 0..m {
        let f = sc.factor(c) / d;
        for row in 0..m {
            full[(row, c)] = j[(row, c)] * f;
        }
    }
    let du = 1e-6 * orbit.velocity;
    let (u, speed) = (orbit.velocity, sc.factor(m));
    let dr = (at(u + du, p, false)?.0 - at(u - du, p, false)?.0) / (2.0 * du) * (speed / d);
    full.column_mut(m).copy_from(&dr);
    let dp = 1e-6 * layout.p_scale;
    let dr =
        (at(u, p + dp, false)?.0 - at(u, p - dp, false)?.0) / (2.0 * dp) * (layout.p_scale / d);
    full.column_mut(m + 1).copy_from(&dr);
    Ok((r / d, full))
}

/// The bordering vectors of the test function.
#[derive(Clone)]
pub(crate) struct Border {
    /// Left (row) border, ≈ the left null vector of `J_z`.
    pub(crate) b: DVector<f64>,
    /// Right (column) border, ≈ the right null vector.
    pub(crate) c: DVector<f64>,
}

impl Border {
    /// From the singular vectors of the smallest singular value of `jz`.
    pub(crate) fn of(jz: &DMatrix<f64>) -> Option<Border> {
        let svd = jz.clone().svd(true, true);
        let i = svd.singular_values.imin();
        let u = svd.u?.column(i).into_owned();
        let v = svd.v_t?.row(i).transpose();
        Some(Border { b: u, c: v })
    }
}

/// `g`, the right vector `v` and the left vector `w` of the bordered `jz`.
pub(crate) fn test_function(
    jz: &DMatrix<f64>,
    border: &Border,
) -> Option<(f64, DVector<f64>, DVector<f64>)> {
    let m = jz.nrows();
    let mut a = DMatrix::zeros(m + 1, m + 1);
    a.view_mut((0, 0), (m, m)).copy_from(jz);
    a.view_mut((0, m), (m, 1)).copy_from(&border.b);
    a.view_mut((m, 0), (1, m)).copy_from(&border.c.transpose());
    let mut e = DVector::zeros(m + 1);
    e[m] = 1.0;
    let lu = a.clone().lu();
    let right = lu.solve(&e)?;
    let left = a.transpose().lu().solve(&e)?;
    let g = right[m];
    Some((
        g,
        right.rows(0, m).into_owned(),
        left.rows(0, m).into_owned(),
    ))
}

/// The fold system's value, Jacobian and next border.
pub(crate) type FoldSystem = (DVector<f64>, DMatrix<f64>, Border);

/// The fold system at `y`: `[F/D; g]` (`m + 1`), its Jacobian (`(m + 1) × (m + 2)`), and the
/// right and left vectors of the test function (the next border).
pub(crate) fn fold_system(
    model: &ParameterModel,
    layout: &Layout,
    border: &Border,
    y: &DVector<f64>,
) -> Result<Option<FoldSystem>, ContinuationError> {
    let m = layout.m();
    let (r, j) = shooting(model, layout, y)?;
    let jz = j.columns(0, m).into_owned();
    let Some((g, v, w)) = test_function(&jz, border) else {
        return Ok(None);
    };
    let norm = v.norm();
    if !(norm > 0.0 && norm.is_finite()) {
        return Ok(None);
    }
    let eps = 1e-5;
    let mut along = DVector::zeros(m + 2);
    along.rows_mut(0, m).copy_from(&(&v / norm));
    let (_, jp) = shooting(model, layout, &(y + &along * eps))?;
    let (_, jm) = shooting(model, layout, &(y - &along * eps))?;
    let dj = (jp - jm) / (2.0 * eps);
    let gradient = (-(w.transpose() * dj) * norm).transpose();
    Ok(assemble(&r, &j, g, &gradient, &v, &w))
}

/// `[r; g]`, the Jacobian `[j; ∇gᵀ]` and the next border (`b` the left vector `w`, `c` the
/// right vector `v`, both normalised); `None` when either vector vanishes.
pub(crate) fn assemble(
    r: &DVector<f64>,
    j: &DMatrix<f64>,
    g: f64,
    gradient: &DVector<f64>,
    v: &DVector<f64>,
    w: &DVector<f64>,
) -> Option<FoldSystem> {
    let m = r.len();
    let (nv, nw) = (v.norm(), w.norm());
    if !(nv > 0.0 && nv.is_finite() && nw > 0.0 && nw.is_finite()) {
        return None;
    }
    let mut value = DVector::zeros(m + 1);
    value.rows_mut(0, m).copy_from(r);
    value[m] = g;
    let mut full = DMatrix::zeros(m + 1, m + 2);
    full.view_mut((0, 0), (m, m + 2)).copy_from(j);
    full.row_mut(m).copy_from(&gradient.transpose());
    let next = Border {
        b: w / nw,
        c: v / nv,
    };
    Some((value, full, next))
}
