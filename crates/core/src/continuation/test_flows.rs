//! Reference flows shared by the continuation tests: Verner at rtol 1e-12, and the
//! finite-difference monodromy built from it.

use nalgebra::{DMatrix, DVector};

use crate::simulate::{simulate, Integrator, SimulationOptions, Stop};
use crate::statespace::StateSpace;

/// Integrate `x0` over `duration` with Verner at rtol 1e-12. The divergence bound is
/// 1e3 × the state's size (at least 1 rad), and the run must reach `duration`: a run stopped
/// at its bound would return a state short of `duration` (a closure of 0 at t = 0).
pub(super) fn verner(ss: &StateSpace, x0: &DVector<f64>, duration: f64) -> DVector<f64> {
    let mut o = SimulationOptions::new(duration, 1e3 * x0.amax().max(1.0)).unwrap();
    o.integrator = Integrator::Verner;
    o.rtol = 1e-12;
    o.atol_ratio = 1e-14;
    o.output_interval = duration / 4.0;
    let run = simulate(ss, x0, &o).unwrap();
    assert_eq!(run.stop, Stop::End, "the Verner reference stopped early");
    run.final_state
}

/// The monodromy over `period` from `x0` by central differences of [`verner`], each state
/// component moved by ε = 1e-6 of the state's size (truncation ~ε², rounding ~1e-12/ε).
pub(super) fn fd_monodromy(ss: &StateSpace, x0: &DVector<f64>, period: f64) -> DMatrix<f64> {
    let n = x0.len();
    let eps = 1e-6 * x0.amax();
    let mut fd = DMatrix::zeros(n, n);
    for i in 0..n {
        let (mut p, mut q) = (x0.clone(), x0.clone());
        p[i] += eps;
        q[i] -= eps;
        let col = (verner(ss, &p, period) - verner(ss, &q, period)) / (2.0 * eps);
        fd.column_mut(i).copy_from(&col);
    }
    fd
}
