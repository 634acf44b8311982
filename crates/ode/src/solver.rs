//! The adaptive integration loop with exact region switching.

use nalgebra::SVector;

use crate::control::{initial_step, Controller, Options};
use crate::error::OdeError;
use crate::observer::{DenseStep, Observer};
use crate::scan::{scan, Direction, SAMPLES};
use crate::step::{rk_step, RkStep};
use crate::switching::{enter_region, guard_rate_along};
use crate::system::SwitchedSystem;
use crate::tableau::ORDER;

/// Why an integration ended normally.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum StopReason {
    /// `t_end` was reached.
    End,
    /// An observer (normally a [`BoundGuard`](crate::BoundGuard)) stopped the run at a
    /// located time: the divergence bound was exceeded.
    Bound,
}

/// Work counters of one integration.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Stats {
    /// Accepted steps (a step redone to a crossing time counts once more).
    pub steps: usize,
    /// Rejected step attempts.
    pub rejections: usize,
    /// Evaluations of the vector field (`SwitchedSystem::rhs`).
    pub rhs_evaluations: usize,
    /// Region switches.
    pub switches: usize,
    /// Events reported by observers.
    pub events: usize,
}

/// Result of a successful integration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outcome<const N: usize, R> {
    /// Why the integration ended.
    pub reason: StopReason,
    /// Final time (`t_end`, or the located bound time).
    pub t: f64,
    /// Final state (integrated, not interpolated).
    pub x: SVector<f64, N>,
    /// Final region.
    pub region: R,
    /// Work counters.
    pub stats: Stats,
}

/// Consecutive switches closer than `1e-12·max(1,|t|)` in time before
/// [`OdeError::Chattering`].
const MAX_STALLED_SWITCHES: usize = 64;

/// Earliest crossing of any guard of `region` (falling below zero) within the step.
fn first_guard_crossing<S, const N: usize>(
    sys: &S,
    region: S::Region,
    st: &RkStep<N>,
    n_guards: usize,
) -> Option<(f64, usize)>
where
    S: SwitchedSystem<N>,
{
    // States and derivatives at the sample points, shared by all guards.
    let mut xs = [SVector::<f64, N>::zeros(); SAMPLES + 1];
    let mut ds = [SVector::<f64, N>::zeros(); SAMPLES + 1];
    let (ta, tb) = (st.t0, st.t1());
    for k in 0..=SAMPLES {
        let th = k as f64 / SAMPLES as f64;
        xs[k] = if k == 0 { st.x0 } else { st.state_at(th) };
        ds[k] = st.derivative_at(th);
    }
    let mut best: Option<(f64, usize)> = None;
    for g in 0..n_guards {
        let value = |t: f64| {
            let x = if t == ta {
                st.x0
            } else {
                st.state_at(st.theta(t))
            };
            sys.guard(region, g, t, &x)
        };
        let rate = |t: f64| guard_rate_along(sys, region, g, st, t);
        scan(
            ta,
            tb,
            |k, t| {
                let v = sys.guard(region, g, t, &xs[k]);
                let r = sys
                    .guard_rate(region, g, t, &xs[k], &ds[k])
                    .unwrap_or_else(|| guard_rate_along(sys, region, g, st, t));
                (v, r)
            },
            value,
            rate,
            Direction::Falling,
            None,
            |t, _| {
                match best {
                    Some((tb, _)) if tb <= t => {}
                    _ => best = Some((t, g)),
                }
                true
            },
        );
    }
    best
}

/// Integrate the switched system `sys` from `(t0, x0)` in `region` to `t_end > t0`.
///
/// Each step holds one region. After every accepted step the guards of the region are
/// searched on the 6th-order dense output (interior samples plus extremum detection, so an
/// enter-and-leave within one step is not missed); at the first crossing `t*` (Brent, to
/// ~2ε|t*|) the step is *redone* from its start with length `t* − t_n`, the region is
/// switched by [`SwitchedSystem::next_region`] and the integration restarts (fresh first
/// stage). See `enter_region` (in `switching.rs`) for the rule applied on the switching surface.
///
/// Observers see every accepted region-pure step; a [`BoundGuard`](crate::BoundGuard) stops
/// the run with [`StopReason::Bound`] at the located bound time (the final state is then
/// integrated to that time by a fresh step).
pub fn integrate<S, O, const N: usize>(
    sys: &S,
    region: S::Region,
    t0: f64,
    x0: SVector<f64, N>,
    t_end: f64,
    opts: &Options,
    mut observer: O,
) -> Result<Outcome<N, S::Region>, OdeError>
where
    S: SwitchedSystem<N>,
    O: Observer<N, S::Region>,
{
    opts.validate()?;
    if !(t0.is_finite() && t_end.is_finite() && t_end > t0) {
        return Err(OdeError::InvalidInterval { t0, t_end });
    }
    if !x0.iter().all(|v| v.is_finite()) {
        return Err(OdeError::NonFinite { t: t0 });
    }
    let mut stats = Stats::default();
    let mut t = t0;
    let mut x = x0;
    let (mut region, mut k1) = enter_region(sys, region, t, &x, &mut stats, &mut observer)?;
    if !k1.iter().all(|v| v.is_finite()) {
        return Err(OdeError::NonFinite { t });
    }
    let mut h = match opts.h_init {
        Some(h) => h,
        None => {
            stats.rhs_evaluations += 1;
            initial_step(opts, t, &x, &k1, ORDER, t_end - t0, |tt, y| {
                sys.rhs(region, tt, y)
            })
        }
    };
    let mut ctrl = Controller::new();
    let mut after_reject = false;
    let mut attempts = 0usize;
    let mut stalled = 0usize;
    let mut last_switch_t = f64::NEG_INFINITY;

    loop {
        if attempts >= opts.max_steps {
            return Err(OdeError::MaxStepsExceeded {
                t,
                max_steps: opts.max_steps,
            });
        }
        attempts += 1;
        let remaining = t_end - t;
        let h_min = opts.min_step.max(16.0 * f64::EPSILON * t.abs().max(1e-300));
        h = h.min(opts.max_step);
        let last = h >= remaining || remaining - h < h_min;
        if last {
            h = remaining;
        } else if h < h_min {
            return Err(OdeError::StepSizeUnderflow { t, h, h_min });
        }
        let f = |tt: f64, y: &SVector<f64, N>| sys.rhs(region, tt, y);
        let mut st = rk_step(f, t, &x, &k1, h);
        stats.rhs_evaluations += 8;
        let err = if st.x1.iter().all(|v| v.is_finite()) {
            opts.error_norm(&st.err, &x, &st.x1)
        } else {
            f64::INFINITY
        };
        let (accepted, fac) = ctrl.ratio(opts, err, after_reject);
        if !accepted {
            stats.rejections += 1;
            after_reject = true;
            h *= fac;
            if h < h_min {
                return Err(OdeError::StepSizeUnderflow { t, h, h_min });
            }
            continue;
        }
        after_reject = false;
        let h_next = h * fac;
        stats.steps += 1;

        let n_guards = sys.guard_count(region);
        let dense = n_guards > 0 || observer.wants_dense();
        if dense {
            st.extend_dense(f);
            stats.rhs_evaluations += 3;
        }
        let crossing = if n_guards > 0 {
            first_guard_crossing(sys, region, &st, n_guards)
        } else {
            None
        };
        if let Some((ts, _)) = crossing {
            // Redo the step exactly to the crossing: a fresh step from the step's start.
            st = rk_step(f, t, &x, &k1, ts - t);
            stats.rhs_evaluations += 8;
            stats.steps += 1;
            if dense {
                st.extend_dense(f);
                stats.rhs_evaluations += 3;
            }
        }
        let step_end = match crossing {
            Some((ts, _)) => ts,
            None if last => t_end,
            None => st.t1(),
        };

        // Observers.
        let mut view = DenseStep {
            step: &st,
            region,
            t_end: step_end,
        };
        let stop = observer
            .stop_time(&view)
            .filter(|ts| *ts <= step_end)
            .map(|ts| ts.max(t));
        if let Some(ts) = stop {
            view.t_end = ts;
        }
        stats.events += observer.observe(&view);
        if let Some(ts) = stop {
            let xs = if ts == step_end {
                st.x1
            } else {
                stats.rhs_evaluations += 8;
                rk_step(f, t, &x, &k1, ts - t).x1
            };
            return Ok(Outcome {
                reason: StopReason::Bound,
                t: ts,
                x: xs,
                region,
                stats,
            });
        }

        // Advance.
        t = step_end;
        x = st.x1;
        if !x.iter().all(|v| v.is_finite()) {
            return Err(OdeError::NonFinite { t });
        }
        h = h_next;
        match crossing {
            Some((_, g)) => {
                let from = region;
                let to = sys.next_region(region, g, t, &x);
                stats.switches += 1;
                observer.on_switch(t, &x, from, to);
                if t - last_switch_t <= 1e-12 * t.abs().max(1.0) {
                    stalled += 1;
                    if stalled > MAX_STALLED_SWITCHES {
                        return Err(OdeError::Chattering {
                            t,
                            switches: stalled,
                            region: format!("{to:?}"),
                        });
                    }
                } else {
                    stalled = 0;
                }
                last_switch_t = t;
                let (r, k) = enter_region(sys, to, t, &x, &mut stats, &mut observer)?;
                region = r;
                k1 = k;
                if !k1.iter().all(|v| v.is_finite()) {
                    return Err(OdeError::NonFinite { t });
                }
                if t >= t_end {
                    return Ok(Outcome {
                        reason: StopReason::End,
                        t,
                        x,
                        region,
                        stats,
                    });
                }
            }
            None => {
                k1 = st.k[8];
                if last {
                    return Ok(Outcome {
                        reason: StopReason::End,
                        t,
                        x,
                        region,
                        stats,
                    });
                }
            }
        }
    }
}
