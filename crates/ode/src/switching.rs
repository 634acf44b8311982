//! Rules at a switching surface.
//!
//! **Entry rule** (applied at the start and after every switch, at the switching point
//! `(t*, x*)`): evaluate every guard `g` of the new region and its rate `ġ = ∇g·f_new(x*)`
//! under the *new* region's vector field. If some guard has `g ≤ 0` and `ġ < 0`, the new
//! field immediately leaves the region through that guard, so the region is switched again
//! (`next_region`) without taking a step; otherwise the region is entered. A guard that is
//! slightly negative by rounding (`g ≈ −1e-17`) but with `ġ ≥ 0` is harmless: crossings are
//! changes of sign class from `≥ 0` to `< 0`, so the guard must first become non-negative
//! before it can trigger again, and the start point of a step never counts as a crossing.
//! Exact tangency (`g ≤ 0`, `ġ = 0`) enters.
//!
//! **Anti-chattering**: more than 8 immediate re-switches at one point, or more than 64
//! consecutive switches each less than `1e-12·max(1,|t|)` after the previous one, end the
//! run with [`OdeError::Chattering`] (sliding motion is not supported) instead of looping.

use nalgebra::SVector;

use crate::error::OdeError;
use crate::observer::Observer;
use crate::solver::Stats;
use crate::step::RkStep;
use crate::system::SwitchedSystem;

/// Immediate re-switches allowed at one point.
const MAX_IMMEDIATE_SWITCHES: usize = 8;

/// Rate of guard `g` at `(t, x)` under velocity `xdot`: the system's exact rate, or a central
/// difference along the straight line `x ± δ ẋ` with `δ = √ε·max(1, |t|)`.
fn guard_rate_at<S, const N: usize>(
    sys: &S,
    region: S::Region,
    g: usize,
    t: f64,
    x: &SVector<f64, N>,
    xdot: &SVector<f64, N>,
) -> f64
where
    S: SwitchedSystem<N>,
{
    sys.guard_rate(region, g, t, x, xdot).unwrap_or_else(|| {
        let d = f64::EPSILON.sqrt() * t.abs().max(1.0);
        let p = sys.guard(region, g, t + d, &(x + xdot * d));
        let m = sys.guard(region, g, t - d, &(x - xdot * d));
        (p - m) / (2.0 * d)
    })
}

/// Rate of guard `g` along the dense output of `st` at `t` (exact rate from the
/// interpolant's derivative, or a central difference with δ = 1e-6 h along the interpolant).
pub(crate) fn guard_rate_along<S, const N: usize>(
    sys: &S,
    region: S::Region,
    g: usize,
    st: &RkStep<N>,
    t: f64,
) -> f64
where
    S: SwitchedSystem<N>,
{
    let th = st.theta(t);
    let x = st.state_at(th);
    let xd = st.derivative_at(th);
    sys.guard_rate(region, g, t, &x, &xd).unwrap_or_else(|| {
        let d = 1e-6 * st.h.abs();
        if d == 0.0 {
            return 0.0;
        }
        let p = sys.guard(region, g, t + d, &st.state_at(st.theta(t + d)));
        let m = sys.guard(region, g, t - d, &st.state_at(st.theta(t - d)));
        (p - m) / (2.0 * d)
    })
}

/// Apply the entry rule at `(t, x)` starting from `region`; returns the region entered and
/// its vector field at `(t, x)` (the first stage of the next step).
pub(crate) fn enter_region<S, O, const N: usize>(
    sys: &S,
    region: S::Region,
    t: f64,
    x: &SVector<f64, N>,
    stats: &mut Stats,
    observer: &mut O,
) -> Result<(S::Region, SVector<f64, N>), OdeError>
where
    S: SwitchedSystem<N>,
    O: Observer<N, S::Region>,
{
    let mut r = region;
    for _ in 0..=MAX_IMMEDIATE_SWITCHES {
        let xdot = sys.rhs(r, t, x);
        stats.rhs_evaluations += 1;
        let exit = (0..sys.guard_count(r))
            .find(|&g| sys.guard(r, g, t, x) <= 0.0 && guard_rate_at(sys, r, g, t, x, &xdot) < 0.0);
        match exit {
            None => return Ok((r, xdot)),
            Some(g) => {
                let to = sys.next_region(r, g, t, x);
                stats.switches += 1;
                observer.on_switch(t, x, r, to);
                r = to;
            }
        }
    }
    Err(OdeError::Chattering {
        t,
        switches: MAX_IMMEDIATE_SWITCHES,
        region: format!("{r:?}"),
    })
}
