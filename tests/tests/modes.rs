//! `freeplay modes` end to end.

mod common;

use common::{run, run_json, temp_file};

fn seed_text() -> String {
    std::fs::read_to_string(common::root().join("sweeps/models/flexible-ka2400.json")).unwrap()
}

/// The seed's printed ratios (three digits) from the shipped model files:
/// ω_α/ω_h = 0.815 and 1.412, ω_b/ω_h = 3.74 ± 0.01.
#[test]
fn modes_json_reproduces_seed_ratios() {
    for (file, ratio) in [
        ("sweeps/models/flexible-ka800.json", 0.815),
        ("sweeps/models/flexible-ka2400.json", 1.412),
        ("sweeps/models/rigid-ka800.json", 0.815),
        ("sweeps/models/rigid-ka2400.json", 1.412),
    ] {
        let v = run_json(&["modes", file, "--json"]);
        let r = v["frequency_ratio"].as_f64().unwrap();
        assert!((r - ratio).abs() < 5e-4, "{file}: {r}");
        let u = &v["uncoupled_hz"];
        let plunge = u["plunge"].as_f64().unwrap();
        assert!((u["pitch"].as_f64().unwrap() / plunge - ratio).abs() < 5e-4);
        let freqs = v["frequencies_hz"].as_array().unwrap();
        if file.contains("flexible") {
            let rb = u["bending"].as_f64().unwrap() / plunge;
            assert!((rb - 3.74).abs() < 0.01, "{file}: ω_b/ω_h = {rb}");
            assert_eq!(freqs.len(), 18);
        } else {
            assert!(u["bending"].is_null());
            assert_eq!(freqs.len(), 2);
        }
        // Ascending and positive.
        let f: Vec<f64> = freqs.iter().map(|x| x.as_f64().unwrap()).collect();
        assert!(f.windows(2).all(|w| w[0] <= w[1]) && f[0] > 0.0);
    }
}

#[test]
fn modes_table_and_help() {
    let out = run(&["modes", "sweeps/models/rigid-ka2400.json"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("ω_α/ω_h = 1.41"), "{text}");
    for args in [&["--help"][..], &["modes", "--help"][..]] {
        let out = run(args);
        assert!(out.status.success());
        assert!(String::from_utf8_lossy(&out.stdout).contains("Usage"));
    }
}

/// Each kind of mistake: exit code 2, one message naming the field, nothing on stdout.
#[test]
fn bad_model_files_exit_2_naming_the_field() {
    let seed = seed_text();
    let cases: Vec<(String, &str)> = vec![
        (
            seed.replace("\"chord\": 0.156", "\"chord\": -1"),
            "structure.chord must be > 0, got -1",
        ),
        (
            seed.replace("\"chord\": 0.156", "\"chrod\": 0.156"),
            "unknown field `chrod`",
        ),
        (
            seed.replace("\"pitch_stiffness\": 2400.0", "\"pitch_stiffness\": -2400"),
            "structure.pitch_stiffness must be > 0",
        ),
        (
            seed.replace(
                "\"plunge_stiffness\": 5.0e5",
                "\"plunge_stiffness\": \"stiff\"",
            ),
            "structure.plunge_stiffness",
        ),
        (
            seed.replace("\"elements\": 8", "\"elements\": 7"),
            "structure.elements must put a node on the elastic axis",
        ),
        (seed.replace("\"mach\": 0.0", "\"mach\": 1.0"), "aero.mach"),
        (
            seed.replace("\"gap_deg\": 0.5", "\"gap_deg\": 0"),
            "freeplay.gap_deg",
        ),
        (
            seed.replace("\"modes\": 4", "\"modes\": 0"),
            "reduction.modes",
        ),
        (
            seed.replace("\"kind\": \"flexible\"", "\"kind\": \"wobbly\""),
            "unknown variant `wobbly`",
        ),
        (seed[..seed.len() / 2].to_string(), "EOF"),
    ];
    for (i, (text, needle)) in cases.iter().enumerate() {
        let path = temp_file(&format!("bad-{i}.json"), text);
        let out = run(&["modes", path.to_str().unwrap(), "--json"]);
        assert_eq!(out.status.code(), Some(2), "case {i}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains(needle),
            "case {i}: expected `{needle}` in `{err}`"
        );
        assert!(out.stdout.is_empty(), "case {i}: stdout not empty");
    }
    let out = run(&["modes", "no/such/model.json"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("cannot read model file"));
}

/// `freeplay ... | head`: a closed stdout ends the process by SIGPIPE, quietly, not with a
/// panic message from `println!`.
#[test]
fn a_closed_stdout_pipe_ends_quietly() {
    use std::os::unix::process::ExitStatusExt;
    use std::process::{Command, Stdio};
    let mut child = Command::new(common::binary())
        .current_dir(common::root())
        .args(["modes", "sweeps/models/flexible-ka2400.json"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Close the read end before the program writes (it assembles the model first).
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    // SIGPIPE (13); success only if the program won the race and wrote before the close.
    assert!(
        out.status.signal() == Some(13) || out.status.success(),
        "status {:?}: {stderr}",
        out.status
    );
}
