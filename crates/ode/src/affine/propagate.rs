//! The propagation loop: output intervals, opened cells, crossings and the entry rule.

use nalgebra::SVector;

use super::cell::{guards, locate, needs_opening, Action, Guard};
use super::flow::ExactFlow;
use super::tangent::TangentSet;
use super::transition::{taylor, taylor_linear};
use crate::error::OdeError;
use crate::region::Region;
use crate::solver::{Stats, StopReason};

/// Immediate re-switches allowed at one point (as the Verner path's entry rule).
const MAX_IMMEDIATE_SWITCHES: usize = 8;
/// Consecutive switches closer than `1e-12·max(1, |t|)` before [`OdeError::Chattering`].
const MAX_STALLED_SWITCHES: usize = 64;

/// Options of [`propagate`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExactOptions {
    /// Propagated time from `t = 0`, s.
    pub duration: f64,
    /// Stop with [`StopReason::Bound`] where `|α|` first exceeds this (located).
    pub bound: Option<f64>,
}

/// What [`propagate`] reports besides its outcome.
pub trait ExactObserver<const N: usize> {
    /// The state at every output time `k·h` (`k = 0, 1, …`, `h` the output interval) up to
    /// the end or the stop.
    fn sample(&mut self, _t: f64, _x: &SVector<f64, N>) {}
    /// A located extremum of `α` (a zero of `α̇`): `maximum` when `α̇` goes from `+` to `−`.
    fn extremum(&mut self, _t: f64, _alpha: f64, _maximum: bool) {}
    /// A switch at `t` (located to round-off; also the immediate re-switches of the
    /// entry rule).
    fn switch(&mut self, _t: f64, _from: Region, _to: Region) {}
}

impl<const N: usize> ExactObserver<N> for () {}

/// The result of [`propagate`].
#[derive(Debug, Clone, PartialEq)]
pub struct ExactOutcome<const N: usize> {
    /// Why it ended.
    pub reason: StopReason,
    /// Final time (the duration, or the located bound time), s.
    pub t: f64,
    /// Final state.
    pub x: SVector<f64, N>,
    /// Final region.
    pub band: Region,
    /// Work: `steps` output intervals, `rhs_evaluations` matrix–vector products with an
    /// `N × N` operator (state and tangents), `switches`, `events` (extrema reported);
    /// `rejections` is always 0.
    pub stats: Stats,
    /// Cells opened (searched for events on their Taylor polynomial).
    pub opened_cells: usize,
    /// Time spent in `[Lower, Gap, Upper]` (by [`Region::index`]), s.
    pub time_in_band: [f64; 3],
}

impl<const N: usize> ExactOutcome<N> {
    /// The time average of `tr A` along the orbit (the sum of all Lyapunov exponents).
    pub fn mean_trace(&self, flow: &ExactFlow<N>) -> f64 {
        let total: f64 = self.time_in_band.iter().sum();
        (0..3)
            .map(|i| flow.regions[i].trace * self.time_in_band[i])
            .sum::<f64>()
            / total
    }
}

/// How the end state of a cell piece was computed (its tangent map is the same).
#[derive(Debug, Clone, Copy)]
enum Piece {
    /// One full cell, `Φ(h_c)`.
    Cell,
    /// A Taylor series over this time.
    Taylor(f64),
}

enum Flowed {
    Continue,
    Stop,
}

struct Run<'a, O, const N: usize> {
    flow: &'a ExactFlow<N>,
    observer: &'a mut O,
    tangents: &'a mut TangentSet<N>,
    bound: Option<f64>,
    x: SVector<f64, N>,
    band: Region,
    values: [f64; 3],
    t: f64,
    stats: Stats,
    opened: usize,
    time_in_band: [f64; 3],
    stalled: usize,
    last_switch: f64,
}

/// Propagate `x0` from `t = 0` over `options.duration` exactly: samples every
/// `flow.output_interval()`, extrema of `α`, switching at the band edges, the divergence
/// bound; `tangents` (possibly [`TangentSet::none`]) carried along. See the
/// [module docs](super).
///
/// On x86-64 CPUs with AVX2 and FMA the loop runs as code compiled for them (detected at
/// run time; the portable build targets SSE2 only). The numbers are the same bit for bit:
/// Rust never contracts `a·b + c` into a fused multiply-add on its own and never reorders
/// floating-point sums, so wider registers change the speed, not the arithmetic
/// (`propagate_is_the_same_with_and_without_avx2` checks it).
pub fn propagate<O, const N: usize>(
    flow: &ExactFlow<N>,
    x0: &SVector<f64, N>,
    options: &ExactOptions,
    observer: &mut O,
    tangents: &mut TangentSet<N>,
) -> Result<ExactOutcome<N>, OdeError>
where
    O: ExactObserver<N>,
{
    let job = Job {
        flow,
        x0,
        options,
        observer,
        tangents,
    };
    #[cfg(target_arch = "x86_64")]
    if wide_registers() {
        // SAFETY: AVX2 and FMA were detected on this CPU.
        return unsafe { propagate_avx2(job) };
    }
    propagate_portable(job)
}

/// The arguments of [`propagate`], passed on to one build of the loop.
pub(super) struct Job<'a, O, const N: usize> {
    pub flow: &'a ExactFlow<N>,
    pub x0: &'a SVector<f64, N>,
    pub options: &'a ExactOptions,
    pub observer: &'a mut O,
    pub tangents: &'a mut TangentSet<N>,
}

/// Whether this CPU runs the AVX2/FMA build of the loop.
#[cfg(target_arch = "x86_64")]
fn wide_registers() -> bool {
    use std::sync::OnceLock;
    static WIDE: OnceLock<bool> = OnceLock::new();
    *WIDE.get_or_init(|| {
        std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma")
    })
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
pub(super) unsafe fn propagate_avx2<O: ExactObserver<N>, const N: usize>(
    job: Job<'_, O, N>,
) -> Result<ExactOutcome<N>, OdeError> {
    propagate_portable(job)
}

/// The loop itself, inlined into each build of [`propagate`].
#[inline(always)]
pub(super) fn propagate_portable<O: ExactObserver<N>, const N: usize>(
    job: Job<'_, O, N>,
) -> Result<ExactOutcome<N>, OdeError> {
    let Job {
        flow,
        x0,
        options,
        observer,
        tangents,
    } = job;
    let duration = options.duration;
    if !(duration.is_finite() && duration > 0.0) {
        return Err(OdeError::InvalidInterval {
            t0: 0.0,
            t_end: duration,
        });
    }
    if !x0.iter().all(|v| v.is_finite()) {
        return Err(OdeError::NonFinite { t: 0.0 });
    }
    if let Some(b) = options.bound {
        if b.is_nan() || b <= 0.0 {
            return Err(OdeError::InvalidOptions("bound must be > 0"));
        }
    }
    if !tangents.is_empty() && !flow.continuous {
        return Err(OdeError::Discontinuous);
    }
    let mut run = Run {
        flow,
        observer,
        tangents,
        bound: options.bound,
        x: *x0,
        band: flow.region_of(flow.alpha(x0)),
        values: [0.0; 3],
        t: 0.0,
        stats: Stats::default(),
        opened: 0,
        time_in_band: [0.0; 3],
        stalled: 0,
        last_switch: f64::NEG_INFINITY,
    };
    run.band = run.enter(run.band)?;
    run.values = flow.values(run.band, &run.x);
    run.observer.sample(0.0, &run.x);
    let h = flow.h;
    let intervals = (duration / h * (1.0 + 4.0 * f64::EPSILON)).floor() as usize;
    for k in 0..intervals {
        let (t0, t1) = (k as f64 * h, (k + 1) as f64 * h);
        if let Flowed::Stop = run.interval(t0, t1)? {
            return Ok(run.finish(StopReason::Bound));
        }
        run.t = t1;
        if (k + 1) % flow.per_sample == 0 {
            run.observer.sample(t1, &run.x);
        }
        run.tangents.renormalize(t0, t1);
    }
    let t_last = intervals as f64 * h;
    if duration - t_last > 1e-12 * h {
        // The partial last interval, in Taylor pieces of at most one cell.
        let pieces = ((duration - t_last) / flow.h_cell).ceil().max(1.0) as usize;
        for j in 0..pieces {
            let ta = t_last + (duration - t_last) * j as f64 / pieces as f64;
            let tb = t_last + (duration - t_last) * (j + 1) as f64 / pieces as f64;
            let tau = tb - ta;
            let r = flow.region(run.band);
            let xb = taylor(&r.a, &r.b, &run.x, tau, flow.degree_for(tau));
            run.stats.rhs_evaluations += flow.degree_for(tau);
            if let Flowed::Stop = run.cell(ta, tb, xb, Piece::Taylor(tau))? {
                return Ok(run.finish(StopReason::Bound));
            }
        }
        run.tangents.renormalize(t_last, duration);
        run.t = duration;
    }
    Ok(run.finish(StopReason::End))
}

impl<O: ExactObserver<N>, const N: usize> Run<'_, O, N> {
    #[inline(always)]
    fn finish(self, reason: StopReason) -> ExactOutcome<N> {
        ExactOutcome {
            reason,
            t: self.t,
            x: self.x,
            band: self.band,
            stats: self.stats,
            opened_cells: self.opened,
            time_in_band: self.time_in_band,
        }
    }

    #[inline(always)]
    fn guards(&self, band: Region, out: &mut [Guard; 4]) -> usize {
        guards(band, self.flow.lower, self.flow.upper, self.bound, out)
    }

    /// One output interval `[t0, t1]`: one product with `Φ(h)` unless a cell may hold an
    /// event; then cell by cell.
    #[inline(always)]
    fn interval(&mut self, t0: f64, t1: f64) -> Result<Flowed, OdeError> {
        let flow = self.flow;
        let m = flow.cells;
        let band = self.band;
        let r = flow.region(band);
        let x1 = r.interval.apply(&self.x);
        self.stats.rhs_evaluations += 1;
        let v1 = flow.values(band, &x1);
        let mut g = [GUARD_NONE; 4];
        let ng = self.guards(band, &mut g);
        let mut previous = self.values;
        let mut open = false;
        for j in 1..=m {
            let current = if j < m {
                flow.grid_values(band, j, &self.x)
            } else {
                v1
            };
            if needs_opening(&g[..ng], &previous, &current, flow.h_cell) {
                open = true;
                break;
            }
            previous = current;
        }
        self.stats.steps += 1;
        if !open {
            self.x = x1;
            self.values = v1;
            self.time_in_band[band.index()] += t1 - t0;
            self.stats.rhs_evaluations += self.tangents.len();
            self.tangents.apply(|v| r.interval.apply_linear(v));
            return Ok(Flowed::Continue);
        }
        for j in 0..m {
            let ta = t0 + j as f64 * flow.h_cell;
            let tb = if j + 1 == m {
                t1
            } else {
                t0 + (j + 1) as f64 * flow.h_cell
            };
            let xb = flow.region(self.band).cell.apply(&self.x);
            self.stats.rhs_evaluations += 1;
            if let Flowed::Stop = self.cell(ta, tb, xb, Piece::Cell)? {
                return Ok(Flowed::Stop);
            }
        }
        Ok(Flowed::Continue)
    }

    /// One cell `[ta, tb]` from the current state, whose end state under the current band
    /// is `xb` (computed as `piece`): accept it, or locate its events, switch and go on
    /// with the rest of the cell in the new band.
    #[inline(always)]
    fn cell(
        &mut self,
        mut ta: f64,
        tb: f64,
        mut xb: SVector<f64, N>,
        mut piece: Piece,
    ) -> Result<Flowed, OdeError> {
        let flow = self.flow;
        loop {
            let band = self.band;
            let r = flow.region(band);
            let delta = tb - ta;
            let vb = flow.values(band, &xb);
            let mut g = [GUARD_NONE; 4];
            let ng = self.guards(band, &mut g);
            let found = if needs_opening(&g[..ng], &self.values, &vb, delta) {
                self.opened += 1;
                let p = flow.poly(band, &self.x);
                Some(locate(&p, &g[..ng], &self.values, &vb, delta))
            } else {
                None
            };
            if let Some(f) = &found {
                for e in f.extrema.iter().flatten() {
                    self.observer.extremum(ta + e.tau, e.alpha, e.maximum);
                    self.stats.events += 1;
                }
            }
            let crossing = found.and_then(|f| f.crossing);
            let Some((tau, action)) = crossing else {
                self.x = xb;
                self.values = vb;
                self.time_in_band[band.index()] += delta;
                self.advance_tangents(band, piece);
                return Ok(Flowed::Continue);
            };
            // The state at the crossing from the nearer end of the piece (the series
            // runs backwards from the end state as well): a shorter step, fewer terms.
            let back = delta - tau;
            let (from, step) = if back < tau {
                (&xb, -back)
            } else {
                (&self.x, tau)
            };
            let degree = flow.degree_for(step);
            let xs = taylor(&r.a, &r.b, from, step, degree);
            self.stats.rhs_evaluations += degree;
            self.advance_tangents(band, Piece::Taylor(tau));
            self.time_in_band[band.index()] += tau;
            self.x = xs;
            ta += tau;
            self.t = ta;
            match action {
                Action::Stop => {
                    self.values = flow.values(band, &xs);
                    return Ok(Flowed::Stop);
                }
                Action::Switch(to) => {
                    self.stats.switches += 1;
                    if ta - self.last_switch <= 1e-12 * ta.abs().max(1.0) {
                        self.stalled += 1;
                        if self.stalled > MAX_STALLED_SWITCHES {
                            return Err(OdeError::Chattering {
                                t: ta,
                                switches: self.stalled,
                                region: format!("{to:?}"),
                            });
                        }
                    } else {
                        self.stalled = 0;
                    }
                    self.last_switch = ta;
                    self.observer.switch(ta, band, to);
                    self.band = self.enter(to)?;
                }
            }
            self.values = flow.values(self.band, &self.x);
            let rest = tb - ta;
            let nr = flow.region(self.band);
            let degree = flow.degree_for(rest);
            xb = taylor(&nr.a, &nr.b, &self.x, rest, degree);
            self.stats.rhs_evaluations += degree;
            piece = Piece::Taylor(rest);
        }
    }

    #[inline(always)]
    fn advance_tangents(&mut self, band: Region, piece: Piece) {
        if self.tangents.is_empty() {
            return;
        }
        let r = self.flow.region(band);
        match piece {
            Piece::Cell => {
                self.stats.rhs_evaluations += self.tangents.len();
                self.tangents.apply(|v| r.cell.apply_linear(v));
            }
            Piece::Taylor(tau) => {
                let degree = self.flow.degree_for(tau);
                self.stats.rhs_evaluations += degree * self.tangents.len();
                self.tangents.apply(|v| taylor_linear(&r.a, v, tau, degree));
            }
        }
    }

    /// The entry rule at the current state: starting from `band`, switch on while a
    /// guard of the band is zero (to `8ε`) and the first non-zero derivative of `α` under
    /// its field leaves through it.
    fn enter(&mut self, mut band: Region) -> Result<Region, OdeError> {
        for _ in 0..=MAX_IMMEDIATE_SWITCHES {
            let mut g = [GUARD_NONE; 4];
            let ng = guards(band, self.flow.lower, self.flow.upper, None, &mut g);
            let p = self.flow.poly(band, &self.x);
            let alpha = p.a[0];
            let exit = g[..ng].iter().find(|guard| {
                let tol = 8.0 * f64::EPSILON * alpha.abs().max(guard.level.abs());
                if guard.value(alpha) > tol {
                    return false;
                }
                (1..=4)
                    .map(|k| guard.sigma * p.derivative_at_zero(k))
                    .find(|d| *d != 0.0)
                    .is_some_and(|d| d < 0.0)
            });
            match exit.map(|guard| guard.action) {
                Some(Action::Switch(to)) => {
                    self.stats.switches += 1;
                    self.observer.switch(self.t, band, to);
                    band = to;
                }
                _ => return Ok(band),
            }
        }
        Err(OdeError::Chattering {
            t: self.t,
            switches: MAX_IMMEDIATE_SWITCHES,
            region: format!("{band:?}"),
        })
    }
}

const GUARD_NONE: Guard = Guard {
    sigma: 1.0,
    level: 0.0,
    action: Action::Stop,
};
