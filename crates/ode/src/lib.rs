//! Verner 6(5) integrator with dense output and exact switching for piecewise-smooth
//! (switched) systems. No I/O, no aerodynamics.
//!
//! * [`tableau`]: Verner's "most efficient" 6(5) pair (DifferentialEquations.jl `Vern6`,
//!   9 stages, FSAL) and its 6th-order interpolant (3 extra stages).
//! * [`rk_step`]/[`RkStep`]: one step on stack data (`SVector<f64, N>`), dense output.
//! * [`Options`]: tolerances, PI step-size control, initial step (Hairer), step limits.
//! * [`SwitchedSystem`]: a vector field per discrete region and guard functions; the
//!   region is fixed within each step, crossings are located on the dense output and the
//!   step is redone exactly to the crossing ([`integrate`]).
//! * [`Region`]: below / inside / above a band `centre ± s` of a scalar output, the regions
//!   of the piecewise-affine [`DeadBand`] system and of the exact propagator
//!   ([`propagate`]); its index picks `A_r`, `b_r`.
//! * [`multi`]: the same for `M` switching outputs, each with its own band: the region
//!   [`Regions`] is the tuple of each output's [`Region`] (`3^M` pairs `A_r`, `b_r`),
//!   [`MultiDeadBand`] (a [`SwitchedSystem`], so [`integrate`] is its Verner path) and its
//!   exact propagator [`MultiExactFlow`] / [`propagate_multi`].
//! * [`Observer`]s outside the stepping loop: [`Sampler`] (fixed output interval),
//!   [`EventDetector`] (zeros of [`EventFn`]s, e.g. Poincaré points α̇ = 0),
//!   [`BoundGuard`] (divergence stop, [`StopReason::Bound`]).
//!
//! ```
//! use freeplay_ode::{integrate, DeadBand, Direction, EventDetector, Linear, Options, Region,
//!                    BoundGuard, Sampler, StopReason};
//! use nalgebra::{Matrix2, Vector2};
//!
//! // Dead-zone oscillator ẍ = −k (x ∓ s) outside |x| ≤ s, free flight inside.
//! let (k, s) = (4.0, 0.1);
//! let spring = Matrix2::new(0.0, 1.0, -k, 0.0);
//! let free = Matrix2::new(0.0, 1.0, 0.0, 0.0);
//! let sys = DeadBand {
//!     a: [spring, free, spring],
//!     b: [Vector2::new(0.0, -k * s), Vector2::zeros(), Vector2::new(0.0, k * s)],
//!     c: Vector2::new(1.0, 0.0),
//!     s,
//!     centre: 0.0,
//! };
//! let mut peaks = Vec::new();
//! let mut samples = 0;
//! let observers = (
//!     EventDetector::new(Linear::component(1), Direction::Falling, |e: &freeplay_ode::Event<2>| {
//!         peaks.push(e.t)
//!     }),
//!     Sampler::new(0.0, 0.01, |_t: f64, _x: &Vector2<f64>| samples += 1),
//!     BoundGuard::new(|_t: f64, x: &Vector2<f64>| 100.0 * s - x[0].abs()),
//! );
//! let out = integrate(&sys, Region::Gap, 0.0, Vector2::new(0.0, 1.0), 10.0,
//!                     &Options::default(), observers).unwrap();
//! assert_eq!(out.reason, StopReason::End);
//! assert!(out.stats.switches > 10);
//! assert!(!peaks.is_empty() && samples == 1001);
//! ```

pub mod affine;
pub mod control;
pub mod deadband;
pub mod error;
pub mod multi;
pub mod observer;
pub mod region;
pub mod scan;
pub mod solver;
pub mod step;
pub mod switching;
pub mod system;
pub mod tableau;

#[cfg(test)]
mod solver_tests;

pub use affine::{propagate, ExactFlow, ExactObserver, ExactOptions, ExactOutcome, TangentSet};
pub use control::Options;
pub use deadband::DeadBand;
pub use error::OdeError;
pub use multi::{
    propagate_multi, MultiDeadBand, MultiExactFlow, MultiExactObserver, MultiExactOptions,
    MultiExactOutcome, OutputSwitches, Regions,
};
pub use observer::{
    BoundGuard, DenseStep, Event, EventDetector, EventFn, Linear, Observer, Sampler,
};
pub use region::{Exit, Region};
pub use scan::Direction;
pub use solver::{integrate, Outcome, Stats, StopReason};
pub use step::{rk_step, RkStep};
pub use system::{Smooth, SwitchedSystem};
