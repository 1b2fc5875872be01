"""Landmark heights against vertex-defined references on the bundled samples.

The references (examples/data/reference_landmarks.json) are anny template
vertices placed at the anatomical landmarks (examples/reference_landmarks.py)
and checked on renders.  The study's geometric definitions do not coincide with
the anatomical ones everywhere, so the bounds are the current accuracy with a
margin: they catch regressions, they do not claim the ISO 20685 target (see
benchmarks/accuracy.py for the full tables).
"""

import json
from pathlib import Path

import numpy as np
import pytest

from landmarks import find_landmarks
from surfacing import prepare_scan

REF = json.loads((Path(__file__).parent.parent / "examples" / "data" / "reference_landmarks.json").read_text())

# landmark prefix -> largest allowed |height error| in mm on the three samples
BOUNDS = {
    # front neck: thin and heavy bodies sit about 25 mm low without calibration (a steady
    # offset per BMI group on the 50 test scans, which a calibration profile removes)
    # shoulder: within 1.6 mm on the samples (4.8 on female_high_bmi with the study's fixed
    # section offsets, before they followed the arm's angle)
    "back_neck": 20.0, "front_neck": 30.0, "side_neck": 30.0, "shoulder": 4.0, "axilla": 8.0,
    "front_axilla_fold": 20.0, "back_axilla_fold": 10.0, "bust": 10.0, "back_waist": 30.0,
}


@pytest.mark.parametrize("name", ["female_thin", "female_average", "female_high_bmi"])
def test_heights_near_references(sample_paths, name):
    path = [p for p in sample_paths if p.stem == name][0]
    scan = prepare_scan(path)
    res = find_landmarks(scan)
    ref = {k: np.asarray(v["position_mm"]) for k, v in REF["samples"][path.name]["landmarks"].items()}
    checked = 0
    for lid, pos in ref.items():
        prefix = lid.replace("_left", "").replace("_right", "")
        if prefix not in BOUNDS:
            continue
        truth = scan.frame.to_canonical(pos[None])[0]
        got = np.asarray(res.landmarks[lid].position)
        assert abs(got[2] - truth[2]) <= BOUNDS[prefix], (lid, got[2] - truth[2])
        checked += 1
    assert checked >= 15
    # bust points: close in 3D too (the nipple cap centre)
    for side in ("left", "right"):
        truth = scan.frame.to_canonical(ref[f"bust_{side}"][None])[0]
        assert np.linalg.norm(np.asarray(res.landmarks[f"bust_{side}"].position) - truth) < 12.0


@pytest.mark.parametrize("name", ["female_thin", "female_average", "female_high_bmi"])
def test_the_shipped_anny_profile_still_fits_its_bodies(sample_paths, name):
    """The three samples are among the 35 generated bodies the ``anny`` profile
    was calibrated on (benchmarks/make_anny_profile.py): in-sample, every
    height lies within a few mm of its reference.  This fails when a change to
    the method leaves the profile's offsets stale: rebuild it then."""
    import sys

    sys.path.insert(0, str(Path(__file__).parent.parent / "benchmarks"))
    from accuracy import truth_heights

    path = [p for p in sample_paths if p.stem == name][0]
    scan = prepare_scan(path)
    ref = {k: scan.frame.to_canonical(np.asarray(v["position_mm"])[None])[0]
           for k, v in REF["samples"][path.name]["landmarks"].items()}
    want = truth_heights(ref)
    res = find_landmarks(scan, profile="anny")
    errs = {k: res.landmarks[k].position[2] - z for k, z in want.items() if k in res.landmarks}
    assert len(errs) == 22 and all(res.landmarks[k].found for k in errs)
    assert max(abs(e) for e in errs.values()) <= 5.0, errs
    # uncorrected, the same heights are up to 13-29 mm off: the profile does the work
    raw = {k: res.landmarks[k].uncorrected[2] - z for k, z in want.items() if k in res.landmarks}
    assert max(abs(e) for e in raw.values()) > 10.0
