//! `freeplay boundary` end to end.

mod common;

use common::{run, run_json};

/// The command's arguments before the options a test adds.
const BASE: [&str; 10] = [
    "boundary",
    "sweeps/models/rigid-ka2400.json",
    "--from-run",
    "160,5",
    "--bifurcation",
    "fold",
    "--parameter",
    "structure.pitch_stiffness",
    "--range",
    "2000:2800",
];

/// The fold curve over `structure.pitch_stiffness` of the rigid K_α = 2400 section from
/// the 160 m/s LCO: the point at the model's K_α is the branch's fold (148.584 m/s, as
/// `continue` reports it), the curve goes both ways in K_α, every point is a `U G L G`
/// orbit with its period, frequency and start state; `--out` writes
/// `DIR/boundaries/part-00000.parquet`, one row per point of the JSON with the documented
/// columns, and a second run writes curve 1.
#[test]
fn boundary_json_and_output_report_the_fold_curve() {
    let dir = std::env::temp_dir().join(format!("freeplay-e2e-boundary-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let mut args = BASE.to_vec();
    args.extend([
        "--speed-range",
        "100:250",
        "--max-points",
        "3",
        "--out",
        dir.to_str().unwrap(),
        "--json",
    ]);
    let v = run_json(&args);
    let points = v["points"].as_array().unwrap();
    assert_eq!(points.len(), 7, "{v}");
    let start = points.iter().find(|p| p["point"] == 0).unwrap();
    assert_eq!(start["parameter"].as_f64().unwrap(), 2400.0);
    let u = start["velocity"].as_f64().unwrap();
    assert!((u - 148.584).abs() < 1e-3, "{u}");
    assert!(points.iter().all(|p| p["signature"] == "U G L G"));
    assert!(points
        .iter()
        .any(|p| p["parameter"].as_f64().unwrap() < 2400.0));
    assert!(points
        .iter()
        .any(|p| p["parameter"].as_f64().unwrap() > 2400.0));
    assert_eq!(start["state"].as_array().unwrap().len(), 12);
    assert_eq!(v["kind"], "fold");
    assert_eq!(v["parameter_path"], "structure.pitch_stiffness");
    assert!(v["codim2"].as_array().unwrap().is_empty());
    let stops = v["stops"].as_array().unwrap();
    assert_eq!(stops.len(), 2);
    assert!(
        stops.iter().all(|s| s["reason"] == "max_points"),
        "{stops:?}"
    );
    let file = dir.join("boundaries/part-00000.parquet");
    assert_eq!(v["output"].as_str().unwrap(), file.to_str().unwrap());
    let rows = common::rows(&dir, "boundaries");
    assert_eq!(rows.len(), points.len());
    let names: Vec<&str> = rows[0].iter().map(|(k, _)| k.as_str()).collect();
    assert_eq!(
        names,
        [
            "curve",
            "point",
            "kind",
            "parameter_path",
            "parameter",
            "velocity",
            "period",
            "frequency_hz",
            "pitch_amplitude_ratio",
            "signature",
            "test_function",
            "state"
        ]
    );
    for (row, p) in rows.iter().zip(points) {
        let get = |name: &str| row.iter().find(|(k, _)| k == name).unwrap().1.clone();
        assert_eq!(
            get("point"),
            parquet::record::Field::Long(p["point"].as_i64().unwrap())
        );
        assert_eq!(
            get("velocity"),
            parquet::record::Field::Double(p["velocity"].as_f64().unwrap())
        );
        assert_eq!(get("kind"), parquet::record::Field::Str("fold".into()));
    }
    let again = run_json(&args);
    assert!(again["output"]
        .as_str()
        .unwrap()
        .ends_with("part-00001.parquet"));
    assert_eq!(again["points"], v["points"], "same spec, same numbers");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Bad arguments exit 2 naming the option or field: a kind not built, an unknown kind, a
/// range without the model's value or not `LO:HI`, a field that is not numeric, a start
/// without an orbit; an `--output` that is a file.
#[test]
fn boundary_bad_arguments_exit_2() {
    let file = common::temp_file("boundary-not-a-dir", "x");
    for (args, needle) in [
        (vec!["--bifurcation", "neimark_sacker"], "not built"),
        (vec!["--bifurcation", "grazing"], "not built"),
        (vec!["--bifurcation", "hopf"], "--bifurcation"),
        (vec!["--range", "100:200"], "does not hold"),
        (vec!["--range", "100"], "--range"),
        (vec!["--range", "3000:2000"], "LO < HI"),
        (vec!["--parameter", "aero.method"], "aero.method"),
        (
            vec!["--parameter", "structure.nothing"],
            "structure.nothing",
        ),
        (vec!["--from-run", "100,5"], "no oscillation"),
        (vec!["--output", file.to_str().unwrap()], "not a directory"),
    ] {
        let mut all = BASE.to_vec();
        // A later option replaces the earlier one for these single-valued options.
        for pair in args.chunks(2) {
            if let Some(i) = all.iter().position(|a| *a == pair[0]) {
                all[i + 1] = pair[1];
            } else {
                all.extend_from_slice(pair);
            }
        }
        let out = run(&all);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{all:?}: {stderr}");
        assert!(stderr.contains(needle), "{all:?}: {stderr}");
    }
}
