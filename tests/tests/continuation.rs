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

/// Bad starts, options, `--output` and `--branch` exit 2 naming the option; a start that
/// does not oscillate (or a DF amplitude without an LCO) says so.
#[test]
fn continue_bad_arguments_exit_2() {
    let file = common::temp_file("not-a-dir", "x");
    for (args, needle) in [
        (vec!["--from-df", "0.8"], "--from-df"),
        (vec!["--from-df", "1.1"], "no LCO at A/s = 1.1"),
        (vec!["--from-df", "2", "--from-run", "180,5"], "--from-run"),
        (vec![], "--from-run"),
        (vec!["--from-run", "180,5", "--branch", "1"], "--out"),
        (
            vec!["--from-run", "180,5", "--output", file.to_str().unwrap()],
            "not a directory",
        ),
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

/// Equal to within a few ulps (a double through JSON text and back).
fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 4.0 * f64::EPSILON * a.abs().max(b.abs())
}

/// `--output DIR`: `DIR/branches/part-00000.parquet`, one row per point of the JSON, with
/// the documented columns and types (README; read back with the parquet crate): 64-bit
/// `branch`/`point`, doubles, a UTF-8 `signature`, a boolean `stable`, `multipliers` as a
/// LIST of LISTs of doubles (`[re, im]`), a nullable `bifurcation` and `state` as a LIST of
/// doubles. The values agree with the JSON; one multiplier of every point is 1 to 1e-9;
/// no temporary file is left; a second run appends branch 1, `--branch 0` replaces 0.
#[test]
fn continue_output_writes_the_branch_table() {
    use parquet::basic::{ConvertedType, Repetition, Type as Physical};
    use parquet::file::reader::{FileReader, SerializedFileReader};
    use parquet::record::Field;

    let dir = std::env::temp_dir().join(format!("freeplay-e2e-cont-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let args = |extra: &[&str]| {
        let mut a = vec![
            "continue",
            "sweeps/models/rigid-ka2400.json",
            "--from-run",
            "180,5",
            "--speed-range",
            "145:190",
            "--max-points",
            "120",
            "--output",
            dir.to_str().unwrap(),
            "--json",
        ];
        a.extend_from_slice(extra);
        a.into_iter().map(str::to_string).collect::<Vec<_>>()
    };
    let call = |extra: &[&str]| {
        let a = args(extra);
        run_json(&a.iter().map(String::as_str).collect::<Vec<_>>())
    };
    let v = call(&[]);
    let file = dir.join("branches/part-00000.parquet");
    assert_eq!(v["output"].as_str().unwrap(), file.to_str().unwrap());
    let points = v["points"].as_array().unwrap();
    assert!(points.iter().all(|p| p["branch"] == 0));

    let reader = SerializedFileReader::new(std::fs::File::open(&file).unwrap()).unwrap();
    let schema = reader.metadata().file_metadata().schema_descr();
    let leaves: Vec<(String, Physical, i16, i16)> = schema
        .columns()
        .iter()
        .map(|c| {
            (
                c.path().string(),
                c.physical_type(),
                c.max_def_level(),
                c.max_rep_level(),
            )
        })
        .collect();
    let d = Physical::DOUBLE;
    let expected: Vec<(&str, Physical, i16, i16)> = vec![
        ("branch", Physical::INT64, 0, 0),
        ("point", Physical::INT64, 0, 0),
        ("velocity", d, 0, 0),
        ("period", d, 0, 0),
        ("frequency_hz", d, 0, 0),
        ("pitch_amplitude_ratio", d, 0, 0),
        ("max_alpha_ratio", d, 0, 0),
        ("min_alpha_ratio", d, 0, 0),
        ("signature", Physical::BYTE_ARRAY, 0, 0),
        ("stable", Physical::BOOLEAN, 0, 0),
        ("max_multiplier_modulus", d, 0, 0),
        ("multipliers.list.element.list.element", d, 2, 2),
        ("bifurcation", Physical::BYTE_ARRAY, 1, 0),
        ("state.list.element", d, 1, 1),
    ];
    let expected: Vec<_> = expected
        .into_iter()
        .map(|(n, t, def, rep)| (n.to_string(), t, def, rep))
        .collect();
    assert_eq!(leaves, expected);
    let root = schema.root_schema();
    let top = |name: &str| {
        root.get_fields()
            .iter()
            .find(|f| f.name() == name)
            .unwrap()
            .clone()
    };
    for name in ["signature", "bifurcation"] {
        assert_eq!(
            top(name).get_basic_info().converted_type(),
            ConvertedType::UTF8
        );
    }
    for name in ["multipliers", "state"] {
        let f = top(name);
        assert_eq!(f.get_basic_info().converted_type(), ConvertedType::LIST);
        assert_eq!(f.get_basic_info().repetition(), Repetition::REQUIRED);
    }
    let inner = top("multipliers").get_fields()[0].get_fields()[0].clone();
    assert_eq!(inner.get_basic_info().converted_type(), ConvertedType::LIST);

    let rows = common::rows(&dir, "branches");
    assert_eq!(rows.len(), points.len());
    let doubles = |f: &Field| -> Vec<f64> {
        match f {
            Field::ListInternal(l) => l
                .elements()
                .iter()
                .map(|e| match e {
                    Field::Double(x) => *x,
                    other => panic!("{other:?}"),
                })
                .collect(),
            other => panic!("not a list: {other:?}"),
        }
    };
    let mut folds = 0;
    for (row, p) in rows.iter().zip(points) {
        let get = |name: &str| &row.iter().find(|(k, _)| k == name).unwrap().1;
        assert_eq!(get("branch"), &Field::Long(0));
        assert_eq!(get("point"), &Field::Long(p["point"].as_i64().unwrap()));
        for name in [
            "velocity",
            "period",
            "frequency_hz",
            "pitch_amplitude_ratio",
            "max_alpha_ratio",
            "min_alpha_ratio",
            "max_multiplier_modulus",
        ] {
            // The JSON text round-trips doubles to within an ulp.
            let Field::Double(x) = get(name) else {
                panic!("{name}: {:?}", get(name));
            };
            assert!(close(*x, p[name].as_f64().unwrap()), "{name}");
        }
        assert_eq!(
            get("signature"),
            &Field::Str(p["signature"].as_str().unwrap().into())
        );
        let stable = p["stable"].as_bool().unwrap();
        assert_eq!(get("stable"), &Field::Bool(stable));
        match p["bifurcation"].as_str() {
            Some(kind) => {
                assert_eq!(get("bifurcation"), &Field::Str(kind.into()));
                folds += usize::from(kind == "fold");
            }
            None => assert_eq!(get("bifurcation"), &Field::Null),
        }
        let state = doubles(get("state"));
        let json_state: Vec<f64> = p["state"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        assert_eq!(state.len(), 12);
        assert!(state.iter().zip(&json_state).all(|(a, b)| close(*a, *b)));
        let multipliers: Vec<Vec<f64>> = match get("multipliers") {
            Field::ListInternal(l) => l.elements().iter().map(doubles).collect(),
            other => panic!("{other:?}"),
        };
        assert_eq!(multipliers.len(), 12);
        assert!(multipliers.iter().all(|m| m.len() == 2));
        let trivial = &multipliers[0];
        assert!(
            (trivial[0] - 1.0).abs() < 1e-9 && trivial[1].abs() < 1e-9,
            "{trivial:?}"
        );
        let largest = multipliers[1..]
            .iter()
            .map(|m| m[0].hypot(m[1]))
            .fold(0.0, f64::max);
        assert!(close(
            largest,
            p["max_multiplier_modulus"].as_f64().unwrap()
        ));
        assert_eq!(stable, largest < 1.0);
    }
    assert_eq!(folds, 1);
    let names: Vec<String> = std::fs::read_dir(dir.join("branches"))
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    assert_eq!(names, vec!["part-00000.parquet".to_string()]);

    // A second family joins the dataset as branch 1; `--branch 0` rewrites branch 0.
    assert_eq!(call(&[])["points"][0]["branch"], 1);
    assert!(dir.join("branches/part-00001.parquet").exists());
    assert_eq!(call(&["--branch", "0"])["points"][0]["branch"], 0);
    assert_eq!(std::fs::read_dir(dir.join("branches")).unwrap().count(), 2);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `--from-df`: the unstable describing-function LCO at A/s = 1.5 (DF speed 224.60 m/s),
/// which no time response reaches, is corrected at the DF speed to the exact unstable
/// orbit (max |α|/s 1.5259: the DF amplitude 1.7 % low) and continued through the same
/// fold as the stable branch of `--from-run` (148.584 m/s). At A/s = 2.4 the DF speed
/// (148.43 m/s) lies below the exact fold, so the start is solved at the DF amplitude
/// instead: 2.4 exactly, at 148.597 m/s, still unstable (the exact fold is at
/// A/s = 2.42, the DF minimum at 2.37).
#[test]
fn continue_from_df_reaches_the_unstable_branch() {
    let start = |a: &str| {
        let v = run_json(&[
            "continue",
            "sweeps/models/rigid-ka2400.json",
            "--from-df",
            a,
            "--speed-range",
            "140:240",
            "--max-points",
            "120",
            "--json",
        ]);
        let p = v["points"]
            .as_array()
            .unwrap()
            .iter()
            .find(|p| p["point"] == 0)
            .unwrap()
            .clone();
        (v, p)
    };
    let (v, p) = start("1.5");
    let df = &v["start"]["from_df"];
    assert_eq!(df["stable"], false);
    let u_df = df["velocity"].as_f64().unwrap();
    assert!((u_df - 224.6027).abs() < 1e-3, "{u_df}");
    assert_eq!(p["velocity"].as_f64().unwrap(), u_df);
    assert_eq!(p["stable"], false);
    assert_eq!(p["signature"], "U G L G");
    let a = p["pitch_amplitude_ratio"].as_f64().unwrap();
    assert!((a - 1.52593).abs() < 1e-4, "{a}");
    let folds = v["folds"].as_array().unwrap();
    assert_eq!(folds.len(), 1, "{folds:?}");
    let fold = folds[0]["velocity"].as_f64().unwrap();
    assert!((fold - 148.584).abs() < 0.01, "{fold}");
    let points = v["points"].as_array().unwrap();
    assert!(points.iter().any(|p| p["stable"] == true));

    let (v, p) = start("2.4");
    assert_eq!(v["start"]["from_df"]["stable"], true);
    assert!((p["pitch_amplitude_ratio"].as_f64().unwrap() - 2.4).abs() < 1e-9);
    let u = p["velocity"].as_f64().unwrap();
    assert!((u - 148.5967).abs() < 1e-3, "{u}");
    assert_eq!(p["stable"], false);
}

/// `plot bifurcation DIR --branches CONT_DIR` and `plot lco MODEL --branches CONT_DIR`:
/// PNG and SVG figures with the stable branch (from a run) and the unstable one (from the
/// DF) drawn, their folds reported.
#[test]
fn plots_draw_continued_branches() {
    let dir = std::env::temp_dir().join(format!("freeplay-e2e-cont-plot-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let cont = dir.join("cont");
    let s = |p: &std::path::Path| p.to_str().unwrap().to_string();
    for start in [["--from-run", "180,5"], ["--from-df", "1.5"]] {
        let out = run(&[
            "continue",
            "sweeps/models/rigid-ka2400.json",
            start[0],
            start[1],
            "--speed-range",
            "140:230",
            "--max-points",
            "150",
            "--output",
            &s(&cont),
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let data = dir.join("bif");
    common::bifurcation_sweep(
        "sweeps/models/rigid-ka2400.json",
        (150.0, 200.0, 6),
        5.0,
        &data,
    );
    for ext in ["png", "svg"] {
        let fig = dir.join(format!("bif.{ext}"));
        let summary = run_json(&[
            "plot",
            "bifurcation",
            &s(&data),
            "--branches",
            &s(&cont),
            "-o",
            &s(&fig),
            "--json",
        ]);
        let branches = summary["branches"].as_array().unwrap();
        assert_eq!(branches.len(), 2, "{summary}");
        for b in branches {
            assert_eq!(b["bifurcations"][0]["kind"], "fold", "{b}");
            let n = b["points"].as_u64().unwrap();
            let stable = b["stable_points"].as_u64().unwrap();
            assert!(stable > 0 && stable < n, "{b}");
        }
        if ext == "png" {
            common::check_png(&summary, 6);
        } else {
            common::check_svg(&fig);
        }
        let fig = dir.join(format!("lco.{ext}"));
        let summary = run_json(&[
            "plot",
            "lco",
            "sweeps/models/rigid-ka2400.json",
            "--branches",
            &s(&cont),
            "-o",
            &s(&fig),
            "--json",
        ]);
        assert_eq!(summary["branches"].as_array().unwrap().len(), 2);
        if ext == "png" {
            common::check_png(&summary, 6);
        } else {
            common::check_svg(&fig);
        }
    }
    // A directory without a branches table is bad input.
    let out = run(&[
        "plot",
        "bifurcation",
        &s(&data),
        "--branches",
        &s(&data),
        "-o",
        &s(&dir.join("x.png")),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--branches"));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `--follow-period-doubling` on the rigid K_α = 1200 section (the K_α = 800 model file with
/// its pitch stiffness changed), whose asymmetric `U G` orbit period-doubles at
/// 160.566 m/s (the continuation unit tests check the doubling against the time domain):
/// the first branch reports the period doubling, the doubled branch is written as branch
/// N + 1 next to it (`part-00000`, `part-00001`), its rows in the JSON's `points` carry
/// `branch` 1 and the signature `U G U G`, and its point nearest the doubling (within
/// 0.01 m/s: the switched orbit lands 7e-4 m/s from it) has twice the parent's period
/// there to 1e-4 (the period changes by 4.8e-5 s per m/s there, 3e-3 of 2T per m/s: at
/// most 3e-5 within 0.01 m/s; the unit test measures 2.7e-6 at the switch).
#[test]
fn continue_follows_the_period_doubled_branch() {
    let path = common::rigid_ka1200();
    let dir = std::env::temp_dir().join(format!("freeplay-e2e-cont-pd-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let v = run_json(&[
        "continue",
        path.to_str().unwrap(),
        "--from-run",
        "150,1",
        "--speed-range",
        "140:175",
        "--max-points",
        "100",
        "--follow-period-doubling",
        "--output",
        dir.to_str().unwrap(),
        "--json",
    ]);
    let pd = v["bifurcations"]
        .as_array()
        .unwrap()
        .iter()
        .find(|b| b["kind"] == "period_doubling")
        .expect("a period doubling");
    let pd_speed = pd["velocity"].as_f64().unwrap();
    assert!((pd_speed - 160.566).abs() < 1e-3, "{pd_speed}");
    let doubled = v["period_doubled"].as_array().unwrap();
    assert_eq!(doubled.len(), 1, "{doubled:?}");
    assert_eq!(doubled[0]["branch"], 1);
    assert_eq!(doubled[0]["period_doubling_of"]["branch"], 0);
    let born = &doubled[0]["period_doubling_of"];
    assert_eq!(born["velocity"].as_f64().unwrap(), pd_speed);
    let parent_period = born["period"].as_f64().unwrap();
    assert_eq!(
        v["period_doubling_switch_failures"]
            .as_array()
            .unwrap()
            .len(),
        0
    );
    let points = v["points"].as_array().unwrap();
    let second: Vec<_> = points.iter().filter(|p| p["branch"] == 1).collect();
    assert!(second.len() > 10, "{}", second.len());
    assert!(second.iter().all(|p| p["signature"] == "U G U G"));
    let nearest = second
        .iter()
        .min_by(|a, b| {
            let d = |p: &&&serde_json::Value| (p["velocity"].as_f64().unwrap() - pd_speed).abs();
            d(a).total_cmp(&d(b))
        })
        .unwrap();
    let du = (nearest["velocity"].as_f64().unwrap() - pd_speed).abs();
    let ratio = nearest["period"].as_f64().unwrap() / (2.0 * parent_period) - 1.0;
    assert!(du < 0.01 && ratio.abs() < 1e-4, "{du} m/s away: {ratio:e}");
    for n in 0..2 {
        assert!(dir.join(format!("branches/part-0000{n}.parquet")).is_file());
    }
}

/// A bifurcation spec's `"continuation"`: once the sweep is complete its branches are in
/// `DIR/branches/`, row for row those of `freeplay continue --output` with the same start,
/// speed range and point budget (the same code, so equal but for nothing); a resume keeps
/// them; a bad field is refused before anything is written.
#[test]
fn a_bifurcation_spec_continues_its_branches() {
    let model = common::root().join("sweeps/models/rigid-ka2400.json");
    let body = |continuation: &str| {
        format!(
            r#"{{"name": "bif-cont", "model": {:?}, "kind": "bifurcation",
                "velocity": {{"start": 150, "stop": 210, "count": 4}}, "a0_ratio": {{"values": [5]}},
                "duration": 1.0, "transient": 0.5, "continuation": {continuation}}}"#,
            model.to_str().unwrap()
        )
    };
    let spec = common::temp_file(
        "bif-cont.json",
        &body(r#"{"from_run": [[180, 5]], "max_points": 40}"#),
    );
    let tmp = std::env::temp_dir().join(format!("freeplay-e2e-bif-cont-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&tmp);
    let (dir, by_hand) = (tmp.join("sweep"), tmp.join("continue"));
    let sweep = |extra: &[&str]| {
        let mut args = vec![
            "sweep",
            spec.to_str().unwrap(),
            "--out",
            dir.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        let out = run(&args);
        assert_eq!(
            out.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8_lossy(&out.stderr).into_owned()
    };
    let log = sweep(&[]);
    assert!(log.contains("continuation: 1 branch(es)"), "{log}");
    let out = run(&[
        "continue",
        model.to_str().unwrap(),
        "--from-run",
        "180,5",
        "--speed-range",
        "150:210",
        "--max-points",
        "40",
        "--output",
        by_hand.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (ours, theirs) = (
        common::rows(&dir, "branches"),
        common::rows(&by_hand, "branches"),
    );
    assert!(ours.len() > 10, "{} rows", ours.len());
    assert_eq!(ours, theirs);
    let again = sweep(&["--resume"]);
    assert!(again.contains("already holds branches; kept"), "{again}");
    assert_eq!(common::parts(&dir, "branches"), ["part-00000.parquet"]);
    // Not for maps, a start outside the range, an A/s inside the gap.
    for (bad, field) in [
        (r#"{"from_df": [0.5]}"#, "continuation.from_df[0]"),
        (r#"{"from_run": [[120, 5]]}"#, "continuation.from_run[0]"),
        (r#"{"from_run": [], "from_df": []}"#, "at least one start"),
    ] {
        let spec = common::temp_file("bif-cont-bad.json", &body(bad));
        let out_dir = tmp.join("bad");
        let out = run(&[
            "sweep",
            spec.to_str().unwrap(),
            "--out",
            out_dir.to_str().unwrap(),
        ]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{stderr}");
        assert!(stderr.contains(field), "{field}: {stderr}");
        assert!(!out_dir.exists(), "nothing written");
    }
    let map = common::temp_file(
        "map-cont.json",
        &body(r#"{"from_run": [[180, 5]]}"#).replace("\"bifurcation\"", "\"map\""),
    );
    let out = run(&[
        "sweep",
        map.to_str().unwrap(),
        "--out",
        tmp.join("map").to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("continuation"));
    std::fs::remove_dir_all(&tmp).unwrap();
}
