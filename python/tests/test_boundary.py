"""Model.boundary equals `freeplay boundary --json` and the curve file of `--out`."""

import pytest

import freeplay
from conftest import MODELS, assert_same


def load(name):
    return freeplay.Model.load(MODELS / f"{name}.json")


def test_fold_curve_over_pitch_stiffness(cli, tmp_path):
    # rigid K_alpha = 2400 from the 160 m/s response: its branch folds near 148.6 m/s
    # (the continuation rows of docs/validation.md); the fold followed over K_alpha.
    report, curve = load("rigid-ka2400").boundary(
        "fold", "structure.pitch_stiffness", (2000, 3000), from_run=(160, 5),
        speed_range=(100, 250), max_points=3)
    model = MODELS / "rigid-ka2400.json"
    args = ("--from-run", "160,5", "--bifurcation", "fold", "--parameter",
            "structure.pitch_stiffness", "--range", "2000:3000", "--speed-range", "100:250",
            "--max-points", "3")
    assert_same(report, cli("boundary", model, *args, "--json"))
    assert report["output"] is None
    assert report["kind"] == "fold"
    assert all(140 < p["velocity"] < 160 for p in report["points"]), report["points"]
    out = tmp_path / "ds"
    cli("boundary", model, *args, "--out", out, "--json")
    want = freeplay.read(out, "boundaries")
    assert curve.equals(want, check_metadata=True)
    assert curve.num_rows == len(report["points"])
    assert curve.column("parameter").to_pylist() == [p["parameter"] for p in report["points"]]


def test_bad_arguments():
    m = load("rigid-ka2400")
    k = "structure.pitch_stiffness"
    cases = [
        (lambda: m.boundary("fold", k, (2000, 3000)), None),
        (lambda: m.boundary("fold", k, (2000, 3000), from_run=(160, 5), from_df=2), None),
        (lambda: m.boundary("nope", k, (2000, 3000), from_run=(160, 5)), "bifurcation"),
        (lambda: m.boundary("fold", k, (2000, 3000), from_df=0.5), "from_df"),
        (lambda: m.boundary("fold", k, (2000, 3000), from_run=(-1, 5)), "from_run"),
        (lambda: m.boundary("fold", k, (3000, 4000), from_run=(160, 5)), "range"),
    ]
    for call, path in cases:
        with pytest.raises(freeplay.InputError) as e:
            call()
        assert e.value.path == path, (path, str(e.value))
