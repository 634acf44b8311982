//! Starting an orbit with several switching outputs from a settled time response: the
//! stretch from a maximum of output 0 back to it, cut at every output's edge crossings.

use std::collections::HashMap;

use freeplay_ode::Region;
use nalgebra::{DMatrix, DVector};

use super::multi_orbit::{
    correct_multi, multi_system_at, output_count, output_law, output_row, product_flow, regions_of,
    MultiOrbit, MultiSegment,
};
use super::start::{return_time, settled};
use super::ContinuationError;
use crate::aero::RationalApproximation;
use crate::response::ResponseOptions;
use crate::simulate::{simulate, SimulationOptions};
use crate::statespace::StateSpace;
use crate::Airfoil;

/// Steps per period on which the crossings of the guess are found (each then placed by
/// linear interpolation, an `O(step²)` guess Newton's method corrects).
const STEPS: usize = 4096;

/// [`super::orbit_from_run`] for a model with several nonlinearities: simulate every
/// output's switching at `velocity` from `a0_ratio` (the classified DOF's initial
/// displacement over its half-gap), take the first maximum of output 0 after the settled
/// record, follow the response until a later maximum returns within 1e-3 of it, cut that
/// stretch at every output's edge crossings into product-region segments and correct it by
/// Newton's method; an orbit of several laps is then reduced to one.
pub fn multi_orbit_from_run(
    airfoil: &Airfoil,
    rfa: &RationalApproximation,
    velocity: f64,
    a0_ratio: f64,
    options: &ResponseOptions,
) -> Result<MultiOrbit, ContinuationError> {
    let ss = multi_system_at(airfoil, rfa, velocity)?;
    if ss.secondary.is_empty() {
        return Err(ContinuationError::Option {
            field: "nonlinearities",
            problem: "has one entry: its orbits are continued with one switching output".into(),
        });
    }
    settled(airfoil, &ss, a0_ratio, options, from_maximum_multi)
}

/// The orbit through the maximum `x_max` of output 0 (frequency estimate `f`, Hz).
pub(super) fn from_maximum_multi(
    ss: &StateSpace,
    velocity: f64,
    x_max: &DVector<f64>,
    f: f64,
) -> Result<MultiOrbit, ContinuationError> {
    let top = ss.outputs.band.dot(x_max);
    let mut follow = SimulationOptions::new(33.0 / f, 1e3 * ss.gap.max(1e-3))?;
    follow.output_interval = 1e-2 / f;
    let run = simulate(ss, x_max, &follow)?;
    let period = return_time(&run, top, f)?;
    let mut flows: HashMap<Vec<Region>, (DMatrix<f64>, DVector<f64>)> = HashMap::new();
    let dt = period / STEPS as f64;
    let segments = cut(ss, x_max, period, |_, regions, x| {
        let (phi, gamma) = flows
            .entry(regions.to_vec())
            .or_insert_with(|| product_flow(ss, regions, dt));
        &*phi * x + &*gamma
    });
    if segments.len() < 2 {
        return Err(ContinuationError::NoOrbit(
            "the orbit never reaches a gap edge (a linear oscillation)".into(),
        ));
    }
    let mut starts = vec![x_max.clone()];
    for seg in &segments[..segments.len() - 1] {
        let (phi, gamma) = product_flow(ss, &seg.regions, seg.duration);
        let next = &phi * starts.last().unwrap() + gamma;
        starts.push(next);
    }
    let orbit = correct_multi(
        ss,
        &MultiOrbit {
            velocity,
            segments,
            starts,
        },
    )?;
    Ok(one_lap(ss, &orbit).unwrap_or(orbit))
}

/// The segments of a motion from `x0` over `period`: `advance(t, regions, x)` the state at
/// `t` from the state `x` one step of [`STEPS`] earlier, in the product region `regions`
/// (the response: that region's exact flow; the DF's first harmonic: the harmonic at `t`);
/// a segment ended where an output leaves its region (the crossing placed by linear
/// interpolation of that output between the steps; several in one step in the order of
/// their interpolated times).
pub(super) fn cut(
    ss: &StateSpace,
    x0: &DVector<f64>,
    period: f64,
    mut advance: impl FnMut(f64, &[Region], &DVector<f64>) -> DVector<f64>,
) -> Vec<MultiSegment> {
    let dt = period / STEPS as f64;
    let mut regions = regions_of(ss, x0);
    let mut x = x0.clone();
    let mut segments = Vec::new();
    let mut t_start = 0.0;
    for step in 0..STEPS {
        let y = advance((step + 1) as f64 * dt, &regions, &x);
        let t0 = step as f64 * dt;
        let mut crossings: Vec<(f64, usize, Region)> = (0..output_count(ss))
            .filter_map(|j| {
                let law = output_law(ss, j);
                let c = output_row(ss, j);
                let (v0, v1) = (c.dot(&x), c.dot(&y));
                let next = law.region_of(v1);
                (next != regions[j]).then(|| {
                    let level = regions[j].edge_between(next, law.lower_edge(), law.upper_edge());
                    let fraction = ((v0 - level) / (v0 - v1)).clamp(0.0, 1.0);
                    (t0 + dt * fraction, j, next)
                })
            })
            .collect();
        crossings.sort_by(|a, b| a.0.total_cmp(&b.0));
        for (t, j, next) in crossings {
            segments.push(MultiSegment {
                regions: regions.clone(),
                duration: t - t_start,
            });
            t_start = t;
            regions[j] = next;
        }
        x = y;
    }
    segments.push(MultiSegment {
        regions,
        duration: period - t_start,
    });
    segments
}

/// `orbit` reduced to one lap when it is `k` ≥ 2 laps of a shorter orbit (as for one
/// output, `start.rs`): its `S − 1` segments after the first repeat every `q`; the first
/// `q` segments and an excursion back to the start, corrected, is the lap if it starts
/// where `orbit` does (to 1e-9 of the state's size) and `k` of its periods are `orbit`'s
/// (to 1e-9 relative).
fn one_lap(ss: &StateSpace, orbit: &MultiOrbit) -> Option<MultiOrbit> {
    let seg = &orbit.segments;
    let s = seg.len();
    let x0 = &orbit.starts[0];
    (2..s)
        .filter(|&q| (s - 1) % q == 0 && (s - 1) / q >= 2)
        .filter(|&q| (q..s).all(|k| seg[k].regions == seg[k - q].regions))
        .find_map(|q| {
            let mut segments = seg[..=q].to_vec();
            segments[q].duration -= seg[0].duration;
            if segments[q].duration <= 0.0 {
                return None;
            }
            let lap = correct_multi(
                ss,
                &MultiOrbit {
                    velocity: orbit.velocity,
                    segments,
                    starts: orbit.starts[..=q].to_vec(),
                },
            )
            .ok()?;
            let laps = ((s - 1) / q) as f64;
            let same_start = (&lap.starts[0] - x0).amax() <= 1e-9 * x0.amax();
            let same_period = (laps * lap.period() - orbit.period()).abs() <= 1e-9 * orbit.period();
            (same_start && same_period).then_some(lap)
        })
}
