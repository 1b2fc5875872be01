"""scanblock.validation: the validation tables (study Tables 5-10, ISO 20685-1) on
synthetic data with a known bias."""

import csv
import subprocess
import sys

import numpy as np
import pytest

from scanblock.validation import read_table, validate


def _write(path, ids, cols, arr, groups=None):
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["subject", *cols] + (["group"] if groups is not None else []))
        for i, sid in enumerate(ids):
            w.writerow([sid, *[f"{x:.3f}" for x in arr[i]]] + ([groups[i]] if groups is not None else []))


@pytest.fixture()
def files(tmp_path):
    rng = np.random.default_rng(7)
    n = 60
    ids = [f"s{i:03d}" for i in range(n)]
    ref = np.column_stack([rng.normal(850, 50, n), rng.normal(720, 50, n), rng.normal(1200, 40, n)])
    bias = np.array([2.0, 12.0, -0.5])  # bust inside +-9, waist outside +-9, height inside +-4
    meas = ref + bias + rng.normal(0.0, [3.0, 3.0, 2.0], (n, 3))
    groups = ["thin" if i % 3 == 0 else "normal" for i in range(n)]
    cols = ["bust_girth", "waist_girth", "bust_height"]
    _write(tmp_path / "ref.csv", ids, cols, ref, groups)
    _write(tmp_path / "meas.csv", ids[::-1], cols, meas[::-1])  # other order, no group column
    return tmp_path, bias


def test_known_bias_is_recovered_and_judged(files):
    d, bias = files
    rows, _ = validate(read_table(d / "meas.csv"), read_table(d / "ref.csv"), by="group")
    by = {(r.measurement, r.group): r for r in rows}
    for k, col in enumerate(["bust_girth", "waist_girth", "bust_height"]):
        r = by[(col, "all")]
        assert r.n == 60
        assert r.ci_low < bias[k] < r.ci_high
        assert r.mean_difference == pytest.approx(bias[k], abs=1.5)
    assert by[("bust_girth", "all")].inside and by[("bust_height", "all")].inside
    assert not by[("waist_girth", "all")].inside  # must fail the criterion
    assert by[("waist_girth", "all")].p_value < 1e-6
    assert by[("bust_girth", "all")].tolerance == 9.0 and by[("bust_height", "all")].tolerance == 4.0
    assert by[("bust_girth", "thin")].n == 20 and by[("bust_girth", "normal")].n == 40


def test_units_scale_the_tolerances(files, tmp_path):
    d, _ = files
    t = read_table(d / "ref.csv")
    rows, _ = validate(t, t, units="cm")
    tol = {r.measurement: r.tolerance for r in rows}
    assert tol == {"bust_girth": 0.9, "waist_girth": 0.9, "bust_height": 0.4}
    assert all(r.inside and r.mean_difference == 0 for r in rows)


def test_cli_writes_the_report(files):
    d, _ = files
    out = d / "report"
    p = subprocess.run([sys.executable, "-m", "scanblock.cli", "validate", str(d / "meas.csv"), str(d / "ref.csv"),
                        "--by", "group", "--out", str(out)], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    assert "| waist_girth | all | 60 |" in p.stdout
    rows = list(csv.DictReader(open(out / "validation.csv")))
    assert len(rows) == 9 and {r["inside"] for r in rows if r["measurement"] == "waist_girth"} == {"False"}
    html = (out / "validation.html").read_text()
    assert html.count("<tr") == 10 and "bland_altman_waist_girth.png" in html
    from PIL import Image

    with Image.open(out / "bland_altman_waist_girth.png") as im:
        assert im.size[0] > 300


@pytest.mark.parametrize("args, message", [
    (["nope.csv", "ref.csv"], "no such file"),
    (["meas.csv", "other.csv"], "share no subject IDs"),
    (["meas.csv", "ref.csv", "--by", "colour"], "no group column"),
])
def test_user_errors_are_one_line(files, args, message):
    d, _ = files
    (d / "other.csv").write_text("subject,bust_girth\nx1,800\nx2,810\n")
    p = subprocess.run([sys.executable, "-m", "scanblock.cli", "validate", *[str(d / a) if a.endswith(".csv") else a
                                                                          for a in args], "--out", str(d / "o")],
                       capture_output=True, text=True)
    assert p.returncode == 2 and message in p.stderr and p.stderr.count("\n") == 1
    assert not (d / "o").exists()
