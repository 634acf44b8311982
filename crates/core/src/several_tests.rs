//! Several nonlinearities at once on Conner's 3-DOF section with a flap: the flap freeplay
//! of a section whose pitch is clamped against the 1-DOF freeplay oscillator's closed form,
//! energy conservation with a pitch and a flap freeplay, and the exact flow against Verner.

use nalgebra::DVector;

use super::*;
use crate::{Airfoil, ModelSpec};

/// Conner's model file with each `(from, to)` replaced, undamped (the shipped file
/// carries the measured per-DOF damping; these checks are of the undamped section).
fn conner_with(replacements: &[(&str, &str)]) -> Airfoil {
    let mut text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../sweeps/models/conner-1997.json"
    ))
    .unwrap();
    for (from, to) in replacements {
        assert!(text.contains(from), "{from}");
        text = text.replace(from, to);
    }
    let mut spec = ModelSpec::from_json(&text).unwrap();
    if let crate::model::StructureSpec::TypicalSectionFlap(t) = &mut spec.structure {
        t.damping_ratios = None;
    }
    Airfoil::new(&spec).unwrap()
}

const BOTH: (&str, &str) = (
    r#"[{ "dof": "flap", "gap_deg": 2.12 }]"#,
    r#"[{ "dof": "flap", "gap_deg": 2.12 }, { "dof": "pitch", "gap_deg": 0.5 }]"#,
);

/// The system of the time response at `u` (every nonlinearity).
fn system(airfoil: &Airfoil, u: f64) -> StateSpace {
    let rfa = airfoil.rfa_at(u).unwrap();
    airfoil.response_system_with(&rfa, u).unwrap()
}

/// The state at rest with the physical displacement `u` (`[h, α, β]`): modal coordinates
/// `ū = φ_bᵀM u` (the basis is complete and mass-normalized), velocities and lags 0.
fn at_rest(airfoil: &Airfoil, ss: &StateSpace, u: [f64; 3]) -> DVector<f64> {
    let phi = &airfoil.basis.shapes;
    let modal = phi.transpose() * &airfoil.structure.mass * DVector::from_row_slice(&u);
    let mut x = DVector::zeros(ss.size());
    x.rows_mut(ss.modes, ss.modes).copy_from(&modal);
    x
}

/// Exact options for `duration` with output every `interval`.
fn options(duration: f64, interval: f64, integrator: Integrator) -> SimulationOptions {
    let mut o = SimulationOptions::new(duration, 1.0).unwrap();
    o.output_interval = interval;
    o.integrator = integrator;
    o.rtol = 1e-12;
    o.atol_ratio = 1e-14;
    o
}

/// (a) The free oscillator `I ẍ + f(x) = 0` with the freeplay `f = 0` in `|x| ≤ s` and
/// `k(x ∓ s)` outside, released at rest from `x = A > s`: outside the gap
/// `x − s = (A − s) cos ωt` (`ω = √(k/I)`) reaches the edge after a quarter period `π/(2ω)`
/// at speed `(A − s)ω`, crosses the gap `2s` at that constant speed, and so on
/// symmetrically: the period is `T = 2π/ω + 4s/((A − s)ω)`, the amplitude stays `A`.
///
/// The flap of Conner's section is that oscillator (`I = I_β`, `k = K_β = I_β ω_β²`, so
/// `ω = ω_β`) when nothing couples it to the wing: no air (U = 0), `x_β = 0` (no static
/// coupling to plunge) and the pitch clamped (its inertial coupling `I_β α̈` vanishes). The
/// clamp is the limit `ω_α → ∞`: the residual coupling moves the period by
/// `O((ω_β/ω_α)²)`, a convergence study. Released from `β = 3s`, 40 periods by the exact
/// flow, the period from the first and last located maxima of β. Measured relative period
/// errors 1.58e-4, 2.22e-6, 1.39e-8 at ω_α = 1e3, 1e4, 1e5 rad/s (ratios 71 and 160 for
/// each × 10: the `ω_α⁻²` law, 100, reached from above), amplitude errors (max |β_max − A|/A)
/// 5.3e-4, 3.8e-6, 3.9e-8. Bounds: at ω_α = 1e5 the period within 1e-7 and the amplitude
/// within 3e-7 (7×, 8×), each ratio in [50, 200].
#[test]
fn uncoupled_flap_freeplay_is_the_closed_form_oscillator() {
    let mut errors = Vec::new();
    for omega_alpha in ["1000.0", "10000.0", "100000.0"] {
        let airfoil = conner_with(&[
            (r#""x_beta": 0.01996"#, r#""x_beta": 0.0"#),
            (
                r#""pitch_frequency": 52.6506"#,
                &format!(r#""pitch_frequency": {omega_alpha}"#),
            ),
        ]);
        let ss = system(&airfoil, 0.0);
        assert!(ss.secondary.is_empty());
        let s = ss.gap;
        let a = 3.0 * s;
        let omega = 109.3093;
        let period = std::f64::consts::TAU / omega + 4.0 * s / ((a - s) * omega);
        let x0 = at_rest(&airfoil, &ss, [0.0, 0.0, a]);
        let sim = simulate(&ss, &x0, &options(40.5 * period, 1e-3, Integrator::Exact)).unwrap();
        let maxima: Vec<_> = sim.poincare.iter().filter(|p| p.maximum).collect();
        let (first, last) = (maxima[0], maxima[maxima.len() - 1]);
        let measured = (last.t - first.t) / (maxima.len() - 1) as f64;
        let error = (measured - period).abs() / period;
        let amplitude = maxima
            .iter()
            .map(|p| (p.alpha - a).abs())
            .fold(0.0, f64::max)
            / a;
        eprintln!(
            "ω_α = {omega_alpha}: {} maxima, period {measured:.12} s vs closed form {period:.12} s ({error:.2e}), amplitude error {amplitude:.1e}, {} switches",
            maxima.len(),
            sim.stats.switches
        );
        assert!(maxima.len() >= 40);
        errors.push((error, amplitude));
    }
    assert!(errors[2].0 < 1e-7 && errors[2].1 < 3e-7, "{errors:?}");
    for pair in errors.windows(2) {
        let ratio = pair[0].0 / pair[1].0;
        assert!((50.0..200.0).contains(&ratio), "{errors:?}");
    }
}

/// The energy `½u̇ᵀMu̇ + V(u)` of the section (physical `u = φ_b ū`) with `V = ½K_h h² +
/// ½K_α δ_α² + ½K_β δ_β²`, `δ = max(|x| − s, 0)` each spring's stretch beyond its gap.
fn energy(airfoil: &Airfoil, ss: &StateSpace, x: &DVector<f64>, gaps: [f64; 2]) -> f64 {
    let n = ss.modes;
    let phi = &airfoil.basis.shapes;
    let st = &airfoil.structure;
    let v = phi * x.rows(0, n);
    let u = phi * x.rows(n, n);
    let flap = st.flap.unwrap();
    let stretch = |x: f64, s: f64| (x.abs() - s).max(0.0);
    let (da, db) = (stretch(u[1], gaps[0]), stretch(u[2], gaps[1]));
    0.5 * (v.transpose() * &st.mass * &v)[0]
        + 0.5 * st.plunge_stiffness * u[0] * u[0]
        + 0.5 * st.pitch_stiffness * da * da
        + 0.5 * flap.stiffness * db * db
}

/// (b) A pitch and a flap freeplay at once, no damping (Conner's ζ = 0) and no air (U = 0):
/// the energy is conserved; both springs are continuous across their gap edges, so the
/// exact flow conserves it to round-off however many switches of either output. Released
/// from α = 4 s_α, β = 3 s_β, h = 0 for 1, 20 and 200 s. Measured relative energy drift
/// 1.4e-14, 1.5e-13, 2.8e-12 (flap/pitch switches 39/30, 1076/633, 9347/6184); bound
/// 2.5e-11 on the worst (9×).
#[test]
fn energy_is_conserved_with_pitch_and_flap_freeplay() {
    let airfoil = conner_with(&[BOTH]);
    let ss = system(&airfoil, 0.0);
    assert_eq!(ss.secondary.len(), 1);
    let (s_beta, s_alpha) = (ss.gap, ss.secondary[0].law.half_gap);
    let gaps = [s_alpha, s_beta];
    let x0 = at_rest(&airfoil, &ss, [0.0, 4.0 * s_alpha, 3.0 * s_beta]);
    let (worst, switches) = energy_drift(&ss, &x0, &[1.0, 20.0, 200.0], 0.1, &|x| {
        energy(&airfoil, &ss, x, gaps)
    });
    assert!(switches.iter().all(|&k| k > 5000), "{switches:?}");
    assert!(worst < 2.5e-11, "{worst}");
}

/// (c) Exact flow against Verner (rtol 1e-12, atol 1e-12 of the initial state) with a flap
/// and a pitch freeplay at 20 m/s (below the linear flutter speed, 23.74 m/s), from
/// β = 3 s_β (seed eq. 21 on the classified flap) for 2 s: the switches of each output are
/// the same in number, and the samples of α and β agree to Verner's error while the
/// response has not amplified it. The difference grows like e^{λt} with λ ≈ 9/s (measured
/// per 0.1-s window: 1.3e-13 at the start, 5.8e-13 at 0.5 s, 1.5e-11 at 1 s, 1.2e-8 at
/// 2 s: the orbit is sensitive, so round-off grows the same way), so the states are
/// compared over the first 0.5 s. Measured: switches flap/pitch [59, 46] by both; over
/// [0, 0.5 s] max |Δβ|/max|β| 2.85e-12, max |Δα|/max|α| 1.06e-12. Bounds: counts equal,
/// each relative difference below 2.5e-11 (9× the larger).
#[test]
fn exact_matches_verner_with_two_nonlinearities() {
    let airfoil = conner_with(&[BOTH]);
    let u = 20.0;
    let ss = system(&airfoil, u);
    let x0 = ss.initial_state(&airfoil, 3.0 * ss.gap).unwrap();
    let run = |integrator| {
        let mut o = options(2.0, 1e-3, integrator);
        o.atol_ratio = 1e-12;
        simulate(&ss, &x0, &o).unwrap()
    };
    let exact = run(Integrator::Exact);
    let verner = run(Integrator::Verner);
    assert_eq!(exact.samples.len(), verner.samples.len());
    let early = |sim: &Simulation| -> Vec<(f64, f64)> {
        sim.samples
            .iter()
            .zip(&sim.beta)
            .filter(|(p, _)| p.t <= 0.5)
            .map(|(p, b)| (p.alpha, *b))
            .collect()
    };
    let (d_alpha, d_beta) = relative_differences(&early(&exact), &early(&verner));
    eprintln!(
        "U = {u}: switches exact {:?}, Verner {:?}; over [0, 0.5 s] max |Δα|/max|α| {d_alpha:.2e}, max |Δβ|/max|β| {d_beta:.2e}; Verner {:?}",
        exact.output_switches, verner.output_switches, verner.stats
    );
    assert!(exact.output_switches.iter().all(|&k| k > 10));
    assert_eq!(exact.output_switches, verner.output_switches);
    assert!(d_alpha < 2.5e-11 && d_beta < 2.5e-11, "{d_alpha} {d_beta}");
}

/// The worst relative drift of `energy` from `x0` over runs of each of `durations` (exact
/// flow, output every `interval`), and the last run's switches per output.
pub(super) fn energy_drift(
    ss: &StateSpace,
    x0: &DVector<f64>,
    durations: &[f64],
    interval: f64,
    energy: &dyn Fn(&DVector<f64>) -> f64,
) -> (f64, Vec<usize>) {
    let e0 = energy(x0);
    let mut worst: f64 = 0.0;
    let mut switches = Vec::new();
    for &duration in durations {
        let sim = simulate(ss, x0, &options(duration, interval, Integrator::Exact)).unwrap();
        let drift = (energy(&sim.final_state) - e0) / e0;
        eprintln!(
            "{duration} s: switches per output {:?}, energy drift {drift:.2e}",
            sim.output_switches
        );
        worst = worst.max(drift.abs());
        switches = sim.output_switches;
    }
    (worst, switches)
}

/// The largest difference of each of two sampled outputs between the records `a` and `b`
/// over its largest magnitude in `a`.
pub(super) fn relative_differences(a: &[(f64, f64)], b: &[(f64, f64)]) -> (f64, f64) {
    let diff = |f: fn(&(f64, f64)) -> f64| {
        let peak = a.iter().map(|v| f(v).abs()).fold(0.0, f64::max);
        a.iter()
            .zip(b)
            .map(|(x, y)| (f(x) - f(y)).abs())
            .fold(0.0, f64::max)
            / peak
    };
    (diff(|v| v.0), diff(|v| v.1))
}
