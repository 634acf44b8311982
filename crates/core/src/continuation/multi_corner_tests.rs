//! Continuation of a two-output orbit through a corner: Conner's section with its flap
//! freeplay (±2.12°, output 0) and a pitch freeplay of ±4° (output 1), as in
//! `multi_tests.rs`. Its branch from the 15 m/s orbit reaches a corner at 15.8234 m/s:
//! segments 2 (`LG`, between the flap's crossing into its lower region and the pitch's
//! into its upper one) and 10 (`UG`, its mirror image) shrink to zero, and past it the
//! pitch crosses first (`GU`, `GL`).

use super::multi_orbit::{multi_system_at, output_law};
use super::multi_tests::{
    against_own_run, conner_with, nearest_stable, print_points, start_at, verner_closure,
};
use super::*;
use crate::simulate::{simulate, SimulationOptions};
use crate::statespace::StateSpace;
use freeplay_ode::Region;
use nalgebra::DVector;

/// The largest distance between the multipliers of `a` and `b`, each of `a`'s matched to
/// the nearest of `b`'s.
fn multiplier_distance(a: &BranchPoint, b: &BranchPoint) -> f64 {
    let d = |x: &[f64; 2], y: &[f64; 2]| (x[0] - y[0]).hypot(x[1] - y[1]);
    a.summary
        .multipliers
        .iter()
        .map(|x| {
            b.summary
                .multipliers
                .iter()
                .map(|y| d(x, y))
                .fold(f64::INFINITY, f64::min)
        })
        .fold(0.0, f64::max)
}

/// The product regions `(flap, pitch)` the exact response from `x0` passes through over
/// `duration` (sampled at `duration / 200 000`), consecutive repeats and a last one equal
/// to the first merged; and the shortest stretch between two changes, s.
fn switch_sequence(ss: &StateSpace, x0: &DVector<f64>, duration: f64) -> (Vec<[Region; 2]>, f64) {
    let mut o = SimulationOptions::new(duration, 1e3 * ss.gap).unwrap();
    o.output_interval = duration / 200_000.0;
    let sim = simulate(ss, x0, &o).unwrap();
    let (flap, pitch) = (output_law(ss, 0), output_law(ss, 1));
    let mut sequence: Vec<[Region; 2]> = Vec::new();
    let (mut last_change, mut shortest) = (0.0, f64::INFINITY);
    for (s, beta) in sim.samples.iter().zip(&sim.beta) {
        let here = [flap.region_of(*beta), pitch.region_of(s.alpha)];
        if sequence.last() != Some(&here) {
            if !sequence.is_empty() {
                shortest = f64::min(shortest, s.t - last_change);
            }
            last_change = s.t;
            sequence.push(here);
        }
    }
    if sequence.len() > 1 && sequence.first() == sequence.last() {
        sequence.pop();
    }
    (sequence, shortest)
}

/// The signature of a sequence of product regions (as [`MultiOrbit::signature`]).
fn signature_of(sequence: &[[Region; 2]]) -> Vec<String> {
    let letter = |r: &Region| match r {
        Region::Upper => 'U',
        Region::Gap => 'G',
        Region::Lower => 'L',
    };
    sequence
        .iter()
        .map(|s| s.iter().map(letter).collect())
        .collect()
}

/// Whether `a` is a cyclic rotation of `b`.
fn is_rotation(a: &[String], b: &[String]) -> bool {
    a.len() == b.len() && (0..b.len()).any(|r| (0..a.len()).all(|i| a[i] == b[(i + r) % b.len()]))
}

/// Through a corner: the branch from the 15 m/s orbit forward (to 16.6 m/s) reaches it at
/// 15.8234 m/s, a `grazing` point, and goes on in the new signature (segments 2 and 10
/// swapped, `LG` → `GU` and `UG` → `GL`) to the end of the speed range. Measured:
/// - the corner orbit's segments 2 and 10 last 3.4e-16 and 1.8e-16 of T (bound 3e-15,
///   ≈ 10×: regula falsi, asked for 1e-10, stopped far below);
/// - the points before, at and after the corner and the next one close under Verner
///   (rtol 1e-12) to 8.6e-13 of the state at worst (bound 1e-11, as in `multi_tests.rs`);
/// - the multipliers change by 0.06598, 0.06592, 0.06588, 0.06581 per m/s between the
///   consecutive points around it (the step across the corner the third): continuous, the
///   rates' spread 2.5e-3 of their size (bound 1e-2, 4×; a jump would show as O(1));
/// - the first point past it (15.8453 m/s, the new segments lasting 4.5e-5 s) and the
///   stable one nearest 16.5 m/s (16.5049 m/s), against the 60-s exact response from their
///   states: max|β|/s 3.6e-16 and 5.4e-15, the period 1.7e-14 and 5.0e-14 relative
///   (7.42830289, 0.185471535 s; 7.88644593, 0.183479804 s; bounds 5e-14, ≈ 10×, and
///   3e-13, 6×: round-off of two exact-flow paths over 60 s); the response's switching
///   over one period after those 60 s (sampled at T/200 000, 48 samples in the shortest
///   segment) is the new signature, up to where it starts.
#[test]
fn the_two_output_branch_goes_through_a_corner() {
    let airfoil = conner_with(r#""gap_deg": 4.0"#);
    let rfa = airfoil.fit_rfa(0.0).unwrap();
    let (orbit, _) = start_at(&airfoil, 15.0);
    let options = ContinuationOptions {
        speed_range: (14.99, 16.6),
        max_points: 60,
        ..ContinuationOptions::default()
    };
    let found = follow_multi(&airfoil, &rfa, &orbit, &options).unwrap();
    let b = &found.branch;
    print_points(b);
    let c = b
        .points
        .iter()
        .position(|p| p.bifurcation == Some("grazing"))
        .unwrap();
    let corner = &found.grazing_orbits[0];
    let period = corner.period();
    let shrunk = [2, 10].map(|k| corner.segments[k].duration.abs() / period);
    let (before, at, after) = (&b.points[c - 1], &b.points[c], &b.points[c + 1]);
    eprintln!(
        "corner at {:.6} m/s: segments 2 and 10 last {shrunk:?} of T; {} -> {}",
        at.summary.velocity, at.summary.signature, after.summary.signature
    );
    assert!((at.summary.velocity - 15.8234).abs() < 1e-4);
    assert!(shrunk.iter().all(|&s| s < 3e-15), "{shrunk:?}");
    assert_eq!(at.summary.signature, before.summary.signature);
    let old: Vec<&str> = before.summary.signature.split(' ').collect();
    let new: Vec<&str> = after.summary.signature.split(' ').collect();
    let changed: Vec<usize> = (0..old.len()).filter(|&k| old[k] != new[k]).collect();
    assert_eq!(changed, [2, 10]);
    assert_eq!((old[2], new[2], old[10], new[10]), ("LG", "GU", "UG", "GL"));
    assert!(b.stops[0].contains("left the speed range"), "{:?}", b.stops);
    let closures = [before, at, after, &b.points[c + 2]].map(|p| verner_closure(&airfoil, &rfa, p));
    eprintln!("closure under Verner around the corner: {closures:?}");
    assert!(closures.iter().all(|&c| c < 1e-11), "{closures:?}");
    let rates = [(c - 2, c - 1), (c - 1, c), (c, c + 1), (c + 1, c + 2)].map(|(i, j)| {
        let du = (b.points[j].summary.velocity - b.points[i].summary.velocity).abs();
        multiplier_distance(&b.points[i], &b.points[j]) / du
    });
    eprintln!(
        "multipliers' change per m/s between consecutive points around the corner: {rates:?}"
    );
    let (lo, hi) = rates.iter().fold((f64::INFINITY, 0.0_f64), |(lo, hi), &r| {
        (lo.min(r), hi.max(r))
    });
    assert!(hi / lo - 1.0 < 1e-2, "{rates:?}");
    let stable_past = nearest_stable(b, 16.5, |p| p.summary.signature == after.summary.signature);
    for p in [after, stable_past] {
        let (da, dt) = against_own_run(&airfoil, &rfa, p);
        let ss = multi_system_at(&airfoil, &rfa, p.summary.velocity).unwrap();
        let x0 = DVector::from_vec(p.summary.state.clone());
        let mut o = SimulationOptions::new(60.0, 1e3 * ss.gap).unwrap();
        o.output_interval = 1.0;
        let settled = simulate(&ss, &x0, &o).unwrap().final_state;
        let (sequence, shortest) = switch_sequence(&ss, &settled, p.summary.period);
        let run_signature = signature_of(&sequence);
        let expected: Vec<String> = p.summary.signature.split(' ').map(String::from).collect();
        eprintln!(
            "  its switching over one more period: {} (shortest stretch {shortest:.2e} s)",
            run_signature.join(" ")
        );
        assert!(da < 5e-14, "{da:e}");
        assert!(dt < 3e-13, "{dt:e}");
        assert!(
            is_rotation(&run_signature, &expected),
            "{}",
            run_signature.join(" ")
        );
    }
}
