//! `freeplay continue` end to end.

mod common;

use common::{run, run_json};

/// The rigid K_α = 2400 LCO family from the 180 m/s response: one fold (the lowest LCO
/// speed, 148.58 m/s by the continuation unit tests, which check it against a follow-down
/// sweep), stable points above it on the branch through 180 m/s, unstable beyond it; every
/// point carries its signature, period, multiplier modulus and start state.
#[test]
fn continue_json_reports_the_fold_and_the_branch() {
    let v = run_json(&[
        "continue",
        "sweeps/models/rigid-ka2400.json",
        "--from-run",
        "180,5",
        "--speed-range",
        "140:200",
        "--max-points",
        "150",
        "--json",
    ]);
    let folds = v["folds"].as_array().unwrap();
    assert_eq!(folds.len(), 1, "{folds:?}");
    let fold = folds[0]["velocity"].as_f64().unwrap();
    assert!((fold - 148.584).abs() < 0.01, "{fold}");
    assert_eq!(v["lowest_lco_speed"].as_f64().unwrap(), fold);
    let points = v["points"].as_array().unwrap();
    let start = points.iter().find(|p| p["point"] == 0).unwrap();
    assert_eq!(start["velocity"].as_f64().unwrap(), 180.0);
    assert_eq!(start["stable"], true);
    assert_eq!(start["signature"], "U G L G");
    assert!((start["pitch_amplitude_ratio"].as_f64().unwrap() - 5.909825).abs() < 1e-5);
    assert_eq!(start["state"].as_array().unwrap().len(), 12);
    assert!(start.get("multipliers").is_none());
    assert!(points.iter().any(|p| p["stable"] == false));
    assert!(v["bifurcations"]
        .as_array()
        .unwrap()
        .iter()
        .any(|b| b["kind"] == "fold"));
}

/// Bad starts and options exit 2 naming the option; a start that does not oscillate says so.
#[test]
fn continue_bad_arguments_exit_2() {
    for (args, needle) in [
        (vec!["--from-run", "180"], "--from-run"),
        (vec!["--from-run", "180,x"], "--from-run"),
        (vec!["--from-run", "-5,2"], "--from-run"),
        (vec!["--from-run", "100,5"], "no oscillation"),
        (
            vec!["--from-run", "180,5", "--speed-range", "200:100"],
            "--speed-range",
        ),
        (
            vec!["--from-run", "180,5", "--speed-range", "100:150"],
            "outside --speed-range",
        ),
        (
            vec!["--from-run", "180,5", "--max-points", "0"],
            "--max-points",
        ),
    ] {
        let mut all = vec!["continue", "sweeps/models/rigid-ka2400.json"];
        all.extend(args.iter());
        let out = run(&all);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{all:?}: {stderr}");
        assert!(stderr.contains(needle), "{all:?}: {stderr}");
    }
}
