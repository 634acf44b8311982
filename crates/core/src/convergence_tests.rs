//! The must-show tests of `"converged"` modes (issue 30) on the seed's flexible models:
//! the count chosen reproduces the full-order model (every one of the 18 beam DOFs kept,
//! no truncation: the independent reference) in the linear flutter speed and in the
//! time-domain response, where the seed's 4 modes do not.

use crate::convergence::ModeConvergence;
use crate::flutter::{vg, AeroTable, FlutterSystem, Order, VgOptions};
use crate::model::ModeCount;
use crate::response::{respond, Response, ResponseOptions};
use crate::test_support::model_text;
use crate::{Airfoil, ModelSpec};
use freeplay_classify::ResponseClass;

/// The shipped flexible model of pitch stiffness `ka` with `"modes": "converged"`.
fn converged(ka: u32) -> Airfoil {
    let text = model_text(&format!("flexible-ka{ka}"));
    let text = text.replace(r#""modes": 4"#, r#""modes": "converged""#);
    let spec = ModelSpec::from_json(&text).unwrap();
    assert_eq!(spec.reduction.modes, ModeCount::Converged);
    Airfoil::new(&spec).unwrap()
}

/// The search's result of `airfoil`, printed.
fn search(airfoil: &Airfoil) -> &ModeConvergence {
    let c = airfoil.convergence.as_deref().expect("a search");
    for s in &c.steps {
        eprintln!(
            "{} modes: U_F {:?}, U_D {:?}, change {:?} ({:?})",
            s.modes, s.flutter_speed, s.divergence_speed, s.change, s.changed_most
        );
    }
    assert_eq!(airfoil.basis.len(), c.modes_used);
    assert!(c.converged && c.last_change.unwrap() < 1e-3);
    c
}

/// The response at `u` m/s from α₀/s = 2 (the seed's 2-s runs analysed after 1 s).
fn response(airfoil: &Airfoil, u: f64) -> Response {
    let ss = airfoil.system_at(u).unwrap();
    respond(airfoil, &ss, 2.0, &ResponseOptions::default()).unwrap()
}

/// The V-g flutter speed of `airfoil` at `order`.
fn flutter_speed(airfoil: &Airfoil, order: Order, table: &AeroTable) -> f64 {
    let system = FlutterSystem::new(airfoil, order);
    vg(&system, table, &VgOptions::default())
        .unwrap()
        .flutter
        .unwrap()
        .speed
}

/// Flexible K_α = 2400: `"converged"` chooses 10 modes (4 → 6 changes the DF LCO speed at
/// A/s = 1.2 by 2.7 %, 6 → 8 by 0.15 %, 8 → 10 by 0.025 %: a regression pin of the
/// search). The issue's claim: its flutter speed is the full order's within 0.1 %, its
/// max|α|/s within 1 %. Asserted: 10 × the measured errors. Flutter speed 165.3907 vs
/// 165.3901 m/s (measured 3.8e-6, asserted 4e-5; the seed's 4 modes' 1.3e-4 fails that
/// bound, asserted too). At 160 m/s from α₀/s = 2 the seed's 4 modes give a period-5
/// response of max|α|/s 13.79; the chosen count gives the LCO of the full order (measured
/// 13.370 vs 13.372, 1.7e-4, asserted 1.5e-3). ~12 s.
#[test]
fn converged_modes_reproduce_the_full_order_at_ka2400() {
    let airfoil = converged(2400);
    let c = search(&airfoil);
    assert_eq!(c.modes_used, 10);
    assert_eq!(c.state_size, 60);
    let full = airfoil.full_order().unwrap();
    let table = AeroTable::new();
    let (u, u_full) = (
        flutter_speed(&airfoil, Order::Reduced, &table),
        flutter_speed(&airfoil, Order::Full, &table),
    );
    eprintln!(
        "flutter: {u} m/s ({} modes), full order {u_full} m/s",
        c.modes_used
    );
    assert!((u - u_full).abs() < 4e-5 * u_full, "{u} vs {u_full}");
    let u4 = flutter_speed(&airfoil.with_modes(4).unwrap(), Order::Reduced, &table);
    eprintln!("flutter: {u4} m/s (4 modes)");
    assert!((u4 - u_full).abs() > 4e-5 * u_full, "{u4} vs {u_full}");
    let (r, r_full) = (response(&airfoil, 160.0), response(&full, 160.0));
    let (a, a_full) = (r.pitch_amplitude_ratio, r_full.pitch_amplitude_ratio);
    eprintln!(
        "160 m/s: {a} ({:?}), full order {a_full} ({:?})",
        r.class, r_full.class
    );
    assert_eq!(r_full.class, Some(ResponseClass::Lco), "{}", r_full.note);
    assert_eq!(r.class, Some(ResponseClass::Lco), "{}", r.note);
    assert!((a - a_full).abs() < 1.5e-3 * a_full, "{a} vs {a_full}");
}

/// Flexible K_α = 800: `"converged"` chooses 10 modes (4 → 6 changes the DF LCO speed at
/// A/s = 1.2 by 3.3 %, 6 → 8 by 0.19 %, 8 → 10 by 0.032 %). ~14 s (two full-order runs).
/// At 190 m/s from α₀/s = 2 the chosen count and the full order give the same periodic
/// (period-2) response, max|α|/s within the issue's 1 % (measured 3.7555 vs 3.7554, 3e-5,
/// asserted 3e-4: 10 × the measurement); at 200 m/s both are chaotic (the seed's 4 modes:
/// a period-35 repeat), max|α|/s within 2 %: the largest excursion in the 1-s window of a
/// chaotic response is not a converged quantity — over 6, 8, 10 modes and the full order it
/// spreads over 4.89–4.97 (measured 4.893 vs 4.964, 1.44 %).
#[test]
fn converged_modes_reproduce_the_full_order_at_ka800() {
    let airfoil = converged(800);
    let c = search(&airfoil);
    assert_eq!(c.modes_used, 10);
    let full = airfoil.full_order().unwrap();
    for (u, class, tolerance) in [
        (190.0, ResponseClass::Periodic, 3e-4),
        (200.0, ResponseClass::Chaotic, 2e-2),
    ] {
        let (r, r_full) = (response(&airfoil, u), response(&full, u));
        let (a, a_full) = (r.pitch_amplitude_ratio, r_full.pitch_amplitude_ratio);
        eprintln!(
            "{u} m/s: {a} ({:?} {:?}), full order {a_full} ({:?} {:?})",
            r.class, r.period, r_full.class, r_full.period
        );
        assert_eq!(r_full.class, Some(class), "{u} m/s full: {}", r_full.note);
        assert_eq!(r.class, Some(class), "{u} m/s: {}", r.note);
        assert!(
            (a - a_full).abs() < tolerance * a_full,
            "{u} m/s: {a} vs {a_full}"
        );
    }
}

/// The kinds that keep every DOF do not search: `"converged"` is their full order, the
/// same basis as the seed's `"modes": 4` (clamped to their 2 or 3 DOFs), bit for bit.
#[test]
fn converged_is_a_no_op_without_truncation() {
    for name in ["rigid-ka2400", "typical-section-hodges", "conner-1997"] {
        let text = model_text(name);
        let spec = ModelSpec::from_json(&text).unwrap();
        let mut converged = spec.clone();
        converged.reduction.modes = ModeCount::Converged;
        let (a, b) = (
            Airfoil::new(&spec).unwrap(),
            Airfoil::new(&converged).unwrap(),
        );
        assert!(
            b.convergence.is_none() && b.modes_used().is_none(),
            "{name}"
        );
        assert_eq!(a.basis.shapes, b.basis.shapes, "{name}");
        assert_eq!(b.basis.len(), b.structure.dofs(), "{name}");
    }
}
