//! `freeplay continue` on a model with two nonlinearities (issue 25): Conner's section with
//! its flap freeplay (±2.12°, classified) and a pitch freeplay (±4°), from the periodic LCO
//! the 15 m/s response from β₀/s = 2 settles on; and with a ±0.5° pitch freeplay from the
//! multi-input describing function (`--from-df`).

mod common;

use common::{run, run_json, temp_file};

const CONNER: &str = "sweeps/models/conner-1997.json";
const SHIPPED: &str = "[{ \"dof\": \"flap\", \"gap_deg\": 2.12 }]";

/// Conner's model file with the flap freeplay and `second` as the second entry, written to
/// a temporary file.
fn with_second(name: &str, second: &str) -> std::path::PathBuf {
    let text = std::fs::read_to_string(common::root().join(CONNER)).unwrap();
    assert!(text.contains(SHIPPED));
    let list = format!("[{{ \"dof\": \"flap\", \"gap_deg\": 2.12 }}, {second}]");
    temp_file(name, &text.replace(SHIPPED, &list))
}

/// Conner's model file with the flap freeplay and a ±4° pitch freeplay.
fn with_pitch(name: &str) -> std::path::PathBuf {
    with_second(name, r#"{ "dof": "pitch", "gap_deg": 4.0 }"#)
}

/// The JSON report: every point's signature has one letter per nonlinearity per segment
/// (flap first), its `amplitudes` give each DOF's `max_abs`, `ratio`, `max_ratio`,
/// `min_ratio` (the flap's ratio the point's `flap_amplitude_ratio`); the start is stable
/// and visits both outputs' edges; the branch file is written; the table prints.
#[test]
fn continue_follows_a_two_nonlinearity_lco_from_a_run() {
    let model = with_pitch("continue-several.json");
    let m = model.to_str().unwrap();
    let out_dir = temp_file("continue-several-out", "");
    let _ = std::fs::remove_file(&out_dir);
    let _ = std::fs::remove_dir_all(&out_dir);
    let o = out_dir.to_str().unwrap();
    let args = [
        "continue",
        m,
        "--from-run",
        "15,2",
        "--speed-range",
        "14.8:15.2",
        "--max-points",
        "2",
    ];
    let mut json = args.to_vec();
    json.extend_from_slice(&["--json", "--out", o]);
    let v = run_json(&json);
    assert_eq!(v["dof"], "flap");
    let points = v["points"].as_array().unwrap();
    assert!(points.len() >= 3, "{v}");
    for p in points {
        let signature = p["signature"].as_str().unwrap();
        assert!(signature.split(' ').all(|s| s.len() == 2), "{signature}");
        let amplitudes = &p["amplitudes"];
        for dof in ["flap", "pitch"] {
            for key in ["max_abs", "ratio", "max_ratio", "min_ratio"] {
                assert!(amplitudes[dof][key].is_f64(), "{dof}.{key} in {p}");
            }
        }
        let flap = amplitudes["flap"]["ratio"].as_f64().unwrap();
        assert_eq!(flap, p["flap_amplitude_ratio"].as_f64().unwrap());
    }
    let start = points.iter().find(|p| p["point"] == 0).unwrap();
    assert_eq!(start["stable"], true);
    assert!(start["amplitudes"]["pitch"]["ratio"].as_f64().unwrap() > 1.0);
    assert!(start["amplitudes"]["flap"]["ratio"].as_f64().unwrap() > 1.0);
    let branch = std::path::Path::new(o).join("branches/part-00000.parquet");
    assert!(branch.exists(), "{}", branch.display());
    let table = run(&args);
    assert!(table.status.success());
    assert!(String::from_utf8_lossy(&table.stdout).contains("max|β|/s"));
}

/// A model with two nonlinearities: `--follow-period-doubling` refused (exit 2, naming the
/// option), and `--from-df` on a law the multi-input describing function does not take
/// (a pitch gap with an offset: naming the option and the field); three nonlinearities
/// refused naming `nonlinearities`; `boundary` still refuses two.
#[test]
fn continue_with_two_nonlinearities_refuses_what_it_cannot_do() {
    let model = with_pitch("continue-several-bad.json");
    let m = model.to_str().unwrap();
    let refused = |args: &[&str], needle: &str| {
        let out = run(args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
        assert!(out.stdout.is_empty());
    };
    let offset = with_second(
        "continue-several-offset.json",
        r#"{ "dof": "pitch", "gap_deg": 0.5, "offset_deg": 0.1 }"#,
    );
    let offset = offset.to_str().unwrap();
    refused(
        &["continue", offset, "--from-df", "10.4"],
        "--from-df: nonlinearities[1].offset_deg",
    );
    refused(
        &[
            "continue",
            m,
            "--from-run",
            "15,2",
            "--follow-period-doubling",
        ],
        "--follow-period-doubling",
    );
    let three = with_second(
        "continue-several-three.json",
        r#"{ "dof": "pitch", "gap_deg": 4.0 }, { "dof": "plunge", "gap_m": 0.01 }"#,
    );
    refused(
        &["continue", three.to_str().unwrap(), "--from-run", "15,2"],
        "nonlinearities",
    );
    refused(
        &[
            "boundary",
            m,
            "--from-run",
            "15,2",
            "--parameter",
            "structure.pitch_frequency",
            "--range",
            "50:55",
            "--bifurcation",
            "fold",
        ],
        "nonlinearities",
    );
}

/// Through a grazing with two nonlinearities: from the 22 m/s response the branch goes
/// down in airspeed until the flap's maximum below its gap (`LL`) and, the orbit being
/// symmetric, its minimum above it (`UU`) reach the flap's edges (21.2616 m/s, the core test
/// `the_two_output_branch_goes_through_a_grazing`); a `grazing` point there, and past it
/// the branch goes on in the new signature (the flap dipping into its gap at both: four
/// segments more, two letters each), turns at a fold and reaches a corner (21.2833 m/s: the
/// flap and the pitch at their edges at once, segments 2 and 8 shrinking to zero), another
/// `grazing` point, past which it goes on with those two segments swapped for the
/// crossings' other order (the same count; before corners were carried through, the
/// direction stopped there, naming "a corner", with the same points up to it).
#[test]
fn continue_with_two_nonlinearities_goes_through_a_grazing() {
    let model = with_pitch("continue-several-grazing.json");
    let m = model.to_str().unwrap();
    let v = run_json(&[
        "continue",
        m,
        "--from-run",
        "22,2",
        "--speed-range",
        "21:22.05",
        "--max-points",
        "100",
        "--json",
    ]);
    let points = v["points"].as_array().unwrap();
    let speed = |p: &serde_json::Value| p["velocity"].as_f64().unwrap();
    let g = points
        .iter()
        .position(|p| p["bifurcation"] == "grazing" && (speed(p) - 21.2616).abs() < 1e-3)
        .unwrap_or_else(|| panic!("no grazing point at 21.2616 m/s: {}", v["stops"]));
    let segments = |p: &serde_json::Value| {
        let s = p["signature"].as_str().unwrap();
        assert!(s.split(' ').all(|s| s.len() == 2), "{s}");
        s.split(' ').count()
    };
    let old = segments(&points[g]);
    // The backward side is listed reversed: the corner comes before the grazing.
    let c = points[..g]
        .iter()
        .rposition(|p| p["bifurcation"] == "grazing")
        .unwrap_or_else(|| panic!("no corner before the grazing: {}", v["stops"]));
    assert!((speed(&points[c]) - 21.2833).abs() < 1e-3, "{}", points[c]);
    assert!(c > 0, "{}", v["stops"]);
    for p in &points[c..g] {
        assert_eq!(segments(p), old + 4, "{p}");
    }
    let letters = |p: &serde_json::Value| -> Vec<String> {
        let s = p["signature"].as_str().unwrap();
        s.split(' ').map(String::from).collect()
    };
    let (at, past) = (letters(&points[c]), letters(&points[c - 1]));
    assert_eq!(past.len(), at.len());
    let changed: Vec<usize> = (0..at.len()).filter(|&k| at[k] != past[k]).collect();
    assert_eq!(changed, [2, 8], "{at:?} -> {past:?}");
    let folds = v["folds"].as_array().unwrap();
    assert!(
        folds.iter().any(|f| (speed(f) - 21.2297).abs() < 1e-3),
        "{folds:?}"
    );
    folds_where_the_branch_turns(&v);
    let stops = v["stops"].as_array().unwrap();
    assert!(
        !stops[1].as_str().unwrap().contains("a corner"),
        "{stops:?}"
    );
}

/// The folds of the grazing branch of `continue_with_two_nonlinearities_goes_through_a_grazing`
/// are where its listed speeds turn, and only there. Past its 21.4471 m/s corner and the
/// 21.5344 m/s fold, a symmetric orbit's two excursions vanish at once; before both were
/// merged, one was, and the "grazing orbit" located on that family (21.4222 m/s) had the
/// other's duration at −8e-3 of the period (not a true orbit), its tangent reversed in
/// airspeed: two folds between monotone points, 21.4215 and 21.0144 m/s (a parabola
/// vertex 42 bracket widths out, amplitude 19.3 against 13.2 … 13.3 there), and
/// `lowest_lco_speed` 21.0144. Now: exactly one fold per turn of the listed speeds, each
/// beyond its extreme point in speed by at most 1e-3 m/s (measured 3.0e-4 at the
/// 21.5344 m/s maximum, 1.3e-5 at the 21.2297 m/s minimum: the parabola through three
/// points about a turn one step wide) and with the amplitude of a point beside it
/// (within the three points' range); both folds the values they had before (regression
/// pins: unchanged to the last digit, 1e-9 m/s allowed), and `lowest_lco_speed` the
/// lower fold, below every point by at most 1e-3 m/s (measured 1.3e-5).
fn folds_where_the_branch_turns(v: &serde_json::Value) {
    let points = v["points"].as_array().unwrap();
    let u: Vec<f64> = points
        .iter()
        .map(|p| p["velocity"].as_f64().unwrap())
        .collect();
    let a: Vec<f64> = points
        .iter()
        .map(|p| p["flap_amplitude_ratio"].as_f64().unwrap())
        .collect();
    let turns: Vec<usize> = (1..u.len() - 1)
        .filter(|&i| (u[i] - u[i - 1]) * (u[i + 1] - u[i]) < 0.0)
        .collect();
    let folds = v["folds"].as_array().unwrap();
    assert_eq!(folds.len(), turns.len(), "{folds:?} at turns {turns:?}");
    for (fold, &t) in folds.iter().zip(&turns) {
        let (fu, fa) = (
            fold["velocity"].as_f64().unwrap(),
            fold["flap_amplitude_ratio"].as_f64().unwrap(),
        );
        let maximum = u[t] > u[t - 1];
        let beyond = if maximum { fu - u[t] } else { u[t] - fu };
        assert!((0.0..=1e-3).contains(&beyond), "{fold} at point {t}");
        let window = &a[t - 1..=t + 1];
        let (lo, hi) = window
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &x| {
                (l.min(x), h.max(x))
            });
        assert!((lo..=hi).contains(&fa), "{fold}: {window:?}");
    }
    let pinned = [21.534448608892724, 21.229738522466857];
    for (fold, want) in folds.iter().zip(pinned) {
        assert!(
            (fold["velocity"].as_f64().unwrap() - want).abs() < 1e-9,
            "{fold}"
        );
    }
    let lowest = v["lowest_lco_speed"].as_f64().unwrap();
    let lowest_point = u.iter().copied().fold(f64::INFINITY, f64::min);
    assert!((lowest - pinned[1]).abs() < 1e-9, "{lowest}");
    assert!(
        (0.0..=1e-3).contains(&(lowest_point - lowest)),
        "{lowest} {lowest_point}"
    );
}

/// `--from-df` with two nonlinearities (Conner's section with the flap and a ±0.5° pitch
/// freeplay): the start is the multi-input DF's LCO (`start.from_df` with the pitch's ratio
/// and gain in `other`), at A_β/s = 10.4 (23.5045 m/s) reached through the time response
/// from its first harmonic's start state (`df_start`: `time_response`), at A_β/s = 20
/// (23.6594 m/s) by Newton on the first harmonic itself (`first_harmonic`; the core tests
/// `the_df_start_with_two_nonlinearities_is_the_run_start`,
/// `the_first_harmonic_df_start_is_the_run_start`), and its point 0 is the orbit
/// `--from-run` corrects at that speed: period and max|β|/s, max|α|/s equal to 1e-12
/// relative (measured 0 to 6e-14 in the core tests; the bound ≥ 16× that, two processes of
/// the same code); stable, signature `UU UG UL GL LL LG LU GU`.
#[test]
fn continue_from_df_with_two_nonlinearities() {
    let model = with_second(
        "continue-several-df.json",
        r#"{ "dof": "pitch", "gap_deg": 0.5 }"#,
    );
    let m = model.to_str().unwrap();
    for (ratio, path, speed) in [
        ("10.4", "time_response", 23.5045),
        ("20", "first_harmonic", 23.6594),
    ] {
        let df = run_json(&[
            "continue",
            m,
            "--from-df",
            ratio,
            "--max-points",
            "1",
            "--json",
        ]);
        assert_eq!(df["df_start"], path, "{df}");
        let start = &df["start"]["from_df"];
        assert_eq!(start["amplitude_ratio"].as_f64(), ratio.parse().ok());
        assert_eq!(start["other"]["dof"], "pitch");
        assert!(start["other"]["amplitude_ratio"].as_f64().unwrap() > 1.0);
        let u = start["velocity"].as_f64().unwrap();
        assert!((u - speed).abs() < 1e-4, "{u}");
        let from_run = run_json(&[
            "continue",
            m,
            "--from-run",
            &format!("{u},2"),
            "--max-points",
            "1",
            "--json",
        ]);
        assert!(from_run.get("df_start").is_none());
        let point0 = |v: &serde_json::Value| {
            v["points"]
                .as_array()
                .unwrap()
                .iter()
                .find(|p| p["point"] == 0)
                .unwrap()
                .clone()
        };
        let (a, b) = (point0(&df), point0(&from_run));
        assert_eq!(a["velocity"].as_f64().unwrap(), u);
        assert_eq!(a["signature"], "UU UG UL GL LL LG LU GU");
        assert_eq!(a["signature"], b["signature"]);
        assert_eq!(a["stable"], true);
        let rel = |x: &serde_json::Value, y: &serde_json::Value| {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            (x - y).abs() / y.abs()
        };
        assert!(rel(&a["period"], &b["period"]) < 1e-12, "{a} {b}");
        for dof in ["flap", "pitch"] {
            let (x, y) = (
                &a["amplitudes"][dof]["ratio"],
                &b["amplitudes"][dof]["ratio"],
            );
            assert!(rel(x, y) < 1e-12, "{ratio} {dof}: {x} {y}");
        }
    }
    let table = run(&["continue", m, "--from-df", "10.4", "--max-points", "1"]);
    assert!(table.status.success());
}
