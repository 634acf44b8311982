//! The exact propagator against the Verner path on the seed models.

use std::time::Instant;

use super::*;
use crate::test_support::seed;
use crate::Airfoil;

fn system(airfoil: &Airfoil, u: f64) -> StateSpace {
    let rfa = airfoil.fit_rfa(0.0).unwrap();
    StateSpace::new(airfoil, &rfa, u, airfoil.spec.gap_rad()).unwrap()
}

fn run_with(
    ss: &StateSpace,
    x0: &DVector<f64>,
    duration: f64,
    integrator: Integrator,
) -> (Simulation, f64) {
    let mut options = SimulationOptions::new(duration, 100.0 * ss.gap * 10.0).unwrap();
    options.integrator = integrator;
    options.rtol = 1e-10;
    options.atol_ratio = 1e-12;
    let start = Instant::now();
    let sim = simulate(ss, x0, &options).unwrap();
    (sim, start.elapsed().as_secs_f64())
}

/// max |α_a − α_b| over the common samples of two runs.
fn max_alpha_difference(a: &Simulation, b: &Simulation) -> f64 {
    a.samples
        .iter()
        .zip(&b.samples)
        .map(|(p, q)| (p.alpha - q.alpha).abs())
        .fold(0.0, f64::max)
}

/// Exact vs Verner (rtol 1e-10) on the seed cases: rigid and flexible, K_α = 800 and 2400,
/// α₀/s = 1, 3, 10, at speeds that give damped, limit-cycle, period-2, chaotic and divergent
/// responses. Over the first 0.3 s (≈ 45 cycles, before the chaotic cases' sensitivity
/// amplifies Verner's own error) the switch counts and stops are identical in all 42 runs
/// and α(t) agrees to 1e-8 of the amplitude in 32 of them; in the other 10 (chaos at
/// 205 m/s, period 2 at 200 m/s, and statically unstable gap dynamics that amplify any
/// error e^{λt}) the difference is Verner's own error, estimated by its rtol-1e-12 run.
#[test]
fn exact_flow_matches_verner_on_the_seed_cases() {
    let cases: [(&str, u32, &[f64]); 4] = [
        ("rigid", 800, &[150.0, 180.0, 200.0, 205.0, 240.0]),
        ("rigid", 2400, &[140.0, 180.0, 200.0, 230.0]),
        ("flexible", 800, &[150.0, 190.0]),
        ("flexible", 2400, &[140.0, 160.0, 220.0]),
    ];
    let mut failures = Vec::new();
    let mut explained = 0;
    for (kind, ka, speeds) in cases {
        let airfoil = seed(kind, ka);
        for &u in speeds {
            let ss = system(&airfoil, u);
            for ratio in [1.0, 3.0, 10.0] {
                let x0 = ss.initial_state(&airfoil, ratio * ss.gap).unwrap();
                let (exact, te) = run_with(&ss, &x0, 0.3, Integrator::Exact);
                let (verner, tv) = run_with(&ss, &x0, 0.3, Integrator::Verner);
                let amplitude = verner
                    .samples
                    .iter()
                    .map(|p| p.alpha.abs())
                    .fold(0.0, f64::max);
                let worst = max_alpha_difference(&exact, &verner) / amplitude;
                eprintln!(
                    "{kind} K_α {ka} U {u} α₀/s {ratio}: max|Δα|/amp {worst:.2e}, switches {} / {}, \
                     stop {:?}/{:?}, samples {}/{}, time exact {:.2} ms Verner {:.2} ms",
                    exact.stats.switches,
                    verner.stats.switches,
                    exact.stop,
                    verner.stop,
                    exact.samples.len(),
                    verner.samples.len(),
                    te * 1e3,
                    tv * 1e3
                );
                let same = exact.stop == verner.stop
                    && exact.samples.len() == verner.samples.len()
                    && exact.stats.switches == verner.stats.switches;
                if !same {
                    failures.push(format!(
                        "{kind} {ka} {u} {ratio}: stop/samples/switches differ"
                    ));
                } else if worst >= 1e-8 {
                    // Where the response amplifies small errors (the gap region is
                    // statically unstable at these speeds; chaos at 205 m/s) the difference
                    // is Verner's own error: estimate it by Verner at rtol 1e-12 and require
                    // the exact flow within 3× that of the rtol-1e-10 run. Verner's error
                    // falls only like rtol^0.2 in these runs (rigid K_α 800, 150 m/s,
                    // α₀/s 10 against the exact flow: 6.2e-7, 4.4e-8, 3.4e-8, 2.3e-8, 1.4e-8
                    // at rtol 1e-8, 1e-10 … 1e-13), so |V₁₀ − V₁₂| underestimates V₁₀'s
                    // error by up to ~2×; measured ratios ≤ 2.3.
                    let mut options = SimulationOptions::new(0.3, 1e3 * ss.gap).unwrap();
                    options.integrator = Integrator::Verner;
                    options.rtol = 1e-12;
                    options.atol_ratio = 1e-14;
                    let tight = simulate(&ss, &x0, &options).unwrap();
                    let verner_error = max_alpha_difference(&tight, &verner) / amplitude;
                    eprintln!(
                        "    amplified: Verner rtol 1e-10 vs 1e-12 differ by {verner_error:.2e}"
                    );
                    explained += 1;
                    if worst > 3.0 * verner_error + 1e-8 {
                        failures.push(format!(
                            "{kind} {ka} {u} {ratio}: {worst:e} vs Verner's {verner_error:e}"
                        ));
                    }
                }
            }
        }
    }
    eprintln!("{explained} of 42 cases beyond 1e-8, each within Verner's own error");
    assert!(failures.is_empty(), "{failures:#?}");
}

/// The one `sweeps/ci.json` point where the two integrators' classes differ at their
/// defaults: rigid K_α = 2400, 190 m/s, α₀/s = 1, a bistable point (an offset equilibrium
/// at α ≈ ±1.2 s and a limit cycle at 8.487 s). The exact flow gives the limit cycle;
/// Verner lands on the equilibria at rtol 1e-8 (its default) and 1e-10, and on the same
/// limit cycle at rtol 1e-12, where its amplitude agrees with the exact flow's to 1e-8
/// (measured 2.2e-9: Verner's own error at that tolerance).
#[test]
fn bistable_ci_point_verner_converges_to_the_exact_flow() {
    use crate::response::{respond, ResponseOptions};
    use freeplay_classify::ResponseClass;
    let airfoil = seed("rigid", 2400);
    let ss = system(&airfoil, 190.0);
    let run = |integrator, rtol| {
        let options = ResponseOptions {
            integrator,
            rtol,
            ..ResponseOptions::default()
        };
        respond(&airfoil, &ss, 1.0, &options).unwrap()
    };
    let exact = run(Integrator::Exact, 1e-8);
    let coarse = run(Integrator::Verner, 1e-8);
    let tight = run(Integrator::Verner, 1e-12);
    assert_eq!(exact.class, Some(ResponseClass::Lco));
    assert_eq!(coarse.class, Some(ResponseClass::Damped));
    assert_eq!(tight.class, Some(ResponseClass::Lco));
    let (a, b) = (exact.pitch_amplitude_ratio, tight.pitch_amplitude_ratio);
    assert!((a - b).abs() < 1e-8 * a, "{a} vs {b}");
}

/// The full 18-DOF model (108 states, spectral-radius bound ≈ 1.3e6 1/s: the Verner path
/// needs ≈ 2.6 million steps for 2 s) through the same response path: flexible K_α = 2400,
/// 160 m/s, α₀/s = 2. The Verner full-order run (4 min 20 s, by hand, docs/validation.md)
/// gave a symmetric period-1 LCO with max|α|/s = 13.3724 at 140.80 Hz; the exact flow must
/// give the same class, period, amplitude to 1e-4 relative (the printed digits) and
/// frequency to 0.01 Hz, with samples on the reduced path's grid.
#[test]
fn full_order_response_matches_the_verner_full_order_run() {
    use crate::response::{respond, ResponseOptions};
    use freeplay_classify::ResponseClass;
    let airfoil = seed("flexible", 2400).full_order().unwrap();
    let ss = system(&airfoil, 160.0);
    assert_eq!(ss.size(), 108);
    let r = respond(&airfoil, &ss, 2.0, &ResponseOptions::default()).unwrap();
    eprintln!(
        "full order: {:?} period {:?} max|α|/s {:.6} at {:?} Hz; {:?}",
        r.class, r.period, r.pitch_amplitude_ratio, r.frequency_hz, r.simulation.stats
    );
    assert_eq!(r.class, Some(ResponseClass::Lco), "{}", r.note);
    assert_eq!(r.period, Some(1));
    assert!((r.pitch_amplitude_ratio - 13.3724).abs() < 1e-4 * 13.3724);
    assert!((r.frequency_hz.unwrap() - 140.80).abs() < 0.01);
    assert_eq!(r.simulation.samples.len(), 20_001);
    assert!((r.simulation.samples[20_000].t - 2.0).abs() < 1e-12);
}
