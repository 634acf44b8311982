//! End-to-end tests of `freeplay flutter`, `freeplay lco` and `freeplay study`.

mod common;
use common::{run, run_json, temp_file};

const HODGES: &str = "sweeps/models/typical-section-hodges.json";

fn hodges_with_freeplay() -> std::path::PathBuf {
    let text = std::fs::read_to_string(common::root().join(HODGES)).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["freeplay"] = serde_json::json!({"gap_deg": 0.5});
    temp_file("hodges-freeplay.json", &v.to_string())
}

fn rigid_theodorsen() -> std::path::PathBuf {
    let text =
        std::fs::read_to_string(common::root().join("sweeps/models/rigid-ka2400.json")).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    v["aero"]["method"] = "theodorsen".into();
    temp_file("rigid-theodorsen.json", &v.to_string())
}

/// The textbook typical section with Jones' C(k): U_F/(bω_α) = 2.170, ω_F/ω_α = 0.644
/// (±0.002, the printed digits), divergence 2√2 (closed form, 1e-9 as in the unit test:
/// the JSON carries every digit); b = 1 m and ω_α = 1 rad/s, so speeds are reduced
/// velocities.
#[test]
fn flutter_hodges_json() {
    let v = run_json(&["flutter", HODGES, "--json"]);
    assert_eq!(v["method"], "vg");
    let f = &v["flutter"];
    let uf = f["reduced_velocity"].as_f64().unwrap();
    let wf = f["frequency_hz"].as_f64().unwrap() * std::f64::consts::TAU;
    assert!((uf - 2.170).abs() < 0.002, "{f}");
    assert!((f["speed"].as_f64().unwrap() - uf).abs() < 1e-12);
    assert!((wf - 0.644).abs() < 0.002, "{f}");
    assert!((f["reduced_frequency"].as_f64().unwrap() - wf / uf).abs() < 1e-9);
    assert_eq!(f["mode"], 2);
    let ud = v["divergence"]["speed"].as_f64().unwrap();
    // 2√2 (closed form) to round-off through the JSON text: measured 4e-16; 4e-15.
    assert!((ud - 8f64.sqrt()).abs() < 4e-15, "{ud}");
    assert_eq!(v["mach"], 0.0);
    let branches = v["branches"].as_array().unwrap();
    assert_eq!(branches.len(), 2);
    for b in branches {
        let points = b["points"].as_array().unwrap();
        assert!(points.len() > 50);
        for key in ["speed", "frequency_hz", "damping"] {
            assert!(points[0][key].is_f64(), "{key}");
        }
    }
    assert!(v["searched_range"]["reduced_frequency"].is_array());
}

/// p-k with hysteretic damping gives the V-g flutter point (1e-10: both refined to 1e-11).
#[test]
fn flutter_pk_matches_vg() {
    let vg = run_json(&["flutter", HODGES, "--json"]);
    let pk = run_json(&["flutter", HODGES, "--method", "pk", "--json"]);
    assert_eq!(pk["method"], "pk");
    let a = vg["flutter"]["speed"].as_f64().unwrap();
    let b = pk["flutter"]["speed"].as_f64().unwrap();
    assert!((a - b).abs() < 1e-10 * a, "{a} vs {b}");
    assert!(pk["branches"][0]["points"][0]["damping"].is_f64());
}

/// Sweeping only k ≥ 1 (speeds below the flutter speed) finds no flutter: `null`, with
/// the searched range stated.
#[test]
fn flutter_null_outside_searched_range() {
    let v = run_json(&[
        "flutter",
        HODGES,
        "--reduced-frequencies",
        "2,1.5,1",
        "--json",
    ]);
    assert!(v["flutter"].is_null(), "{}", v["flutter"]);
    assert_eq!(v["searched_range"]["reduced_frequency"][0], 1.0);
    assert!(!v["divergence"].is_null());
    let text = run(&["flutter", HODGES, "--reduced-frequencies", "2,1.5,1"]);
    assert!(text.status.success());
    assert!(String::from_utf8_lossy(&text.stdout).contains("none in the searched range"));
}

/// `lco` JSON shape; N(A)/K_α against the closed form to 4 decimals (1e-4); the LCO speed tends to
/// the linear flutter speed as A/s grows (A/s = 1e4: 1e-3 relative); the minimum is the
/// lowest speed.
#[test]
fn lco_json_and_large_amplitude_limit() {
    let model = hodges_with_freeplay();
    let model = model.to_str().unwrap();
    let v = run_json(&[
        "lco",
        model,
        "--amplitude-ratios",
        "1.5,2,3,10,10000",
        "--json",
    ]);
    let points = v["points"].as_array().unwrap();
    assert_eq!(points.len(), 5);
    for (p, n) in points.iter().zip([0.2191, 0.3910, 0.5836, 0.8729]) {
        assert!(
            (p["stiffness_ratio"].as_f64().unwrap() - n).abs() < 1e-4,
            "{p}"
        );
    }
    for key in [
        "amplitude_ratio",
        "stiffness_ratio",
        "speed",
        "frequency_hz",
        "stable",
        "bias_ratio",
    ] {
        assert!(points[2].get(key).is_some(), "{key}");
    }
    // The symmetric law: no mean pitch, by symmetry.
    assert!(points.iter().all(|p| p["bias_ratio"] == 0.0), "{v}");
    let linear = run_json(&["flutter", HODGES, "--json"])["flutter"]["speed"]
        .as_f64()
        .unwrap();
    let large = points[4]["speed"].as_f64().unwrap();
    assert!(
        (large - linear).abs() < 1e-3 * linear,
        "{large} vs {linear}"
    );
    let min = v["minimum_speed"].as_f64().unwrap();
    for p in points {
        if let Some(u) = p["speed"].as_f64() {
            assert!(u >= min - 1e-9);
        }
    }
}

/// `study` over the pitch stiffness (rigid strip, Theodorsen): ω_α/ω_h grows with K_α,
/// divergence is below flutter at ω_α/ω_h = 0.58 and above at 1.41.
#[test]
fn study_pitch_stiffness_json() {
    let model = rigid_theodorsen();
    let v = run_json(&[
        "study",
        model.to_str().unwrap(),
        "--pitch-stiffness",
        "400:2400:3",
        "--json",
    ]);
    assert_eq!(v["parameter"], "pitch_stiffness");
    let points = v["points"].as_array().unwrap();
    assert_eq!(points.len(), 3);
    let ratio = |i: usize| points[i]["frequency_ratio"].as_f64().unwrap();
    assert!(ratio(0) < ratio(1) && ratio(1) < ratio(2));
    let speed = |i: usize, what: &str| points[i][what]["speed"].as_f64().unwrap();
    assert!(speed(0, "divergence") < speed(0, "flutter"));
    assert!(speed(2, "divergence") > speed(2, "flutter"));
    assert!(
        points[0]["natural_frequencies_hz"]
            .as_array()
            .unwrap()
            .len()
            == 2
    );
    let t = run_json(&[
        "study",
        model.to_str().unwrap(),
        "--thickness",
        "0.0015:0.0025:2",
        "--json",
    ]);
    assert_eq!(t["points"].as_array().unwrap().len(), 2);
}

fn assert_exit_2(args: &[&str], needle: &str) {
    let out = run(args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
    assert!(stderr.contains(needle), "{args:?}: {stderr}");
    assert!(out.stdout.is_empty(), "{args:?}");
}

/// Bad input exits with code 2 and a message naming the option or field.
#[test]
fn bad_arguments_exit_2() {
    let freeplay = hodges_with_freeplay();
    let freeplay = freeplay.to_str().unwrap();
    let rigid = rigid_theodorsen();
    let rigid = rigid.to_str().unwrap();
    assert_exit_2(&["flutter", HODGES, "--method", "xy"], "--method");
    assert_exit_2(
        &["flutter", HODGES, "--reduced-frequencies", "0,1"],
        "--reduced-frequencies",
    );
    assert_exit_2(
        &["flutter", HODGES, "--reduced-frequencies", "a,1"],
        "--reduced-frequencies",
    );
    assert_exit_2(
        &["flutter", HODGES, "--method", "pk", "--speeds", "3:1:10"],
        "--speeds",
    );
    assert_exit_2(&["flutter", HODGES, "--speeds", "1:3:10"], "--speeds");
    assert_exit_2(&["flutter", "no-such-file.json"], "no-such-file.json");
    assert_exit_2(&["lco", HODGES], "freeplay");
    assert_exit_2(
        &["lco", freeplay, "--amplitude-ratios", "0.5,2"],
        "--amplitude-ratios",
    );
    assert_exit_2(
        &["study", rigid, "--pitch-stiffness", "1:2"],
        "--pitch-stiffness",
    );
    assert_exit_2(
        &["study", rigid, "--thickness", "-1:0.002:3"],
        "--thickness",
    );
    assert_exit_2(&["study", rigid], "--pitch-stiffness");
    assert_exit_2(
        &["study", HODGES, "--thickness", "0.001:0.002:2"],
        "structure.kind",
    );
}

/// `freeplay lco` on a model with a preload or an offset gap: the dual-input describing
/// function, the mean pitch in `bias_ratio` (α_b/s) and the `α_b/s` column of the table.
/// A nose-up preload or a gap centred nose up gives a nose-up mean (`bias_ratio` > 0); for
/// the offset gap the mean tends to the gap centre as A/s grows, pushed beyond it by the
/// steady aerodynamic moment (elastic axis aft of the quarter chord): above
/// `offset/s = 0.2` here.
#[test]
fn lco_with_a_preload_or_an_offset_reports_the_bias() {
    for field in ["\"preload\": 5.0", "\"offset_deg\": 0.1"] {
        let text = std::fs::read_to_string(common::root().join("sweeps/models/rigid-ka2400.json"))
            .unwrap()
            .replace("\"gap_deg\": 0.5", &format!("\"gap_deg\": 0.5, {field}"));
        let model = common::temp_file("law.json", &text);
        let model = model.to_str().unwrap();
        let v = run_json(&["lco", model, "--amplitude-ratios", "2,5", "--json"]);
        for p in v["points"].as_array().unwrap() {
            let bias = p["bias_ratio"].as_f64().unwrap_or_else(|| panic!("{p}"));
            assert!(bias > 0.0 && p["speed"].as_f64().is_some(), "{field}: {p}");
            if field.contains("offset") {
                assert!(bias > 0.2, "{p}");
            }
        }
        assert!(v["minimum"]["bias_ratio"].as_f64().is_some(), "{v}");
        let out = run(&["lco", model, "--amplitude-ratios", "2"]);
        assert!(out.status.success());
        assert!(String::from_utf8_lossy(&out.stdout).contains("α_b/s"));
    }
}

/// `--q-evaluation interpolated` end to end: the V-g flutter point of rigid K_α = 2400
/// equals the direct one (measured 2.2e-12 relative in speed, 3.7e-12 in frequency;
/// 4e-11), and a bad value exits 2 naming the option.
#[test]
fn q_evaluation_interpolated_matches_direct() {
    let model = "sweeps/models/rigid-ka2400.json";
    let direct = run_json(&["flutter", model, "--json"]);
    let interpolated = run_json(&["flutter", model, "--q-evaluation", "interpolated", "--json"]);
    for key in ["speed", "frequency_hz"] {
        let a = direct["flutter"][key].as_f64().unwrap();
        let b = interpolated["flutter"][key].as_f64().unwrap();
        assert!((a - b).abs() < 4e-11 * a, "{key}: {a} vs {b}");
    }
    assert_exit_2(
        &["flutter", model, "--q-evaluation", "cubic"],
        "--q-evaluation",
    );
}
