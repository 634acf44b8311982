//! The defining system of a boundary's kind: the shooting equations and the test function
//! of the matrix that is singular on the curve (fold: the airspeed-free shooting Jacobian,
//! `fold.rs`; period doubling: the monodromy plus the identity, `doubling.rs`), or the
//! grazing conditions (`graze.rs`), or the complex pair on the unit circle (`torus.rs`).

use nalgebra::{DMatrix, DVector};

use super::super::ContinuationError;
use super::doubling::{doubling_system, shifted};
use super::fold::{fold_system, shooting, test_function, Border, FoldSystem, Layout};
use super::graze::grazing_system;
use super::model::ParameterModel;
use super::torus::torus_system;
use super::BifurcationKind;

/// The system of `kind` at `y`: `[F/D; g]`, its Jacobian and the next border (`None` where
/// the bordered matrix is singular).
pub(crate) fn defining_system(
    kind: BifurcationKind,
    model: &ParameterModel,
    layout: &Layout,
    border: &Border,
    y: &DVector<f64>,
) -> Result<Option<FoldSystem>, ContinuationError> {
    match kind {
        BifurcationKind::PeriodDoubling => doubling_system(model, layout, border, y),
        BifurcationKind::Grazing => grazing_system(model, layout, border, y),
        BifurcationKind::NeimarkSacker => torus_system(model, layout, border, y),
        _ => fold_system(model, layout, border, y),
    }
}

/// The matrix that is singular where the condition of `kind` holds, at `y`: the scaled
/// airspeed-free shooting Jacobian (fold) or `M + I` (period doubling).
pub(crate) fn condition_matrix(
    kind: BifurcationKind,
    model: &ParameterModel,
    layout: &Layout,
    y: &DVector<f64>,
) -> Result<DMatrix<f64>, ContinuationError> {
    match kind {
        BifurcationKind::PeriodDoubling => shifted(model, layout, y),
        _ => {
            let m = layout.m();
            Ok(shooting(model, layout, y)?.1.columns(0, m).into_owned())
        }
    }
}

/// The test function of `kind` at `y` with `border`, and the border for the next point
/// (`None` where the bordered matrix is singular).
pub(crate) fn test_value(
    kind: BifurcationKind,
    model: &ParameterModel,
    layout: &Layout,
    border: &Border,
    y: &DVector<f64>,
) -> Result<Option<(f64, Border)>, ContinuationError> {
    let a = condition_matrix(kind, model, layout, y)?;
    Ok(test_function(&a, border).and_then(|(g, v, w)| {
        let (nv, nw) = (v.norm(), w.norm());
        (nv > 0.0 && nw > 0.0 && nv.is_finite() && nw.is_finite()).then(|| {
            (
                g,
                Border {
                    b: w / nw,
                    c: v / nv,
                },
            )
        })
    }))
}
