//! Time-domain response of the piecewise-linear aeroelastic system with switching at
//! α = ±s, by one of two integrators of `freeplay-ode`:
//!
//! * [`Integrator::Exact`] (the default): the closed-form flow of each affine region,
//!   `x(t + h) = Φ_r(h)x(t) + Γ_r(h)` from the exponential of the augmented matrix, with
//!   crossings and extrema located to round-off on the flow itself
//!   ([`freeplay_ode::affine`]). No step-size control and no tolerance: one output sample
//!   is one matrix–vector product, whatever the stiffness of the model.
//! * [`Integrator::Verner`]: the adaptive Verner 6(5) pair with dense output and exact
//!   switching, for comparison (and for vector fields that are not piecewise affine).
//!
//! The state-space system of [`StateSpace`] is copied onto fixed-size stack matrices
//! (`SMatrix<f64, N, N>`, `N` the next size of a fixed ladder ≥ the state size, padded with
//! inert zero states), so the integration allocates nothing per step.

use nalgebra::{DVector, SMatrix, SVector};
use thiserror::Error;

use freeplay_ode::{
    integrate, propagate, BoundGuard, DeadBand, Direction, Event, EventDetector, ExactFlow,
    ExactObserver, ExactOptions, Linear, OdeError, Options, Sampler, Stats, StopReason, TangentSet,
};

use crate::statespace::StateSpace;
use multi::{advance as multi_advance, run_verner as multi_verner};

/// Options of [`simulate`].
#[derive(Debug, Clone, PartialEq)]
pub struct SimulationOptions {
    /// Simulated time, s.
    pub duration: f64,
    /// Output sample interval, s.
    pub output_interval: f64,
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance as a fraction of the initial state's largest component
    /// (the response is homogeneous in the initial amplitude).
    pub atol_ratio: f64,
    /// Divergence bound on |α| (rad): the run stops as divergent beyond it.
    pub divergence_bound: f64,
    /// The integrator (`rtol` and `atol_ratio` apply to [`Integrator::Verner`] only).
    pub integrator: Integrator,
}

/// Which integrator [`simulate`] uses.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Integrator {
    /// The exact piecewise-affine flow (closed form per region, crossings to round-off).
    #[default]
    Exact,
    /// Adaptive Verner 6(5) with dense output and exact switching.
    Verner,
}

impl Integrator {
    /// The name used in model, spec and command-line options.
    pub fn name(self) -> &'static str {
        match self {
            Integrator::Exact => "exact",
            Integrator::Verner => "verner",
        }
    }
}

impl SimulationOptions {
    /// Defaults for a run of `duration` seconds with divergence bound `bound` (rad):
    /// output every 1e-4 s, rtol 1e-8, atol 1e-10 of the initial state.
    pub fn new(duration: f64, bound: f64) -> Result<SimulationOptions, SimulationError> {
        let o = SimulationOptions {
            duration,
            output_interval: 1e-4,
            rtol: 1e-8,
            atol_ratio: 1e-10,
            divergence_bound: bound,
            integrator: Integrator::Exact,
        };
        o.validate()?;
        Ok(o)
    }

    /// Check every option.
    pub fn validate(&self) -> Result<(), SimulationError> {
        let positive = |field: &'static str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(SimulationError::Option {
                    field,
                    problem: format!("must be a finite number > 0, got {v}"),
                })
            }
        };
        positive("duration", self.duration)?;
        positive("output_interval", self.output_interval)?;
        positive("rtol", self.rtol)?;
        positive("atol_ratio", self.atol_ratio)?;
        positive("divergence_bound", self.divergence_bound)
    }
}

/// Errors of a simulation.
#[derive(Debug, Error)]
pub enum SimulationError {
    /// An option is out of range.
    #[error("{field} {problem}")]
    Option {
        /// The option.
        field: &'static str,
        /// What is wrong.
        problem: String,
    },
    /// The state is larger than the largest supported fixed size.
    #[error("state size {size} exceeds the supported maximum {max}")]
    StateTooLarge {
        /// State size.
        size: usize,
        /// The maximum.
        max: usize,
    },
    /// The integrator failed.
    #[error("integration failed: {0}")]
    Integration(#[from] OdeError),
    /// The output samples do not fit in memory (a raised `max_samples`).
    #[error(transparent)]
    Allocation(#[from] crate::limits::AllocationError),
}

/// One output sample (SI units, radians).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time, s.
    pub t: f64,
    /// Pitch α.
    pub alpha: f64,
    /// Pitch rate α̇.
    pub alpha_dot: f64,
    /// Plunge h (positive down).
    pub h: f64,
    /// Plunge rate ḣ.
    pub h_dot: f64,
    /// Leading-edge displacement (positive down).
    pub w_le: f64,
}

impl Sample {
    /// The sample at `t` of the state `x` with the output rows `rows` (α, α̇, h, ḣ, w_le,
    /// β, β̇: [`output_rows`]).
    #[inline(always)]
    fn at<const N: usize>(rows: &[SVector<f64, N>; 7], t: f64, x: &SVector<f64, N>) -> Sample {
        Sample {
            t,
            alpha: rows[0].dot(x),
            alpha_dot: rows[1].dot(x),
            h: rows[2].dot(x),
            h_dot: rows[3].dot(x),
            w_le: rows[4].dot(x),
        }
    }
}

/// A located zero of the switching output's rate ([`crate::statespace::Outputs::band_rate`]:
/// α̇, or the flap's β̇ with the nonlinearity on its hinge): `maximum` when it goes from + to −.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoincarePoint {
    /// Time, s.
    pub t: f64,
    /// The switching output at the crossing (pitch α, or the flap's β), rad.
    pub alpha: f64,
    /// A maximum of α (else a minimum).
    pub maximum: bool,
}

/// How a run ended (serialized in lowercase: `"end"`, `"divergent"`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Stop {
    /// Reached the requested duration.
    End,
    /// |α| exceeded the divergence bound.
    Divergent,
}

/// The result of [`simulate`].
#[derive(Debug, Clone)]
pub struct Simulation {
    /// How it ended.
    pub stop: Stop,
    /// Final time, s.
    pub final_time: f64,
    /// Fixed-interval samples from the dense output.
    pub samples: Vec<Sample>,
    /// Every α̇ = 0 crossing.
    pub poincare: Vec<PoincarePoint>,
    /// Integrator work.
    pub stats: Stats,
    /// Final state.
    pub final_state: DVector<f64>,
    /// The flap rotation β (rad, trailing edge down) at each sample; empty without a flap.
    pub beta: Vec<f64>,
    /// The flap rate β̇ (rad/s) at each sample; empty without a flap.
    pub beta_dot: Vec<f64>,
    /// Switches of each switching output (the classified nonlinearity's first, then each
    /// secondary one's: [`StateSpace::secondary`]); with one nonlinearity `[switches]`.
    pub output_switches: Vec<usize>,
}

/// State sizes with compiled integrators; a system is padded to the next one. 72–108 are
/// the full-order seed model (18 DOF) with 2–4 lags.
pub const STATE_SIZES: [usize; 14] = [4, 6, 8, 12, 16, 18, 24, 30, 36, 48, 60, 72, 90, 108];

/// Return `f::<N>(args)` for the smallest compiled state size `N` ≥ `n` (the sizes of
/// [`STATE_SIZES`], listed again here because const generics need literals), or
/// [`SimulationError::StateTooLarge`].
macro_rules! with_state_size {
    ($n:expr, $f:ident $args:tt) => {
        with_state_size!(@sizes $n, $f $args; 4, 6, 8, 12, 16, 18, 24, 30, 36, 48, 60, 72, 90, 108)
    };
    (@sizes $n:expr, $f:ident $args:tt; $($size:literal),*) => {{
        let n = $n;
        $(if n <= $size {
            return $f::<$size> $args;
        })*
        Err(SimulationError::StateTooLarge {
            size: n,
            max: STATE_SIZES[STATE_SIZES.len() - 1],
        })
    }};
}

/// Integrate `ss` from `x0` over `options.duration` with `options.integrator`.
pub fn simulate(
    ss: &StateSpace,
    x0: &DVector<f64>,
    options: &SimulationOptions,
) -> Result<Simulation, SimulationError> {
    options.validate()?;
    let several = !ss.secondary.is_empty();
    match (options.integrator, several) {
        (Integrator::Exact, _) => with_state_size!(ss.size(), run_exact_only(ss, x0, options)),
        (Integrator::Verner, false) => with_state_size!(ss.size(), run(ss, x0, options)),
        (Integrator::Verner, true) => {
            with_state_size!(ss.size(), multi_verner(ss, x0, options))
        }
    }
}

/// Lyapunov exponents of the response from the tangent flow of the exact propagator.
#[derive(Debug, Clone, PartialEq)]
pub struct TangentLyapunov {
    /// Exponents, 1/s, the largest first (one, or the whole spectrum).
    pub exponents: Vec<f64>,
    /// Measured time, s.
    pub measured_time: f64,
    /// The time average of `tr A` along the orbit, 1/s (the sum of the whole spectrum).
    pub mean_trace: f64,
}

/// How many Lyapunov exponents [`simulate_with_tangents`] measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TangentRequest {
    /// None.
    None,
    /// The largest (one tangent vector).
    Largest,
    /// All of them (one tangent vector per state, re-orthonormalised every sample).
    Spectrum,
}

/// [`simulate`] with the exact propagator, carrying tangent vectors along the trajectory
/// and measuring their growth from `measure_from` (s) to the end: the largest Lyapunov
/// exponent or the whole spectrum. The tangent map is the product of the regions'
/// transition matrices split at the crossing times: the freeplay moment `K_α(α ∓ s)` is
/// continuous across α = ±s, so the variational equation has no jump there (the saltation
/// matrix is the identity; see [`freeplay_ode::affine`]).
pub fn simulate_with_tangents(
    ss: &StateSpace,
    x0: &DVector<f64>,
    options: &SimulationOptions,
    request: TangentRequest,
    measure_from: f64,
) -> Result<(Simulation, Option<TangentLyapunov>), SimulationError> {
    options.validate()?;
    if !(measure_from.is_finite() && measure_from >= 0.0 && measure_from < options.duration) {
        return Err(SimulationError::Option {
            field: "measure_from",
            problem: format!("must be in [0, duration), got {measure_from}"),
        });
    }
    with_state_size!(
        ss.size(),
        run_exact(ss, x0, options, (request, measure_from))
    )
}

/// Advance `state` (length `ss.size()`) by `duration` seconds without output, with
/// relative tolerance `rtol` and absolute tolerance `atol`. For the Benettin companion
/// trajectories of the Lyapunov exponent ([`AeroFlow`]).
pub fn advance(
    ss: &StateSpace,
    state: &mut [f64],
    duration: f64,
    rtol: f64,
    atol: f64,
) -> Result<Stats, SimulationError> {
    if ss.secondary.is_empty() {
        with_state_size!(ss.size(), advance_fixed(ss, state, duration, rtol, atol))
    } else {
        with_state_size!(ss.size(), multi_advance(ss, state, duration, rtol, atol))
    }
}

/// The single-output switched system of `ss` for the exact propagator and Verner: its
/// three regions' matrices and forcings and the band output, zero-padded to `N ≥
/// ss.size()` states; the band `|c·x − offset| ≤ gap` (rad, or m on plunge).
pub fn dead_band<const N: usize>(ss: &StateSpace) -> DeadBand<N> {
    DeadBand {
        a: ss.a.each_ref().map(padded_matrix::<N>),
        b: ss.b.each_ref().map(padded_vector::<N>),
        c: padded_vector::<N>(&ss.outputs.band),
        s: ss.gap,
        centre: ss.law.offset,
    }
}

fn advance_fixed<const N: usize>(
    ss: &StateSpace,
    state: &mut [f64],
    duration: f64,
    rtol: f64,
    atol: f64,
) -> Result<Stats, SimulationError> {
    let system = dead_band::<N>(ss);
    advance_system(
        &system,
        |x| system.region_of(x),
        state,
        duration,
        (rtol, atol),
    )
}

/// Advance `state` by `duration` s on `system` (its region at a state by `region_of`) by
/// Verner with tolerances `(rtol, atol)`, without output.
fn advance_system<const N: usize, S: freeplay_ode::SwitchedSystem<N>>(
    system: &S,
    region_of: impl Fn(&SVector<f64, N>) -> S::Region,
    state: &mut [f64],
    duration: f64,
    (rtol, atol): (f64, f64),
) -> Result<Stats, SimulationError> {
    let mut start = SVector::<f64, N>::zeros();
    start.rows_mut(0, state.len()).copy_from_slice(state);
    let region = region_of(&start);
    let outcome = integrate(
        system,
        region,
        0.0,
        start,
        duration,
        &Options::new(rtol, atol)?,
        (),
    )?;
    state.copy_from_slice(&outcome.x.as_slice()[..state.len()]);
    Ok(outcome.stats)
}

/// The aeroelastic system as a [`freeplay_classify::Flow`] for the two-trajectory
/// Benettin estimate of the largest Lyapunov exponent. A failed step fills the state with
/// NaN (the estimate then reports it).
#[derive(Debug, Clone)]
pub struct AeroFlow<'a> {
    /// The system.
    pub state_space: &'a StateSpace,
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
}

impl freeplay_classify::Flow for AeroFlow<'_> {
    fn dim(&self) -> usize {
        self.state_space.size()
    }

    fn advance(&mut self, _t: f64, state: &mut [f64], dt: f64) {
        if advance(self.state_space, state, dt, self.rtol, self.atol).is_err() {
            state.iter_mut().for_each(|x| *x = f64::NAN);
        }
    }
}

/// The output rows α, α̇, h, ḣ, w_le, β and β̇ (zero without a flap) padded to `N`.
fn output_rows<const N: usize>(ss: &StateSpace) -> [SVector<f64, N>; 7] {
    let o = &ss.outputs;
    let none = DVector::zeros(o.alpha.len());
    let beta = o.beta.as_ref().unwrap_or(&none);
    let beta_dot = o.beta_dot.as_ref().unwrap_or(&none);
    [
        &o.alpha,
        &o.alpha_dot,
        &o.h,
        &o.h_dot,
        &o.w_le,
        beta,
        beta_dot,
    ]
    .map(padded_vector::<N>)
}

fn padded_matrix<const N: usize>(m: &nalgebra::DMatrix<f64>) -> SMatrix<f64, N, N> {
    let mut out = SMatrix::<f64, N, N>::zeros();
    out.view_mut((0, 0), (m.nrows(), m.ncols())).copy_from(m);
    out
}

fn padded_vector<const N: usize>(v: &DVector<f64>) -> SVector<f64, N> {
    let mut out = SVector::<f64, N>::zeros();
    out.rows_mut(0, v.len()).copy_from(v);
    out
}

/// Room for every output sample of the run, refused (not aborted) when a raised
/// `max_samples` asks for more than the machine can give.
fn sample_buffer(options: &SimulationOptions) -> Result<Vec<Sample>, SimulationError> {
    let wanted = crate::limits::sample_capacity(options.duration, options.output_interval);
    let mut samples = Vec::new();
    crate::limits::try_reserve(&mut samples, wanted, || format!("{wanted} output samples"))?;
    Ok(samples)
}

fn run<const N: usize>(
    ss: &StateSpace,
    x0: &DVector<f64>,
    options: &SimulationOptions,
) -> Result<Simulation, SimulationError> {
    let system = dead_band::<N>(ss);
    let region = system.region_of(&padded_vector::<N>(x0));
    // The divergence bound is on the switching output (pitch, or the flap with its hinge
    // nonlinear), as in the exact propagator.
    let bounded = vec![padded_vector::<N>(&ss.outputs.band)];
    verner(ss, x0, options, (&system, region), bounded, ())
}

/// The Verner response of `system` (starting in `region`) from `x0`: samples, the section
/// at the switching output's rate zeros (pitch, or the flap with its hinge nonlinear, as
/// in the exact propagator), the divergence bound on each of the outputs `bounded`, and
/// `extra` observing too.
fn verner<const N: usize, S, O>(
    ss: &StateSpace,
    x0: &DVector<f64>,
    options: &SimulationOptions,
    (system, region): (&S, S::Region),
    bounded: Vec<SVector<f64, N>>,
    extra: O,
) -> Result<Simulation, SimulationError>
where
    S: freeplay_ode::SwitchedSystem<N>,
    S::Region: Copy,
    O: freeplay_ode::Observer<N, S::Region>,
{
    let n = ss.size();
    let start = padded_vector::<N>(x0);
    let rows = output_rows::<N>(ss);
    let band_row = padded_vector::<N>(&ss.outputs.band);
    let band_rate_row = padded_vector::<N>(&ss.outputs.band_rate);
    let scale = x0.amax().max(f64::MIN_POSITIVE);
    let ode_options = Options::new(options.rtol, options.atol_ratio * scale)?;
    let mut samples = sample_buffer(options)?;
    let has_flap = ss.outputs.beta.is_some();
    let mut flap = (Vec::new(), Vec::new());
    let mut poincare = Vec::new();
    let bound = options.divergence_bound;
    let outcome = {
        let observers = (
            Sampler::new(
                0.0,
                options.output_interval,
                |t: f64, x: &SVector<f64, N>| {
                    samples.push(Sample::at(&rows, t, x));
                    if has_flap {
                        flap.0.push(rows[5].dot(x));
                        flap.1.push(rows[6].dot(x));
                    }
                },
            ),
            EventDetector::new(
                Linear::new(band_rate_row, 0.0),
                Direction::Either,
                |e: &Event<N>| {
                    poincare.push(PoincarePoint {
                        t: e.t,
                        alpha: band_row.dot(&e.x),
                        maximum: e.direction == Direction::Falling,
                    })
                },
            ),
            BoundGuard::new(move |_t: f64, x: &SVector<f64, N>| {
                let first = bound - bounded[0].dot(x).abs();
                bounded[1..]
                    .iter()
                    .fold(first, |m, c| m.min(bound - c.dot(x).abs()))
            }),
            extra,
        );
        integrate(
            system,
            region,
            0.0,
            start,
            options.duration,
            &ode_options,
            observers,
        )?
    };
    Ok(Simulation::finished(
        (outcome.reason, outcome.t, &outcome.x.as_slice()[..n]),
        samples,
        poincare,
        outcome.stats,
        flap,
    ))
}

impl Simulation {
    /// `max |β|` (rad) of the flap over the samples at `t ≥ after` (s); `None` without a
    /// flap or without samples there.
    pub fn beta_max_abs(&self, after: f64) -> Option<f64> {
        self.samples
            .iter()
            .zip(&self.beta)
            .filter(|(p, _)| p.t >= after)
            .map(|(_, b)| b.abs())
            .reduce(f64::max)
    }

    /// The result of a run that ended for `reason` at `t` in `state` (the first `n`
    /// components of the padded state), with the flap's `(β, β̇)` samples (empty without a
    /// flap); one switching output.
    fn finished(
        (reason, t, state): (StopReason, f64, &[f64]),
        samples: Vec<Sample>,
        poincare: Vec<PoincarePoint>,
        stats: Stats,
        (beta, beta_dot): (Vec<f64>, Vec<f64>),
    ) -> Simulation {
        Simulation {
            stop: match reason {
                StopReason::End => Stop::End,
                StopReason::Bound => Stop::Divergent,
            },
            final_time: t,
            samples,
            poincare,
            stats,
            final_state: DVector::from_column_slice(state),
            beta,
            beta_dot,
            output_switches: vec![stats.switches],
        }
    }
}

/// A tangent set of `request` for `n` states, measured from `measure_from` (s).
fn tangent_set<const N: usize>(
    request: TangentRequest,
    n: usize,
    measure_from: f64,
) -> TangentSet<N> {
    match request {
        TangentRequest::None => TangentSet::none(),
        TangentRequest::Largest => TangentSet::largest(n, measure_from),
        TangentRequest::Spectrum => TangentSet::spectrum(n, measure_from),
    }
}

/// The exponents `tangents` measured, with the orbit's mean trace; `None` when nothing
/// was measured.
fn measured<const N: usize>(
    tangents: &TangentSet<N>,
    mean_trace: impl FnOnce() -> f64,
) -> Option<TangentLyapunov> {
    (!tangents.is_empty() && tangents.measured_time() > 0.0).then(|| TangentLyapunov {
        exponents: tangents.exponents(),
        measured_time: tangents.measured_time(),
        mean_trace: mean_trace(),
    })
}

/// Collects samples and Poincaré points from the exact propagator.
struct ExactRecorder<'a, const N: usize> {
    rows: [SVector<f64, N>; 7],
    samples: &'a mut Vec<Sample>,
    flap: Option<&'a mut (Vec<f64>, Vec<f64>)>,
    poincare: &'a mut Vec<PoincarePoint>,
}

impl<const N: usize> ExactObserver<N> for ExactRecorder<'_, N> {
    #[inline(always)]
    fn sample(&mut self, t: f64, x: &SVector<f64, N>) {
        self.samples.push(Sample::at(&self.rows, t, x));
        if let Some((beta, beta_dot)) = self.flap.as_deref_mut() {
            beta.push(self.rows[5].dot(x));
            beta_dot.push(self.rows[6].dot(x));
        }
    }

    fn extremum(&mut self, t: f64, alpha: f64, maximum: bool) {
        self.poincare.push(PoincarePoint { t, alpha, maximum });
    }
}

fn run_exact_only<const N: usize>(
    ss: &StateSpace,
    x0: &DVector<f64>,
    options: &SimulationOptions,
) -> Result<Simulation, SimulationError> {
    run_exact::<N>(ss, x0, options, (TangentRequest::None, 0.0)).map(|(sim, _)| sim)
}

fn run_exact<const N: usize>(
    ss: &StateSpace,
    x0: &DVector<f64>,
    options: &SimulationOptions,
    (request, measure_from): (TangentRequest, f64),
) -> Result<(Simulation, Option<TangentLyapunov>), SimulationError> {
    if !ss.secondary.is_empty() {
        return multi::run_exact::<N>(ss, x0, options, (request, measure_from));
    }
    let n = ss.size();
    let system = dead_band::<N>(ss);
    let flow = ExactFlow::new(&system, options.output_interval)?;
    let start = padded_vector::<N>(x0);
    let rows = output_rows::<N>(ss);
    let mut samples = sample_buffer(options)?;
    let mut flap = (Vec::new(), Vec::new());
    let mut poincare = Vec::new();
    let mut tangents = tangent_set::<N>(request, n, measure_from);
    let outcome = {
        let mut recorder = ExactRecorder {
            rows,
            samples: &mut samples,
            flap: ss.outputs.beta.as_ref().map(|_| &mut flap),
            poincare: &mut poincare,
        };
        propagate(
            &flow,
            &start,
            &ExactOptions {
                duration: options.duration,
                bound: Some(options.divergence_bound),
            },
            &mut recorder,
            &mut tangents,
        )?
    };
    let lyapunov = measured(&tangents, || outcome.mean_trace(&flow));
    let simulation = Simulation::finished(
        (outcome.reason, outcome.t, &outcome.x.as_slice()[..n]),
        samples,
        poincare,
        outcome.stats,
        flap,
    );
    Ok((simulation, lyapunov))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Airfoil, ModelSpec};

    use crate::test_support::seed;

    fn run_case(airfoil: &Airfoil, u: f64, gap: f64, a0: f64, duration: f64) -> Simulation {
        let rfa = airfoil.fit_rfa(0.0).unwrap();
        let ss = StateSpace::new(airfoil, &rfa, u, gap).unwrap();
        let x0 = ss.initial_state(airfoil, a0).unwrap();
        let bound = 100.0 * gap.max(a0);
        simulate(&ss, &x0, &SimulationOptions::new(duration, bound).unwrap()).unwrap()
    }

    /// Linear region exactness on the real system: with s = 0 (linear model) the response
    /// equals e^{At}x₀ (nalgebra's matrix exponential) to the tolerance scale: 1e-6 of the
    /// initial amplitude after 0.05 s (about 5 cycles) at rtol 1e-8.
    #[test]
    fn linear_response_matches_matrix_exponential() {
        let airfoil = seed("rigid", 2400);
        let rfa = airfoil.fit_rfa(0.0).unwrap();
        let ss = StateSpace::new(&airfoil, &rfa, 150.0, 0.0).unwrap();
        let a0 = 0.01;
        let x0 = ss.initial_state(&airfoil, a0).unwrap();
        let sim = simulate(&ss, &x0, &SimulationOptions::new(0.05, 1.0).unwrap()).unwrap();
        let exact = (&ss.a[freeplay_ode::Region::Upper.index()] * 0.05).exp() * &x0;
        let alpha_exact = ss.outputs.alpha.dot(&exact);
        let alpha = ss.outputs.alpha.dot(&sim.final_state);
        assert!(
            (alpha - alpha_exact).abs() < 1e-6 * a0,
            "{alpha} vs {alpha_exact}"
        );
    }

    /// Homogeneity: with no preload, scaling s and α₀ together scales the whole response
    /// (1e-9 relative: the tolerances scale with the initial state, the step sequence and
    /// switching times are then identical up to round-off).
    #[test]
    fn response_is_homogeneous_in_gap_and_amplitude() {
        let airfoil = seed("rigid", 2400);
        let s = 0.5f64.to_radians();
        let one = run_case(&airfoil, 180.0, s, 2.0 * s, 0.1);
        let three = run_case(&airfoil, 180.0, 3.0 * s, 6.0 * s, 0.1);
        assert!(one.stats.switches > 4, "switches {}", one.stats.switches);
        assert_eq!(one.samples.len(), three.samples.len());
        let peak = one
            .samples
            .iter()
            .map(|p| p.alpha.abs())
            .fold(0.0, f64::max);
        for (a, b) in one.samples.iter().zip(&three.samples) {
            assert!(
                (3.0 * a.alpha - b.alpha).abs() < 1e-9 * 3.0 * peak,
                "t={}",
                a.t
            );
        }
    }

    /// At U = 0 with zero damping the freeplay system's energy (kinetic + strain of the
    /// nominal structure + freeplay potential ½K_α(|α| − s)² outside the gap) is conserved
    /// over 1000 cycles of the lowest mode: to 1e-8 relative by Verner at rtol 1e-11, to
    /// 1e-10 by the exact flow (round-off only).
    #[test]
    fn energy_is_conserved_in_vacuo() {
        let text = std::fs::read_to_string(format!(
            "{}/../../sweeps/models/flexible-ka2400.json",
            env!("CARGO_MANIFEST_DIR")
        ))
        .unwrap()
        .replace("\"damping_ratio\": 0.005", "\"damping_ratio\": 0.0");
        let airfoil = Airfoil::new(&ModelSpec::from_json(&text).unwrap()).unwrap();
        let rfa = airfoil.fit_rfa(0.0).unwrap();
        let s = 0.5f64.to_radians();
        let ss = StateSpace::new(&airfoil, &rfa, 0.0, s).unwrap();
        let x0 = ss.initial_state(&airfoil, 10.0 * s).unwrap();
        let n = ss.modes;
        let st = &airfoil.structure;
        let gm = airfoil.basis.generalized_mass(st);
        let gk0 = airfoil.basis.generalized_nominal_stiffness(st);
        let energy = |x: &DVector<f64>| {
            let v = x.rows(0, n);
            let u = x.rows(n, n);
            let alpha = airfoil.basis.pitch_row.dot(&u);
            let stretch = (alpha.abs() - s).max(0.0);
            0.5 * (v.transpose() * &gm * v)[0]
                + 0.5 * (u.transpose() * &gk0 * u)[0]
                + 0.5 * st.pitch_stiffness * stretch * stretch
        };
        let f_low = airfoil.basis.linear_frequencies(st).unwrap()[0] / std::f64::consts::TAU;
        let duration = 1000.0 / f_low;
        let e0 = energy(&x0);
        for (integrator, tolerance) in [(Integrator::Verner, 1e-8), (Integrator::Exact, 1e-10)] {
            let mut options = SimulationOptions::new(duration, 1.0).unwrap();
            options.rtol = 1e-11;
            options.atol_ratio = 1e-13;
            options.output_interval = duration / 10.0;
            options.integrator = integrator;
            let sim = simulate(&ss, &x0, &options).unwrap();
            let e1 = energy(&sim.final_state);
            eprintln!(
                "{integrator:?}: energy drift {:.2e} over 1000 cycles, {} switches, {:?}",
                (e1 - e0) / e0,
                sim.stats.switches,
                sim.stats
            );
            assert!(sim.stats.switches > 1000, "{}", sim.stats.switches);
            assert!(
                ((e1 - e0) / e0).abs() < tolerance,
                "drift {}",
                (e1 - e0) / e0
            );
        }
    }

    /// docs/physics.md: above some speed the gap is statically unstable and the rigid section
    /// settles just outside it at α* = K_α·s/(K_α − q·c²·c_m,α) (c_m,α the steady moment
    /// slope about the EA, here the DLM's, which the RFA reproduces exactly at k = 0; plunge
    /// carries no steady aerodynamic moment). The damped response must end there after
    /// 3 s: to 1e-13 relative (measured 9.6e-15 at 150 m/s, 2.5e-15 at 180: the aeroelastic
    /// modes have decayed to round-off), pitch rate below 1e-10 α* (measured 1.1e-11).
    #[test]
    fn damped_response_settles_on_the_offset_equilibrium() {
        let airfoil = seed("rigid", 2400);
        let s = 0.5f64.to_radians();
        let cm_alpha = airfoil
            .aero
            .section_coefficients(0.0, 0.0)
            .unwrap()
            .cm_alpha
            .re;
        let c = airfoil.structure.chord;
        let ka = airfoil.structure.pitch_stiffness;
        for u in [150.0, 180.0] {
            let sim = run_case(&airfoil, u, s, s, 3.0);
            let q = 0.5 * airfoil.spec.aero.air_density * u * u;
            let expected = ka * s / (ka - q * c * c * cm_alpha);
            let last = sim.samples.last().unwrap();
            eprintln!(
                "U {u}: settled α/s {:.8}, closed form {:.8}, rel {:.1e}, α̇/α* {:.1e}",
                last.alpha / s,
                expected / s,
                (last.alpha - expected).abs() / expected,
                last.alpha_dot.abs() / expected
            );
            assert_eq!(sim.stop, Stop::End);
            assert!(
                (last.alpha - expected).abs() < 1e-13 * expected,
                "U {u}: {} vs {expected}",
                last.alpha
            );
            assert!(last.alpha_dot.abs() < 1e-10 * expected);
        }
    }
}

#[cfg(test)]
mod validation {
    use super::*;
    use crate::Airfoil;

    use crate::test_support::seed;

    /// Seed Fig. 8: free (in vacuo) response of the fictitious-mass model against the full
    /// 18-DOF model, linear (s = 0) and α₀/s = 10, from the same physical initial condition,
    /// leading-edge displacement over 20 ms (≈ 3 cycles of the lowest mode). Linear: the
    /// 4-mode model is within 1 % of the peak (measured 0.45 %). With the freeplay every
    /// impact on the spring excites modes the 4-mode basis drops: measured 3.4 % with 4
    /// modes, required < 5 %, and the difference must shrink as modes are added (6, 8):
    /// a convergence study towards the full model.
    #[test]
    fn fictitious_mass_model_matches_full_model_in_vacuo() {
        let reduced = seed("flexible", 2400);
        let full = reduced.full_order().unwrap();
        let rfa = reduced.fit_rfa(0.0).unwrap();
        let s = 0.5f64.to_radians();
        let history = |airfoil: &Airfoil, gap: f64| {
            let ss = StateSpace::new(airfoil, &rfa, 0.0, gap).unwrap();
            let x0 = ss.initial_state(airfoil, 10.0 * s).unwrap();
            let mut options = SimulationOptions::new(0.02, 1.0).unwrap();
            options.rtol = 1e-10;
            simulate(&ss, &x0, &options).unwrap().samples
        };
        let with_modes = |modes: usize| {
            let mut spec = reduced.spec.clone();
            spec.reduction.modes = modes.into();
            Airfoil::new(&spec).unwrap()
        };
        for (gap, tolerance) in [(0.0, 0.01), (s, 0.05)] {
            let reference = history(&full, gap);
            let peak = reference.iter().map(|p| p.w_le.abs()).fold(0.0, f64::max);
            let mut previous = f64::INFINITY;
            for modes in [4, 6, 8] {
                let h = history(&with_modes(modes), gap);
                let worst = h
                    .iter()
                    .zip(&reference)
                    .map(|(a, b)| (a.w_le - b.w_le).abs())
                    .fold(0.0, f64::max)
                    / peak;
                eprintln!("gap {gap}, {modes} modes: max |Δw_le| / peak = {worst:.3e}");
                if modes == 4 {
                    assert!(worst < tolerance, "gap {gap}: {worst}");
                }
                assert!(
                    worst < previous,
                    "gap {gap}, {modes} modes: {worst} ≥ {previous}"
                );
                previous = worst;
            }
        }
    }

    /// Linear sanity: below the state-space flutter speed the linear model decays; 5 %
    /// above it grows at the rate of the unstable eigenvalue (the envelope's log slope over
    /// the last 0.2 s, where that mode dominates, within 1e-9 of Re λ relative: measured
    /// 8.9e-11).
    #[test]
    fn linear_model_decays_below_and_grows_above_flutter() {
        let airfoil = seed("rigid", 2400);
        let rfa = airfoil.fit_rfa(0.0).unwrap();
        let uf = StateSpace::flutter_speed(&airfoil, &rfa, 400.0, 80)
            .unwrap()
            .unwrap();
        eprintln!("rigid K_α = 2400 state-space flutter speed {uf:.3} m/s");
        let a0 = 1e-3;
        let peaks = |u: f64, duration: f64| {
            let ss = StateSpace::new(&airfoil, &rfa, u, 0.0).unwrap();
            let x0 = ss.initial_state(&airfoil, a0).unwrap();
            let sim = simulate(&ss, &x0, &SimulationOptions::new(duration, 1e6).unwrap()).unwrap();
            let growth = ss
                .linear_eigenvalues()
                .iter()
                .map(|l| l.re)
                .fold(f64::NEG_INFINITY, f64::max);
            let maxima: Vec<(f64, f64)> = sim
                .poincare
                .iter()
                .filter(|p| p.maximum)
                .map(|p| (p.t, p.alpha.abs()))
                .collect();
            (maxima, growth)
        };
        let (below, g_below) = peaks(0.95 * uf, 1.0);
        assert!(g_below < 0.0);
        assert!(below.last().unwrap().1 < 0.5 * below[0].1.max(a0));
        let (above, g_above) = peaks(1.05 * uf, 0.6);
        assert!(g_above > 0.0);
        let tail: Vec<_> = above.iter().filter(|p| p.0 > 0.4).collect();
        let (first, last) = (tail[0], tail[tail.len() - 1]);
        let rate = (last.1 / first.1).ln() / (last.0 - first.0);
        eprintln!(
            "growth: envelope {rate:.3} 1/s, eigenvalue {g_above:.3} 1/s ({:.1e} relative)",
            (rate - g_above).abs() / g_above
        );
        assert!(
            (rate - g_above).abs() < 1e-9 * g_above,
            "{rate} vs {g_above}"
        );
    }
}

#[path = "simulate_multi.rs"]
mod multi;

#[cfg(test)]
#[path = "simulate_exact_tests.rs"]
mod exact_tests;

#[cfg(test)]
#[path = "several_tests.rs"]
mod several_tests;

#[cfg(test)]
#[path = "plunge_tests.rs"]
mod plunge_tests;
