//! The chordwise-flexible strip with a hinge (`sweeps/models/flexible-flap.json`) end to
//! end: `modes`, `flutter`, `simulate`, and its bad input.

mod common;

use common::{run, run_json, temp_file};

const MODEL: &str = "sweeps/models/flexible-flap.json";

/// `freeplay modes --json`: 19 DOFs (the 18 of the seed's 8-element beam and β), the
/// uncoupled flap frequency the file gives (ω_β = 1500 rad/s, 238.732 Hz, to round-off),
/// and the hinge mode (the fourth) at 835.858 Hz, the frequency the core test
/// `structure::model::strip_flap_tests::hinge_mode_matches_the_continuous_strip` checks
/// against the continuous strip's closed form (2.5e-4 above it): here a regression pin
/// (1e-6 relative) of the binary's output.
#[test]
fn modes_of_the_flexible_strip_with_a_hinge() {
    let v = run_json(&["modes", MODEL, "--json"]);
    assert_eq!(v["dofs"].as_u64(), Some(19));
    let flap = v["uncoupled_hz"]["flap"].as_f64().unwrap();
    assert!(
        (flap - 1500.0 / std::f64::consts::TAU).abs() < 1e-9,
        "{flap}"
    );
    let hinge = v["frequencies_hz"][3].as_f64().unwrap();
    assert!((hinge - 835.857813).abs() < 1e-6 * 835.86, "{hinge}");
    assert_eq!(v["modes_used"].as_u64(), Some(6), "{v}");
}

/// `freeplay flutter --json` (V-g, the file's 6 fictitious-mass modes): 144.332 m/s,
/// 139.24 Hz, a regression pin (1e-6 relative) of the binary's output, within 1e-4 of the
/// full-order 144.3176 m/s that the core test
/// `structure::model::strip_flap_flutter_tests::stiff_hinge_tends_to_the_strip_without_a_hinge`
/// prints (measured 1.0e-4 apart: the 6-mode basis).
#[test]
fn flutter_of_the_flexible_strip_with_a_hinge() {
    let v = run_json(&["flutter", MODEL, "--json"]);
    let speed = v["flutter"]["speed"].as_f64().unwrap();
    let frequency = v["flutter"]["frequency_hz"].as_f64().unwrap();
    eprintln!("flutter {speed} m/s {frequency} Hz");
    assert!((speed - 144.331979).abs() < 1e-6 * 144.33, "{speed}");
    assert!((frequency - 139.23674).abs() < 1e-6 * 139.24, "{frequency}");
    assert!(((speed - 144.3176) / 144.3176).abs() < 2e-4, "{speed}");
}

/// `freeplay simulate --json` with the freeplay on the hinge: the flap's amplitude is
/// reported (`amplitudes.flap`, its ratio to the 0.5° half-gap), by the exact flow and by
/// Verner the same class; `--initial flap=2` starts from a rigid flap rotation.
#[test]
fn simulate_the_flexible_strip_with_a_flap_freeplay() {
    let args = |extra: &[&'static str]| {
        let mut a = vec![
            "simulate",
            MODEL,
            "--velocity",
            "130",
            "--duration",
            "0.3",
            "--transient",
            "0.15",
            "--json",
        ];
        a.extend_from_slice(extra);
        a
    };
    let exact = run_json(&args(&["--a0-ratio", "2"]));
    let verner = run_json(&args(&["--a0-ratio", "2", "--integrator", "verner"]));
    let ratio = exact["amplitudes"]["flap"]["ratio"].as_f64().unwrap();
    let max_abs = exact["amplitudes"]["flap"]["max_abs"].as_f64().unwrap();
    eprintln!(
        "exact: {} {ratio}; Verner: {} {}",
        exact["class"], verner["class"], verner["amplitudes"]["flap"]["ratio"]
    );
    assert!(
        (max_abs / 0.5f64.to_radians() - ratio).abs() < 1e-12 * ratio,
        "{exact}"
    );
    assert!(ratio > 1.0, "the flap leaves its gap at 130 m/s: {ratio}");
    assert_eq!(exact["class"], verner["class"]);
    assert_eq!(exact["modes_used"].as_u64(), Some(6));
    let initial = run_json(&args(&["--initial", "flap=2"]));
    assert!(initial["amplitudes"]["flap"]["ratio"].as_f64().unwrap() > 1.0);
}

/// Bad input exits 2 naming the field, nothing on stdout: a hinge off the beam's nodes
/// (with the nearest node) or within round-off of the trailing edge, outside the chord, a flap nonlinearity on a strip without a
/// flap, Theodorsen's strip theory on the flexible strip.
#[test]
fn bad_flap_input_names_the_field() {
    let text = std::fs::read_to_string(common::root().join(MODEL)).unwrap();
    for (i, (from, to, needle)) in [
        (
            "\"hinge\": 0.75",
            "\"hinge\": 0.7",
            "structure.flap.hinge must fall on a beam node",
        ),
        // Within round-off of the trailing edge (hinge × 8 within 1e-9 of node 8): no
        // element would be left to the flap.
        (
            "\"hinge\": 0.75",
            "\"hinge\": 0.99999999995",
            "structure.flap.hinge must fall on a beam node",
        ),
        (
            "\"hinge\": 0.75",
            "\"hinge\": 1.2",
            "structure.flap.hinge must be a chord fraction",
        ),
        (
            ",\n    \"flap\": { \"hinge\": 0.75, \"frequency\": 1500.0 }",
            "",
            "nonlinearities[0].dof \"flap\" needs",
        ),
        (
            "\"method\": \"dlm\"",
            "\"method\": \"theodorsen\"",
            "aero.method \"theodorsen\" is rigid-section strip theory",
        ),
    ]
    .into_iter()
    .enumerate()
    {
        assert!(text.contains(from), "{from}");
        let path = temp_file(
            &format!("flexible-flap-bad-{i}.json"),
            &text.replace(from, to),
        );
        for command in ["modes", "flutter"] {
            let out = run(&[command, path.to_str().unwrap(), "--json"]);
            let err = String::from_utf8_lossy(&out.stderr);
            // `modes` builds no aerodynamics: the Theodorsen case is `flutter`'s.
            if i == 4 && command == "modes" {
                assert_eq!(out.status.code(), Some(0), "{err}");
                continue;
            }
            assert_eq!(out.status.code(), Some(2), "{command} {i}: {err}");
            assert!(err.contains(needle), "{command} {i}: {err}");
            assert!(out.stdout.is_empty());
        }
    }
}
