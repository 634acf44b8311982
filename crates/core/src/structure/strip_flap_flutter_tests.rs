//! The flexible strip with a hinge in flutter and in time: its limits (a stiff hinge, a
//! stiff wing) against the strip without a hinge and the rigid strip with a flap, and a
//! flap-freeplay response by the exact flow against Verner.

use super::strip_flap_tests::flexible_flap_with;
use super::*;
use crate::flutter::{vg, AeroTable, FlutterPoint, FlutterSystem, Order, VgOptions};
use crate::Airfoil;

/// The linear flutter point of `spec` by V-g at `order`.
fn flutter(spec: &ModelSpec, order: Order) -> FlutterPoint {
    let airfoil = Airfoil::new(spec).unwrap();
    let system = FlutterSystem::new(&airfoil, order);
    vg(&system, &AeroTable::new(), &VgOptions::default())
        .unwrap()
        .flutter
        .expect("flutter")
}

/// `flexible-flap.json` as the strip without its flap (the seed's flexible K_α = 2400 on
/// the same 12-chordwise-box lattice, whose box edges include the hinge line's).
fn without_flap() -> ModelSpec {
    let mut spec = flexible_flap_with(&[]);
    let StructureSpec::Flexible(s) = &mut spec.structure else {
        panic!()
    };
    s.flap = None;
    spec.nonlinearities = None;
    spec
}

/// (a) A stiff hinge: as `K_β → ∞` the hinged strip's flutter tends to the strip without a
/// hinge (same beam, same lattice: 12 chordwise boxes put an edge on the hinge either
/// way), full order (the limit is the structure's). `ω_β` 1500 → 1.5e4, 1.5e5, 1.5e6 rad/s
/// (`K_β` × 100 each): measured ΔU/U −1.265e-1, −1.418e-3, −1.420e-5, −1.420e-7 (flutter
/// speed 144.32 m/s at the file's hinge against 165.21 m/s without), Δf/f −2.1e-2,
/// −1.76e-4, −1.75e-6, −1.75e-8: the 1/K_β law of a spring in series (ratios 89, 99.9,
/// 100.0). Bounds: below the limit each time, each ratio after the first in [80, 120], the
/// stiffest within 1e-6 in speed and 1e-7 in frequency (7×, 6×).
#[test]
fn stiff_hinge_tends_to_the_strip_without_a_hinge() {
    let reference = flutter(&without_flap(), Order::Full);
    let mut errors = Vec::new();
    for w in ["1500.0", "1.5e4", "1.5e5", "1.5e6"] {
        let to = format!("\"frequency\": {w}");
        let spec = flexible_flap_with(&[("\"frequency\": 1500.0", &to)]);
        let p = flutter(&spec, Order::Full);
        let e = (p.speed - reference.speed) / reference.speed;
        let ef = (p.frequency_hz - reference.frequency_hz) / reference.frequency_hz;
        eprintln!(
            "ω_β {w}: flutter {:.6} m/s {:.4} Hz, without hinge {:.6} m/s {:.4} Hz: ΔU/U {e:+.3e}, Δf/f {ef:+.3e}",
            p.speed, p.frequency_hz, reference.speed, reference.frequency_hz
        );
        errors.push((e, ef));
    }
    assert!(errors.iter().all(|&(e, _)| e < 0.0), "{errors:?}");
    for pair in errors[1..].windows(2) {
        let ratio = pair[0].0 / pair[1].0;
        assert!((80.0..120.0).contains(&ratio), "{errors:?}");
    }
    let (e, ef) = errors[3];
    assert!(e.abs() < 1e-6 && ef.abs() < 1e-7, "{errors:?}");
}

/// (b) A stiff wing: with the beam's `E` × 10², 10⁴ the hinged strip's flutter tends to the
/// rigid strip with a flap on the same lattice (170.524 m/s, 150.91 Hz): measured ΔU/U
/// −2.777e-3, −2.795e-5 (the 1/E law, ratio 99.4). Bounds: ratio in [80, 120], within
/// 1e-4 at 10⁴ (3.6×). The rigid strip with a flap by the DLM against Theodorsen's flap
/// strip theory (170.994 m/s, 146.98 Hz): −0.27 % in speed, within the same lattice's
/// difference for pitch and plunge alone (the rigid strip without a flap, DLM 213.897 m/s
/// against Theodorsen 217.599 m/s: −1.70 %, the ≈ 1.4–1.8 % of the pitch checks); asserted:
/// |Δ_flap| below |Δ_pitch|, and each below 2 %.
#[test]
fn stiff_wing_tends_to_the_rigid_strip_with_a_flap() {
    let rigid = |spec: &ModelSpec| {
        let mut spec = spec.clone();
        let StructureSpec::Flexible(s) = &spec.structure else {
            panic!()
        };
        spec.structure = StructureSpec::Rigid(s.clone());
        spec
    };
    let theodorsen = |spec: &ModelSpec| {
        let mut spec = spec.clone();
        spec.aero.method = crate::model::AeroMethod::Theodorsen;
        spec
    };
    let base = flexible_flap_with(&[]);
    let rigid_dlm = flutter(&rigid(&base), Order::Full);
    let mut errors = Vec::new();
    for e in ["71e11", "71e13"] {
        let to = format!("\"youngs_modulus\": {e}");
        let spec = flexible_flap_with(&[("\"youngs_modulus\": 71e9", &to)]);
        let p = flutter(&spec, Order::Full);
        let error = (p.speed - rigid_dlm.speed) / rigid_dlm.speed;
        eprintln!(
            "E {e}: flutter {:.6} m/s {:.4} Hz, rigid strip with flap (DLM) {:.6} m/s {:.4} Hz: ΔU/U {error:+.3e}",
            p.speed, p.frequency_hz, rigid_dlm.speed, rigid_dlm.frequency_hz,
        );
        errors.push(error);
    }
    let ratio = errors[0] / errors[1];
    assert!(
        (80.0..120.0).contains(&ratio) && errors[1].abs() < 1e-4,
        "{errors:?}"
    );
    let rigid_strip = flutter(&theodorsen(&rigid(&base)), Order::Full);
    let pitch_dlm = flutter(&rigid(&without_flap()), Order::Full);
    let pitch_strip = flutter(&theodorsen(&rigid(&without_flap())), Order::Full);
    let flap = (rigid_dlm.speed - rigid_strip.speed) / rigid_strip.speed;
    let pitch = (pitch_dlm.speed - pitch_strip.speed) / pitch_strip.speed;
    eprintln!(
        "rigid with flap: DLM {:.6} m/s {:.4} Hz, Theodorsen {:.6} m/s {:.4} Hz ({flap:+.3e}); without flap: DLM {:.6}, Theodorsen {:.6} ({pitch:+.3e})",
        rigid_dlm.speed,
        rigid_dlm.frequency_hz,
        rigid_strip.speed,
        rigid_strip.frequency_hz,
        pitch_dlm.speed,
        pitch_strip.speed,
    );
    assert!(
        flap.abs() < pitch.abs() && pitch.abs() < 0.02,
        "{flap} {pitch}"
    );
}

/// (d) A flap-freeplay time response of the shipped file (0.5° on the hinge, 6 modes) at
/// 100 m/s (below its linear flutter, 144.3 m/s), from β₀ = 2s (seed eq. 21 on the
/// classified flap: a rigid flap rotation about the hinge plus the first mode), 0.1 s
/// (14 cycles of the 139 Hz response): the exact piecewise-affine flow against Verner at
/// rtol 1e-12 (atol 1e-12 of the initial state): the same switches of the band output
/// (measured 61 by both), and α and β agreeing to Verner's error: measured max |Δα|/max|α|
/// 2.5e-11, max |Δβ|/max|β| 4.0e-11 (max |β|/s 3.40). Bounds: counts equal, each relative
/// difference below 2e-10 (5× the larger).
#[test]
fn flap_freeplay_response_exact_matches_verner() {
    use crate::simulate::{simulate, Integrator, SimulationOptions};
    let airfoil = Airfoil::new(&flexible_flap_with(&[])).unwrap();
    let u = 100.0;
    let rfa = airfoil.rfa_at(u).unwrap();
    let ss = airfoil.response_system_with(&rfa, u).unwrap();
    let x0 = ss.initial_state(&airfoil, 2.0 * ss.gap).unwrap();
    let run = |integrator| {
        let mut o = SimulationOptions::new(0.1, 0.05).unwrap();
        o.output_interval = 1e-4;
        o.integrator = integrator;
        o.rtol = 1e-12;
        o.atol_ratio = 1e-12;
        simulate(&ss, &x0, &o).unwrap()
    };
    let exact = run(Integrator::Exact);
    let verner = run(Integrator::Verner);
    assert_eq!(exact.samples.len(), verner.samples.len());
    let relative = |a: &[f64], b: &[f64]| {
        let peak = a.iter().map(|v| v.abs()).fold(0.0, f64::max);
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max)
            / peak
    };
    let alpha = |s: &crate::simulate::Simulation| -> Vec<f64> {
        s.samples.iter().map(|p| p.alpha).collect()
    };
    let d_alpha = relative(&alpha(&exact), &alpha(&verner));
    let d_beta = relative(&exact.beta, &verner.beta);
    let peak_beta = exact.beta.iter().map(|v| v.abs()).fold(0.0, f64::max);
    eprintln!(
        "U = {u}: switches exact {:?}, Verner {:?}; max|β|/s {:.4}; max |Δα|/max|α| {d_alpha:.2e}, max |Δβ|/max|β| {d_beta:.2e}; Verner {:?}",
        exact.output_switches,
        verner.output_switches,
        peak_beta / ss.gap,
        verner.stats
    );
    assert!(exact.output_switches.iter().all(|&k| k > 10));
    assert_eq!(exact.output_switches, verner.output_switches);
    assert!(d_alpha < 2e-10 && d_beta < 2e-10, "{d_alpha} {d_beta}");
}
