//! The piecewise-smooth (switched) system interface.

use core::fmt::Debug;

use nalgebra::SVector;

/// A piecewise-smooth system: a vector field per discrete *region*, and per region a set of
/// scalar guard functions. The trajectory stays in a region while all its guards are ≥ 0;
/// when guard `k` of region `r` falls below zero the integrator switches to
/// `next_region(r, k, t*, x*)` at the located crossing time `t*`.
///
/// The region is held fixed during a step: all stages of a step (and of its interpolant)
/// evaluate `rhs` with the same region.
pub trait SwitchedSystem<const N: usize> {
    /// Discrete state.
    type Region: Copy + Eq + Debug;

    /// Vector field of `region` at `(t, x)`.
    fn rhs(&self, region: Self::Region, t: f64, x: &SVector<f64, N>) -> SVector<f64, N>;

    /// Number of guards of `region` (at most 64). Default: none (a smooth system).
    fn guard_count(&self, _region: Self::Region) -> usize {
        0
    }

    /// Value of guard `k` of `region`; ≥ 0 inside the region.
    fn guard(&self, _region: Self::Region, _k: usize, _t: f64, _x: &SVector<f64, N>) -> f64 {
        1.0
    }

    /// Time derivative of guard `k` along a trajectory through `x` with velocity `xdot`
    /// (`∇g · ẋ + ∂g/∂t`). `None` (default) makes the integrator use a central difference
    /// of the guard along the dense output instead.
    fn guard_rate(
        &self,
        _region: Self::Region,
        _k: usize,
        _t: f64,
        _x: &SVector<f64, N>,
        _xdot: &SVector<f64, N>,
    ) -> Option<f64> {
        None
    }

    /// Region entered when guard `k` of `region` crosses zero (downwards) at `(t, x)`.
    fn next_region(
        &self,
        region: Self::Region,
        _k: usize,
        _t: f64,
        _x: &SVector<f64, N>,
    ) -> Self::Region {
        region
    }
}

/// A smooth system `ẋ = f(t, x)` viewed as a switched system with a single region `()`.
#[derive(Debug, Clone, Copy)]
pub struct Smooth<F>(pub F);

impl<const N: usize, F> SwitchedSystem<N> for Smooth<F>
where
    F: Fn(f64, &SVector<f64, N>) -> SVector<f64, N>,
{
    type Region = ();
    fn rhs(&self, _region: (), t: f64, x: &SVector<f64, N>) -> SVector<f64, N> {
        (self.0)(t, x)
    }
}
