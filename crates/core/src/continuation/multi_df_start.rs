//! Starting an orbit with several switching outputs from the multi-input describing
//! function (`freeplay continue --from-df` on a model with several nonlinearities).
//!
//! The DF LCO of classified amplitude `A_c/s_c` ([`crate::flutter::multi_lco_at`]) gives
//! the speed `U_DF`, the frequency `ω` and every other nonlinearity's ratio `r_j = A_j/s_j`
//! and gain. On the state space at `U_DF` the equivalent linear system is
//!
//! `A_eq = A_G + Σ_j N₀(r_j)(A_{E_j} − A_G)`
//!
//! (`A_G` every output in its gap, `A_{E_j}` output `j` engaged and the others in their
//! gaps, `N₀` the slack gap's describing function; with an inner stiffness `M_f` the gap's
//! `M_f K_j` and the engaged `K_j` make the gain `M_f + (1 − M_f)N₀`, the law's). Its
//! eigenvector `v` for the eigenvalue `λ` nearest `iω` (inverse iteration), scaled so that
//! output 0 is `x_0(t) = Re(c_0·v e^{iωt}) = A_c cos ωt`, is the first harmonic
//! `x(t) = Re(v e^{i Im(λ) t})`: it starts at a maximum of output 0, and its crossings of
//! every output's edges over one period, in time order, give the segments (signature and
//! durations), the harmonic at each segment's start its start state. Newton's method then
//! corrects it at `U_DF` ([`correct_multi`]). Where that fails, the time domain is run
//! from the harmonic's start state for one record and the orbit it settles on taken as
//! with `--from-run` ([`super::multi_orbit_from_run`]); [`DfStartPath`] says which.
//!
//! On Conner's section with the flap (±2.12°) and a ±0.5° pitch freeplay both paths are
//! taken (`multi_df_tests.rs`): at A_β/s = 20 (23.6594 m/s) Newton corrects the first
//! harmonic itself, and at A_β/s = 10.4 (23.5045 m/s) the harmonic is not in Newton's
//! basin: its signature is the exact orbit's but its pitch amplitude 14 % too large (near
//! the closed-gap flutter speed, where `dU/dA → 0`), and at the flap's maximum the pitch
//! still rises in the exact orbit (α̇ = +5.6 rad/s) and already falls in the harmonic
//! (−7.1 rad/s), the segments around it 0.046/0.024 s against 0.036/0.039 s; Newton's first
//! full step makes a short segment's duration negative (a Newton with its step halved until
//! the residual falls, tried while writing this, stalls at the guess's residual). There the
//! time response from the harmonic's start state is taken. Both land on the orbit
//! `--from-run` finds at the DF speed. With a ±4° pitch freeplay the first harmonic is
//! corrected at A_β/s = 20 and not at 3, 6 or 10.4 (the time response is).

use freeplay_ode::Region;
use nalgebra::DVector;
use num_complex::Complex64;
use serde::Serialize;

use super::multi_orbit::{
    correct_multi, multi_system_at, output_count, output_row, MultiOrbit, MultiSegment,
};
use super::multi_start::{cut, from_maximum_multi};
use super::start::{
    check_df_ratio, df_lco_with, equivalent_mode, settle_from, with_df_stability, DfLco,
};
use super::ContinuationError;
use crate::aero::RationalApproximation;
use crate::error::ModelError;
use crate::flutter::{
    multi_lco_at, AeroTable, LcoOptions, MultiLcoOptions, MultiLcoPoint, MultiStop,
};
use crate::response::ResponseOptions;
use crate::simulate::{simulate, SimulationOptions, Stop};
use crate::statespace::StateSpace;
use crate::Airfoil;

/// How a describing-function start with several nonlinearities reached its orbit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum DfStartPath {
    /// The DF's first harmonic, cut at the outputs' edge crossings, corrected by Newton's
    /// method at the DF speed.
    FirstHarmonic,
    /// Newton's method failed on the first harmonic: the orbit the time response from the
    /// harmonic's start state settles on (as `--from-run`), at the DF speed.
    TimeResponse,
}

/// The describing-function start of `--from-df` on `airfoil`: the single-input DF LCO
/// ([`df_lco_with`]) with one nonlinearity, the multi-input one ([`multi_df_lco_with`])
/// with several.
pub fn df_start(
    airfoil: &Airfoil,
    amplitude_ratio: f64,
    table: &AeroTable,
) -> Result<DfLco, ContinuationError> {
    if super::several_nonlinearities(airfoil) {
        multi_df_lco_with(airfoil, amplitude_ratio, table)
    } else {
        df_lco_with(airfoil, amplitude_ratio, table)
    }
}

/// The multi-input describing-function LCO of `airfoil` at the classified amplitude ratio
/// `amplitude_ratio` (> 1): speed, frequency, the other nonlinearity's ratio and gain
/// ([`DfLco::other`]) and the DF stability `dU/dA_c > 0` by central differences at
/// `A_c/s_c ± 0.1 %` (as [`df_lco_with`]; a side without a converged LCO counts as an
/// infinite speed). Reduced order, default V-g options and fixed-point tolerance, as
/// `freeplay lco`. A fixed point that stops unconverged is [`ContinuationError::NoOrbit`]
/// naming its [`MultiStop`], and so is a law the multi-input DF refuses (offset,
/// preload), naming its field.
pub fn multi_df_lco_with(
    airfoil: &Airfoil,
    amplitude_ratio: f64,
    table: &AeroTable,
) -> Result<DfLco, ContinuationError> {
    check_df_ratio(amplitude_ratio)?;
    if airfoil.spec.nonlinearity_list().len() != 2 {
        return Err(ContinuationError::Option {
            field: "nonlinearities",
            problem: "a describing-function start with several nonlinearities takes two".into(),
        });
    }
    table.prepare(airfoil)?;
    let options = MultiLcoOptions {
        lco: LcoOptions {
            refine_minimum: false,
            ..LcoOptions::default()
        },
        ..MultiLcoOptions::default()
    };
    // A law the multi-input DF refuses is the start's: no DF orbit to start from.
    let at = |a: f64| {
        multi_lco_at(airfoil, table, a, &options).map_err(|e| match e {
            ModelError::Invalid { field, problem } => {
                ContinuationError::NoOrbit(format!("{field}: {problem}"))
            }
            other => other.into(),
        })
    };
    let speed = |p: &MultiLcoPoint| p.flutter.map(|f| f.speed);
    let ((centre, flutter), stable) = with_df_stability(
        amplitude_ratio,
        at,
        speed,
        |centre| match (centre.stop, centre.flutter) {
            (MultiStop::Converged, Some(f)) => Ok((centre, f)),
            (stop, _) => {
                let why = match stop {
                    MultiStop::NoFlutter => {
                        "the equivalent linear system does not flutter in the V-g range"
                    }
                    MultiStop::SingularStiffness => "the equivalent stiffness is singular",
                    MultiStop::NotConverged => "the fixed point did not converge",
                    MultiStop::Converged => "no flutter point",
                };
                Err(ContinuationError::NoOrbit(format!(
                    "the multi-input describing function has no LCO at A/s = {amplitude_ratio}: {why}"
                )))
            }
        },
    )?;
    let classified = airfoil.spec.classified_index();
    let other = centre
        .dofs
        .iter()
        .enumerate()
        .find(|(i, _)| *i != classified)
        .map(|(_, d)| *d);
    Ok(DfLco {
        amplitude_ratio,
        velocity: flutter.speed,
        frequency_hz: flutter.frequency_hz,
        stable,
        other,
    })
}

/// The exact periodic orbit near the multi-input DF LCO `df` (first harmonic, else the time response)
/// and the path that reached it.
pub fn multi_orbit_from_df(
    airfoil: &Airfoil,
    rfa: &RationalApproximation,
    df: &DfLco,
) -> Result<(MultiOrbit, DfStartPath), ContinuationError> {
    let ss = multi_system_at(airfoil, rfa, df.velocity)?;
    if ss.secondary.is_empty() {
        return Err(ContinuationError::Option {
            field: "nonlinearities",
            problem: "has one entry: its orbits are continued with one switching output".into(),
        });
    }
    let guess = multi_harmonic_guess(&ss, df)?;
    if let Ok(orbit) = correct_multi(&ss, &guess) {
        return Ok((orbit, DfStartPath::FirstHarmonic));
    }
    let no_orbit = |why: String| {
        ContinuationError::NoOrbit(format!(
            "Newton's method did not converge on the describing function's first harmonic at {} m/s, and {why}",
            df.velocity
        ))
    };
    let options = ResponseOptions::default();
    let mut record = SimulationOptions::new(options.duration, 1e3 * ss.gap.max(1e-3))?;
    record.output_interval = options.duration;
    let run = simulate(&ss, &guess.starts[0], &record)?;
    if run.stop != Stop::End {
        return Err(no_orbit(
            "the response from its start state diverges".into(),
        ));
    }
    let orbit = settle_from(
        &ss,
        run.final_state,
        df.frequency_hz,
        &options,
        from_maximum_multi,
    )
    .map_err(|e| match e {
        ContinuationError::NoOrbit(why) | ContinuationError::Option { problem: why, .. } => {
            no_orbit(format!(
                "the response from its start state gives no orbit ({why})"
            ))
        }
        ContinuationError::NotConverged { .. } => no_orbit(format!(
            "the orbit the response from its start state reaches does not correct ({e})"
        )),
        other => other,
    })?;
    Ok((orbit, DfStartPath::TimeResponse))
}

/// The first-harmonic orbit of the multi-input DF LCO `df` on `ss` (see the
/// [module docs](self)).
fn multi_harmonic_guess(ss: &StateSpace, df: &DfLco) -> Result<MultiOrbit, ContinuationError> {
    let m = output_count(ss);
    let gap = vec![Region::Gap; m];
    let (a_gap, _) = ss.product_field(&gap);
    let mut a_eq = a_gap.clone();
    for j in 0..m {
        let ratio = if j == 0 {
            df.amplitude_ratio
        } else {
            df.other.map_or(0.0, |o| o.amplitude_ratio)
        };
        let mut engaged = gap.clone();
        engaged[j] = Region::Upper;
        let (a_j, _) = ss.product_field(&engaged);
        a_eq += (a_j - &a_gap) * crate::freeplay::describing_function(ratio);
    }
    let omega = std::f64::consts::TAU * df.frequency_hz;
    let (lambda, v) = equivalent_mode(&a_eq, omega)?;
    let top = output_row(ss, 0).map(|x| Complex64::new(x, 0.0)).dot(&v);
    if top.norm() < 1e-12 {
        return Err(ContinuationError::NoOrbit(
            "the DF mode does not move the classified nonlinearity's DOF".into(),
        ));
    }
    let v = v * (Complex64::new(df.amplitude_ratio * ss.gap, 0.0) / top);
    let w = lambda.im;
    let at = |t: f64| -> DVector<f64> {
        let e = Complex64::new(0.0, w * t).exp();
        v.map(|c| (c * e).re)
    };
    let period = std::f64::consts::TAU / w;
    let x0 = at(0.0);
    let segments: Vec<MultiSegment> = cut(ss, &x0, period, |t, _, _| at(t));
    if segments.len() < 2 {
        return Err(ContinuationError::NoOrbit(
            "the describing function's first harmonic never reaches a gap edge".into(),
        ));
    }
    let mut t = 0.0;
    let starts = segments
        .iter()
        .map(|s| {
            let x = at(t);
            t += s.duration;
            x
        })
        .collect();
    Ok(MultiOrbit {
        velocity: df.velocity,
        segments,
        starts,
    })
}
