//! Continuation with several nonlinearities: Conner's section with its flap freeplay
//! (±2.12°, classified: output 0) and a pitch freeplay of ±4° (output 1). At 15 m/s the
//! time response from β₀/s = 2 settles on a periodic LCO (15.9 Hz) visiting both outputs'
//! edges (`freeplay simulate`: max|β|/s 6.9, max|α|/s 3.0); with ±0.5° … ±1.5° on pitch it is
//! chaotic at 12–18 m/s, so the tests use ±4°. The orbit: 16 segments
//! `UG GG LG LU GU UU GU LU LG GG UG UL GL LL GL UL` (flap letter first), period 0.18809 s
//! (5.317 Hz), max|β|/s 6.8805, max|α|/s 2.9771, max|μ| 0.486 (stable).

use super::multi_orbit::multi_system_at;
use super::test_flows::{fd_monodromy, verner};
use super::*;
use crate::aero::RationalApproximation;
use crate::response::ResponseOptions;
use crate::statespace::StateSpace;
use crate::test_support::model_text;
use crate::{Airfoil, ModelSpec};
use nalgebra::DVector;

/// Conner's section with the flap freeplay and a second nonlinearity `second` (a JSON
/// object's fields after `"dof": "pitch"`).
pub(super) fn conner_with(second: &str) -> Airfoil {
    let text = model_text("conner-1997").replace(
        r#"[{ "dof": "flap", "gap_deg": 2.12 }]"#,
        &format!(r#"[{{ "dof": "flap", "gap_deg": 2.12 }}, {{ "dof": "pitch", {second} }}]"#),
    );
    Airfoil::new(&ModelSpec::from_json(&text).unwrap()).unwrap()
}

/// The start orbit at `u` from β₀/s = 2 on `airfoil` and the system there.
pub(super) fn start_at(airfoil: &Airfoil, u: f64) -> (MultiOrbit, StateSpace) {
    let rfa = airfoil.fit_rfa(0.0).unwrap();
    let orbit = multi_orbit_from_run(airfoil, &rfa, u, 2.0, &ResponseOptions::default()).unwrap();
    (orbit, multi_system_at(airfoil, &rfa, u).unwrap())
}

/// (a) The two-output orbit closes under Verner (rtol 1e-12, every output's switching
/// located on its dense output) over its period: measured 9.9e-13 of the state's size
/// (Verner's own error over one period), bound 1e-11 (10×; the issue's 1e-7 of the
/// amplitude is met with room). Its signature has two letters per segment and both outputs
/// leave their gaps; it is stable.
#[test]
fn the_two_output_orbit_closes_under_verner() {
    let airfoil = conner_with(r#""gap_deg": 4.0"#);
    let (orbit, ss) = start_at(&airfoil, 15.0);
    let (summary, amplitudes) = summarize_multi(&ss, &orbit).unwrap();
    let x0 = &orbit.starts[0];
    let back = verner(&ss, x0, orbit.period());
    let closure = (&back - x0).amax() / x0.amax();
    eprintln!(
        "two-output orbit at 15 m/s: {} ({} segments), period {:.8e} s, closure {closure:.2e}, max|μ| {:.5}, amplitudes {:?}",
        summary.signature,
        orbit.segments.len(),
        summary.period,
        summary.max_multiplier_modulus,
        amplitudes
    );
    assert!(summary.signature.split(' ').all(|s| s.len() == 2));
    assert!(summary.signature.split(' ').any(|s| !s.ends_with('G')));
    assert!(amplitudes.0.iter().all(|a| a.ratio > 1.0));
    assert!(summary.stable);
    assert!(closure < 1e-11, "{closure:e}");
}

/// (b) The multipliers against the finite-difference monodromy of the Verner flow (central
/// differences, ε = 1e-6 of the state's size: truncation ~ε², rounding ~1e-12/ε): the
/// matrices agree to 3.3e-8 of their size (bound 3e-7, 9×), with no saltation term at any
/// of the 16 junctions; the trivial multiplier is 1 − 9e-15 (bound 1e-13, 11×).
#[test]
fn two_output_multipliers_match_a_finite_difference_monodromy() {
    let airfoil = conner_with(r#""gap_deg": 4.0"#);
    let (orbit, ss) = start_at(&airfoil, 15.0);
    let m = monodromy_multi(&ss, &orbit);
    let fd = fd_monodromy(&ss, &orbit.starts[0], orbit.period());
    let difference = (&fd - &m).amax() / m.amax();
    let mu = multipliers_multi(&ss, &orbit);
    eprintln!(
        "two-output monodromy vs finite differences: {difference:.2e}; trivial {:?}",
        mu[0]
    );
    assert!(difference < 3e-7, "{difference:e}");
    assert!((mu[0] - 1.0).norm() < 1e-13, "{:?}", mu[0]);
}

/// The time domain at `u` from β₀/s = 2 (exact flow, 60 s, every output switching): the
/// flap tests' max|β|/s over output 0's extrema of the last 5 s and period.
fn time_domain(airfoil: &Airfoil, u: f64) -> (f64, f64) {
    let rfa = airfoil.fit_rfa(0.0).unwrap();
    let ss = multi_system_at(airfoil, &rfa, u).unwrap();
    let (amplitude, period) = super::flap_tests::time_domain_lco(airfoil, &ss, 60.0, 5.0);
    (amplitude, period.unwrap())
}

/// Every point of `b` and its stops and bifurcations, on stderr.
pub(super) fn print_points(b: &Branch) {
    eprintln!("stops {:?}; bifurcations {:?}", b.stops, b.bifurcations);
    for p in &b.points {
        eprintln!(
            "  {:3} U {:.6} f {:.5} |β|/s {:.6} {} stable {} {:?}",
            p.point,
            p.summary.velocity,
            p.summary.frequency_hz,
            p.summary.pitch_amplitude_ratio,
            p.summary.signature,
            p.summary.stable,
            p.bifurcation
        );
    }
}

/// The relative differences `(max|β|/s, period)` of the branch point `p` from the
/// `amplitude` and `period` of a time response (`what`), printed.
fn relative_to(p: &BranchPoint, (amplitude, period): (f64, f64), what: &str) -> (f64, f64) {
    let da = (amplitude - p.summary.pitch_amplitude_ratio).abs() / amplitude;
    let dt = (period - p.summary.period).abs() / period;
    eprintln!(
        "U {:.4} {}: {what} |β|/s {amplitude:.8} T {period:.8e}; branch {:.8} {:.8e}; rel {da:.2e} {dt:.2e}",
        p.summary.velocity, p.summary.signature, p.summary.pitch_amplitude_ratio, p.summary.period
    );
    (da, dt)
}

/// The relative differences `(max|β|/s, period)` of the branch point `p` from the 60-s
/// exact response at its airspeed ([`time_domain`]).
fn against_time_domain(airfoil: &Airfoil, p: &BranchPoint) -> (f64, f64) {
    let found = time_domain(airfoil, p.summary.velocity);
    relative_to(p, found, "time domain")
}

/// The closure `|φ_T(x₀) − x₀|∞ / |x₀|∞` of the branch point `p` under Verner (rtol 1e-12).
pub(super) fn verner_closure(
    airfoil: &Airfoil,
    rfa: &RationalApproximation,
    p: &BranchPoint,
) -> f64 {
    let ss = multi_system_at(airfoil, rfa, p.summary.velocity).unwrap();
    let x0 = DVector::from_vec(p.summary.state.clone());
    let back = verner(&ss, &x0, p.summary.period);
    (&back - &x0).amax() / x0.amax()
}

/// The stable point of `b` that `keep` accepts with the airspeed nearest `target`.
pub(super) fn nearest_stable(
    b: &Branch,
    target: f64,
    keep: impl Fn(&BranchPoint) -> bool,
) -> &BranchPoint {
    b.points
        .iter()
        .filter(|p| p.summary.stable && keep(p))
        .min_by(|x, y| {
            (x.summary.velocity - target)
                .abs()
                .total_cmp(&(y.summary.velocity - target).abs())
        })
        .unwrap()
}

/// The relative differences `(max|β|/s, period)` of the branch point `p` from the 60-s
/// exact response from its own state (its last 5 s: [`super::flap_tests::lco_from`]).
pub(super) fn against_own_run(
    airfoil: &Airfoil,
    rfa: &RationalApproximation,
    p: &BranchPoint,
) -> (f64, f64) {
    let ss = multi_system_at(airfoil, rfa, p.summary.velocity).unwrap();
    let x0 = DVector::from_vec(p.summary.state.clone());
    let (amplitude, period) = super::flap_tests::lco_from(&ss, &x0, 60.0, 5.0);
    relative_to(p, (amplitude, period.unwrap()), "60-s run from its state")
}

/// (c) The branch equals the time domain: at the start (15 m/s) and at the stable branch
/// point nearest 16.5 m/s (the last one, 15.472 m/s, after 12 points each way from 14.48),
/// the period and max|β|/s of the branch against a 60-s exact response at that point's
/// airspeed. Measured: amplitude 9.6e-15 and 4.0e-15, period 4.5e-14 and 1.1e-13 relative
/// (6.88054614, 0.188088479 s; 7.18159161, 0.186617589 s); bounds 5e-14 and 3e-13 (5×,
/// 3×: round-off of two exact-flow paths).
#[test]
fn the_two_output_branch_equals_the_time_domain() {
    let airfoil = conner_with(r#""gap_deg": 4.0"#);
    let rfa = airfoil.fit_rfa(0.0).unwrap();
    let (orbit, _) = start_at(&airfoil, 15.0);
    let options = ContinuationOptions {
        speed_range: (14.0, 17.0),
        max_points: 12,
        ..ContinuationOptions::default()
    };
    let found = follow_multi(&airfoil, &rfa, &orbit, &options).unwrap();
    let b = &found.branch;
    print_points(b);
    assert_eq!(found.amplitudes.len(), b.points.len());
    let start = b.points.iter().find(|p| p.point == 0).unwrap();
    let other = nearest_stable(b, 16.5, |_| true);
    for p in [start, other] {
        let (da, dt) = against_time_domain(&airfoil, p);
        assert!(da < 5e-14, "{da:e}");
        assert!(dt < 3e-13, "{dt:e}");
    }
}

/// (d) A pitch nonlinearity that never leaves its region and has the linear spring's
/// stiffness there (gap ±30°, `inner_stiffness_ratio` 1: a freeplay's slack inside would be
/// the model without the pitch spring, not the model without the nonlinearity): the orbit
/// and branch equal the one-nonlinearity continuation of the flap-only model. Measured:
/// the start state 2.1e-15 and the period 4.6e-16 relative (`UG GG LG GG` against
/// `U G L G`), the three points each way 6.8e-15 at worst (airspeed, period, amplitude);
/// bounds 2e-14, 5e-15, 7e-14 (≈ 10×: round-off; the two time responses the starts are cut
/// from run different propagators).
#[test]
fn an_inert_second_nonlinearity_changes_nothing() {
    let both = conner_with(r#""gap_deg": 30.0, "inner_stiffness_ratio": 1.0"#);
    let flap = Airfoil::new(&ModelSpec::from_json(&model_text("conner-1997")).unwrap()).unwrap();
    let rfa = flap.fit_rfa(0.0).unwrap();
    let (multi, _) = start_at(&both, 15.0);
    let single = orbit_from_run(&flap, &rfa, 15.0, 2.0, &ResponseOptions::default()).unwrap();
    let state = (&multi.starts[0] - &single.starts[0]).amax() / single.starts[0].amax();
    let period = (multi.period() - single.period()).abs() / single.period();
    eprintln!(
        "inert pitch: {} vs {}; start {state:.2e}, period {period:.2e}",
        multi.signature(),
        single.signature()
    );
    assert_eq!(multi.segments.len(), single.segments.len());
    assert!(state < 2e-14, "{state:e}");
    assert!(period < 5e-15, "{period:e}");
    let options = ContinuationOptions {
        speed_range: (14.0, 16.0),
        max_points: 3,
        ..ContinuationOptions::default()
    };
    let a = follow_multi(&both, &rfa, &multi, &options).unwrap().branch;
    let b = follow(&flap, &rfa, &single, &options).unwrap();
    assert_eq!(a.points.len(), b.points.len());
    let worst = a
        .points
        .iter()
        .zip(&b.points)
        .map(|(p, q)| {
            let du = (p.summary.velocity - q.summary.velocity).abs() / q.summary.velocity;
            let dt = (p.summary.period - q.summary.period).abs() / q.summary.period;
            let da = (p.summary.pitch_amplitude_ratio - q.summary.pitch_amplitude_ratio).abs()
                / q.summary.pitch_amplitude_ratio;
            du.max(dt).max(da)
        })
        .fold(0.0, f64::max);
    eprintln!("inert pitch branch: worst relative difference {worst:.2e}");
    assert!(worst < 7e-14, "{worst:e}");
}

/// The branch followed far both ways (8 … 24 m/s, up to 150 points each): every point a
/// true orbit of its signature. Both ways a segment between crossings of the two outputs
/// shrinks to zero (the flap and the pitch reach their edges at once, a corner; the orbit
/// being symmetric, its mirror image with it): located and marked `grazing`, the branch
/// goes on with that segment swapped for the crossings' other order (the segment count
/// unchanged, two segments' letters changed). Measured: forward at 15.8234 m/s (segment 2,
/// max|β|/s 7.4136: `LG` → `GU`) and 17.8011 m/s (segment 1: `GG` → `UU`); backward at
/// 10.8612 m/s (segment 7, 4.2781: `LU` → `GG`), then a Neimark–Sacker point, a fold and
/// a third corner at 10.5091 m/s (segment 6: `GU` → `UG`); each direction ends after its
/// 150 points. (Before corners were carried through, the branch stopped at the first
/// corner each way, 15.8234 and 10.8612 m/s, with the same points up to there; before the
/// corner guard, it went on through them on "virtual" orbits with a negative duration.)
#[test]
fn the_two_output_branch_goes_through_its_corners() {
    let airfoil = conner_with(r#""gap_deg": 4.0"#);
    let rfa = airfoil.fit_rfa(0.0).unwrap();
    let (orbit, _) = start_at(&airfoil, 15.0);
    let options = ContinuationOptions {
        speed_range: (8.0, 24.0),
        max_points: 150,
        ..ContinuationOptions::default()
    };
    let found = follow_multi(&airfoil, &rfa, &orbit, &options).unwrap();
    let b = &found.branch;
    print_points(b);
    assert_eq!(b.stops, ["forward: 150 points", "backward: 150 points"]);
    let mut corners = Vec::new();
    for (i, p) in b.points.iter().enumerate() {
        if p.bifurcation != Some("grazing") {
            continue;
        }
        // The backward side is listed reversed: past a corner is before it in the list.
        let past = if p.point > 0 { i + 1 } else { i - 1 };
        let old: Vec<&str> = p.summary.signature.split(' ').collect();
        let new: Vec<&str> = b.points[past].summary.signature.split(' ').collect();
        assert_eq!(old.len(), new.len(), "{} {}", old.join(" "), new.join(" "));
        let changed: Vec<usize> = (0..old.len()).filter(|&k| old[k] != new[k]).collect();
        assert_eq!(changed.len(), 2, "{changed:?}");
        assert_eq!(changed[1], changed[0] + old.len() / 2, "{changed:?}");
        corners.push((
            p.summary.velocity,
            changed[0],
            old[changed[0]],
            new[changed[0]],
        ));
    }
    eprintln!("corners {corners:?}");
    let expected = [
        (10.5091, 6, "GU", "UG"),
        (10.8612, 7, "LU", "GG"),
        (15.8234, 2, "LG", "GU"),
        (17.8011, 1, "GG", "UU"),
    ];
    assert_eq!(corners.len(), expected.len(), "{corners:?}");
    for (c, e) in corners.iter().zip(expected) {
        assert!((c.0 - e.0).abs() < 1e-4, "{corners:?}");
        assert_eq!((c.1, c.2, c.3), (e.1, e.2, e.3), "{corners:?}");
    }
}

/// (e) Through a grazing: from the 22 m/s response (β₀/s = 2) the branch `UU UG UL GL LL
/// LG LU GU` goes down in airspeed until the flap's maximum in segment 4 (`LL`: the flap
/// below its gap) reaches its lower edge and, the orbit being symmetric, its minimum in
/// segment 0 (`UU`) the upper one: measured at 21.2616 m/s, the grazing orbit's smallest
/// |margin| 4.6e-13 (bound 5e-12, ≈ 10×; located to 1e-10 of s by regula falsi, which
/// stopped well below). Past it the flap dips into its gap at both (`UU GU UU`, `LL GL LL`:
/// four segments more), the new family folds at 21.2297 m/s and reaches a corner
/// (21.2833 m/s), carried through (`multi_corner_tests.rs`; e2e `continue_several.rs`). Against a second method: the orbits on both sides of the contact and the
/// grazing orbit close under Verner (rtol 1e-12) to 9.0e-13 of the state (bound 1e-11, as
/// (a)); a stable point on each side (21.4533 m/s, old signature; 21.2405 m/s, new), the
/// 60-s exact response from its state against the branch: max|β|/s 5.3e-14 and 1.8e-14,
/// period 9.4e-14 and 2.4e-14 relative (bounds 1e-13 (2×) and 3e-13 as (c): round-off of
/// two exact-flow paths over 60 s). (From β₀/s = 2 the response at 21.45 m/s settles
/// elsewhere: max|β|/s 13.35 against the branch's 13.08, so the runs start on the orbit.)
#[test]
fn the_two_output_branch_goes_through_a_grazing() {
    let airfoil = conner_with(r#""gap_deg": 4.0"#);
    let rfa = airfoil.fit_rfa(0.0).unwrap();
    let (orbit, _) = start_at(&airfoil, 22.0);
    let options = ContinuationOptions {
        speed_range: (20.5, 22.5),
        max_points: 80,
        ..ContinuationOptions::default()
    };
    let found = follow_multi(&airfoil, &rfa, &orbit, &options).unwrap();
    let b = &found.branch;
    print_points(b);
    // The backward side is listed reversed: its first grazing is the last in the list.
    let g = b
        .points
        .iter()
        .rposition(|p| p.bifurcation == Some("grazing"))
        .unwrap();
    let grazing = &found.grazing_orbits[0];
    assert_eq!(grazing.velocity, b.points[g].summary.velocity);
    let ss_g = multi_system_at(&airfoil, &rfa, grazing.velocity).unwrap();
    let margin = super::multi_grazing::multi_margins(&ss_g, grazing)
        .iter()
        .map(|m| m.value.abs())
        .fold(f64::INFINITY, f64::min);
    let u_g = b.points[g].summary.velocity;
    eprintln!("grazing at {u_g:.6} m/s, smallest |margin| {margin:.2e}");
    assert!((u_g - 21.2616).abs() < 1e-4, "{u_g}");
    assert!(margin < 5e-12, "{margin:e}");
    let old = &b.points[g].summary.signature;
    let past = &b.points[g - 1];
    assert_ne!(&past.summary.signature, old);
    let count = |s: &str| s.split(' ').count();
    assert_eq!(count(&past.summary.signature), count(old) + 4);
    assert!(past.summary.velocity < u_g);
    let worst_closure = [&b.points[g + 1], &b.points[g], past, &b.points[g - 2]]
        .map(|p| verner_closure(&airfoil, &rfa, p))
        .into_iter()
        .fold(0.0, f64::max);
    eprintln!("closure under Verner around the grazing: {worst_closure:.2e}");
    assert!(worst_closure < 1e-11, "{worst_closure:e}");
    let side = |new: bool, target: f64| {
        nearest_stable(b, target, |p| (p.summary.signature != *old) == new)
    };
    let fold = b.folds[0].velocity;
    eprintln!("fold of the new family at {fold:.6} m/s");
    assert!(fold < u_g && fold > u_g - 0.1, "{fold}");
    for p in [side(false, u_g + 0.2), side(true, 0.5 * (u_g + fold))] {
        let (da, dt) = against_own_run(&airfoil, &rfa, p);
        assert!(da < 1e-13, "{da:e}");
        assert!(dt < 3e-13, "{dt:e}");
    }
}
