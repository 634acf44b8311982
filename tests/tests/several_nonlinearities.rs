//! Several nonlinearities at once end to end (issue 25): `simulate` of Conner's section with
//! a flap and a pitch freeplay, `--initial`, `classify_dof`, the flap run file, and the
//! commands that support one nonlinearity only refusing several (exit 2, naming
//! `nonlinearities`).

mod common;

use common::{run, run_json, temp_file};

const CONNER: &str = "sweeps/models/conner-1997.json";
const SHIPPED: &str = "[{ \"dof\": \"flap\", \"gap_deg\": 2.12 }]";
const BOTH: &str =
    "[{ \"dof\": \"flap\", \"gap_deg\": 2.12 }, { \"dof\": \"pitch\", \"gap_deg\": 0.5 }]";

/// Conner's model file with the flap and a pitch freeplay, written to a temporary file.
fn both(name: &str, extra: &str) -> std::path::PathBuf {
    let text = std::fs::read_to_string(common::root().join(CONNER)).unwrap();
    assert!(text.contains(SHIPPED));
    temp_file(name, &text.replace(SHIPPED, &format!("{BOTH}{extra}")))
}

/// A failed command: exit 2 and the message containing `needle`.
fn assert_refused(args: &[&str], needle: &str) {
    let out = run(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert!(err.contains(needle), "{args:?}: {err}");
}

/// `simulate --json` with two nonlinearities: each DOF's amplitude (`max_abs` in rad and
/// its ratio to that DOF's own half-gap), the class of the classified (first) DOF, the same
/// by both integrators' switch counts; `classify_dof` moves the classification to pitch
/// (its half-gap reported) and names only a nonlinearity's DOF.
#[test]
fn simulate_with_a_flap_and_a_pitch_freeplay() {
    let model = both("several-both.json", "");
    let m = model.to_str().unwrap();
    let args = |integrator: &'static str| {
        vec![
            "simulate",
            m,
            "--velocity",
            "20",
            "--a0-ratio",
            "3",
            "--duration",
            "2",
            "--transient",
            "1",
            "--integrator",
            integrator,
            "--json",
        ]
    };
    let v = run_json(&args("exact"));
    let flap = &v["amplitudes"]["flap"];
    let pitch = &v["amplitudes"]["pitch"];
    let (s_flap, s_pitch) = (2.12f64.to_radians(), 0.5f64.to_radians());
    for (a, s) in [(flap, s_flap), (pitch, s_pitch)] {
        let max_abs = a["max_abs"].as_f64().unwrap();
        let ratio = a["ratio"].as_f64().unwrap();
        assert!(max_abs > s, "{v}");
        assert!((ratio - max_abs / s).abs() < 1e-12 * ratio, "{v}");
    }
    assert!((v["gap_rad"].as_f64().unwrap() - s_flap).abs() < 1e-15);
    assert!(v["switches"].as_u64().unwrap() > 20);
    let verner = run_json(&args("verner"));
    assert_eq!(v["switches"], verner["switches"]);
    // The pitch classified: its gap is the reference.
    let by_pitch = both("several-pitch.json", ", \"classify_dof\": \"pitch\"");
    let mut pitch_args = args("exact");
    pitch_args[1] = by_pitch.to_str().unwrap();
    let p = run_json(&pitch_args);
    assert!((p["gap_rad"].as_f64().unwrap() - s_pitch).abs() < 1e-15);
    let ratio = p["pitch_amplitude_ratio"].as_f64().unwrap();
    let pitch_max = p["amplitudes"]["pitch"]["max_abs"].as_f64().unwrap();
    assert!((ratio - pitch_max / s_pitch).abs() < 1e-12 * ratio, "{p}");
    let bad = both("several-plunge.json", ", \"classify_dof\": \"plunge\"");
    assert_refused(&["modes", bad.to_str().unwrap()], "classify_dof");
}

/// `--initial DOF=RATIO,…`: each DOF displaced by its ratio of its own gap; the flap run
/// file gains `beta` and `beta_dot` (and `beta` there is the run's flap response: its
/// largest value after the transient is the JSON's flap `max_abs`).
#[test]
fn initial_displacements_and_the_flap_run_file() {
    let model = both("several-initial.json", "");
    let path = temp_file("several-run.parquet", "");
    let v = run_json(&[
        "simulate",
        model.to_str().unwrap(),
        "--velocity",
        "20",
        "--initial",
        "flap=2,pitch=-1.5",
        "--duration",
        "2",
        "--transient",
        "1",
        "--out",
        path.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v["a0_ratio"].as_f64(), Some(2.0));
    let file = common::read_run_file(&path);
    assert_eq!(
        file.columns,
        [
            "t",
            "alpha",
            "alpha_dot",
            "h",
            "h_dot",
            "w_le",
            "beta",
            "beta_dot"
        ]
    );
    let mut first = None;
    let mut beta_max: f64 = 0.0;
    for values in &file.samples {
        first.get_or_insert((values["alpha"], values["beta"], values["beta_dot"]));
        if values["t"] >= 1.0 {
            beta_max = beta_max.max(values["beta"].abs());
        }
    }
    // At rest at t = 0 with the displacements asked for (the 3-mode basis is complete).
    let (alpha0, beta0, beta_dot0) = first.unwrap();
    assert!(
        (alpha0 + 1.5 * 0.5f64.to_radians()).abs() < 1e-12,
        "{alpha0}"
    );
    assert!(
        (beta0 - 2.0 * 2.12f64.to_radians()).abs() < 1e-12,
        "{beta0}"
    );
    assert_eq!(beta_dot0, 0.0);
    let expected = v["amplitudes"]["flap"]["max_abs"].as_f64().unwrap();
    assert!(
        (beta_max - expected).abs() < 1e-15,
        "{beta_max} vs {expected}"
    );
}

/// Bad `--initial` values and flags: exit 2 naming the option.
#[test]
fn bad_initial_displacements_are_refused() {
    let model = both("several-bad.json", "");
    let m = model.to_str().unwrap();
    for (initial, needle) in [
        ("wing=1", "unknown DOF"),
        ("flap=x", "not a finite number"),
        ("flap=1,flap=2", "flap given twice"),
        ("flap", "is not DOF=RATIO"),
        ("flap=0", "every ratio is 0"),
    ] {
        assert_refused(
            &["simulate", m, "--velocity", "20", "--initial", initial],
            needle,
        );
    }
    assert_refused(
        &[
            "simulate",
            "sweeps/models/rigid-ka2400.json",
            "--velocity",
            "20",
            "--initial",
            "flap=1",
        ],
        "the structure has no flap",
    );
    // `simulate m --velocity 20 --initial flap=1` with `extra` appended.
    let refused_with = |extra: &[&str], needle: &str| {
        let mut args = vec!["simulate", m, "--velocity", "20", "--initial", "flap=1"];
        args.extend_from_slice(extra);
        assert_refused(&args, needle);
    };
    refused_with(&["--a0-ratio", "2"], "--a0-ratio");
    assert_refused(&["simulate", m, "--velocity", "20"], "--a0-ratio");
    refused_with(&["--lyapunov-spectrum"], "--lyapunov-spectrum");
}

/// The commands that support one nonlinearity refuse several (exit 2, naming
/// `nonlinearities`; a sweep's `continuation` naming it), never running on the first
/// alone; the linear analyses (all springs engaged) run. (A sweep's map of several runs:
/// `sweep_several.rs`; `lco` on several, the multi-input DF: `lco_several.rs`; `continue`
/// on two, from a run or the multi-input DF: `continue_several.rs`.)
#[test]
fn one_nonlinearity_commands_refuse_several() {
    let model = both("several-refused.json", "");
    let m = model.to_str().unwrap();
    let export = temp_file("several-export.json", "");
    assert_refused(
        &[
            "model",
            m,
            "--velocity",
            "20",
            "--export",
            export.to_str().unwrap(),
        ],
        "nonlinearities",
    );
    let spec = temp_file(
        "several-sweep.json",
        &format!(
            r#"{{"name": "several", "model": "{m}", "kind": "bifurcation", "velocity": {{"values": [20.0]}}, "a0_ratio": {{"values": [2.0]}}, "continuation": {{"from_run": [[20.0, 2.0]]}}}}"#
        ),
    );
    let out_dir = temp_file("several-sweep-out", "");
    let _ = std::fs::remove_file(&out_dir);
    assert_refused(
        &[
            "sweep",
            spec.to_str().unwrap(),
            "--out",
            out_dir.to_str().unwrap(),
        ],
        "continuation",
    );
    assert!(!out_dir.exists(), "nothing half-written");
    let modes = run_json(&["modes", m, "--json"]);
    assert_eq!(modes["frequencies_hz"].as_array().unwrap().len(), 3);
}
