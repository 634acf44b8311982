//! Helpers shared by the end-to-end tests: locate (or build) the `freeplay` binary and run it.

#![allow(dead_code)]

use std::fs::File;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

use parquet::file::reader::{FileReader, SerializedFileReader};
use parquet::record::Field;

/// The workspace root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

/// Path to the release `freeplay` binary next to this test executable, built on first use
/// if `cargo test` did not build it (`make test` builds it first).
pub fn binary() -> &'static Path {
    static BIN: OnceLock<PathBuf> = OnceLock::new();
    BIN.get_or_init(|| {
        let exe = std::env::current_exe().unwrap();
        // target/<profile>/deps/<test> → target/<profile>/freeplay
        let profile_dir = exe.parent().unwrap().parent().unwrap().to_path_buf();
        let bin = profile_dir.join(format!("freeplay{}", std::env::consts::EXE_SUFFIX));
        let release = profile_dir.file_name().is_some_and(|n| n == "release");
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        let mut build = Command::new(cargo);
        build
            .current_dir(root())
            .args(["build", "-q", "-p", "freeplay-cli"]);
        if release {
            build.arg("--release");
        }
        let status = build.status().expect("run cargo build");
        assert!(status.success(), "building freeplay failed");
        assert!(bin.exists(), "no binary at {}", bin.display());
        bin
    })
}

/// Run `freeplay` with `args` from the workspace root.
pub fn run(args: &[&str]) -> Output {
    Command::new(binary())
        .current_dir(root())
        .args(args)
        .output()
        .expect("run freeplay")
}

/// The arguments of `freeplay simulate MODEL --velocity 150 --a0-ratio 1` followed by
/// `extra`: the short run the hostile-input tests start from.
pub fn simulate_args<'a>(model: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let mut args = vec!["simulate", model, "--velocity", "150", "--a0-ratio", "1"];
    args.extend_from_slice(extra);
    args
}

/// Run `freeplay args` from the workspace root; kill it by its process id if it is still
/// running after `watchdog` and return `None` (a hang, for the caller to report: a
/// watchdog, not a speed requirement). With `address_space_kib`, under that address-space
/// limit (`ulimit -v`): an allocation beyond it fails, which in Rust aborts with a signal.
pub fn run_watched(
    args: &[&str],
    watchdog: std::time::Duration,
    address_space_kib: Option<u64>,
) -> Option<Output> {
    let mut command = match address_space_kib {
        Some(kib) => {
            let mut c = Command::new("sh");
            c.arg("-c")
                .arg(format!("ulimit -v {kib} && exec \"$0\" \"$@\""))
                .arg(binary());
            c
        }
        None => Command::new(binary()),
    };
    let child = command
        .current_dir(root())
        .args(args)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("run freeplay");
    let pid = child.id();
    let (done, finished) = std::sync::mpsc::channel();
    let waiter = std::thread::spawn(move || {
        let out = child.wait_with_output();
        let _ = done.send(());
        out
    });
    if finished.recv_timeout(watchdog).is_err() {
        let _ = Command::new("kill")
            .args(["-KILL", &pid.to_string()])
            .status();
        let _ = waiter.join();
        return None;
    }
    Some(waiter.join().unwrap().expect("wait for freeplay"))
}

/// Run `freeplay` with `args` and the environment variables `env` added.
pub fn run_with_env(args: &[&str], env: &[(&str, &str)]) -> Output {
    Command::new(binary())
        .current_dir(root())
        .args(args)
        .envs(env.iter().copied())
        .output()
        .expect("run freeplay")
}

/// The test hook's environment variable: the listed points fail on purpose.
pub const FAULTS_VAR: &str = "FREEPLAY_TEST_FAULTS";

/// Run and parse stdout as exactly one JSON object, asserting success.
pub fn run_json(args: &[&str]) -> serde_json::Value {
    let out = run(args);
    assert!(
        out.status.success(),
        "freeplay {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    serde_json::from_str(text.trim())
        .unwrap_or_else(|e| panic!("not one JSON object ({e}): {text}"))
}

/// Write `text` to a fresh temporary file named `name` and return its path. Every call
/// gets its own directory, so tests running in parallel never share a file.
pub fn temp_file(name: &str, text: &str) -> PathBuf {
    static CALLS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let call = CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let dir = std::env::temp_dir().join(format!("freeplay-e2e-{}-{call}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

// --- figures

/// The PNG's size from its IHDR chunk.
pub fn png_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap();
    assert!(
        bytes.len() > 20_000,
        "{} is only {} bytes",
        path.display(),
        bytes.len()
    );
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "not a PNG");
    assert_eq!(&bytes[12..16], b"IHDR");
    let be = |i: usize| u32::from_be_bytes(bytes[i..i + 4].try_into().unwrap());
    (be(16), be(20))
}

/// The columns of the boundaries table (`DIR/boundaries/`), in order.
pub const BOUNDARY_COLUMNS: [&str; 12] = [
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
    "state",
];

/// `freeplay boundary` of the fold over K_α of the rigid K_α = 2400 section from its
/// 160 m/s LCO, before the range and the options a test adds.
#[allow(dead_code)]
pub const FOLD_OVER_PITCH_STIFFNESS: [&str; 9] = [
    "boundary",
    "sweeps/models/rigid-ka2400.json",
    "--from-run",
    "160,5",
    "--bifurcation",
    "fold",
    "--parameter",
    "structure.pitch_stiffness",
    "--range",
];

/// The rigid seed section with K_α = 1200 N·m/rad (the K_α = 800 model file, pitch
/// stiffness changed; its `U G` orbit doubles at 160.566 m/s), written to a temporary file.
#[allow(dead_code)]
pub fn rigid_ka1200() -> PathBuf {
    let model = std::fs::read_to_string(root().join("sweeps/models/rigid-ka800.json"))
        .unwrap()
        .replace("\"pitch_stiffness\": 800.0", "\"pitch_stiffness\": 1200.0");
    assert!(model.contains("1200.0"));
    temp_file("rigid-ka1200.json", &model)
}

/// The figure exists, has the reported size, several colours and some (not all) ink.
pub fn check_png(summary: &serde_json::Value, min_colours: u64) -> PathBuf {
    let path = PathBuf::from(summary["out"].as_str().unwrap());
    let (w, h) = png_size(&path);
    let image = &summary["image"];
    assert_eq!(image["width"].as_u64().unwrap(), u64::from(w));
    assert_eq!(image["height"].as_u64().unwrap(), u64::from(h));
    assert!(w >= 1000 && h >= 700, "{w}×{h} too small to read");
    let colours = image["colours"].as_u64().unwrap();
    assert!(colours >= min_colours, "only {colours} colours: {summary}");
    let ink = image["ink"].as_f64().unwrap();
    assert!((0.02..0.8).contains(&ink), "ink fraction {ink}: {summary}");
    path
}

/// The file is an SVG with an axis label.
pub fn check_svg(path: &Path) {
    let text = std::fs::read_to_string(path).unwrap();
    assert!(text.contains("<svg"), "not an SVG");
    assert!(
        text.contains("Airspeed") || text.contains("Time") || text.contains("Pitch amplitude"),
        "no axis label"
    );
}

/// Run a bifurcation sweep of `model` (path from the workspace root) at `a0_ratio` over
/// `count` speeds from `start` to `stop` (2-s records, 1-s transient, no following) into
/// `out`, asserting success.
pub fn bifurcation_sweep(
    model: &str,
    (start, stop, count): (f64, f64, usize),
    a0_ratio: f64,
    out: &Path,
) {
    let spec = temp_file(
        "bifurcation.json",
        &format!(
            r#"{{"name": "e2e-bifurcation", "model": "{}", "kind": "bifurcation",
                "velocity": {{"start": {start:?}, "stop": {stop:?}, "count": {count}}},
                "a0_ratio": {{"values": [{a0_ratio:?}]}}, "follow": "none",
                "duration": 2.0, "transient": 1.0, "chunk_size": 2}}"#,
            root().join(model).display()
        ),
    );
    sweep_quietly(&spec, out);
}

/// Run `freeplay sweep SPEC --out OUT --quiet`, asserting exit 0.
pub fn sweep_quietly(spec: &Path, out: &Path) {
    let result = run(&[
        "sweep",
        spec.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(
        result.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&result.stderr)
    );
}

// --- a run file (`simulate --out run.parquet`), read with the parquet crate

/// A run file as a user's reader sees it: its column names, row count, key–value
/// metadata, and every row's `f64` columns by name.
pub struct RunFile {
    pub columns: Vec<String>,
    pub rows: i64,
    pub metadata: std::collections::HashMap<String, String>,
    pub samples: Vec<std::collections::HashMap<String, f64>>,
}

/// Read the run file at `path` ([`RunFile`]).
pub fn read_run_file(path: &Path) -> RunFile {
    let reader = SerializedFileReader::new(File::open(path).unwrap()).unwrap();
    let meta = reader.metadata().file_metadata();
    let columns = meta
        .schema_descr()
        .columns()
        .iter()
        .map(|c| c.name().to_string())
        .collect();
    let metadata = meta
        .key_value_metadata()
        .map(|kv| {
            kv.iter()
                .map(|k| (k.key.clone(), k.value.clone().unwrap_or_default()))
                .collect()
        })
        .unwrap_or_default();
    let rows = meta.num_rows();
    let samples = reader
        .get_row_iter(None)
        .unwrap()
        .map(|row| {
            row.unwrap()
                .get_column_iter()
                .map(|(k, f)| match f {
                    Field::Double(x) => (k.clone(), *x),
                    other => panic!("{k}: {other:?}"),
                })
                .collect()
        })
        .collect();
    RunFile {
        columns,
        rows,
        metadata,
        samples,
    }
}

// --- sweep datasets (read with the parquet crate's record reader, not the engine's writer)

/// One row as (column, value) pairs.
pub type Row = Vec<(String, Field)>;

/// The double column `name` of `row`.
#[allow(dead_code)]
pub fn f64_of(row: &Row, name: &str) -> f64 {
    match row.iter().find(|(k, _)| k == name) {
        Some((_, Field::Double(v))) => *v,
        other => panic!("column {name}: {other:?}"),
    }
}

/// The string column `name` of `row`.
#[allow(dead_code)]
pub fn str_of(row: &Row, name: &str) -> String {
    match row.iter().find(|(k, _)| k == name) {
        Some((_, Field::Str(s))) => s.clone(),
        other => panic!("column {name}: {other:?}"),
    }
}

/// The `part-*.parquet` file names of `dir/table`, sorted.
pub fn parts(dir: &Path, table: &str) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir.join(table))
        .map(|d| {
            d.map(|e| e.unwrap().file_name().into_string().unwrap())
                .filter(|n| n.starts_with("part-") && n.ends_with(".parquet"))
                .collect()
        })
        .unwrap_or_default();
    names.sort();
    names
}

/// Rows of every part file of `dir/table` in file order, without `elapsed_s`.
pub fn rows(dir: &Path, table: &str) -> Vec<Row> {
    let mut all = Vec::new();
    for name in parts(dir, table) {
        let reader =
            SerializedFileReader::new(File::open(dir.join(table).join(name)).unwrap()).unwrap();
        for record in reader.get_row_iter(None).unwrap() {
            all.push(
                record
                    .unwrap()
                    .get_column_iter()
                    .filter(|(k, _)| k.as_str() != "elapsed_s")
                    .map(|(k, v)| (k.clone(), v.clone()))
                    .collect(),
            );
        }
    }
    all
}

/// Rows per part file (to compare datasets file by file).
pub fn rows_by_file(dir: &Path, table: &str) -> Vec<(String, usize)> {
    parts(dir, table)
        .into_iter()
        .map(|name| {
            let reader =
                SerializedFileReader::new(File::open(dir.join(table).join(&name)).unwrap())
                    .unwrap();
            let n = reader.metadata().file_metadata().num_rows() as usize;
            (name, n)
        })
        .collect()
}

/// Assert that the datasets `a` and `b` hold the same `table`: the same part files with the
/// same row counts, and the same rows in order (every column but `elapsed_s`). Returns the
/// number of rows.
pub fn assert_same_dataset(a: &Path, b: &Path, table: &str) -> usize {
    assert_eq!(
        rows_by_file(a, table),
        rows_by_file(b, table),
        "part files differ"
    );
    let (x, y) = (rows(a, table), rows(b, table));
    assert_eq!(x.len(), y.len(), "row counts differ");
    for (i, (p, q)) in x.iter().zip(&y).enumerate() {
        assert_eq!(p, q, "{table} row {i} differs");
    }
    x.len()
}
