//! A plunge nonlinearity (`{"dof": "plunge", "gap_m": …}`, the plunge `h` at the elastic
//! axis, positive down): the uncoupled section's plunge against the closed form of the
//! piecewise-linear oscillator, energy conservation with a plunge and a pitch freeplay,
//! and the exact flow against Verner with the plunge switched by the structure and a flap
//! freeplay beside it.

use nalgebra::DVector;

use super::several_tests::{energy_drift, relative_differences};
use super::*;
use crate::{Airfoil, ModelSpec};

/// Hodges' typical section (`sweeps/models/typical-section-hodges.json`: b = 1 m, μ = 20,
/// ω_h = 0.4, ω_α = 1 rad/s, undamped) with `x_alpha` and the nonlinearities `list`.
fn hodges(x_alpha: f64, list: &str) -> Airfoil {
    let text = crate::test_support::model_text("typical-section-hodges");
    let text = text
        .replace(r#""x_alpha": 0.1"#, &format!(r#""x_alpha": {x_alpha}"#))
        .replace(
            r#""reduction""#,
            &format!(r#""nonlinearities": {list}, "reduction""#),
        );
    Airfoil::new(&ModelSpec::from_json(&text).unwrap()).unwrap()
}

/// The system of the time response at `u` (every nonlinearity).
fn system(airfoil: &Airfoil, u: f64) -> StateSpace {
    let rfa = airfoil.rfa_at(u).unwrap();
    airfoil.response_system_with(&rfa, u).unwrap()
}

/// Options for `duration` with output every `interval`, rtol 1e-12.
fn options(duration: f64, interval: f64, integrator: Integrator) -> SimulationOptions {
    let mut o = SimulationOptions::new(duration, 1.0).unwrap();
    o.output_interval = interval;
    o.integrator = integrator;
    o.rtol = 1e-12;
    o.atol_ratio = 1e-12;
    o
}

/// The period of the free oscillator `m ḧ + f(h) = 0` with the general law of inner
/// stiffness ratio `M_f` (`f = M_f k h` in `|h| ≤ s`, `k(h ∓ e)` outside with
/// `e = (1 − M_f)s`, continuous), released at rest from `h = A > s`, `ω = √(k/m)`:
/// outside the gap `h − e = (A − e) cos ωt` reaches the edge at `t₁ = acos(M_f s/(A − e))/ω`
/// with speed `v = ω√((A − e)² − (M_f s)²)`; inside, `h = X sin(ω_i τ)` with `ω_i = √M_f ω`
/// and `X² = s² + v²/ω_i²`, crossing the gap in `2 asin(s/X)/ω_i` (`2s/v` for `M_f = 0`).
/// The motion is symmetric: `T = 4t₁ + 2·(gap crossing)`.
fn closed_form_period(omega: f64, s: f64, a: f64, mf: f64) -> f64 {
    let e = (1.0 - mf) * s;
    let t1 = (mf * s / (a - e)).acos() / omega;
    let v = omega * ((a - e).powi(2) - (mf * s).powi(2)).sqrt();
    let crossing = if mf == 0.0 {
        2.0 * s / v
    } else {
        let wi = mf.sqrt() * omega;
        let x = (s * s + v * v / (wi * wi)).sqrt();
        2.0 * (s / x).asin() / wi
    };
    4.0 * t1 + 2.0 * crossing
}

/// (a) With `x_α = 0` the typical section's mass matrix is diagonal, so in still air
/// (U = 0) its plunge is exactly the 1-DOF piecewise-linear oscillator of
/// [`closed_form_period`] (`ω = ω_h = 0.4 rad/s`), whatever the pitch does (at rest
/// here). A plunge gap of 1 cm, released from h = 3s, 40 periods by the exact flow, the
/// period from the first and last located maxima of h, for a slack gap (M_f = 0) and a
/// bilinear spring (M_f = 0.25). Measured relative period errors 1.77e-13 and 1.30e-13,
/// amplitude errors (max |h_max − A|/A, the maxima located at ḣ = 0) 9.8e-13 and
/// 1.2e-12, the pitch identically 0. Bounds 1e-12 and 5e-12 (≤ 8×, 5×: round-off).
#[test]
fn uncoupled_plunge_freeplay_is_the_closed_form_oscillator() {
    for mf in [0.0, 0.25] {
        let airfoil = hodges(
            0.0,
            &format!(r#"[{{"dof": "plunge", "gap_m": 0.01, "inner_stiffness_ratio": {mf}}}]"#),
        );
        let ss = system(&airfoil, 0.0);
        assert_eq!(ss.outputs.band_dof, crate::model::NonlinearDof::Plunge);
        let s = ss.gap;
        assert_eq!(s, 0.01);
        let a = 3.0 * s;
        let omega = airfoil.structure.uncoupled_frequencies().plunge;
        assert!((omega - 0.4).abs() < 1e-12, "{omega}");
        let period = closed_form_period(omega, s, a, mf);
        let x0 = ss
            .initial_displacement(&airfoil, &[(crate::model::NonlinearDof::Plunge, a)])
            .unwrap();
        let sim = simulate(&ss, &x0, &options(40.5 * period, 0.05, Integrator::Exact)).unwrap();
        let maxima: Vec<_> = sim.poincare.iter().filter(|p| p.maximum).collect();
        let (first, last) = (maxima[0], maxima[maxima.len() - 1]);
        let measured = (last.t - first.t) / (maxima.len() - 1) as f64;
        let error = (measured - period).abs() / period;
        let amplitude = maxima
            .iter()
            .map(|p| (p.alpha - a).abs())
            .fold(0.0, f64::max)
            / a;
        let pitch = sim
            .samples
            .iter()
            .map(|p| p.alpha.abs())
            .fold(0.0, f64::max);
        eprintln!(
            "M_f = {mf}: {} maxima, period {measured:.12} s vs closed form {period:.12} s ({error:.2e}), amplitude error {amplitude:.1e}, max |α| {pitch:e}, {} switches",
            maxima.len(),
            sim.stats.switches
        );
        assert!(maxima.len() >= 40);
        assert!(error < 1e-12 && amplitude < 5e-12, "{error} {amplitude}");
        assert!(pitch < 1e-15, "{pitch}");
    }
}

/// The energy `½u̇ᵀMu̇ + ½K_h δ_h² + ½K_α δ_α²` of the 2-DOF section (physical
/// `u = φ_b ū = [h, α]`), `δ = max(|x| − s, 0)` each spring's stretch beyond its gap.
fn energy(airfoil: &Airfoil, ss: &StateSpace, x: &DVector<f64>, gaps: [f64; 2]) -> f64 {
    let n = ss.modes;
    let phi = &airfoil.basis.shapes;
    let st = &airfoil.structure;
    let v = phi * x.rows(0, n);
    let u = phi * x.rows(n, n);
    let stretch = |x: f64, s: f64| (x.abs() - s).max(0.0);
    let (dh, da) = (stretch(u[0], gaps[0]), stretch(u[1], gaps[1]));
    0.5 * (v.transpose() * &st.mass * &v)[0]
        + 0.5 * st.plunge_stiffness * dh * dh
        + 0.5 * st.pitch_stiffness * da * da
}

/// (b) A plunge (1 cm, classified: the structure switches K_h) and a pitch (0.5°)
/// freeplay at once on the coupled section (x_α = 0.1), no damping and no air: both
/// springs are continuous across their gap edges, so the exact flow conserves the energy
/// to round-off however many switches of either output. Released at rest from
/// h = 3 s_h, α = 4 s_α for 100, 1000 and 5000 s (the section's periods are 6–16 s).
/// Measured relative drift 1.5e-14, 1.5e-13, 7.3e-13 (plunge/pitch switches 18/54,
/// 180/542, 902/2708); bound 5e-12 on the worst (7×).
#[test]
fn energy_is_conserved_with_plunge_and_pitch_freeplay() {
    let airfoil = hodges(
        0.1,
        r#"[{"dof": "plunge", "gap_m": 0.01}, {"dof": "pitch", "gap_deg": 0.5}]"#,
    );
    let ss = system(&airfoil, 0.0);
    assert_eq!(ss.secondary.len(), 1);
    let (s_h, s_alpha) = (ss.gap, ss.secondary[0].law.half_gap);
    assert_eq!((s_h, s_alpha), (0.01, 0.5f64.to_radians()));
    use crate::model::NonlinearDof::{Pitch, Plunge};
    let x0 = ss
        .initial_displacement(&airfoil, &[(Plunge, 3.0 * s_h), (Pitch, 4.0 * s_alpha)])
        .unwrap();
    let gaps = [s_h, s_alpha];
    let (worst, switches) = energy_drift(&ss, &x0, &[100.0, 1000.0, 5000.0], 1.0, &|x| {
        energy(&airfoil, &ss, x, gaps)
    });
    assert!(switches.iter().all(|&k| k > 500), "{switches:?}");
    assert!(worst < 5e-12, "{worst}");
}

/// (c) Exact flow against Verner (rtol 1e-12, atol 1e-12 of the initial state) on
/// Conner's undamped section with a plunge freeplay (±2 mm, classified: the structure
/// switches K_h) and the flap's (±2.12°) at 18 m/s, Jones, from h = 2 s_h (seed eq. 21 on
/// the plunge), 2 s: the switches of each output equal in number, and h and β agree to
/// Verner's error over the first 0.5 s (the response amplifies any difference, as with
/// pitch and flap). Measured: switches plunge/flap [9, 91] by both; over [0, 0.5 s]
/// max |Δh|/max|h| 3.1e-12, max |Δβ|/max|β| 1.7e-11. Bounds: counts equal, each relative
/// difference below 5e-11 (3× the larger).
#[test]
fn exact_matches_verner_with_a_plunge_freeplay() {
    let mut text = crate::test_support::model_text("conner-1997");
    text = text.replace(
        r#"[{ "dof": "flap", "gap_deg": 2.12 }]"#,
        r#"[{ "dof": "plunge", "gap_m": 0.002 }, { "dof": "flap", "gap_deg": 2.12 }]"#,
    );
    let mut spec = ModelSpec::from_json(&text).unwrap();
    if let crate::model::StructureSpec::TypicalSectionFlap(t) = &mut spec.structure {
        t.damping_ratios = None;
    }
    let airfoil = Airfoil::new(&spec).unwrap();
    let u = 18.0;
    let ss = system(&airfoil, u);
    assert_eq!(ss.outputs.band_dof, crate::model::NonlinearDof::Plunge);
    let x0 = ss.initial_state(&airfoil, 2.0 * ss.gap).unwrap();
    let run = |integrator| simulate(&ss, &x0, &options(2.0, 1e-3, integrator)).unwrap();
    let exact = run(Integrator::Exact);
    let verner = run(Integrator::Verner);
    assert_eq!(exact.samples.len(), verner.samples.len());
    let early = |sim: &Simulation| -> Vec<(f64, f64)> {
        sim.samples
            .iter()
            .zip(&sim.beta)
            .filter(|(p, _)| p.t <= 0.5)
            .map(|(p, b)| (p.h, *b))
            .collect()
    };
    let (d_h, d_beta) = relative_differences(&early(&exact), &early(&verner));
    eprintln!(
        "U = {u}: switches exact {:?}, Verner {:?}; over [0, 0.5 s] max |Δh|/max|h| {d_h:.2e}, max |Δβ|/max|β| {d_beta:.2e}; Verner {:?}",
        exact.output_switches, verner.output_switches, verner.stats
    );
    assert!(exact.output_switches.iter().all(|&k| k >= 5));
    assert_eq!(exact.output_switches, verner.output_switches);
    assert!(d_h < 5e-11 && d_beta < 5e-11, "{d_h} {d_beta}");
}
