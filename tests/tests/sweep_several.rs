//! A sweep of a model with several nonlinearities (issue 25): Conner's section with its
//! flap freeplay and a pitch freeplay. Each point is `freeplay simulate`'s run (the class,
//! frequency and each DOF's amplitude bit for bit), the map gains one
//! `amplitude_ratio_<dof>` column per nonlinear DOF, and the rows are the same whatever
//! the thread and shard count.

mod common;

use common::{assert_same_dataset, root, rows, run, run_json, sweep_quietly, temp_file, Row};
use parquet::record::Field;

const CONNER: &str = "sweeps/models/conner-1997.json";
const SHIPPED: &str = "[{ \"dof\": \"flap\", \"gap_deg\": 2.12 }]";
const BOTH: &str =
    "[{ \"dof\": \"flap\", \"gap_deg\": 2.12 }, { \"dof\": \"pitch\", \"gap_deg\": 0.5 }]";

/// Conner's model with the flap and a pitch freeplay, written to a temporary file.
fn both_model() -> std::path::PathBuf {
    let text = std::fs::read_to_string(root().join(CONNER)).unwrap();
    assert!(text.contains(SHIPPED));
    temp_file("sweep-several-model.json", &text.replace(SHIPPED, BOTH))
}

/// A map sweep of `model` over 12 and 20 m/s × a0_ratio 1.5 and 3 (4-s records, 2-s
/// transient, one point per chunk), with `extra` spec fields.
fn spec(name: &str, model: &std::path::Path, extra: &str) -> std::path::PathBuf {
    temp_file(
        &format!("{name}.json"),
        &format!(
            r#"{{"name": "e2e-{name}", "model": "{}", "kind": "map",
                "velocity": {{"values": [12.0, 20.0]}}, "a0_ratio": {{"values": [1.5, 3.0]}},
                "duration": 4.0, "transient": 2.0, "chunk_size": 1{extra}}}"#,
            model.display()
        ),
    )
}

/// The same number through `simulate --json`'s text: the test's JSON reader parses a
/// printed float to within 1 ulp (measured 2.2e-16 relative on a flap amplitude ratio).
const ULP: f64 = 1e-15;

fn column(row: &Row, name: &str) -> Field {
    row.iter()
        .find(|(k, _)| k == name)
        .unwrap_or_else(|| panic!("no column {name}: {row:?}"))
        .1
        .clone()
}

fn double(row: &Row, name: &str) -> f64 {
    match column(row, name) {
        Field::Double(v) => v,
        other => panic!("{name}: {other:?}"),
    }
}

fn out_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("freeplay-e2e-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// `freeplay sweep SPEC --out OUT --quiet EXTRA…`, asserting exit 0.
fn sweep_with(spec: &str, out: &std::path::Path, extra: &[&str]) {
    let mut args = vec!["sweep", spec, "--out", out.to_str().unwrap(), "--quiet"];
    args.extend_from_slice(extra);
    let result = run(&args);
    let log = String::from_utf8_lossy(&result.stderr);
    assert_eq!(result.status.code(), Some(0), "{args:?}: {log}");
}

/// `simulate --json` of `model` at `velocity` with `start` (e.g. `--a0-ratio 1.5`).
fn simulate(model: &str, velocity: f64, start: [&str; 2]) -> serde_json::Value {
    let u = velocity.to_string();
    run_json(&[
        "simulate",
        model,
        "--velocity",
        &u,
        start[0],
        start[1],
        "--duration",
        "4",
        "--transient",
        "2",
        "--json",
    ])
}

/// Every point of the pitch + flap sweep is `simulate`'s run of the model: class,
/// frequency and switch count bit for bit, each DOF's amplitude ratio and
/// `pitch_amplitude_ratio` to the 1 ulp of reading the JSON back ([`ULP`]); the map has
/// `amplitude_ratio_flap` and `amplitude_ratio_pitch` in the model's order. One thread, two
/// threads, and two shards into one directory give the same rows; `--dry-run` runs.
#[test]
fn a_sweep_runs_every_nonlinearity_deterministically() {
    let model = both_model();
    let spec = spec("sweep-several", &model, "");
    let (one, two, sharded) = (
        out_dir("several-1"),
        out_dir("several-2"),
        out_dir("several-sharded"),
    );
    let spec = spec.to_str().unwrap();
    // The dry run's calibration points run the same system (nothing written).
    let dry = out_dir("several-dry");
    sweep_with(spec, &dry, &["--dry-run"]);
    assert!(!dry.exists());
    sweep_with(spec, &one, &["--threads", "1"]);
    sweep_with(spec, &two, &["--threads", "2"]);
    for shard in ["0/2", "1/2"] {
        sweep_with(spec, &sharded, &["--shard", shard, "--threads", "1"]);
    }
    assert!(sharded.join("_SUCCESS").exists());
    assert_eq!(assert_same_dataset(&one, &two, "map"), 4);
    assert_eq!(assert_same_dataset(&one, &sharded, "map"), 4);
    let map = rows(&one, "map");
    let names: Vec<&str> = map[0].iter().map(|(k, _)| k.as_str()).collect();
    let at = |n: &str| names.iter().position(|k| *k == n).unwrap();
    assert!(at("pitch_amplitude_ratio") < at("amplitude_ratio_flap"));
    assert_eq!(at("amplitude_ratio_flap") + 1, at("amplitude_ratio_pitch"));
    let m = model.to_str().unwrap();
    for row in &map {
        let (u, r) = (double(row, "velocity"), double(row, "a0_ratio"));
        let sim = simulate(m, u, ["--a0-ratio", &r.to_string()]);
        assert_eq!(column(row, "status"), Field::Str("ok".into()), "{row:?}");
        assert_eq!(
            column(row, "class"),
            Field::Str(sim["class"].as_str().unwrap().into()),
            "U = {u}, a0 = {r}: {sim}"
        );
        assert_eq!(
            column(row, "frequency_hz"),
            sim["frequency_hz"]
                .as_f64()
                .map_or(Field::Null, Field::Double)
        );
        assert_eq!(
            column(row, "switches"),
            Field::Long(sim["switches"].as_i64().unwrap())
        );
        for dof in ["flap", "pitch"] {
            let expected = sim["amplitudes"][dof]["ratio"].as_f64().unwrap();
            let got = double(row, &format!("amplitude_ratio_{dof}"));
            assert!(
                (got - expected).abs() <= ULP * expected,
                "{dof}: {got} vs {expected}"
            );
        }
        let (a, b) = (
            double(row, "pitch_amplitude_ratio"),
            sim["pitch_amplitude_ratio"].as_f64().unwrap(),
        );
        assert!((a - b).abs() <= ULP * b, "{a} vs {b}");
    }
    for d in [one, two, sharded] {
        let _ = std::fs::remove_dir_all(d);
    }
}

/// `"initial_dof": "pitch"` on the pitch + flap model starts at rest with the pitch
/// displaced by a0_ratio times its own half-gap: `simulate --initial pitch=R`'s run (the
/// class, and the amplitudes to [`ULP`]). The flap-only model's map has the one
/// `amplitude_ratio_flap` column.
#[test]
fn the_a0_axis_displaces_any_dof_and_flap_maps_have_their_column() {
    let model = both_model();
    let dir = out_dir("several-initial");
    sweep_quietly(
        &spec(
            "sweep-several-initial",
            &model,
            r#", "initial_dof": "pitch""#,
        ),
        &dir,
    );
    let m = model.to_str().unwrap();
    for row in rows(&dir, "map") {
        let (u, r) = (double(&row, "velocity"), double(&row, "a0_ratio"));
        let sim = simulate(m, u, ["--initial", &format!("pitch={r}")]);
        assert_eq!(
            column(&row, "class"),
            Field::Str(sim["class"].as_str().unwrap().into())
        );
        for dof in ["flap", "pitch"] {
            let expected = sim["amplitudes"][dof]["ratio"].as_f64().unwrap();
            let got = double(&row, &format!("amplitude_ratio_{dof}"));
            assert!(
                (got - expected).abs() <= ULP * expected,
                "{dof}: {got} vs {expected}"
            );
        }
    }
    let flap = out_dir("several-flap-only");
    sweep_quietly(&spec("sweep-flap-only", &root().join(CONNER), ""), &flap);
    let map = rows(&flap, "map");
    let amplitude_columns: Vec<&str> = map[0]
        .iter()
        .map(|(k, _)| k.as_str())
        .filter(|k| k.starts_with("amplitude_ratio_"))
        .collect();
    assert_eq!(amplitude_columns, ["amplitude_ratio_flap"]);
    for d in [dir, flap] {
        let _ = std::fs::remove_dir_all(d);
    }
}
