//! Sweep axes over an entry of the `"nonlinearities"` list by its 0-based index (issue 25):
//! Conner's section over its flap gap `nonlinearities.0.gap_deg` × airspeed, each row
//! `freeplay simulate`'s run of the model file with that gap written in; the pitch +
//! flap model over its second entry; a bad index exits 2, naming the path, and writes
//! nothing.

mod common;

use common::{f64_of, root, rows, run, run_json, str_of, sweep_quietly, temp_file};
use parquet::record::Field;

const CONNER: &str = "sweeps/models/conner-1997.json";
const SHIPPED: &str = "[{ \"dof\": \"flap\", \"gap_deg\": 2.12 }]";

/// Conner's model with the `nonlinearities` list `list`, written to `name`.
fn model_with(name: &str, list: &str) -> std::path::PathBuf {
    let text = std::fs::read_to_string(root().join(CONNER)).unwrap();
    assert!(text.contains(SHIPPED));
    temp_file(name, &text.replace(SHIPPED, list))
}

/// A map of `model` over 12 and 20 m/s × a0_ratio 1.5 and the axis `path` over `values`
/// (4-s records, 2-s transient).
fn spec(name: &str, model: &std::path::Path, path: &str, values: &str) -> std::path::PathBuf {
    temp_file(
        &format!("{name}.json"),
        &format!(
            r#"{{"name": "e2e-{name}", "model": "{}", "kind": "map",
                "velocity": {{"values": [12.0, 20.0]}}, "a0_ratio": {{"values": [1.5]}},
                "axes": [{{"path": "{path}", "values": {values}}}],
                "duration": 4.0, "transient": 2.0, "chunk_size": 1}}"#,
            model.display()
        ),
    )
}

fn out_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("freeplay-e2e-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// Each row of the sweep in `dir` over `path` is `simulate --json` of the model with the
/// axis value written in by `write(value)`: class and frequency bit for bit.
fn rows_are_simulate(dir: &std::path::Path, path: &str, write: impl Fn(f64) -> std::path::PathBuf) {
    let map = rows(dir, "map");
    assert_eq!(map.len(), 4);
    for row in &map {
        let (u, value) = (f64_of(row, "velocity"), f64_of(row, path));
        let model = write(value);
        let sim = run_json(&[
            "simulate",
            model.to_str().unwrap(),
            "--velocity",
            &u.to_string(),
            "--a0-ratio",
            "1.5",
            "--duration",
            "4",
            "--transient",
            "2",
            "--json",
        ]);
        assert_eq!(str_of(row, "status"), "ok", "{row:?}");
        assert_eq!(
            str_of(row, "class"),
            sim["class"].as_str().unwrap(),
            "U = {u}, {path} = {value}: {sim}"
        );
        let frequency = match row.iter().find(|(k, _)| k == "frequency_hz") {
            Some((_, Field::Double(v))) => Some(v.to_bits()),
            Some((_, Field::Null)) => None,
            other => panic!("frequency_hz: {other:?}"),
        };
        assert_eq!(
            frequency,
            sim["frequency_hz"].as_f64().map(f64::to_bits),
            "U = {u}, {path} = {value}"
        );
    }
}

/// The flap gap of Conner's section as an axis: a column named by the path, each row the
/// run of the model file with that gap.
#[test]
fn a_map_over_the_flap_gap_is_simulate_of_each_gap() {
    let path = "nonlinearities.0.gap_deg";
    let dir = out_dir("list-axis-flap");
    sweep_quietly(
        &spec("list-axis-flap", &root().join(CONNER), path, "[1.0, 2.12]"),
        &dir,
    );
    rows_are_simulate(&dir, path, |gap| {
        model_with(
            &format!("list-axis-flap-{gap}.json"),
            &format!("[{{ \"dof\": \"flap\", \"gap_deg\": {gap} }}]"),
        )
    });
    let _ = std::fs::remove_dir_all(dir);
}

/// The pitch + flap model over its second entry, the pitch gap.
#[test]
fn a_map_over_the_second_entry() {
    let both = |gap: f64| {
        format!("[{{ \"dof\": \"flap\", \"gap_deg\": 2.12 }}, {{ \"dof\": \"pitch\", \"gap_deg\": {gap} }}]")
    };
    let model = model_with("list-axis-both.json", &both(0.5));
    let path = "nonlinearities.1.gap_deg";
    let dir = out_dir("list-axis-pitch");
    sweep_quietly(&spec("list-axis-pitch", &model, path, "[0.25, 0.5]"), &dir);
    rows_are_simulate(&dir, path, |gap| {
        model_with(&format!("list-axis-both-{gap}.json"), &both(gap))
    });
    let _ = std::fs::remove_dir_all(dir);
}

/// An index past the list's end: exit 2, the message names the path and the list's
/// length, nothing is written.
#[test]
fn a_bad_index_exits_2_and_writes_nothing() {
    let dir = out_dir("list-axis-bad");
    let spec = spec(
        "list-axis-bad",
        &root().join(CONNER),
        "nonlinearities.1.gap_deg",
        "[1.0]",
    );
    let result = run(&[
        "sweep",
        spec.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
        "--quiet",
    ]);
    let log = String::from_utf8_lossy(&result.stderr);
    assert_eq!(result.status.code(), Some(2), "{log}");
    assert!(
        log.contains(
            "nonlinearities.1.gap_deg index 1 is out of range: nonlinearities has 1 entry"
        ),
        "{log}"
    );
    assert!(!dir.exists());
}
