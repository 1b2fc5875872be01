"""Regenerate the measurement fixtures of the pattern tests.

Runs ``scanblock measure`` on the three bundled sample scans (synthetic
bodies) and writes ``tests/data/measurements_<sample>.json`` beside this
script: ``{"source": <scan path>, "measurements": {id: value}}``, value in mm
(degrees for angles) or null when not measured.

Usage (from anywhere)::

    python tests/data/make_measurements.py
"""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
SAMPLES = ("female_thin", "female_average", "female_high_bmi")


def measurements(sample: str) -> dict[str, object]:
    """The fixture of one sample: its source and ``{id: value}``.

    Args:
        sample: the sample's name, e.g. "female_average".

    Returns:
        ``{"source": "examples/data/<sample>.ply", "measurements": {id: value}}``.
    """
    source = f"examples/data/{sample}.ply"
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "measurements.json"
        subprocess.run([sys.executable, "-m", "scanblock.cli", "measure", source, "--json", str(out)],
                       cwd=ROOT, check=True, stdout=subprocess.DEVNULL)
        data = json.loads(out.read_text())
    return {"source": data["source"], "measurements": {k: m["value"] for k, m in data["measurements"].items()}}


def main() -> None:
    """Write the three fixtures."""
    for sample in SAMPLES:
        path = HERE / f"measurements_{sample}.json"
        path.write_text(json.dumps(measurements(sample), indent=1) + "\n")
        print(path.relative_to(ROOT))


if __name__ == "__main__":
    main()
