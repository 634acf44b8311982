"""Model.continue_lco equals `freeplay continue --json` and the branch files of `--out`."""

import pytest

import freeplay
from conftest import MODELS, assert_same


def load(name):
    return freeplay.Model.load(MODELS / f"{name}.json")


def test_from_run_with_fold_and_doubling_followed(cli, tmp_path):
    # rigid K_alpha = 800 from the 180 m/s response: the branch folds at 179 m/s (the
    # seed's Fig. 13a); period doublings followed (none found: the switch list is empty).
    report, branches = load("rigid-ka800").continue_lco(
        from_run=(180, 1), speed_range=(150, 250), max_points=40, follow_period_doubling=True)
    model = MODELS / "rigid-ka800.json"
    args = ("--from-run", "180,1", "--speed-range", "150:250", "--max-points", "40",
            "--follow-period-doubling")
    assert_same(report, cli("continue", model, *args, "--json"))
    assert [b["kind"] for b in report["bifurcations"]] == ["fold"]
    out = tmp_path / "ds"
    cli("continue", model, *args, "--out", out, "--json")
    want = freeplay.read(out, "branches")
    assert branches.equals(want, check_metadata=True)
    assert branches.num_rows == len(report["points"])


def test_from_df_default_range(cli):
    report, branches = load("rigid-ka2400").continue_lco(from_df=2, max_points=8)
    want = cli("continue", MODELS / "rigid-ka2400.json", "--from-df", "2", "--max-points", "8",
               "--json")
    assert_same(report, want)
    assert report["output"] is None
    assert branches.column("velocity").to_pylist() == [p["velocity"] for p in report["points"]]


def test_bad_arguments():
    m = load("rigid-ka2400")
    cases = [
        (lambda: m.continue_lco(), None),
        (lambda: m.continue_lco(from_run=(180, 2), from_df=2), None),
        (lambda: m.continue_lco(from_df=0.5), "from_df"),
        (lambda: m.continue_lco(from_run=(-1, 2)), "from_run"),
        (lambda: m.continue_lco(from_run=(180, 2), speed_range=(200, 100)), "speed_range"),
        (lambda: m.continue_lco(from_run=(180, 2), speed_range=(190, 250)), "from_run"),
        (lambda: m.continue_lco(from_run=(180, 2), max_points=0), "max_points"),
    ]
    for call, path in cases:
        with pytest.raises(freeplay.InputError) as e:
            call()
        assert e.value.path == path, (path, str(e.value))


def test_needs_freeplay():
    import json
    d = json.loads((MODELS / "rigid-ka2400.json").read_text())
    d.pop("freeplay")
    with pytest.raises(freeplay.InputError) as e:
        freeplay.Model.from_dict(d).continue_lco(from_df=2)
    assert e.value.path == "freeplay"


def test_two_nonlinearities_equal_the_cli(cli, tmp_path):
    # Conner's section with the flap (+-2.12 deg, classified) and a pitch (+-4 deg)
    # freeplay, from the 15 m/s response, beta0/s = 2 (the core multi_tests' model): the
    # report (its points with two-letter segments and each DOF's amplitudes) equals
    # `freeplay continue --from-run 15,2 --json` of the same model file; the branch table
    # has one row per point.
    import json
    d = json.loads((MODELS / "conner-1997.json").read_text())
    d["nonlinearities"] = [{"dof": "flap", "gap_deg": 2.12}, {"dof": "pitch", "gap_deg": 4.0}]
    path = tmp_path / "conner-flap-pitch.json"
    path.write_text(json.dumps(d))
    report, branches = freeplay.Model.load(path).continue_lco(
        from_run=(15, 2), speed_range=(14, 16), max_points=6)
    want = cli("continue", path, "--from-run", "15,2", "--speed-range", "14:16",
               "--max-points", "6", "--json")
    assert_same(report, want)
    assert report["dof"] == "flap"
    assert len(report["points"]) == 13
    assert all(len(p["signature"].split()[0]) == 2 for p in report["points"])
    assert branches.num_rows == len(report["points"])


@pytest.mark.parametrize("ratio, path", [(10.4, "time_response"), (20.0, "first_harmonic")])
def test_two_nonlinearities_from_df_equal_the_cli(cli, tmp_path, ratio, path):
    # Conner's section with the flap (+-2.12 deg, classified) and a pitch (+-0.5 deg)
    # freeplay from the multi-input describing function (the core multi_df_tests' model):
    # at A_beta/s = 10.4 the start goes through the time response from the first
    # harmonic's start state, at 20 Newton corrects the first harmonic itself (`df_start`).
    # The report equals `freeplay continue --from-df A --json` of the same model file.
    import json
    d = json.loads((MODELS / "conner-1997.json").read_text())
    d["nonlinearities"] = [{"dof": "flap", "gap_deg": 2.12}, {"dof": "pitch", "gap_deg": 0.5}]
    model = tmp_path / "conner-flap-pitch-05.json"
    model.write_text(json.dumps(d))
    report, branches = freeplay.Model.load(model).continue_lco(from_df=ratio, max_points=3)
    want = cli("continue", model, "--from-df", str(ratio), "--max-points", "3", "--json")
    assert_same(report, want)
    assert report["df_start"] == path
    assert report["start"]["from_df"]["amplitude_ratio"] == ratio
    assert report["start"]["from_df"]["other"]["dof"] == "pitch"
    assert all(len(p["signature"].split()[0]) == 2 for p in report["points"])
    assert branches.num_rows == len(report["points"])
