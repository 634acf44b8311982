//! Interpolated `Q(k)` against direct evaluation (`docs/validation.md`, "Interpolated
//! Q(k)"): the same analyses with [`AeroTable::with_evaluation`] `Interpolated` and `Direct`.

use super::tests::model;
use super::*;
use crate::model::MachSpec;
use crate::Airfoil;

const SEEDS: [&str; 4] = [
    "rigid-ka2400",
    "flexible-ka2400",
    "rigid-ka800",
    "flexible-ka800",
];

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

fn flutter(airfoil: &Airfoil, table: &AeroTable) -> FlutterPoint {
    let system = FlutterSystem::new(airfoil, Order::Reduced);
    vg(&system, table, &VgOptions::default())
        .unwrap()
        .flutter
        .unwrap()
}

/// The worst relative differences (speed, frequency) of V-g flutter interpolated against
/// direct over `specs`.
fn flutter_differences(specs: &[crate::ModelSpec]) -> (f64, f64) {
    let (mut du, mut df) = (0.0f64, 0.0f64);
    for spec in specs {
        let airfoil = Airfoil::new(spec).unwrap();
        let d = flutter(&airfoil, &AeroTable::new());
        let i = flutter(
            &airfoil,
            &AeroTable::with_evaluation(QEvaluation::Interpolated),
        );
        eprintln!(
            "M {:?}: U {} / {} ({:.1e}), f {} / {} ({:.1e})",
            spec.aero.mach,
            d.speed,
            i.speed,
            rel(i.speed, d.speed),
            d.frequency_hz,
            i.frequency_hz,
            rel(i.frequency_hz, d.frequency_hz)
        );
        du = du.max(rel(i.speed, d.speed));
        df = df.max(rel(i.frequency_hz, d.frequency_hz));
    }
    (du, df)
}

/// V-g flutter of the four seed models (reduced order, default grid, M = 0): interpolated
/// Q(k) (40 nodes in ln k) against direct DLM evaluation. Issue 30 asks for 1e-6 relative;
/// measured worst 1.0e-10 (speed, flexible K_α = 800) and 7.3e-11 (frequency, flexible
/// K_α = 2400): 1e-9.
#[test]
fn interpolated_flutter_equals_direct_on_the_seed_models() {
    let specs: Vec<_> = SEEDS.iter().map(|n| model(n)).collect();
    let (du, df) = flutter_differences(&specs);
    eprintln!("worst: speed {du:.2e}, frequency {df:.2e}");
    assert!(du < 1e-9 && df < 1e-9, "speed {du:e}, frequency {df:e}");
}

/// The same at the matched Mach number of rigid K_α = 2400 (M = 0.620825, fixed, so the
/// matched iteration's own 1e-7 tolerance on M does not enter) on both K_α = 2400 models:
/// 64 nodes above Mach 0. Measured worst 8.1e-9 (speed) and 5.1e-8 (frequency): 8e-8 and
/// 5e-7, below issue 30's 1e-6.
#[test]
fn interpolated_flutter_equals_direct_at_a_matched_mach() {
    let specs: Vec<_> = ["rigid-ka2400", "flexible-ka2400"]
        .iter()
        .map(|n| {
            let mut spec = model(n);
            spec.aero.mach = MachSpec::Fixed(0.6208245846370444);
            spec
        })
        .collect();
    let (du, df) = flutter_differences(&specs);
    eprintln!("worst: speed {du:.2e}, frequency {df:.2e}");
    assert!(du < 8e-8 && df < 5e-7, "speed {du:e}, frequency {df:e}");
}

/// Describing-function LCO speeds of the four seed models at A/s = 1.5, 2, 5 (reduced
/// order, no refined minimum, to keep the test short), interpolated against direct. Issue
/// 30 asks for 1e-5 relative; measured worst 6.2e-10: 6e-9.
#[test]
fn interpolated_df_lco_speeds_equal_direct_on_the_seed_models() {
    let options = LcoOptions {
        refine_minimum: false,
        ..LcoOptions::default()
    };
    let mut worst = 0.0f64;
    for name in SEEDS {
        let airfoil = Airfoil::new(&model(name)).unwrap();
        let run = |table: &AeroTable| {
            describing_function_lco(&airfoil, table, &[1.5, 2.0, 5.0], &options).unwrap()
        };
        let d = run(&AeroTable::new());
        let i = run(&AeroTable::with_evaluation(QEvaluation::Interpolated));
        for (p, q) in d.points.iter().zip(&i.points) {
            let (Some(p), Some(q)) = (p.flutter, q.flutter) else {
                assert_eq!(p.flutter.is_some(), q.flutter.is_some(), "{name}");
                continue;
            };
            eprintln!(
                "{name}: U {} / {} ({:.1e})",
                p.speed,
                q.speed,
                rel(q.speed, p.speed)
            );
            worst = worst.max(rel(q.speed, p.speed));
        }
    }
    eprintln!("worst DF LCO speed difference {worst:.2e}");
    assert!(worst < 6e-9, "{worst:e}");
}

/// Below, above and at the grid's ends the interpolating table evaluates directly or
/// returns the node: `k = 0` (steady), `k = 3` (above `k_max = 2`) and `k = 2`, `0.01`
/// (nodes) give the direct matrix bit for bit.
#[test]
fn interpolated_table_is_direct_outside_its_grid_and_at_its_nodes() {
    let airfoil = Airfoil::new(&model("rigid-ka2400")).unwrap();
    let direct = AeroTable::new();
    let table = AeroTable::with_evaluation(QEvaluation::Interpolated);
    for k in [0.0, 3.0, 2.0, 0.01] {
        assert_eq!(
            table.full_matrix(&airfoil, 0.0, k).unwrap(),
            direct.full_matrix(&airfoil, 0.0, k).unwrap(),
            "k = {k}"
        );
    }
    // One tabulation: 40 nodes and k = 0, 3 (the nodes 2 and 0.01 among the 40).
    assert_eq!(table.evaluations(), 42);
}
