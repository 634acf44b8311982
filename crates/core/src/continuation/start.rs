//! Starting orbits: from a time-domain response that settled on a periodic orbit, or from
//! a describing-function LCO (stable or unstable).

use super::orbit::{band_samples, correct, edge, segment_flow, system_at, Orbit, Segment};
use super::ContinuationError;
use freeplay_ode::Region;
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

use crate::aero::RationalApproximation;
use crate::flutter::{lco_at, AeroTable, DofGain, FlutterPoint, LcoOptions};
use crate::response::{respond, ResponseOptions};
use crate::simulate::{simulate, SimulationOptions};
use crate::statespace::StateSpace;
use crate::Airfoil;

/// Simulate `airfoil` at `velocity` from `α₀/s = a0_ratio` (`options`' record; the
/// switching DOF's ratio, β₀/s with the nonlinearity on a flap hinge), take the first
/// maximum of the switching output after the record, follow the response until a later maximum returns
/// to within 1e-3 of it (after one maximum for a period-1 orbit, n for period n, at most
/// 32), cut that stretch into segments at the band edges and correct it by Newton's method.
/// Where the response has not returned by then, it is simulated one more record at a time
/// (at most 15 more) and tried again.
pub fn orbit_from_run(
    airfoil: &Airfoil,
    rfa: &RationalApproximation,
    velocity: f64,
    a0_ratio: f64,
    options: &ResponseOptions,
) -> Result<Orbit, ContinuationError> {
    let ss = system_at(airfoil, rfa, velocity)?;
    settled(airfoil, &ss, a0_ratio, options, from_maximum)
}

/// The orbit `build` makes from the first maximum of the switching output after the
/// settled response of `ss` from `a0_ratio` ([`orbit_from_run`]'s records), whatever kind
/// of orbit it is (one switching output, or several: `multi_start.rs`).
pub(super) fn settled<O>(
    airfoil: &Airfoil,
    ss: &StateSpace,
    a0_ratio: f64,
    options: &ResponseOptions,
    build: impl Fn(&StateSpace, f64, &DVector<f64>, f64) -> Result<O, ContinuationError>,
) -> Result<O, ContinuationError> {
    let velocity = ss.velocity;
    let response = respond(airfoil, ss, a0_ratio, options)?;
    let f = response.frequency_hz.ok_or_else(|| {
        ContinuationError::NoOrbit(format!(
            "the response at {velocity} m/s from α₀/s = {a0_ratio} has no oscillation ({})",
            response.note
        ))
    })?;
    if response.simulation.stop != crate::simulate::Stop::End {
        return Err(ContinuationError::NoOrbit(format!(
            "the response at {velocity} m/s diverges"
        )));
    }
    settle_from(
        ss,
        response.simulation.final_state.clone(),
        f,
        options,
        build,
    )
}

/// The orbit `build` makes from the first maximum of the switching output after `x_end`
/// (the end of a record, frequency estimate `f`, Hz) once the response there has returned
/// to it, simulated one more record of `options` at a time (at most [`EXTRA_RECORDS`])
/// while it has not ([`settled`]'s loop).
pub(super) fn settle_from<O>(
    ss: &StateSpace,
    mut x_end: DVector<f64>,
    f: f64,
    options: &ResponseOptions,
    build: impl Fn(&StateSpace, f64, &DVector<f64>, f64) -> Result<O, ContinuationError>,
) -> Result<O, ContinuationError> {
    let velocity = ss.velocity;
    let bound = 1e3 * ss.gap.max(1e-3);
    let mut record = 0;
    loop {
        match from_record_end(ss, velocity, &x_end, f, &build) {
            Err(ContinuationError::NoOrbit(why)) if record < EXTRA_RECORDS => {
                // Not settled yet (a lightly damped section, e.g. Conner's, needs tens of
                // seconds): one more record, then try again.
                let mut more = SimulationOptions::new(options.duration, bound)?;
                more.output_interval = options.duration;
                let run = simulate(ss, &x_end, &more)?;
                if run.stop != crate::simulate::Stop::End {
                    return Err(ContinuationError::NoOrbit(format!(
                        "the response at {velocity} m/s diverges ({why})"
                    )));
                }
                x_end = run.final_state;
                record += 1;
            }
            other => return other,
        }
    }
}

/// How many records past the first [`orbit_from_run`] simulates at most while the
/// response has not returned to its maximum: a response that settles within the first
/// record (every pitch model's start so far) never reaches them.
const EXTRA_RECORDS: usize = 15;

/// The orbit through the first maximum of the switching output after `x_end`, if the
/// response has settled there ([`from_maximum`]).
fn from_record_end<O>(
    ss: &StateSpace,
    velocity: f64,
    x_end: &DVector<f64>,
    f: f64,
    build: impl Fn(&StateSpace, f64, &DVector<f64>, f64) -> Result<O, ContinuationError>,
) -> Result<O, ContinuationError> {
    let bound = 1e3 * ss.gap.max(1e-3);
    let mut look = SimulationOptions::new(3.0 / f, bound)?;
    look.output_interval = 1e-2 / f;
    let ahead = simulate(ss, x_end, &look)?;
    let t_max = ahead
        .poincare
        .iter()
        .find(|p| p.maximum && p.t > 0.0)
        .map(|p| p.t)
        .ok_or_else(|| {
            ContinuationError::NoOrbit(
                "no maximum of the switching output (the nonlinear DOF) after the record".into(),
            )
        })?;
    let to_max = SimulationOptions::new(t_max, bound)?;
    let x_max = simulate(ss, x_end, &to_max)?.final_state;
    build(ss, velocity, &x_max, f)
}

/// The orbit through the pitch maximum `x_max` (frequency estimate `f`, Hz).
pub(super) fn from_maximum(
    ss: &StateSpace,
    velocity: f64,
    x_max: &nalgebra::DVector<f64>,
    f: f64,
) -> Result<Orbit, ContinuationError> {
    let alpha_max = ss.outputs.band.dot(x_max);
    let mut follow = SimulationOptions::new(33.0 / f, 1e3 * ss.gap.max(1e-3))?;
    follow.output_interval = 1e-3 / f;
    let run = simulate(ss, x_max, &follow)?;
    let period = return_time(&run, alpha_max, f)?;
    let law = ss.law;
    let mut segments = Vec::new();
    let mut region = law.region_of(alpha_max);
    let mut t_start = 0.0;
    let band: Vec<(f64, f64)> = band_samples(ss, &run).collect();
    for w in band.windows(2) {
        let ((t0, x0), (t1, x1)) = (w[0], w[1]);
        if t1 > period {
            break;
        }
        let next = law.region_of(x1);
        if next != region {
            let level = edge(region, next, &law);
            let (a0, a1) = (x0 - level, x1 - level);
            let t = t0 + (t1 - t0) * a0 / (a0 - a1);
            segments.push(Segment {
                region,
                duration: t - t_start,
            });
            t_start = t;
            region = next;
        }
    }
    segments.push(Segment {
        region,
        duration: period - t_start,
    });
    if segments.len() < 2 {
        return Err(ContinuationError::NoOrbit(
            "the orbit never reaches the gap edges (a linear oscillation)".into(),
        ));
    }
    let mut starts = vec![x_max.clone()];
    for seg in &segments[..segments.len() - 1] {
        let (phi, gamma) = segment_flow(ss, seg.region, seg.duration);
        let next = &phi * starts.last().unwrap() + gamma;
        starts.push(next);
    }
    let orbit = correct(
        ss,
        &Orbit {
            velocity,
            segments,
            starts,
        },
    )?;
    Ok(one_lap(ss, &orbit).unwrap_or(orbit))
}

/// The time of the first maximum of the switching output in `run` (from a maximum of
/// value `alpha_max`, frequency estimate `f`, Hz) after half a period that returns to
/// within 1e-3 of it.
pub(super) fn return_time(
    run: &crate::simulate::Simulation,
    alpha_max: f64,
    f: f64,
) -> Result<f64, ContinuationError> {
    run.poincare
        .iter()
        .filter(|p| p.maximum && p.t > 0.5 / f)
        .find(|p| (p.alpha - alpha_max).abs() < 1e-3 * alpha_max.abs())
        .map(|p| p.t)
        .ok_or_else(|| {
            ContinuationError::NoOrbit(
                "the response does not return to its maximum (of the switching output) within 1e-3 in 32 maxima".into(),
            )
        })
}

/// `orbit` reduced to one lap when it is `k` ≥ 2 laps of a shorter orbit. An orbit of a
/// lightly damped section (Conner's) returns to within 1e-3 of its maximum only after
/// several laps, which Newton's method then corrects as one orbit of several laps. The
/// orbit starts inside the region of its first and last segments, so `S − 1` of its `S`
/// segments repeat every `q = (S − 1)/k`: the guess is its first `q` segments and an
/// excursion back to the start, corrected by Newton's method; it is the lap if it starts
/// where `orbit` does (to 1e-9 of the state's size) and `k` of its periods are `orbit`'s
/// (to 1e-9 relative). The fewest segments per lap are tried first; `None` when none is.
fn one_lap(ss: &StateSpace, orbit: &Orbit) -> Option<Orbit> {
    let seg = &orbit.segments;
    let s = seg.len();
    let x0 = &orbit.starts[0];
    (1..s)
        .filter(|&q| q >= 2 && (s - 1) % q == 0 && (s - 1) / q >= 2)
        .filter(|&q| (q..s).all(|k| seg[k].region == seg[k - q].region))
        .find_map(|q| {
            let mut segments = seg[..=q].to_vec();
            segments[q].duration -= seg[0].duration;
            if segments[q].duration <= 0.0 {
                return None;
            }
            let guess = Orbit {
                velocity: orbit.velocity,
                segments,
                starts: orbit.starts[..=q].to_vec(),
            };
            let lap = correct(ss, &guess).ok()?;
            let laps = ((s - 1) / q) as f64;
            let same_start = (&lap.starts[0] - x0).amax() <= 1e-9 * x0.amax();
            let same_period = (laps * lap.period() - orbit.period()).abs() <= 1e-9 * orbit.period();
            (same_start && same_period).then_some(lap)
        })
}

/// A describing-function LCO to start a branch from.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct DfLco {
    /// A/s of the first harmonic.
    pub amplitude_ratio: f64,
    /// The DF LCO speed, m/s (V-g flutter speed of the model with pitch stiffness
    /// `N(A)·K_α`).
    pub velocity: f64,
    /// The DF LCO frequency, Hz.
    pub frequency_hz: f64,
    /// `dU/dA > 0` by central differences at A/s ± 0.1 % (the DF stability rule).
    pub stable: bool,
    /// With two nonlinearities, the other one's DOF, amplitude ratio and gain at the LCO
    /// (the multi-input DF, [`super::multi_df_lco_with`]); absent with one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub other: Option<DofGain>,
}

/// The describing-function LCO of `airfoil` at `amplitude_ratio` (> 1), its speed,
/// frequency and DF stability (reduced order, default V-g options, as `freeplay lco`).
pub fn df_lco(airfoil: &Airfoil, amplitude_ratio: f64) -> Result<DfLco, ContinuationError> {
    df_lco_with(airfoil, amplitude_ratio, &AeroTable::new())
}

/// [`df_lco`] with the aerodynamic table `table` (e.g. one interpolating `Q(k)`,
/// [`AeroTable::with_evaluation`]).
pub fn df_lco_with(
    airfoil: &Airfoil,
    amplitude_ratio: f64,
    table: &AeroTable,
) -> Result<DfLco, ContinuationError> {
    check_df_ratio(amplitude_ratio)?;
    table.prepare(airfoil)?;
    let options = LcoOptions {
        refine_minimum: false,
        ..LcoOptions::default()
    };
    let at = |a: f64| -> Result<Option<FlutterPoint>, ContinuationError> {
        Ok(lco_at(airfoil, table, a, &options)?.flutter)
    };
    let (centre, stable) = with_df_stability(
        amplitude_ratio,
        at,
        |f| f.map(|f| f.speed),
        |c| {
            c.ok_or_else(|| {
            ContinuationError::NoOrbit(format!(
                "the describing function has no LCO at A/s = {amplitude_ratio} (no flutter of the equivalent linear model in the V-g range)"
            ))
        })
        },
    )?;
    Ok(DfLco {
        amplitude_ratio,
        velocity: centre.speed,
        frequency_hz: centre.frequency_hz,
        stable,
        other: None,
    })
}

/// `amplitude_ratio` checked as a describing-function start's A/s: finite and > 1.
pub(super) fn check_df_ratio(amplitude_ratio: f64) -> Result<(), ContinuationError> {
    if amplitude_ratio.is_finite() && amplitude_ratio > 1.0 {
        Ok(())
    } else {
        Err(ContinuationError::Option {
            field: "from_df",
            problem: format!("A/s must be a finite number > 1, got {amplitude_ratio}"),
        })
    }
}

/// A describing-function LCO `at(A/s)` at `amplitude_ratio` made into its start by
/// `centre_of`, and its DF stability: `dU/dA > 0` by central differences at
/// A/s ± 0.1 % (of `A/s − 1` when that is below 1), `speed` the LCO speed of a side
/// (`None`: an infinite speed, no LCO there).
pub(super) fn with_df_stability<P: Send, Q>(
    amplitude_ratio: f64,
    at: impl Fn(f64) -> Result<P, ContinuationError> + Sync,
    speed: impl Fn(&P) -> Option<f64> + Sync,
    centre_of: impl FnOnce(P) -> Result<Q, ContinuationError>,
) -> Result<(Q, bool), ContinuationError> {
    let delta = 1e-3 * (amplitude_ratio - 1.0).min(1.0);
    let side = |a: f64| at(a).map(|p| speed(&p).unwrap_or(f64::INFINITY));
    // The three analyses in parallel (rayon): each a pure function of its amplitude and
    // the table's Q(k), the same bits on any thread count; errors in the order the
    // sequential code met them.
    let (centre, (plus, minus)) = rayon::join(
        || at(amplitude_ratio),
        || {
            rayon::join(
                || side(amplitude_ratio + delta),
                || side(amplitude_ratio - delta),
            )
        },
    );
    let centre = centre_of(centre?)?;
    let slope = plus? - minus?;
    Ok((centre, slope > 0.0))
}

/// The exact periodic orbit near the describing-function LCO `df`, unstable ones included
/// (which no time response reaches).
///
/// The guess is the DF's first harmonic on the state space at `df.velocity`: the
/// eigenvector `v` of the equivalent linear system `A_gap + N(A)(A_engaged − A_gap)` for
/// its eigenvalue nearest `iω_DF` (inverse iteration), scaled so that
/// `α(t) = Re(c·v e^{iωt}) = A·s·cos ωt`, cut into segments `U G L G U` at
/// `cos ωt = ±1/A`, the segment start states sampled from the harmonic. Newton's method
/// then corrects it at `df.velocity`; if that fails (the exact family need not reach the
/// DF speed, e.g. near the fold), the pitch maximum is held at `A·s` and the airspeed
/// solved for instead.
pub fn orbit_from_df(
    airfoil: &Airfoil,
    rfa: &RationalApproximation,
    df: &DfLco,
) -> Result<Orbit, ContinuationError> {
    let ss = system_at(airfoil, rfa, df.velocity)?;
    let guess = harmonic_guess(&ss, df)?;
    match correct(&ss, &guess) {
        Ok(orbit) => Ok(orbit),
        Err(_) => super::arclength::correct_at_amplitude(
            airfoil,
            rfa,
            &guess,
            df.amplitude_ratio * ss.gap,
        ),
    }
}

/// The first-harmonic orbit of `df` on `ss` (see [`orbit_from_df`]).
fn harmonic_guess(ss: &StateSpace, df: &DfLco) -> Result<Orbit, ContinuationError> {
    let nf = crate::freeplay::describing_function(df.amplitude_ratio);
    let (a_gap, a_engaged) = (&ss.a[Region::Gap.index()], &ss.a[Region::Upper.index()]);
    let a_eq = a_gap + (a_engaged - a_gap) * nf;
    let omega = std::f64::consts::TAU * df.frequency_hz;
    let (lambda, v) = equivalent_mode(&a_eq, omega)?;
    let alpha_row = ss.outputs.band.map(|x| Complex64::new(x, 0.0));
    let pitch = alpha_row.dot(&v);
    if pitch.norm() < 1e-12 {
        return Err(ContinuationError::NoOrbit(
            "the DF mode has no pitch".into(),
        ));
    }
    let amplitude = df.amplitude_ratio * ss.gap;
    let v = v * (Complex64::new(amplitude, 0.0) / pitch);
    let w = lambda.im;
    let at = |t: f64| -> DVector<f64> {
        let e = Complex64::new(0.0, w * t).exp();
        v.map(|c| (c * e).re)
    };
    let t1 = (1.0 / df.amplitude_ratio).acos() / w;
    let half = std::f64::consts::PI / w;
    let times = [0.0, t1, half - t1, half + t1, 2.0 * half - t1, 2.0 * half];
    let regions = [
        Region::Upper,
        Region::Gap,
        Region::Lower,
        Region::Gap,
        Region::Upper,
    ];
    Ok(Orbit {
        velocity: df.velocity,
        segments: regions
            .iter()
            .zip(times.windows(2))
            .map(|(&region, t)| Segment {
                region,
                duration: t[1] - t[0],
            })
            .collect(),
        starts: times[..5].iter().map(|&t| at(t)).collect(),
    })
}

/// The eigenvalue `λ` of the equivalent linear system `a_eq` nearest `iω` (`omega`,
/// rad/s; upper half-plane) and its eigenvector (unit norm, by three steps of inverse
/// iteration with a shift just off `λ`).
pub(super) fn equivalent_mode(
    a_eq: &DMatrix<f64>,
    omega: f64,
) -> Result<(Complex64, DVector<Complex64>), ContinuationError> {
    let n = a_eq.nrows();
    let target = Complex64::new(0.0, omega);
    let lambda = a_eq
        .clone()
        .complex_eigenvalues()
        .iter()
        .copied()
        .filter(|l| l.im > 0.0)
        .min_by(|a, b| (a - target).norm().total_cmp(&(b - target).norm()))
        .ok_or_else(|| {
            ContinuationError::NoOrbit(
                "the equivalent linear system at the DF speed has no oscillatory mode".into(),
            )
        })?;
    // Inverse iteration with a shift just off the eigenvalue.
    let shift = lambda * Complex64::new(1.0 + 1e-9, 1e-9);
    let m = a_eq.map(|x| Complex64::new(x, 0.0)) - DMatrix::<Complex64>::identity(n, n) * shift;
    let lu = m.lu();
    let mut v = DVector::<Complex64>::from_element(n, Complex64::new(1.0, 0.0));
    for _ in 0..3 {
        v = lu.solve(&v).ok_or_else(|| {
            ContinuationError::NoOrbit("singular inverse iteration on the DF mode".into())
        })?;
        v /= Complex64::new(v.norm(), 0.0);
    }
    Ok((lambda, v))
}
