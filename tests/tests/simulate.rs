//! `freeplay simulate` end to end.

mod common;

use common::{run, run_json};

/// The rigid K_α = 2400 section at 180 m/s, α₀/s = 1: the response settles on the offset
/// static equilibrium just outside the gap, α*/s = K_α/(K_α − q c² c_m,α) = 1.1759 with the
/// DLM's c_m,α = 0.74355 (`freeplay aero`): 1e-4 relative on the 2 s run's amplitude.
#[test]
fn simulate_json_settles_on_offset_equilibrium() {
    let v = run_json(&[
        "simulate",
        "sweeps/models/rigid-ka2400.json",
        "--velocity",
        "180",
        "--a0-ratio",
        "1",
        "--json",
    ]);
    assert_eq!(v["stop"], "end");
    assert_eq!(v["class"], "damped");
    let q = 0.5 * 1.225 * 180.0f64 * 180.0;
    let expected = 2400.0 / (2400.0 - q * 0.156f64.powi(2) * 0.743_550_3);
    let r = v["pitch_amplitude_ratio"].as_f64().unwrap();
    assert!((r - expected).abs() < 1e-4 * expected, "{r} vs {expected}");
    assert!(v["steps"].as_u64().unwrap() > 100);
    assert!(v["rhs_evaluations"].as_u64().unwrap() > v["steps"].as_u64().unwrap());
}

/// Far above the flutter speed the run stops early as divergent.
#[test]
fn simulate_stops_divergent_fast() {
    let v = run_json(&[
        "simulate",
        "sweeps/models/rigid-ka2400.json",
        "--velocity",
        "260",
        "--a0-ratio",
        "1",
        "--json",
    ]);
    assert_eq!(v["stop"], "divergent");
    assert!(v["final_time"].as_f64().unwrap() < 1.0);
}

#[test]
fn simulate_bad_arguments_exit_2() {
    for args in [
        &[
            "simulate",
            "sweeps/models/rigid-ka2400.json",
            "--velocity",
            "-5",
            "--a0-ratio",
            "1",
        ][..],
        &[
            "simulate",
            "sweeps/models/rigid-ka2400.json",
            "--velocity",
            "100",
            "--a0-ratio",
            "0",
        ][..],
        &[
            "simulate",
            "sweeps/models/rigid-ka2400.json",
            "--velocity",
            "100",
            "--a0-ratio",
            "1",
            "--transient",
            "5",
        ][..],
    ] {
        let out = run(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(out.stdout.is_empty());
    }
}
