"""The visual report: pictures, and the HTML page checked in headless Chromium
(loads without errors, the 3D view draws, every landmark label is there)."""

import re
import shutil
import subprocess
import sys

import numpy as np
import pytest
from PIL import Image


@pytest.fixture(scope="module")
def report(tmp_path_factory, average_path):
    out = tmp_path_factory.mktemp("report")
    p = subprocess.run([sys.executable, "-m", "scanblock.cli", "report", str(average_path), "--out", str(out)],
                       capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr
    return out


def _chromium():
    exe = shutil.which("chromium") or shutil.which("chromium-browser") or shutil.which("google-chrome")
    if exe is None:
        pytest.fail("headless Chromium is needed: tests/setup.sh installs Debian's chromium")
    return [exe, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars", "--allow-file-access-from-files"]


def test_pictures_are_written(report):
    for name in ("views.png", "closeups.png", "block.png"):
        with Image.open(report / name) as im:
            assert im.size[0] > 500 and im.size[1] > 300
            assert len(np.unique(np.asarray(im.convert("L")))) > 20  # not blank


def test_page_is_self_contained(report):
    page = (report / "report.html").read_text()
    assert not re.search(r"""(src|href)\s*=\s*["']?(https?:)?//""", page)
    assert page.count("data:image/png;base64,") == 3
    assert "<svg" in page and "test_square" in page
    assert "bust_girth" in page and "group: bmi" in page


def test_page_renders_in_chromium(report, average_path):
    import json

    from landmarks import find_landmarks
    from surfacing import prepare_scan

    url = (report / "report.html").as_uri()
    dom = subprocess.run([*_chromium(), "--virtual-time-budget=5000", "--dump-dom", url],
                         capture_output=True, text=True, timeout=120).stdout
    body = re.search(r"<body([^>]*)>", dom).group(1)
    assert 'data-rendered="ok"' in body and "data-error" not in body
    inked = int(re.search(r'data-inked="(\d+)"', body).group(1))
    assert inked > 20000  # of 900 x 760 canvas pixels: the body, its curves and points are drawn
    found = [k for k, l in find_landmarks(prepare_scan(average_path)).landmarks.items() if l.found]
    for lid in found:
        assert f'id="lm-{lid}"' in dom and f">{lid}</div>" in dom, lid
    shot = report / "shot.png"
    subprocess.run([*_chromium(), "--window-size=1000,1400", f"--screenshot={shot}", url],
                   capture_output=True, text=True, timeout=120)
    with Image.open(shot) as im:
        view = np.asarray(im.convert("L").crop((30, 450, 920, 1200)))
        assert (view < 200).sum() > 5000
    assert json.loads(re.search(r'<script type="application/json" id="scene">(.*?)</script>', dom, re.S)
                      .group(1))["landmarks"].keys() == set(found)
