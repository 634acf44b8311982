//! Tests of the flutter module against closed forms, the textbook section and each other.

use super::*;
use crate::model::LiftDeficiency;
use crate::{Airfoil, ModelSpec};

pub(crate) fn model(name: &str) -> ModelSpec {
    let text = std::fs::read_to_string(format!(
        "{}/../../sweeps/models/{name}.json",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    ModelSpec::from_json(&text).unwrap()
}

pub(crate) fn hodges(deficiency: LiftDeficiency) -> Airfoil {
    let mut spec = model("typical-section-hodges");
    spec.aero.lift_deficiency = deficiency;
    Airfoil::new(&spec).unwrap()
}

/// Hodges & Pierce's typical section (a_h = −0.2, x_α = 0.1, μ = 20, r_α² = 0.24,
/// ω_h/ω_α = 0.4, no damping) with Jones' C(k): the book prints U_F/(bω_α) = 2.170 and
/// ω_F/ω_α = 0.644 (three decimals): ±0.002 allows the rounding of the printed value plus
/// the book's graphical/approximate solution. Divergence has the closed form
/// U_D/(bω_α) = √(μ r_α²/(2(a_h + ½))) = 2√2, to 1e-9 (a 2×2 real eigenproblem).
#[test]
fn hodges_typical_section() {
    for deficiency in [LiftDeficiency::Jones, LiftDeficiency::Exact] {
        let airfoil = hodges(deficiency);
        let system = FlutterSystem::new(&airfoil, Order::Reduced);
        let table = AeroTable::new();
        let r = vg(&system, &table, &VgOptions::default()).unwrap();
        let f = r.flutter.expect("flutter");
        let d = divergence(&system, &table).unwrap().expect("divergence");
        eprintln!(
            "{deficiency:?}: U_F/(bω_α) = {:.6}, ω_F/ω_α = {:.6}, k_F = {:.6}, mode {}, U_D/(bω_α) = {:.9}",
            f.reduced_velocity, f.frequency, f.reduced_frequency, f.mode, d.reduced_velocity
        );
        assert!((d.reduced_velocity - 8f64.sqrt()).abs() < 1e-9);
        if deficiency == LiftDeficiency::Jones {
            assert!((f.reduced_velocity - 2.170).abs() < 0.002, "{f:?}");
            // ω_α = 1 rad/s, so ω_F/ω_α is the frequency itself.
            assert!((f.frequency - 0.644).abs() < 0.002, "{f:?}");
        }
    }
}
