//! Newton's method on a boundary's defining system: at a fixed parameter (locating the
//! bifurcation on a one-parameter branch), and on the hyperplane normal to the curve's
//! tangent (the pseudo-arclength corrector).

use nalgebra::{DMatrix, DVector};

use super::super::arclength::admissible;
use super::super::ContinuationError;
use super::fold::{Border, Layout};
use super::model::ParameterModel;
use super::system::defining_system;

/// Residual tolerance: the shooting rows over the state scale and the test function.
const RESIDUAL: f64 = 1e-10;
/// Step tolerance in the scaled unknowns.
const STEP: f64 = 1e-10;

/// A corrected point: `y`, the iterations taken, the border for the next point.
pub(crate) struct Corrected {
    pub(crate) y: DVector<f64>,
    pub(crate) iterations: usize,
    pub(crate) border: Border,
    /// The Jacobian of the defining system at `y`.
    pub(crate) jacobian: DMatrix<f64>,
}

/// Newton on `[G(y); row·(y − anchor)] = 0` from `guess`: `row` is the tangent (the
/// pseudo-arclength corrector) or the parameter's unit vector (fixed parameter).
pub(crate) fn newton(
    model: &ParameterModel,
    layout: &Layout,
    border: &Border,
    guess: &DVector<f64>,
    row: &DVector<f64>,
    iterations: usize,
) -> Result<Option<Corrected>, ContinuationError> {
    let anchor = guess.clone();
    let mut y = guess.clone();
    let mut last = f64::INFINITY;
    let n = y.len();
    for iteration in 1..=iterations {
        if !admissible(&layout.orbit(&y).0) {
            return Ok(None);
        }
        let Some((value, j, _)) = defining_system(layout.condition, model, layout, border, &y)?
        else {
            return Ok(None);
        };
        let mut a = DMatrix::zeros(n, n);
        a.view_mut((0, 0), (n - 1, n)).copy_from(&j);
        a.row_mut(n - 1).copy_from(&row.transpose());
        let mut rhs = DVector::zeros(n);
        rhs.rows_mut(0, n - 1).copy_from(&(-&value));
        rhs[n - 1] = -row.dot(&(&y - &anchor));
        let Some(step) = a.lu().solve(&rhs) else {
            return Ok(None);
        };
        y += &step;
        let size = step.amax();
        if size < STEP && value.amax() < RESIDUAL {
            let Some((value, jacobian, next)) =
                defining_system(layout.condition, model, layout, border, &y)?
            else {
                return Ok(None);
            };
            if value.amax() < RESIDUAL {
                return Ok(Some(Corrected {
                    y,
                    iterations: iteration,
                    border: next,
                    jacobian,
                }));
            }
        }
        if !size.is_finite() || (size > 4.0 * last && iteration > 2) {
            return Ok(None);
        }
        last = size;
    }
    Ok(None)
}
