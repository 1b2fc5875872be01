"""landmarks.paramfile: the configuration ``scanblock defaults`` prints reads back
as the defaults, and an edited value is read."""

import subprocess
import sys

from landmarks import LandmarkParams


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "scanblock", *map(str, args)],
                          capture_output=True, text=True, timeout=600)


def test_default_configuration_round_trips(tmp_path):
    r = _cli("defaults")
    assert r.returncode == 0 and "[neck]" in r.stdout and "contour_angle_deg = 35.0" in r.stdout
    assert "girth_deviation = 0.09" in r.stdout and "fold_threshold_mm = 0.8" in r.stdout
    cfg = tmp_path / "d.toml"
    cfg.write_text(r.stdout)
    assert LandmarkParams.from_toml(cfg) == LandmarkParams()
    cfg.write_text(r.stdout.replace("tilt_step_deg = 1.0", "tilt_step_deg = 2.0"))
    assert LandmarkParams.from_toml(cfg).neck.tilt_step_deg == 2.0
