"""landmarks.body_cad: the body's torso and neck surfaces fitted to the samples."""

import numpy as np
import pytest


@pytest.fixture(scope="module")
def average(landmark_results, sample_surfaces):
    return landmark_results["female_average"], sample_surfaces["female_average"]


@pytest.mark.parametrize("name", ["female_thin", "female_high_bmi"])
def test_torso_surface_p95_within_1_6_mm(sample_paths, sample_surfaces, name):
    path = next(p for p in sample_paths if p.stem == name)
    t = sample_surfaces[path.stem]["torso"]
    # p95 1.51 mm on female_thin, whose torso ends at a front neck point 11 mm below the
    # shoulder tops (the top sections cut through the shoulder slopes)
    assert t.deviation["p95_mm"] <= 1.6 and t.deviation["mean_mm"] < 0.6 and t.deviation["n"] > 1000


def test_torso_and_neck_surfaces_fit_the_scan(average):
    _, surfs = average
    t, n = surfs["torso"], surfs["neck"]
    # p95 2.08 mm: the armscye planes that cut the arms off pass through the shoulder
    # point, which on this sample lies 11 mm further out and lower with the ridge line
    # (1.09 mm with the study's fixed shoulder sections): more of the deltoid slope, where
    # the horizontal sections change fastest, stays on the torso
    assert t.deviation["mean_mm"] < 0.6 and t.deviation["p95_mm"] <= 2.2
    assert n.deviation["p95_mm"] < 1.5 and n.deviation["n"] > 200
    assert t.z_range[1] == pytest.approx(n.z_range[0], abs=1e-6)  # they meet at the front neck point
    ring_t, ring_n = t.grid(np.linspace(0, 1, 90, endpoint=False), [1.0])[0], n.grid(np.linspace(0, 1, 90, endpoint=False), [0.0])[0]
    # the same section, fitted twice (as the end of each loft: 2.3 mm apart at worst, near
    # the shoulders, where the sections change fastest with height)
    assert np.abs(ring_t - ring_n).max() < 2.5
