//! Fold curves of the rigid seed section against the one-parameter continuation, the
//! gap's scaling law, the exact flow and their defining condition.

use nalgebra::{DMatrix, DVector};

use super::*;
use crate::continuation::orbit::{residual, scale, system_at};
use crate::continuation::{follow, orbit_from_run, Start};
use crate::response::ResponseOptions;
use crate::simulate::{simulate, Integrator, SimulationOptions};
use crate::test_support::model_text;
use crate::{Airfoil, ModelSpec};

fn model(text: &str) -> ModelSpec {
    ModelSpec::from_json(text).unwrap()
}

/// The stable LCO of the seed section at 160 m/s (α₀/s = 5), 12 m/s above its fold.
const START: Start = Start::Run {
    velocity: 160.0,
    a0_ratio: 5.0,
};

fn options(max_points: usize) -> BoundaryOptions {
    BoundaryOptions {
        branch: ContinuationOptions {
            speed_range: (100.0, 250.0),
            max_points: 80,
            ..ContinuationOptions::default()
        },
        max_points,
        ..BoundaryOptions::default()
    }
}

fn fold_curve(spec: &ModelSpec, path: &str, range: (f64, f64), points: usize) -> BoundaryCurve {
    let parameter = Parameter {
        path: path.into(),
        range,
    };
    boundary(
        spec,
        START,
        BifurcationKind::Fold,
        &parameter,
        &options(points),
    )
    .unwrap()
}

/// The model of `spec` with the field at `path` set to the point's parameter, built anew
/// (airfoil and Roger fit), and its state space at the point's airspeed.
pub(super) fn built_at(
    spec: &ModelSpec,
    path: &str,
    p: &BoundaryPoint,
) -> (
    Airfoil,
    crate::aero::RationalApproximation,
    crate::statespace::StateSpace,
) {
    let spec = spec.with_field(path, p.parameter).unwrap();
    let airfoil = Airfoil::new(&spec).unwrap();
    let rfa = airfoil.fit_rfa(0.0).unwrap();
    let ss = system_at(&airfoil, &rfa, p.summary.velocity).unwrap();
    (airfoil, rfa, ss)
}

/// Verner (rtol 1e-12) from the orbit's start over its period: the largest state error
/// over the state's size.
pub(super) fn closure(ss: &crate::statespace::StateSpace, p: &BoundaryPoint) -> f64 {
    let mut o = SimulationOptions::new(p.summary.period, 1.0).unwrap();
    o.integrator = Integrator::Verner;
    o.rtol = 1e-12;
    o.atol_ratio = 1e-14;
    o.output_interval = p.summary.period / 4.0;
    let x0 = DVector::from_column_slice(&p.summary.state);
    let back = simulate(ss, &x0, &o).unwrap().final_state;
    (back - &x0).amax() / x0.amax()
}

/// The smallest singular value of the airspeed-free shooting Jacobian of `orbit` (the
/// analytic one of `orbit.rs`, columns scaled by the state's size and the period, rows
/// over the state's size), as `|J v|` for its right singular vector `v` (the SVD rounds a
/// value below its own precision to 0).
fn smallest_singular_value(ss: &crate::statespace::StateSpace, orbit: &Orbit) -> f64 {
    let (_, j) = residual(ss, orbit, true);
    let j = j.unwrap();
    let (d, period) = (scale(orbit), orbit.period());
    let states = orbit.starts.len() * orbit.starts[0].len();
    let scaled = DMatrix::from_fn(j.nrows(), j.ncols(), |r, c| {
        j[(r, c)] * if c < states { 1.0 } else { period / d }
    });
    let svd = scaled.clone().svd(false, true);
    let i = svd.singular_values.imin();
    let v = svd.v_t.unwrap().row(i).transpose();
    (&scaled * v).norm()
}

/// The fold curve over `structure.pitch_stiffness` of the rigid seed section (K_α = 2400,
/// its fold 148.584 m/s), 8 points each way from the fold (K_α 2183 … 2835), against the
/// one-parameter continuation: at every other point but the last (8 values of K_α) the model
/// with that K_α is built anew, its describing-function LCO at A/s = 3 (the stable side)
/// corrected and continued down through its fold with a fine step (max 0.01, so the
/// parabola vertex of `follow` is accurate); the speeds agree to 6e-8 relative (measured
/// ≤ 5.1e-9; the issue asks 1e-6). Every point of the curve closes under Verner at rtol
/// 1e-12 to 6e-11 of the state's size (measured ≤ 7.6e-12; the issue asks 1e-7), and the
/// smallest singular value of its scaled airspeed-free Jacobian is ≤ 1.3e-11 (measured
/// ≤ 1.3e-12; the issue asks 1e-8), against 1.0e-5 at the 160 m/s orbit off the fold (asserted > 1e-8).
#[test]
fn the_fold_curve_over_pitch_stiffness_equals_the_branch_folds() {
    let spec = model(&model_text("rigid-ka2400"));
    let t = std::time::Instant::now();
    let curve = fold_curve(&spec, "structure.pitch_stiffness", (1500.0, 3500.0), 8);
    eprintln!("{:?} in {:?}", curve.stops, t.elapsed());
    assert_eq!(curve.points.len(), 17);
    let mut worst = (0.0f64, 0.0f64, 0.0f64);
    let mut compared = 0;
    for (i, p) in curve.points.iter().enumerate() {
        let (airfoil, rfa, ss) = built_at(&spec, "structure.pitch_stiffness", p);
        let u = p.summary.velocity;
        let c = closure(&ss, p);
        let sigma = smallest_singular_value(&ss, &p.orbit);
        worst.1 = worst.1.max(c);
        worst.2 = worst.2.max(sigma);
        let mut line = format!(
            "{:3} K {:.4} U {:.9} A/s {:.5} {} closure {c:.1e} σ_min {sigma:.1e}",
            p.point, p.parameter, u, p.summary.pitch_amplitude_ratio, p.summary.signature
        );
        // The last point (K_α 2835) is not compared: the branch from the DF start at A/s = 3
        // found no fold within its 300 points there.
        if i % 2 == 0 && i + 1 < curve.points.len() {
            // The DF LCO of A/s = 3 (above the fold's 2.3 … 2.7: the stable branch),
            // corrected: from the time domain at 160 m/s, some of these K_α settle at rest.
            let df = crate::continuation::df_lco(&airfoil, 3.0).unwrap();
            let orbit = Start::Df(df).orbit(&airfoil, &rfa).unwrap();
            let branch_options = ContinuationOptions {
                speed_range: (u - 5.0, u + 15.0),
                max_points: 300,
                max_step: 0.01,
                ..ContinuationOptions::default()
            };
            let branch = follow(&airfoil, &rfa, &orbit, &branch_options).unwrap();
            // The LCO onset: the lowest fold (the unstable branch beyond may turn again).
            let fold = branch
                .folds
                .iter()
                .map(|f| f.velocity)
                .reduce(f64::min)
                .expect("a fold");
            let relative = (fold - u).abs() / u;
            worst.0 = worst.0.max(relative);
            compared += 1;
            line += &format!(", branch fold {fold:.9} ({relative:.1e})");
        }
        eprintln!("{line}");
    }
    let start_orbit = {
        let airfoil = Airfoil::new(&spec).unwrap();
        let rfa = airfoil.fit_rfa(0.0).unwrap();
        let o = orbit_from_run(&airfoil, &rfa, 160.0, 5.0, &ResponseOptions::default()).unwrap();
        smallest_singular_value(&system_at(&airfoil, &rfa, 160.0).unwrap(), &o)
    };
    eprintln!(
        "worst: fold speed {:.1e}, closure {:.1e}, σ_min {:.1e} (σ_min off the fold, 160 m/s: {start_orbit:.1e})",
        worst.0, worst.1, worst.2
    );
    assert!(compared >= 5);
    assert!(worst.0 < 6e-8, "{worst:?}");
    assert!(worst.1 < 6e-11, "{worst:?}");
    assert!(worst.2 < 1.3e-11, "{worst:?}");
    assert!(start_orbit > 1e-8, "{start_orbit:e}");
}

/// Without a preload the flow scales with the gap (every term of the freeplay law is
/// proportional to s, so the orbit of gap s is s times one orbit): the fold speed does not
/// depend on `freeplay.gap_deg`, and its curve over 0.471° … 0.529° (3 points each way) is
/// flat to 1e-13 relative (measured 1.3e-14; the issue asks 1e-9). With a preload
/// (0.5 N·m/m, a moment that does not scale with s) it is not: the fold speed changes by
/// 2.0e-6 relative over the same gaps (asserted > 1e-7).
#[test]
fn the_fold_curve_over_the_gap_is_flat_without_preload_only() {
    let flat = fold_curve(
        &model(&model_text("rigid-ka2400")),
        "freeplay.gap_deg",
        (0.3, 0.8),
        3,
    );
    let text = model_text("rigid-ka2400")
        .replace("\"gap_deg\": 0.5", "\"gap_deg\": 0.5, \"preload\": 0.5");
    let preloaded = fold_curve(&model(&text), "freeplay.gap_deg", (0.3, 0.8), 3);
    let spread = |c: &BoundaryCurve| {
        let u: Vec<f64> = c.points.iter().map(|p| p.summary.velocity).collect();
        let gaps: Vec<f64> = c.points.iter().map(|p| p.parameter).collect();
        let (lo, hi) = u
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(a, b), &v| (a.min(v), b.max(v)));
        let (glo, ghi) = gaps
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(a, b), &v| (a.min(v), b.max(v)));
        eprintln!(
            "gap {glo:.4} … {ghi:.4}°: U {lo:.10} … {hi:.10}; stops {:?}",
            c.stops
        );
        ((hi - lo) / lo, ghi - glo)
    };
    let (f, fg) = spread(&flat);
    let (p, pg) = spread(&preloaded);
    eprintln!("without preload {f:.1e}, with {p:.1e}");
    assert!(fg > 0.01 && pg > 0.01, "{fg} {pg}");
    assert!(f < 1e-13, "{f:e}");
    assert!(p > 1e-7, "{p:e}");
}

/// Kinds not built, a range without the model's value and a path that is not a numeric
/// field are refused before anything is computed, naming what is wrong.
#[test]
fn bad_requests_are_refused_naming_the_field() {
    let spec = model(&model_text("rigid-ka2400"));
    let parameter = |path: &str, range| Parameter {
        path: path.into(),
        range,
    };
    let run = |kind, p: &Parameter| {
        boundary(&spec, START, kind, p, &BoundaryOptions::default())
            .unwrap_err()
            .to_string()
    };
    let k = parameter("structure.pitch_stiffness", (100.0, 200.0));
    let e = run(BifurcationKind::NeimarkSacker, &k);
    assert!(e.contains("does not hold") && e.contains("2400"), "{e}");
    let e = run(
        BifurcationKind::Fold,
        &parameter("structure.pitch_stiffness", (100.0, 200.0)),
    );
    assert!(e.contains("does not hold") && e.contains("2400"), "{e}");
    let e = run(BifurcationKind::Fold, &parameter("aero.method", (0.0, 1.0)));
    assert!(e.contains("aero.method"), "{e}");
    let e = run(
        BifurcationKind::Fold,
        &parameter("structure.nothing", (0.0, 1.0)),
    );
    assert!(e.contains("structure.nothing"), "{e}");
}
