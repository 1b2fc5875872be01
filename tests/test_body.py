"""landmarks.body: height ranges (where a landmark's criterion is flat to within a
tolerance) and runs of sections across the seam, on analytic scores and the
sample."""

import json

import numpy as np
import pytest

from landmarks.body import flat_range, run_order
from landmarks.params import LandmarkParams, ParameterError

RANGED = ("front_neck", "back_waist", "bust_left", "bust_right", "back_protrusion_left", "back_protrusion_right")


@pytest.mark.parametrize("a, tol", [(50.0, 1.0), (200.0, 0.5), (20.0, 3.0)])
def test_flat_range_of_a_parabola(a, tol):
    # score = -(z - z0)^2 / a is within tol of its maximum for |z - z0| <= sqrt(a * tol)
    z = np.linspace(900.0, 1100.0, 20001)
    z0 = 1012.3
    score = -((z - z0) ** 2) / a
    lo, hi = flat_range(z, score, int(np.argmax(score)), tol)
    assert lo == pytest.approx(z0 - np.sqrt(a * tol), abs=0.02)
    assert hi == pytest.approx(z0 + np.sqrt(a * tol), abs=0.02)


def test_flat_range_stops_at_the_first_drop():
    # two equal maxima apart: only the run about the chosen one counts
    z = np.arange(100.0)
    score = np.where(np.abs(z - 20) < 5, 0.0, -10.0) + np.where(np.abs(z - 70) < 5, 10.0, 0.0)
    assert flat_range(z, score, 20, 1.0) == (16.0, 24.0)


def test_run_order_keeps_a_run_across_the_seam():
    sel = np.zeros(10, bool)
    sel[[8, 9, 0, 1]] = True
    assert run_order(sel).tolist() == [8, 9, 0, 1]


def test_ranges_nest_and_shrink_with_the_tolerance(sample_landmarks):
    widths = {}
    ranges = {}
    for tol in (0.1, 1.0, 4.0):
        p = LandmarkParams().with_overrides({"confidence.flat_tolerance_mm": tol})
        res = sample_landmarks("female_average", p)
        ranges[tol] = {k: res.landmarks[k].height_range for k in RANGED}
        widths[tol] = {k: r[1] - r[0] for k, r in ranges[tol].items()}
    for k in RANGED:
        assert widths[0.1][k] < widths[1.0][k] < widths[4.0][k], (k, [widths[t][k] for t in widths])
        lo, hi = ranges[1.0][k]
        assert ranges[4.0][k][0] <= lo and hi <= ranges[4.0][k][1]
        # a tenth of a millimetre pins a smooth optimum to a few sections
        assert widths[0.1][k] < 0.5 * widths[1.0][k] + 2.0, k


def test_ranges_are_in_the_json_and_bad_tolerances_are_refused(landmark_results):
    res = landmark_results["female_average"]
    d = json.loads(json.dumps(res.to_dict()))
    for k in RANGED:
        # the JSON carries the finder's range, not one rebuilt around the point
        assert d["details"][k]["height_range_canonical_mm"] == pytest.approx(list(res.landmarks[k].height_range),
                                                                              abs=1e-9)
        lo, hi = d["details"][k]["height_range_canonical_mm"]
        assert hi - lo > 1.0, k
    assert d["details"]["axilla_left"]["height_range_canonical_mm"] is None
    with pytest.raises(ParameterError):
        LandmarkParams().with_overrides({"confidence.flat_tolerance_mm": 0.0})


def test_the_region_cache_is_bounded_and_gives_the_same_regions(sample_scans):
    from landmarks.body import REGIONS_KEPT, Body

    body = Body(sample_scans["female_average"])
    first = body.region(900.0, 1200.0)
    for k in range(REGIONS_KEPT + 3):
        body.region(1000.0 + 10 * k, 1300.0)
    assert len(body._regions) == REGIONS_KEPT
    again = body.region(900.0, 1200.0)  # evicted, cut again
    assert again is not first
    assert np.array_equal(again.vertices, first.vertices) and np.array_equal(again.faces, first.faces)
    assert body.region(900.0, 1200.0) is again  # the most recent is kept
    z = first.vertices[:, 2]
    assert z.min() >= 900.0 and z.max() <= 1200.0
