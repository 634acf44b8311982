//! Sweeps over model fields (`"axes"`): maps of K_α × airspeed against the flutter study,
//! the dataset's axis columns, and the expensive parts built once.

mod common;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use common::{f64_of, root, rows, run, run_json, str_of, temp_file, Row};

fn out_dir(name: &str) -> PathBuf {
    let out = std::env::temp_dir().join(format!("freeplay-e2e-axes-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    out
}

/// Run `freeplay sweep SPEC --out OUT --threads 2 EXTRA…`, asserting exit 0; its stderr
/// (the start and summary lines).
fn sweep(spec: &Path, out: &Path, extra: &[&str]) -> String {
    let mut args = vec![
        "sweep",
        spec.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--threads",
        "2",
    ];
    args.extend_from_slice(extra);
    let result = run(&args);
    let stderr = String::from_utf8_lossy(&result.stderr).into_owned();
    assert_eq!(result.status.code(), Some(0), "{stderr}");
    stderr
}

/// The seed's rigid K_α section over 20 pitch stiffnesses × 30 airspeeds, with the
/// freeplay (`M_f = 0`) and without it (`M_f = 1`, the linear section), against
/// `freeplay study --pitch-stiffness` on the same values (V-g on the exact DLM `Q(k)`).
///
/// The study's boundary is `B(K_α) = min(U_F, U_D)` (flutter or static divergence). On
/// the 30-speed grid (step 6.55 m/s):
/// - linear section: every point below `B` is bounded and every point above diverges, for
///   all 20 stiffnesses — `B` lies between the last bounded and the first divergent speed.
///   (The time domain's flutter speed, from the Roger fit of `Q̄(k)` with viscous modal
///   damping, is within 0.3 % of V-g's: 213.2 against 213.8 m/s at K_α = 2400 in
///   docs/validation.md, a tenth of a grid step.)
/// - freeplay section: no point diverges more than one step below `B` (below flutter the
///   outer linear system is stable; the LCO amplitude grows without bound as U → U_F, so the
///   last bounded speed can fall a step short: measured 1.1 m/s below `U_F` at K_α = 2900).
///   Where `B` is the largest flutter speed of any stiffness up to `K_α` on the grid
///   (`B(K) = max_{K' ≤ K} B(K')`) the first divergent speed is within one step of `B`.
///   Elsewhere (K_α ≤ 2300, where `U_F` falls as K_α rises, and just past the minimum) a
///   response that lives partly in the gap has a smaller effective stiffness whose flutter
///   speed is higher, and stays bounded above `B` (the describing-function picture); there
///   only the lower bound is asserted.
///
/// The lattice is solved once for all 40 models: `Q(k)` depends on the aerodynamic
/// geometry only (16 reduced frequencies of the fit grid); one airfoil and one fit per
/// stiffness, shared by both freeplay laws.
#[test]
fn pitch_stiffness_map_boundary_equals_the_flutter_study() {
    let (lo, hi, count) = (500.0, 3350.0, 20);
    let spec = root().join("sweeps/pitch-stiffness-map.json");
    let text: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&spec).unwrap()).unwrap();
    let stiffness = &text["axes"][1];
    assert_eq!(stiffness["path"], "structure.pitch_stiffness");
    assert_eq!(
        (&stiffness["start"], &stiffness["stop"], &stiffness["count"]),
        (&lo.into(), &hi.into(), &count.into()),
        "the shipped spec's stiffness grid is the study's"
    );
    let out = out_dir("ka-map");
    let log = sweep(&spec, &out, &[]);
    assert!(
        log.contains("1200 points of 40 models"),
        "the start line counts the models: {log}"
    );
    assert!(
        log.contains(
            "built once: 20 airfoils, 20 aerodynamic fits, 16 matrices Q(k) of 1 aerodynamic geometry"
        ),
        "{log}"
    );

    let study = run_json(&[
        "study",
        "--pitch-stiffness",
        &format!("{lo}:{hi}:{count}"),
        "sweeps/models/rigid-ka2400.json",
        "--json",
    ]);
    let boundary: Vec<(f64, f64)> = study["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            let speed = |k: &str| p[k]["speed"].as_f64().unwrap_or(f64::INFINITY);
            (
                p["value"].as_f64().unwrap(),
                speed("flutter").min(speed("divergence")),
            )
        })
        .collect();
    assert_eq!(boundary.len(), count);

    // (M_f, K_α) → [(U, divergent?)] sorted by U.
    let mut maps: BTreeMap<(u64, u64), Vec<(f64, bool)>> = BTreeMap::new();
    let table = rows(&out, "map");
    assert_eq!(table.len(), 1200);
    for row in &table {
        let key = (
            f64_of(row, "freeplay.inner_stiffness_ratio").to_bits(),
            f64_of(row, "structure.pitch_stiffness").to_bits(),
        );
        assert_eq!(str_of(row, "status"), "ok");
        let divergent = str_of(row, "class") == "divergent";
        maps.entry(key)
            .or_default()
            .push((f64_of(row, "velocity"), divergent));
    }
    let step = 190.0 / 29.0;
    let mut running_max = 0.0f64;
    for &(k, b) in &boundary {
        // The study's values are the sweep's (both `start + (stop − start)·i/(n − 1)`).
        let line = |m_f: f64| {
            let mut v = maps[&(m_f.to_bits(), k.to_bits())].clone();
            v.sort_by(|a, b| a.0.total_cmp(&b.0));
            v
        };
        let first_divergent =
            |v: &[(f64, bool)]| v.iter().find(|p| p.1).map_or(f64::INFINITY, |p| p.0);
        let linear = line(1.0);
        for &(u, divergent) in &linear {
            assert_eq!(
                divergent,
                u > b,
                "linear K_α = {k}: U = {u} m/s {} but the study's boundary is {b:.3} m/s",
                if divergent { "diverges" } else { "is bounded" }
            );
        }
        let freeplay = first_divergent(&line(0.0));
        assert!(
            freeplay >= b - step,
            "freeplay K_α = {k}: diverges at {freeplay} m/s, more than a step below {b:.3}"
        );
        if b >= running_max {
            assert!(
                freeplay <= b + step,
                "freeplay K_α = {k}: first divergence {freeplay} m/s, more than a step above {b:.3}"
            );
        }
        running_max = running_max.max(b);
    }

    // The figure: K_α against U for one law, a panel per law, or an error naming the
    // axes left free.
    let plot = |extra: &[&str]| {
        let png = out.join(format!("map-{}.png", extra.len()));
        let mut args = vec![
            "plot",
            "map",
            out.to_str().unwrap(),
            "--out",
            png.to_str().unwrap(),
            "--json",
        ];
        args.extend_from_slice(extra);
        run(&args)
    };
    let one = plot(&[
        "--y",
        "structure.pitch_stiffness",
        "--where",
        "freeplay.inner_stiffness_ratio=1",
    ]);
    assert!(
        one.status.success(),
        "{}",
        String::from_utf8_lossy(&one.stderr)
    );
    let summary: serde_json::Value = serde_json::from_slice(&one.stdout).unwrap();
    assert_eq!(summary["points"], 600);
    assert_eq!(summary["panels"].as_array().unwrap().len(), 1);
    assert_eq!(summary["flutter_speed"], serde_json::Value::Null);
    common::check_png(&summary, 3);
    let two = plot(&["--y", "structure.pitch_stiffness"]);
    let summary: serde_json::Value = serde_json::from_slice(&two.stdout).unwrap();
    let captions: Vec<&str> = summary["panels"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["caption"].as_str().unwrap())
        .collect();
    assert_eq!(
        captions,
        [
            "freeplay.inner_stiffness_ratio = 0",
            "freeplay.inner_stiffness_ratio = 1"
        ]
    );
    let free = plot(&[]);
    let stderr = String::from_utf8_lossy(&free.stderr);
    assert_eq!(free.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("freeplay.inner_stiffness_ratio, structure.pitch_stiffness")
            && stderr.contains("--where"),
        "{stderr}"
    );
    std::fs::remove_dir_all(&out).unwrap();
}

/// A preload axis: one column named by its path; the preload-0 model's rows are those of
/// the same sweep without axes (same numbers, same order); one airfoil and one fit serve
/// every preload; a resume skips everything; `--compare` refuses another axis grid.
#[test]
fn a_preload_axis_is_a_column_and_shares_the_fit() {
    let model = root().join("sweeps/models/rigid-ka2400.json");
    let body = |axes: &str| {
        format!(
            r#"{{"name": "preload", "model": {:?},
                "velocity": {{"values": [150, 180, 230]}}, "a0_ratio": {{"values": [1, 4]}}{axes},
                "duration": 1.0, "transient": 0.5, "chunk_size": 4}}"#,
            model.to_str().unwrap()
        )
    };
    let with = temp_file(
        "preload.json",
        &body(r#", "axes": [{"path": "freeplay.preload", "values": [0, 20]}]"#),
    );
    let without = temp_file("plain.json", &body(""));
    let (a, b) = (out_dir("preload"), out_dir("plain"));
    let log = sweep(&with, &a, &[]);
    assert!(
        log.contains("built once: 1 airfoil, 1 aerodynamic fit,"),
        "{log}"
    );
    sweep(&without, &b, &["--quiet"]);
    let (with_rows, plain_rows) = (rows(&a, "map"), rows(&b, "map"));
    assert_eq!(with_rows.len(), 12);
    let names: Vec<&str> = with_rows[0].iter().map(|(k, _)| k.as_str()).collect();
    assert_eq!(&names[..3], &["velocity", "a0_ratio", "freeplay.preload"]);
    let zero: Vec<Row> = with_rows
        .iter()
        .filter(|r| f64_of(r, "freeplay.preload") == 0.0)
        .map(|r| {
            r.iter()
                .filter(|(k, _)| k != "freeplay.preload")
                .cloned()
                .collect()
        })
        .collect();
    assert_eq!(zero, plain_rows, "preload 0 is the model itself");
    // 20 N·m of preload changes the map.
    let loaded: Vec<f64> = with_rows
        .iter()
        .filter(|r| f64_of(r, "freeplay.preload") == 20.0)
        .map(|r| f64_of(r, "pitch_amplitude_ratio"))
        .collect();
    let unloaded: Vec<f64> = zero
        .iter()
        .map(|r| f64_of(r, "pitch_amplitude_ratio"))
        .collect();
    assert_ne!(loaded, unloaded);

    let again = sweep(&with, &a, &["--resume"]);
    assert!(again.contains("0 points computed"), "{again}");
    let compare = run(&[
        "sweep",
        "--compare",
        a.to_str().unwrap(),
        b.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&compare.stderr);
    assert_eq!(compare.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("axes"), "{stderr}");
    std::fs::remove_dir_all(&a).unwrap();
    std::fs::remove_dir_all(&b).unwrap();
}
