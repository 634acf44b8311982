//! Observers: everything that *watches* the solution without changing it — fixed-interval
//! samples, located events (e.g. Poincaré points α̇ = 0), and the divergence bound.
//!
//! After each accepted, region-pure step the solver hands the observer a [`DenseStep`] (the
//! step's continuous extension). Observers live outside the stepping loop, so samples and
//! events can be streamed to a callback without being stored.

use nalgebra::SVector;

use crate::scan::{scan, Direction, SAMPLES};
use crate::step::RkStep;

/// Read-only view of one accepted step and its dense output, restricted to
/// `[t_start(), t_end()]`.
#[derive(Debug, Clone, Copy)]
pub struct DenseStep<'a, const N: usize, R> {
    pub(crate) step: &'a RkStep<N>,
    pub(crate) region: R,
    pub(crate) t_end: f64,
}

impl<'a, const N: usize, R: Copy> DenseStep<'a, N, R> {
    /// Start of the step.
    pub fn t_start(&self) -> f64 {
        self.step.t0
    }
    /// End of the observed part of the step (the step end, or the stop time).
    pub fn t_end(&self) -> f64 {
        self.t_end
    }
    /// Region of the whole step.
    pub fn region(&self) -> R {
        self.region
    }
    /// State at the start of the step.
    pub fn x_start(&self) -> &SVector<f64, N> {
        &self.step.x0
    }
    /// Interpolated state at `t` (6th order when the interpolant was computed, which the
    /// solver does whenever the observer [`wants_dense`](Observer::wants_dense) or the region
    /// has guards; cubic Hermite otherwise).
    pub fn state(&self, t: f64) -> SVector<f64, N> {
        if t == self.step.t0 {
            return self.step.x0;
        }
        self.step.state_at(self.step.theta(t))
    }
    /// Interpolated time derivative at `t`.
    pub fn derivative(&self, t: f64) -> SVector<f64, N> {
        self.step.derivative_at(self.step.theta(t))
    }
    /// The underlying step (stages, error estimate).
    pub fn raw(&self) -> &RkStep<N> {
        self.step
    }
}

/// Watches the integration. All methods but [`observe`](Observer::observe) have defaults.
pub trait Observer<const N: usize, R> {
    /// Whether the 6th-order interpolant is needed (3 extra field evaluations per step).
    fn wants_dense(&self) -> bool {
        true
    }
    /// Called first for each step: return `Some(t)` to end the integration at `t` within the
    /// step (reported as [`StopReason::Bound`](crate::StopReason::Bound)).
    fn stop_time(&mut self, _step: &DenseStep<'_, N, R>) -> Option<f64> {
        None
    }
    /// Called for each accepted step (truncated at the stop time, if any). Returns the
    /// number of events reported (summed into [`Stats::events`](crate::Stats::events)).
    fn observe(&mut self, step: &DenseStep<'_, N, R>) -> usize;
    /// Called at each region switch.
    fn on_switch(&mut self, _t: f64, _x: &SVector<f64, N>, _from: R, _to: R) {}
}

impl<const N: usize, R> Observer<N, R> for () {
    fn wants_dense(&self) -> bool {
        false
    }
    fn observe(&mut self, _step: &DenseStep<'_, N, R>) -> usize {
        0
    }
}

impl<const N: usize, R, O: Observer<N, R> + ?Sized> Observer<N, R> for &mut O {
    fn wants_dense(&self) -> bool {
        (**self).wants_dense()
    }
    fn stop_time(&mut self, step: &DenseStep<'_, N, R>) -> Option<f64> {
        (**self).stop_time(step)
    }
    fn observe(&mut self, step: &DenseStep<'_, N, R>) -> usize {
        (**self).observe(step)
    }
    fn on_switch(&mut self, t: f64, x: &SVector<f64, N>, from: R, to: R) {
        (**self).on_switch(t, x, from, to)
    }
}

macro_rules! tuple_observer {
    ($($name:ident . $idx:tt),+) => {
        impl<const N: usize, R: Copy, $($name: Observer<N, R>),+> Observer<N, R> for ($($name,)+) {
            fn wants_dense(&self) -> bool {
                false $(|| self.$idx.wants_dense())+
            }
            fn stop_time(&mut self, step: &DenseStep<'_, N, R>) -> Option<f64> {
                let mut t: Option<f64> = None;
                $(
                    if let Some(s) = self.$idx.stop_time(step) {
                        t = Some(t.map_or(s, |u| u.min(s)));
                    }
                )+
                t
            }
            fn observe(&mut self, step: &DenseStep<'_, N, R>) -> usize {
                0 $(+ self.$idx.observe(step))+
            }
            fn on_switch(&mut self, t: f64, x: &SVector<f64, N>, from: R, to: R) {
                $(self.$idx.on_switch(t, x, from, to);)+
            }
        }
    };
}
tuple_observer!(A.0);
tuple_observer!(A.0, B.1);
tuple_observer!(A.0, B.1, C.2);
tuple_observer!(A.0, B.1, C.2, D.3);

/// A scalar function of `(t, x)` whose zeros are events (or whose sign is a bound).
pub trait EventFn<const N: usize> {
    /// Value at `(t, x)`.
    fn value(&self, t: f64, x: &SVector<f64, N>) -> f64;
    /// Time derivative along a trajectory with velocity `xdot`; `None` (default) makes the
    /// observer use a central difference along the dense output.
    fn rate(&self, _t: f64, _x: &SVector<f64, N>, _xdot: &SVector<f64, N>) -> Option<f64> {
        None
    }
}

impl<const N: usize, F: Fn(f64, &SVector<f64, N>) -> f64> EventFn<N> for F {
    fn value(&self, t: f64, x: &SVector<f64, N>) -> f64 {
        self(t, x)
    }
}

/// The linear functional `c·x + offset` (e.g. α̇ = c_dot·x for Poincaré points α̇ = 0),
/// with its exact rate `c·ẋ`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Linear<const N: usize> {
    /// Coefficients.
    pub c: SVector<f64, N>,
    /// Constant term.
    pub offset: f64,
}

impl<const N: usize> Linear<N> {
    /// `c·x + offset`.
    pub fn new(c: SVector<f64, N>, offset: f64) -> Self {
        Self { c, offset }
    }
    /// The functional `x[i]`.
    pub fn component(i: usize) -> Self {
        let mut c = SVector::<f64, N>::zeros();
        c[i] = 1.0;
        Self { c, offset: 0.0 }
    }
}

impl<const N: usize> EventFn<N> for Linear<N> {
    fn value(&self, _t: f64, x: &SVector<f64, N>) -> f64 {
        self.c.dot(x) + self.offset
    }
    fn rate(&self, _t: f64, _x: &SVector<f64, N>, xdot: &SVector<f64, N>) -> Option<f64> {
        Some(self.c.dot(xdot))
    }
}

/// Value of `e` along the dense output at `t`.
fn value_along<const N: usize, E: EventFn<N>>(e: &E, s: &RkStep<N>, t: f64) -> f64 {
    let x = if t == s.t0 {
        s.x0
    } else {
        s.state_at(s.theta(t))
    };
    e.value(t, &x)
}

/// Time derivative of `e` along the dense output at `t` (exact rate, or central difference
/// with δ = 1e-6 h: truncation ~1e-12 h² f''' and rounding ~1e-13/1e-6 relative, ample for
/// the sign tests and extremum location that use it).
fn rate_along<const N: usize, E: EventFn<N>>(e: &E, s: &RkStep<N>, t: f64) -> f64 {
    let th = s.theta(t);
    let x = s.state_at(th);
    let xd = s.derivative_at(th);
    e.rate(t, &x, &xd).unwrap_or_else(|| {
        let d = 1e-6 * s.h.abs();
        if d == 0.0 {
            return 0.0;
        }
        let vp = e.value(t + d, &s.state_at(s.theta(t + d)));
        let vm = e.value(t - d, &s.state_at(s.theta(t - d)));
        (vp - vm) / (2.0 * d)
    })
}

/// Scan `[ta, tb]` of a step for crossings of `e`.
pub(crate) fn scan_fn<const N: usize, E: EventFn<N>, C: FnMut(f64, Direction) -> bool>(
    e: &E,
    s: &RkStep<N>,
    ta: f64,
    tb: f64,
    dir: Direction,
    start: Option<f64>,
    found: C,
) -> f64 {
    scan(
        ta,
        tb,
        |_, t| (value_along(e, s, t), rate_along(e, s, t)),
        |t| value_along(e, s, t),
        |t| rate_along(e, s, t),
        dir,
        start,
        found,
    )
}

/// Calls `f(t, x)` at `t0, t0 + dt, t0 + 2dt, …` with states from the dense output
/// (times are `t0 + k·dt`, not accumulated).
#[derive(Debug, Clone)]
pub struct Sampler<F> {
    t0: f64,
    dt: f64,
    next: u64,
    f: F,
}

impl<F> Sampler<F> {
    /// Sample every `dt > 0` starting at `t0`.
    pub fn new(t0: f64, dt: f64, f: F) -> Self {
        assert!(dt > 0.0 && dt.is_finite(), "sampling interval must be > 0");
        Self { t0, dt, next: 0, f }
    }
    /// Number of samples delivered so far.
    pub fn count(&self) -> u64 {
        self.next
    }
    /// Give back the callback.
    pub fn into_inner(self) -> F {
        self.f
    }
}

impl<const N: usize, R: Copy, F: FnMut(f64, &SVector<f64, N>)> Observer<N, R> for Sampler<F> {
    fn observe(&mut self, step: &DenseStep<'_, N, R>) -> usize {
        loop {
            let t = self.t0 + self.next as f64 * self.dt;
            if t > step.t_end() {
                break;
            }
            if t >= step.t_start() {
                let x = step.state(t);
                (self.f)(t, &x);
            }
            self.next += 1;
        }
        0
    }
}

/// A located event.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Event<const N: usize> {
    /// Event time.
    pub t: f64,
    /// State at the event (from the dense output).
    pub x: SVector<f64, N>,
    /// Direction of the crossing (`Rising` or `Falling`).
    pub direction: Direction,
}

/// Locates zeros of an [`EventFn`] in a given direction on the dense output and passes each
/// [`Event`] to a callback, in time order. A zero is a change of sign class (`≥ 0` vs `< 0`);
/// the value at a step boundary is carried over, so an event on a boundary is reported once.
#[derive(Debug, Clone)]
pub struct EventDetector<E, F> {
    func: E,
    direction: Direction,
    callback: F,
    last: Option<(f64, f64)>,
    count: usize,
}

impl<E, F> EventDetector<E, F> {
    /// Report zeros of `func` crossing in `direction` to `callback`.
    pub fn new(func: E, direction: Direction, callback: F) -> Self {
        Self {
            func,
            direction,
            callback,
            last: None,
            count: 0,
        }
    }
    /// Number of events reported.
    pub fn count(&self) -> usize {
        self.count
    }
    /// Give back the callback.
    pub fn into_inner(self) -> F {
        self.callback
    }
}

impl<const N: usize, R: Copy, E: EventFn<N>, F: FnMut(&Event<N>)> Observer<N, R>
    for EventDetector<E, F>
{
    fn observe(&mut self, step: &DenseStep<'_, N, R>) -> usize {
        let ta = step.t_start();
        let start = self.last.filter(|(t, _)| *t == ta).map(|(_, v)| v);
        let s = step.raw();
        let mut n = 0;
        let (func, cb) = (&self.func, &mut self.callback);
        let end = scan_fn(func, s, ta, step.t_end(), self.direction, start, |t, d| {
            let x = if t == s.t0 {
                s.x0
            } else {
                s.state_at(s.theta(t))
            };
            cb(&Event { t, x, direction: d });
            n += 1;
            false
        });
        self.last = Some((step.t_end(), end));
        self.count += n;
        n
    }
}

/// Divergence guard: ends the integration ([`StopReason::Bound`](crate::StopReason::Bound))
/// at the first time the function falls below zero (it must be ≥ 0 inside the admissible
/// set, e.g. `100 s − |α|`), located on the dense output like any event.
#[derive(Debug, Clone)]
pub struct BoundGuard<E> {
    func: E,
}

impl<E> BoundGuard<E> {
    /// Stop when `func < 0`.
    pub fn new(func: E) -> Self {
        Self { func }
    }
}

impl<const N: usize, R: Copy, E: EventFn<N>> Observer<N, R> for BoundGuard<E> {
    fn stop_time(&mut self, step: &DenseStep<'_, N, R>) -> Option<f64> {
        let s = step.raw();
        let ta = step.t_start();
        if value_along(&self.func, s, ta) < 0.0 {
            return Some(ta);
        }
        let mut hit = None;
        scan_fn(
            &self.func,
            s,
            ta,
            step.t_end(),
            Direction::Falling,
            None,
            |t, _| {
                hit = Some(t);
                true
            },
        );
        hit
    }
    fn observe(&mut self, _step: &DenseStep<'_, N, R>) -> usize {
        0
    }
}

/// Samples per step used by the crossing search (exposed for documentation).
pub const SCAN_SAMPLES: usize = SAMPLES;
