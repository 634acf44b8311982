//! The period doubling's defining system: the shooting equations `F(z, U, p) = 0` and the
//! test function `g(z, U, p) = 0` of the bordered monodromy shifted by the identity,
//!
//! ```text
//! [ M + I  b ] [ v ]   [ 0 ]            [ (M + I)ᵀ  c ] [ w ]   [ 0 ]
//! [ cᵀ     0 ] [ g ] = [ 1 ],           [ bᵀ        0 ] [ h ] = [ 1 ],
//! ```
//!
//! `M = Φ_{S−1} ⋯ Φ_0` the monodromy of the orbit's segment flows (`n × n`, no saltation
//! at the junctions: the fields of neighbouring regions agree on the band edges), `b`, `c`
//! the left and right null vectors of `M + I` at the last accepted point. `g = 0` exactly
//! where `M` has the multiplier −1 (Govaerts 2000, ch. 4, the minimally extended system
//! for a flip of a map, here the orbit's Poincaré map through its monodromy). `M` depends
//! on the durations, the airspeed and the parameter only (not on the start states):
//! `∂M/∂τ_k = Φ_{S−1} ⋯ Φ_{k+1} A_k Φ_k ⋯ Φ_0` analytically, the airspeed and parameter
//! derivatives by central differences (δU = 1e-6 U, δp = 1e-6 p_s), and
//! `∂g/∂y = −wᵀ (∂M/∂y) v`.

use nalgebra::{DMatrix, DVector};

use super::super::orbit::{segment_flow, system_at, Orbit};
use super::super::ContinuationError;
use super::fold::{assemble, shooting, test_function, Border, FoldSystem, Layout};
use super::model::ParameterModel;
use crate::statespace::StateSpace;

/// `M + I` of `orbit` on `ss` and, when asked, `∂M/∂τ_k` for every segment.
pub(crate) fn shifted_monodromy(
    ss: &StateSpace,
    orbit: &Orbit,
    durations: bool,
) -> (DMatrix<f64>, Vec<DMatrix<f64>>) {
    let n = ss.size();
    let flows: Vec<DMatrix<f64>> = orbit
        .segments
        .iter()
        .map(|seg| segment_flow(ss, seg.region, seg.duration).0)
        .collect();
    // before[k] = Φ_{k−1} ⋯ Φ_0 (before[0] = I).
    let mut before = vec![DMatrix::identity(n, n)];
    for phi in &flows {
        let last = before.last().expect("the identity first");
        before.push(phi * last);
    }
    let mut m = before.pop().expect("S + 1 products");
    let mut derivatives = Vec::new();
    if durations {
        // after = Φ_{S−1} ⋯ Φ_{k+1}, built from the last segment down.
        let mut after = DMatrix::identity(n, n);
        let mut reversed = Vec::with_capacity(flows.len());
        for (k, seg) in orbit.segments.iter().enumerate().rev() {
            let a = ss.region(seg.region).0;
            reversed.push(&after * a * &flows[k] * &before[k]);
            after *= &flows[k];
        }
        reversed.reverse();
        derivatives = reversed;
    }
    for i in 0..n {
        m[(i, i)] += 1.0;
    }
    (m, derivatives)
}

/// `M + I` at `y`, the system at its airspeed and parameter.
fn shifted_at(
    model: &ParameterModel,
    layout: &Layout,
    y: &DVector<f64>,
    du: f64,
    dp: f64,
) -> Result<DMatrix<f64>, ContinuationError> {
    let (orbit, p) = layout.orbit(y);
    let (airfoil, rfa) = model.at(p + dp)?;
    let ss = system_at(&airfoil, &rfa, orbit.velocity + du)?;
    Ok(shifted_monodromy(&ss, &orbit, false).0)
}

/// `M + I` of the orbit at `y` (for the border and the test function of a point).
pub(crate) fn shifted(
    model: &ParameterModel,
    layout: &Layout,
    y: &DVector<f64>,
) -> Result<DMatrix<f64>, ContinuationError> {
    shifted_at(model, layout, y, 0.0, 0.0)
}

/// The period-doubling system at `y`: `[F/D; g]` (`m + 1`), its Jacobian
/// (`(m + 1) × (m + 2)`, in the scaled unknowns of [`Layout`]) and the next border.
pub(crate) fn doubling_system(
    model: &ParameterModel,
    layout: &Layout,
    border: &Border,
    y: &DVector<f64>,
) -> Result<Option<FoldSystem>, ContinuationError> {
    let m = layout.m();
    let (r, j) = shooting(model, layout, y)?;
    let (orbit, p) = layout.orbit(y);
    let (airfoil, rfa) = model.at(p)?;
    let ss = system_at(&airfoil, &rfa, orbit.velocity)?;
    let (b, by_duration) = shifted_monodromy(&ss, &orbit, true);
    let Some((g, v, w)) = test_function(&b, border) else {
        return Ok(None);
    };
    let along = |d: &DMatrix<f64>| -(w.transpose() * d * &v)[(0, 0)];
    let mut gradient = DVector::zeros(m + 2);
    let s = orbit.segments.len();
    let n = ss.size();
    for (k, d) in by_duration.iter().enumerate() {
        let i = s * n + k;
        gradient[i] = along(d) * layout.sc.factor(i);
    }
    let du = 1e-6 * orbit.velocity;
    let dm = (shifted_at(model, layout, y, du, 0.0)? - shifted_at(model, layout, y, -du, 0.0)?)
        / (2.0 * du);
    gradient[m] = along(&dm) * layout.sc.factor(m);
    let dp = 1e-6 * layout.p_scale;
    let dm = (shifted_at(model, layout, y, 0.0, dp)? - shifted_at(model, layout, y, 0.0, -dp)?)
        / (2.0 * dp);
    gradient[m + 1] = along(&dm) * layout.p_scale;
    Ok(assemble(&r, &j, g, &gradient, &v, &w))
}
