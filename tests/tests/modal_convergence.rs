//! `reduction.modes = "converged"` end to end (issue 30): `freeplay modes --convergence`,
//! the `modes_used` key of the JSON outputs, and `freeplay sweep --check-modes K`.

mod common;

use common::{run, run_json, temp_file};

/// The seed's flexible K_α = 2400 model with `"modes": "converged"`, as a temporary file.
fn converged_model() -> std::path::PathBuf {
    let text =
        std::fs::read_to_string(common::root().join("sweeps/models/flexible-ka2400.json")).unwrap();
    temp_file(
        "flexible-converged.json",
        &text.replace(r#""modes": 4"#, r#""modes": "converged""#),
    )
}

/// The table's JSON: 4, 6, 8, 10 modes, the last change below the tolerance, 10 chosen
/// (the regression pin of core `convergence_tests`); the rigid model has nothing to
/// converge, and says so. `modes --json` names the count used for the flexible model only.
#[test]
fn modes_convergence_reports_the_search() {
    let model = converged_model();
    let v = run_json(&["modes", model.to_str().unwrap(), "--convergence", "--json"]);
    let modes: Vec<u64> = v["steps"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["modes"].as_u64().unwrap())
        .collect();
    assert_eq!(modes, vec![4, 6, 8, 10], "{v}");
    assert_eq!(v["modes_used"], 10);
    assert_eq!(v["state_size"], 60);
    assert_eq!(v["converged"], true);
    assert!(v["last_change"].as_f64().unwrap() < 1e-3);
    assert_eq!(v["file_modes"], "converged");
    let out = run(&["modes", model.to_str().unwrap(), "--convergence"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("\"converged\": 10 modes, state size 60"),
        "{text}"
    );
    let rigid = run_json(&[
        "modes",
        "sweeps/models/rigid-ka2400.json",
        "--convergence",
        "--json",
    ]);
    assert_eq!(rigid["applicable"], false);
    assert_eq!(rigid["modes_used"], 2);
    let flexible = run_json(&["modes", model.to_str().unwrap(), "--json"]);
    assert_eq!(flexible["modes_used"], 10);
    assert_eq!(flexible["reduced_model_hz"].as_array().unwrap().len(), 10);
    let seed = run_json(&["modes", "sweeps/models/flexible-ka2400.json", "--json"]);
    assert_eq!(seed["modes_used"], 4);
    let rigid = run_json(&["modes", "sweeps/models/rigid-ka2400.json", "--json"]);
    assert!(rigid.get("modes_used").is_none(), "{rigid}");
}

/// A sweep spec of the shipped model `model` at 140 and 160 m/s from α₀/s = 2 (2-s runs,
/// the first second a transient).
fn two_point_spec(name: &str, model: &str, kind: &str) -> serde_json::Value {
    serde_json::json!({
        "name": name,
        "model": common::root().join(format!("sweeps/models/{model}.json")),
        "kind": kind,
        "velocity": {"values": [140.0, 160.0]},
        "a0_ratio": {"values": [2.0]},
        "duration": 2.0,
        "transient": 1.0
    })
}

/// The must-show of `--check-modes`: with the seed's 4 modes the flexible K_α = 2400
/// model at 160 m/s from α₀/s = 2 is periodic (period 5), but lco with 8 modes and at the
/// full order (core `response` and `convergence_tests`); the check reports the
/// disagreement in the summary line, `DIR/mode_check.json` and `--status`. The 140 m/s
/// point (damped with all three) agrees.
#[test]
fn check_modes_reports_the_disagreement_at_160_m_s() {
    let spec = two_point_spec("check-modes-ka2400", "flexible-ka2400", "map");
    let spec = temp_file("check.json", &spec.to_string());
    let out_dir = spec.parent().unwrap().join("out");
    let out = run(&[
        "sweep",
        spec.to_str().unwrap(),
        "--out",
        out_dir.to_str().unwrap(),
        "--check-modes",
        "2",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let err = String::from_utf8_lossy(&out.stderr);
    let line = "DISAGREE: U = 160, a0/s = 2: periodic with 4 modes, lco with 8, lco at the full order (18)";
    assert!(err.contains(line), "{err}");
    assert!(
        err.contains("classes agree with twice the modes at 1/2 and with the full order at 1/2"),
        "{err}"
    );
    let check: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out_dir.join("mode_check.json")).unwrap())
            .unwrap();
    assert_eq!(check["disagreements"], 1);
    let status = run(&["sweep", "--status", out_dir.to_str().unwrap()]);
    assert!(String::from_utf8_lossy(&status.stdout).contains(line));
    let status = run_json(&["sweep", "--status", out_dir.to_str().unwrap(), "--json"]);
    assert_eq!(status["mode_check"]["disagreements"], 1);
}

/// `check_modes` of a sweep it does not apply to (a bifurcation diagram, or a map from
/// `initial_dof`) is refused when the spec is read, and `--check-modes` when it is parsed:
/// exit 2 naming `check_modes`, before any point runs (no output directory).
#[test]
fn check_modes_is_refused_before_the_sweep_runs() {
    let refused = |spec: &serde_json::Value, file: &str, extra: &[&str]| {
        let spec = temp_file(file, &spec.to_string());
        let out_dir = spec.parent().unwrap().join("out");
        let mut args = vec![
            "sweep",
            spec.to_str().unwrap(),
            "--out",
            out_dir.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        let out = run(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(err.contains("check_modes"), "{err}");
        assert!(!out_dir.exists(), "{err}");
    };
    let mut spec = two_point_spec("check-modes-bifurcation", "rigid-ka2400", "bifurcation");
    spec["check_modes"] = 2.into();
    refused(&spec, "check-bifurcation.json", &[]);
    spec["kind"] = "map".into();
    spec["initial_dof"] = "pitch".into();
    spec.as_object_mut().unwrap().remove("check_modes");
    refused(&spec, "check-initial-dof.json", &["--check-modes", "2"]);
}
