//! The time response of a system with several nonlinearities ([`StateSpace::secondary`]
//! non-empty): the product regions of every output's band ([`freeplay_ode::multi`]), by the
//! exact flow ([`propagate_multi`]) or by Verner with every output's switching
//! ([`MultiDeadBand`] as a switched system).
//!
//! Output 0 is the switched spring's (the classified nonlinearity: its extrema are the
//! Poincaré points, as with one nonlinearity), outputs `1…` the secondary springs' in
//! order. The divergence bound applies to every output, scaled by each secondary's
//! [`crate::statespace::SecondarySpring::bound_scale`] (1 between angles; a plunge output's
//! bound is the angle's arc at one semichord).

use nalgebra::{DVector, SVector};

use freeplay_ode::{
    propagate_multi, MultiDeadBand, MultiExactFlow, MultiExactObserver, MultiExactOptions,
    OutputSwitches, Regions, Stats,
};

use super::{
    advance_system, measured, output_rows, padded_matrix, padded_vector, sample_buffer,
    tangent_set, verner, PoincarePoint, Sample, Simulation, SimulationError, SimulationOptions,
    TangentLyapunov, TangentRequest,
};
use crate::statespace::StateSpace;

/// The number of outputs the compiled multi-output paths take: the switched spring and
/// one secondary (any two of pitch, plunge and flap).
pub(super) const OUTPUTS: usize = 2;

/// Refuse a system with more outputs than [`OUTPUTS`].
pub(super) fn check_outputs(ss: &StateSpace) -> Result<(), SimulationError> {
    let m = 1 + ss.secondary.len();
    if m == OUTPUTS {
        Ok(())
    } else {
        Err(SimulationError::Option {
            field: "nonlinearities",
            problem: format!("{m} switching outputs: the time response takes 1 or {OUTPUTS}"),
        })
    }
}

/// The divergence bound of output `j` for the switched output's `bound`.
fn bound_of(ss: &StateSpace, j: usize, bound: f64) -> f64 {
    if j == 0 {
        bound
    } else {
        bound * ss.secondary[j - 1].bound_scale
    }
}

/// The system as [`MultiDeadBand`] padded to `N`: output 0 the switched spring's, then
/// each secondary spring's, each product region's field [`StateSpace::product_field`].
fn multi_dead_band<const N: usize, const M: usize>(ss: &StateSpace) -> MultiDeadBand<N, M> {
    let laws: [_; M] = std::array::from_fn(|j| {
        if j == 0 {
            ss.law
        } else {
            ss.secondary[j - 1].law
        }
    });
    let c = std::array::from_fn(|j| {
        padded_vector::<N>(if j == 0 {
            &ss.outputs.band
        } else {
            &ss.secondary[j - 1].band
        })
    });
    MultiDeadBand::from_fn(
        c,
        laws.map(|l| l.half_gap),
        laws.map(|l| l.offset),
        |r: Regions<M>| {
            let (a, b) = ss.product_field(&r.0);
            (padded_matrix::<N>(&a), padded_vector::<N>(&b))
        },
    )
}

/// Collects samples, output 0's extrema and each output's switches from the exact
/// propagator.
struct Recorder<'a, const N: usize> {
    rows: [SVector<f64, N>; 7],
    samples: &'a mut Vec<Sample>,
    flap: Option<&'a mut (Vec<f64>, Vec<f64>)>,
    poincare: &'a mut Vec<PoincarePoint>,
}

impl<const N: usize, const M: usize> MultiExactObserver<N, M> for Recorder<'_, N> {
    fn sample(&mut self, t: f64, x: &SVector<f64, N>) {
        self.samples.push(Sample::at(&self.rows, t, x));
        if let Some((beta, beta_dot)) = self.flap.as_deref_mut() {
            beta.push(self.rows[5].dot(x));
            beta_dot.push(self.rows[6].dot(x));
        }
    }

    fn extremum(&mut self, t: f64, j: usize, alpha: f64, maximum: bool) {
        if j == 0 {
            self.poincare.push(PoincarePoint { t, alpha, maximum });
        }
    }
}

/// The exact response (and tangent exponents) of a system with several outputs.
pub(super) fn run_exact<const N: usize>(
    ss: &StateSpace,
    x0: &DVector<f64>,
    options: &SimulationOptions,
    (request, measure_from): (TangentRequest, f64),
) -> Result<(Simulation, Option<TangentLyapunov>), SimulationError> {
    check_outputs(ss)?;
    let n = ss.size();
    let system = multi_dead_band::<N, OUTPUTS>(ss);
    let flow = MultiExactFlow::new(&system, options.output_interval)?;
    let start = padded_vector::<N>(x0);
    let mut samples = sample_buffer(options)?;
    let mut flap = (Vec::new(), Vec::new());
    let mut poincare = Vec::new();
    let mut tangents = tangent_set::<N>(request, n, measure_from);
    let outcome = {
        let mut recorder = Recorder {
            rows: output_rows::<N>(ss),
            samples: &mut samples,
            flap: ss.outputs.beta.as_ref().map(|_| &mut flap),
            poincare: &mut poincare,
        };
        propagate_multi(
            &flow,
            &start,
            &MultiExactOptions {
                duration: options.duration,
                bound: std::array::from_fn(|j| Some(bound_of(ss, j, options.divergence_bound))),
            },
            &mut recorder,
            &mut tangents,
        )?
    };
    let lyapunov = measured(&tangents, || outcome.mean_trace(&flow));
    let mut simulation = Simulation::finished(
        (outcome.reason, outcome.t, &outcome.x.as_slice()[..n]),
        samples,
        poincare,
        outcome.stats,
        flap,
    );
    simulation.output_switches = outcome.switches.to_vec();
    Ok((simulation, lyapunov))
}

/// The Verner response of a system with several outputs: every output's band exits are
/// guards, output 0's rate zeros the Poincaré points, every output bounded.
pub(super) fn run_verner<const N: usize>(
    ss: &StateSpace,
    x0: &DVector<f64>,
    options: &SimulationOptions,
) -> Result<Simulation, SimulationError> {
    check_outputs(ss)?;
    let system = multi_dead_band::<N, OUTPUTS>(ss);
    let region = system.region_of(&padded_vector::<N>(x0));
    let mut switches = [0; OUTPUTS];
    let counter = OutputSwitches {
        counts: &mut switches,
    };
    // Every output bounded by the one bound: each row over its bound's scale (exactly
    // the row between angles).
    let bounded = system
        .c
        .iter()
        .enumerate()
        .map(|(j, c)| c / bound_of(ss, j, 1.0))
        .collect();
    let mut simulation = verner(ss, x0, options, (&system, region), bounded, counter)?;
    simulation.output_switches = switches.to_vec();
    Ok(simulation)
}

/// [`super::advance`] for a system with several outputs (Verner, no output).
pub(super) fn advance<const N: usize>(
    ss: &StateSpace,
    state: &mut [f64],
    duration: f64,
    rtol: f64,
    atol: f64,
) -> Result<Stats, SimulationError> {
    check_outputs(ss)?;
    let system = multi_dead_band::<N, OUTPUTS>(ss);
    advance_system(
        &system,
        |x| system.region_of(x),
        state,
        duration,
        (rtol, atol),
    )
}
