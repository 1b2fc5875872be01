"""The corpus of bad and awkward inputs (tests/corpus/make_corpus.py): each
case has its outcome, with no traceback, no silent wrong answer and no file
left behind."""

import json

import numpy as np
import pytest

from corpus.make_corpus import CASES, build
from scanblock.cli import main


@pytest.fixture(scope="session")
def corpus(tmp_path_factory):
    """``{case name: scan file}``, every case (the anny bodies too) built once per session."""
    return build(tmp_path_factory.mktemp("corpus"))


@pytest.fixture(scope="session")
def clean(landmark_results):
    """The average sample's canonical landmarks."""
    return {k: np.asarray(l.position) for k, l in landmark_results["female_average"].landmarks.items()}


def _warnings(r: dict) -> list[str]:
    """Every warning and missing reason of a landmarks JSON, a landmark's prefixed with its ID."""
    return (r["warnings"] + r["body_warnings"] + [f"{k}: {w}" for k, d in r["details"].items() for w in d["warnings"]]
            + [f"{k}: {why}" for k, why in r["missing"].items()])


@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_each_case_has_its_outcome(case, corpus, clean, tmp_path, capsys):
    out = tmp_path / "landmarks.json"
    rc = main(["landmarks", str(corpus[case.name]), "--json", str(out), *case.args])
    err = capsys.readouterr().err
    assert "Traceback" not in err
    if case.outcome == "error":
        lines = err.strip().splitlines()
        assert rc == 2 and len(lines) == 1 and lines[0].startswith("scanblock: error: "), err
        assert case.words in lines[0], lines[0]
        assert list(tmp_path.iterdir()) == []  # nothing written, not even a temporary file
        return
    assert rc == 0, err
    r = json.loads(out.read_text())
    if case.outcome == "warn":
        assert any(case.words in w for w in _warnings(r)), _warnings(r)
        assert r["status"] == "warning"
        return
    assert not r["missing"], r["missing"]
    if case.outcome == "same":
        assert r["status"] == "ok", _warnings(r)
        moved = {k: float(np.linalg.norm(np.asarray(p) - clean[k])) for k, p in r["landmarks_canonical_mm"].items()}
        worst = max(moved, key=moved.get)
        assert moved[worst] <= case.tol_mm, (worst, moved[worst])


def test_the_corpus_has_the_cases_the_issue_names():
    names = {c.name for c in CASES}
    for wanted in ("t_pose", "seated", "child", "male", "two_people", "platform_box_60mm", "non_manifold_fin",
                   "inverted_normals", "dense_cloud_5pc_outliers", "faces_15pc_removed", "faces_5pc_removed",
                   "hole_at_the_front_neck",
                   "upside_down_told_up", "vertical_plane", "tilted_10deg"):
        assert wanted in names


def test_strict_makes_a_body_warning_an_error_with_nothing_written(corpus, tmp_path, capsys):
    out = tmp_path / "landmarks.json"
    assert main(["landmarks", str(corpus["t_pose"]), "--json", str(out), "--strict"]) == 2
    err = capsys.readouterr().err
    assert "--strict: body: the left arm is raised" in err and not out.exists()
