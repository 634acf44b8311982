//! The describing-function start with several nonlinearities (issue 25): Conner's section
//! as shipped (per-DOF damping) with the flap freeplay (±2.12°, classified) and a pitch
//! freeplay of ±0.5°, from the multi-input DF at A_β/s = 10.4 (23.5045 m/s, on the DF's
//! rising branch; `freeplay simulate` settles there on a period-1 LCO, the multi-input DF
//! test (c) of `flutter/multi_describing_tests.rs`), Q(k) interpolated as
//! `freeplay continue --from-df` evaluates it by default.

use super::multi_orbit::multi_system_at;
use super::test_flows::verner;
use super::*;
use crate::flutter::{AeroTable, QEvaluation};
use crate::response::ResponseOptions;
use crate::statespace::StateSpace;
use crate::test_support::model_text;
use crate::{Airfoil, ModelSpec};

/// Conner's section with the flap freeplay and a ±0.5° pitch freeplay.
fn conner_flap_pitch() -> Airfoil {
    let text = model_text("conner-1997").replace(
        r#"[{ "dof": "flap", "gap_deg": 2.12 }]"#,
        r#"[{ "dof": "flap", "gap_deg": 2.12 }, { "dof": "pitch", "gap_deg": 0.5 }]"#,
    );
    Airfoil::new(&ModelSpec::from_json(&text).unwrap()).unwrap()
}

/// The DF LCO at A_β/s = `ratio`, the orbit its start reaches, the path, and the system.
fn df_start_orbit(airfoil: &Airfoil, ratio: f64) -> (DfLco, MultiOrbit, DfStartPath, StateSpace) {
    let table = AeroTable::with_evaluation(QEvaluation::Interpolated);
    let df = df_start(airfoil, ratio, &table).unwrap();
    let rfa = airfoil.rfa_at(df.velocity).unwrap();
    let (orbit, path) = multi_orbit_from_df(airfoil, &rfa, &df).unwrap();
    let ss = multi_system_at(airfoil, &rfa, df.velocity).unwrap();
    (df, orbit, path, ss)
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// The DF start at A_β/s = `ratio` against the orbit `--from-run` corrects from the
/// response at the DF speed from β₀/s = 2.
struct AgainstRun {
    path: DfStartPath,
    signature: String,
    /// Both orbits stable.
    stable: bool,
    /// The start state's closure under Verner (rtol 1e-12) over the period, relative to the
    /// state's size.
    closure: f64,
    /// The start states' difference relative to the state's size; the periods', max|β|/s's
    /// and max|α|/s's relative differences.
    start: f64,
    period: f64,
    flap: f64,
    pitch: f64,
}

impl AgainstRun {
    /// The path is `path`, both orbits `UU UG UL GL LL LG LU GU` and stable, and the
    /// closure, start, period, flap and pitch differences below `bounds`, in that order.
    fn assert_within(&self, path: DfStartPath, bounds: [f64; 5]) {
        assert_eq!(self.path, path);
        assert_eq!(self.signature, "UU UG UL GL LL LG LU GU");
        assert!(self.stable);
        let found = [self.closure, self.start, self.period, self.flap, self.pitch];
        for ((name, x), bound) in ["closure", "start", "period", "flap", "pitch"]
            .iter()
            .zip(found)
            .zip(bounds)
        {
            assert!(x < bound, "{name}: {x:e} (bound {bound:e})");
        }
    }
}

fn against_run(ratio: f64) -> AgainstRun {
    let airfoil = conner_flap_pitch();
    let (df, orbit, path, ss) = df_start_orbit(&airfoil, ratio);
    let x0 = &orbit.starts[0];
    let closure = (&verner(&ss, x0, orbit.period()) - x0).amax() / x0.amax();
    let rfa = airfoil.rfa_at(df.velocity).unwrap();
    let run = multi_orbit_from_run(
        &airfoil,
        &rfa,
        df.velocity,
        2.0,
        &ResponseOptions::default(),
    )
    .unwrap();
    let (from_df, a_df) = summarize_multi(&ss, &orbit).unwrap();
    let (from_run, a_run) = summarize_multi(&ss, &run).unwrap();
    let found = AgainstRun {
        path,
        stable: from_df.stable && from_run.stable,
        closure,
        start: (&run.starts[0] - x0).amax() / x0.amax(),
        period: rel(from_df.period, from_run.period),
        flap: rel(a_df.0[0].ratio, a_run.0[0].ratio),
        pitch: rel(a_df.0[1].ratio, a_run.0[1].ratio),
        signature: from_df.signature.clone(),
    };
    eprintln!(
        "DF start A/s {ratio} {path:?} at {} m/s: {} T {:.12e} stable {} |β|/s {} |α|/s {}; closure {:.2e}; \
         against the run start ({}): start {:.2e} period {:.2e} flap {:.2e} pitch {:.2e}",
        df.velocity, from_df.signature, from_df.period, from_df.stable, a_df.0[0].ratio, a_df.0[1].ratio,
        found.closure, from_run.signature, found.start, found.period, found.flap, found.pitch
    );
    assert_eq!(from_df.signature, from_run.signature);
    found
}

/// (1) and (2). The start orbit closes under Verner (rtol 1e-12) over its period: measured
/// 1.6e-12 of the state's size (Verner's own error over one period, as the run start's
/// 9.9e-13 in `multi_tests.rs`), bound 1e-11 (6×). It is the orbit `--from-run` corrects
/// from the response at the same speed from β₀/s = 2 (signature `UU UG UL GL LL LG LU GU`,
/// stable): start states 2.1e-13 of the state's size apart, period 1.7e-16, max|β|/s
/// 2.7e-14 and max|α|/s 4.1e-14 relative (round-off: both are Newton's solution from two
/// time responses that settle on the one attractor); bounds 2e-12, 1e-15, 3e-13, 4e-13
/// (6–11×). At A_β/s = 10.4 the first harmonic is not in Newton's basin, so the start
/// goes through the time response from the harmonic's start state (`time_response`).
#[test]
fn the_df_start_with_two_nonlinearities_is_the_run_start() {
    against_run(10.4).assert_within(
        DfStartPath::TimeResponse,
        [1e-11, 2e-12, 1e-15, 3e-13, 4e-13],
    );
}

/// (1') The first-harmonic path: at A_β/s = 20 (23.6594 m/s, the pitch's DF ratio 213,
/// closer to the closed-gap flutter speed, where the orbit is nearer to harmonic) Newton
/// corrects the DF's first harmonic itself (`first_harmonic`), and the orbit is the one
/// `--from-run` corrects at that speed from β₀/s = 2 (signature `UU UG UL GL LL LG LU GU`,
/// stable; max|β|/s 16.12, max|α|/s 165.6). Measured: closure 1.5e-12 of the state's size
/// (bound 1e-11, 7×); start states 5.4e-14 of the state's size apart, period 8.4e-16,
/// max|β|/s 4.2e-14 and max|α|/s 6.2e-14 relative (round-off: one orbit, Newton's solution
/// from the harmonic and from a settled response); bounds 5e-13, 5e-15, 3e-13, 5e-13 (6–9×).
#[test]
fn the_first_harmonic_df_start_is_the_run_start() {
    against_run(20.0).assert_within(
        DfStartPath::FirstHarmonic,
        [1e-11, 5e-13, 5e-15, 3e-13, 5e-13],
    );
}

/// (3) The DF's prediction against the exact orbit it starts (second method here,
/// approximate: the DF is first-harmonic). Measured: max|β|/s 10.4 vs 10.484 (0.80 %),
/// max|α|/s 104.11 vs 91.50 (13.8 %: near the closed-gap flutter speed 23.806 m/s dU/dA → 0,
/// so the DF's small speed error is a large amplitude error, as against the time domain in
/// the multi-input DF's test (c)), frequency 6.0226 vs 6.0498 Hz (0.45 %). Bounds 2 %,
/// 30 %, 1 % (2.2–2.5 × measured). The DF's `other` names the pitch, its gain the law's at
/// its ratio to 8.4e-12 (the last iterate's gain, within the fixed point's 1e-9 on the
/// ratio; bound 1e-10).
#[test]
fn the_multi_input_df_predicts_the_orbit_it_starts() {
    let airfoil = conner_flap_pitch();
    let (df, orbit, _, ss) = df_start_orbit(&airfoil, 10.4);
    let (summary, amplitudes) = summarize_multi(&ss, &orbit).unwrap();
    let other = df.other.unwrap();
    let flap = rel(df.amplitude_ratio, amplitudes.0[0].ratio);
    let pitch = rel(other.amplitude_ratio, amplitudes.0[1].ratio);
    let frequency = rel(df.frequency_hz, summary.frequency_hz);
    eprintln!(
        "DF |β|/s {} |α|/s {} {} Hz; orbit {} {} {} Hz; differences {flap:.2e} {pitch:.2e} {frequency:.2e}",
        df.amplitude_ratio,
        other.amplitude_ratio,
        df.frequency_hz,
        amplitudes.0[0].ratio,
        amplitudes.0[1].ratio,
        summary.frequency_hz
    );
    assert_eq!(other.dof, crate::model::NonlinearDof::Pitch);
    let law = ss.secondary[0].law;
    let gain = (other.gain - law.describing_function(other.amplitude_ratio)).abs();
    assert!(gain < 1e-10, "{gain:e}");
    assert!(flap < 0.02, "{flap:e}");
    assert!(pitch < 0.30, "{pitch:e}");
    assert!(frequency < 0.01, "{frequency:e}");
}
