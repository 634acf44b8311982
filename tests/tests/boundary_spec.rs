//! A sweep spec's `boundaries`: the curves written into `DIR/boundaries/` after the map,
//! equal to `freeplay boundary`'s for the same options; a bad entry refused naming its
//! field.

mod common;

use common::{f64_of, root, rows, run, run_json, str_of, temp_file};

/// A one-point rigid K_α = 2400 map with a short fold curve over K_α (the start and
/// options of `common::FOLD_OVER_PITCH_STIFFNESS`, 3 points per direction).
fn spec(entry: &str) -> std::path::PathBuf {
    let model = root().join("sweeps/models/rigid-ka2400.json");
    temp_file(
        "spec.json",
        &format!(
            r#"{{"name": "boundary-spec", "model": "{}",
               "velocity": {{"values": [160.0]}}, "a0_ratio": {{"values": [5.0]}},
               "boundaries": [{entry}]}}"#,
            model.display()
        ),
    )
}

/// The integer column `name` of `row`.
fn i64_of(row: &common::Row, name: &str) -> i64 {
    match row.iter().find(|(k, _)| k == name) {
        Some((_, parquet::record::Field::Long(v))) => *v,
        other => panic!("column {name}: {other:?}"),
    }
}

const FOLD: &str = r#"{"bifurcation": "fold", "parameter": "structure.pitch_stiffness",
    "range": [2200.0, 2600.0], "from_run": [160.0, 5.0], "speed_range": [100.0, 250.0],
    "max_points": 3}"#;

#[test]
fn a_specs_boundaries_equal_the_cli_curve() {
    let out = std::env::temp_dir().join(format!("freeplay-e2e-bspec-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    common::sweep_quietly(&spec(FOLD), &out);
    assert!(
        out.join("_SUCCESS").exists(),
        "complete with its boundaries"
    );
    let status = run_json(&["sweep", "--status", out.to_str().unwrap(), "--json"]);
    assert_eq!(status["boundaries"]["state"], "present", "{status}");
    assert_eq!(status["complete"], true);
    let table = rows(&out, "boundaries");
    let columns: Vec<&str> = table[0].iter().map(|(k, _)| k.as_str()).collect();
    assert_eq!(columns, common::BOUNDARY_COLUMNS);
    let mut args = common::FOLD_OVER_PITCH_STIFFNESS.to_vec();
    args.extend([
        "2200:2600",
        "--speed-range",
        "100:250",
        "--max-points",
        "3",
        "--json",
    ]);
    let cli = run_json(&args);
    let points = cli["points"].as_array().unwrap();
    assert!(points.len() >= 3, "{} points", points.len());
    assert_eq!(table.len(), points.len());
    for (row, p) in table.iter().zip(points) {
        assert_eq!(str_of(row, "kind"), "fold");
        assert_eq!(str_of(row, "parameter_path"), "structure.pitch_stiffness");
        assert_eq!(i64_of(row, "curve"), 0);
        assert_eq!(Some(i64_of(row, "point")), p["point"].as_i64());
        for (column, key) in [
            ("parameter", "parameter"),
            ("velocity", "velocity"),
            ("period", "period"),
            ("pitch_amplitude_ratio", "pitch_amplitude_ratio"),
            ("test_function", "test_function"),
        ] {
            // Equal up to the JSON reader's last-digit rounding (serde_json's default
            // float parsing is not exactly round-trip).
            let (a, b) = (f64_of(row, column), p[key].as_f64().unwrap());
            assert!(
                (a - b).abs() <= 4.0 * f64::EPSILON * a.abs().max(b.abs()),
                "{column}: {a} vs {b}"
            );
        }
        assert_eq!(str_of(row, "signature"), p["signature"].as_str().unwrap());
    }
    // A resume keeps the verified curves.
    let again = run(&[
        "sweep",
        spec(FOLD).to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--resume",
    ]);
    assert_eq!(again.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&again.stderr).contains("kept"));
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn a_bad_boundaries_entry_exits_2_naming_the_field() {
    for (entry, field) in [
        (
            FOLD.replace("structure.pitch_stiffness", "structure.nope"),
            "boundaries[0].parameter",
        ),
        (
            FOLD.replace("2200.0, 2600.0", "2500.0, 2600.0"),
            "boundaries[0].range",
        ),
        (
            FOLD.replace("\"fold\"", "\"hopf\""),
            "boundaries[0].bifurcation",
        ),
        (
            FOLD.replace("\"max_points\": 3", "\"max_points\": 0"),
            "boundaries[0].max_points",
        ),
        (
            FOLD.replace("\"from_run\": [160.0, 5.0],", ""),
            "boundaries[0]",
        ),
    ] {
        let out = std::env::temp_dir().join(format!(
            "freeplay-e2e-bspec-bad-{}-{}",
            std::process::id(),
            field.len()
        ));
        let _ = std::fs::remove_dir_all(&out);
        let result = run(&[
            "sweep",
            spec(&entry).to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        let stderr = String::from_utf8_lossy(&result.stderr);
        assert_eq!(result.status.code(), Some(2), "{field}: {stderr}");
        assert!(stderr.contains(field), "{field}: {stderr}");
        assert!(!out.exists(), "{field}: nothing written");
    }
}
