//! Period-doubling curves of the rigid seed section (K_α = 1200, the asymmetric `U G`
//! orbit) against the one-parameter continuation's located doublings, and their defining
//! condition.

use super::tests::{built_at, closure};
use super::*;
use crate::continuation::orbit::multipliers;
use crate::continuation::{follow, orbit_from_run, Start};
use crate::response::ResponseOptions;
use crate::test_support::model_text;
use crate::ModelSpec;

/// The rigid seed section with K_α = 1200 N·m/rad (its `U G` orbit doubles near 160 m/s).
fn model() -> ModelSpec {
    let text = model_text("rigid-ka800")
        .replace("\"pitch_stiffness\": 800.0", "\"pitch_stiffness\": 1200.0");
    assert!(text.contains("1200.0"));
    ModelSpec::from_json(&text).unwrap()
}

/// The stable `U G` orbit from the 150 m/s response (α₀/s = 1), below the doubling.
const START: Start = Start::Run {
    velocity: 150.0,
    a0_ratio: 1.0,
};

fn doubling_curve(range: (f64, f64), points: usize) -> BoundaryCurve {
    let options = BoundaryOptions {
        branch: ContinuationOptions {
            speed_range: (140.0, 175.0),
            max_points: 100,
            ..ContinuationOptions::default()
        },
        max_points: points,
        ..BoundaryOptions::default()
    };
    let parameter = Parameter {
        path: "structure.pitch_stiffness".into(),
        range,
    };
    boundary(
        &model(),
        START,
        BifurcationKind::PeriodDoubling,
        &parameter,
        &options,
    )
    .unwrap()
}

/// The period-doubling curve over `structure.pitch_stiffness` from K_α = 1200, against the
/// one-parameter continuation: at every point the model with that K_α is built anew, its
/// `U G` orbit taken from the time domain 2 m/s below the curve (α₀/s = 1) and continued
/// over ±4 m/s, and its doubling located by regula falsi on |μ| − 1 along that branch (to
/// 1e-10 in the arclength). The curve from K_α = 1200 (160.566 m/s) runs 4 points down to
/// K_α 1060 (164.276 m/s) and 3 up to 1329 (158.266 m/s; the next step leaves the range);
/// at all 8 the speeds agree to 2e-13 relative (measured ≤ 2.6e-14; the issue asks 1e-6).
/// Every point's orbit closes under Verner at rtol 1e-12 to 3e-11 of the state's size
/// (measured ≤ 3.8e-12; the issue asks 1e-7), and its multiplier nearest −1 is −1 to 1e-13
/// (measured ≤ 9.8e-15; the issue asks 1e-8).
#[test]
fn the_doubling_curve_over_pitch_stiffness_equals_the_branch_doublings() {
    let t = std::time::Instant::now();
    let curve = doubling_curve((1000.0, 1400.0), 4);
    eprintln!("{:?} {:?} in {:?}", curve.stops, curve.codim2, t.elapsed());
    let mut worst = (0.0f64, 0.0f64, 0.0f64);
    let mut compared = 0;
    let base = model();
    for p in &curve.points {
        let (airfoil, rfa, ss) = built_at(&base, "structure.pitch_stiffness", p);
        let u = p.summary.velocity;
        let c = closure(&ss, p);
        let minus_one = multipliers(&ss, &p.orbit)
            .iter()
            .map(|m| (m + 1.0).norm())
            .fold(f64::INFINITY, f64::min);
        worst.1 = worst.1.max(c);
        worst.2 = worst.2.max(minus_one);
        let mut line = format!(
            "{:3} K {:.4} U {:.9} A/s {:.5} {} closure {c:.1e} |μ+1| {minus_one:.1e} g {:.1e}",
            p.point,
            p.parameter,
            u,
            p.summary.pitch_amplitude_ratio,
            p.summary.signature,
            p.test_function
        );
        let below = orbit_from_run(&airfoil, &rfa, u - 2.0, 1.0, &ResponseOptions::default());
        match below {
            Ok(orbit) if orbit.signature() == p.summary.signature => {
                let options = ContinuationOptions {
                    speed_range: (u - 4.0, u + 4.0),
                    max_points: 100,
                    ..ContinuationOptions::default()
                };
                let branch = follow(&airfoil, &rfa, &orbit, &options).unwrap();
                let pd = branch
                    .period_doublings
                    .iter()
                    .map(|o| o.velocity)
                    .min_by(|a, b| (a - u).abs().total_cmp(&(b - u).abs()))
                    .expect("a doubling");
                let relative = (pd - u).abs() / u;
                worst.0 = worst.0.max(relative);
                compared += 1;
                line += &format!(", branch doubling {pd:.9} ({relative:.1e})");
            }
            Ok(orbit) => line += &format!(", run: {}", orbit.signature()),
            Err(e) => line += &format!(", run: {e}"),
        }
        eprintln!("{line}");
    }
    eprintln!(
        "worst: doubling speed {:.1e}, closure {:.1e}, |μ+1| {:.1e}",
        worst.0, worst.1, worst.2
    );
    assert_eq!(curve.points.len(), 8);
    assert!(compared >= 5, "{compared}");
    assert!(worst.0 < 2e-13, "{worst:?}");
    assert!(worst.1 < 3e-11, "{worst:?}");
    assert!(worst.2 < 1e-13, "{worst:?}");
}
