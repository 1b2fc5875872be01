import sys
from pathlib import Path

import pytest

HERE = Path(__file__).parent
sys.path.insert(0, str(HERE))

DATA = HERE.parent / "examples" / "data"
SAMPLES = ["female_thin.ply", "female_average.ply", "female_high_bmi.ply"]


@pytest.fixture(scope="session")
def sample_paths():
    paths = [DATA / s for s in SAMPLES]
    for p in paths:
        assert p.exists(), f"bundled sample scan missing: {p}"
    return paths


@pytest.fixture(scope="session")
def average_path(sample_paths):
    return sample_paths[1]
