"""Build the shipped ``anny`` correction profile (landmarks/profiles/anny.toml).

It is the study's calibration (``scanblock calibrate``) run on the generated
test bodies against their vertex-defined anatomical reference points: the 35
clean bodies of ``examples/make_test_bodies.py`` (their scan-like variants
repeat them), reference heights under the study's definitions
(:func:`accuracy.truth_heights`).  ``benchmarks/accuracy.py --calibrate-cv``
measures the same procedure without the body under test.

    python examples/make_test_bodies.py --out /tmp/scanblock_bodies   # needs anny + torch
    python benchmarks/make_anny_profile.py --bodies /tmp/scanblock_bodies --out landmarks/profiles/anny.toml
"""

from __future__ import annotations

import argparse
import csv
import json
import sys
import tempfile
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from accuracy import truth_heights  # noqa: E402

from landmarks.results import LANDMARK_IDS  # noqa: E402
from scanblock.tuning import run_calibrate  # noqa: E402

DESCRIPTION = ("Calibrated on {n} generated anny bodies (BMI groups, neck, shoulder and upper-body postures, "
               "arms touching) against vertex-defined anatomical landmarks: for scans without reference data of "
               "their own. Synthetic bodies, not a survey: check it on your scanner's data.")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bodies", default="/tmp/scanblock_bodies")
    ap.add_argument("--out", default="landmarks/profiles/anny.toml")
    args = ap.parse_args()
    root = Path(args.bodies)
    bodies = [b for b in json.loads((root / "truth.json").read_text())["bodies"] if b["kind"] == "mesh"
              and "__" not in b["name"]]
    with tempfile.TemporaryDirectory() as tmp:
        ref = Path(tmp) / "reference.csv"
        with open(ref, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(["subject", *LANDMARK_IDS])
            for b in bodies:
                z = truth_heights({k: np.asarray(v, float) for k, v in b["landmarks_canonical_mm"].items()})
                w.writerow([Path(b["file"]).stem] + [f"{z[k]:.3f}" if k in z else "" for k in LANDMARK_IDS])
        md = run_calibrate([root / b["file"] for b in bodies], ref, args.out, name="anny",
                           description=DESCRIPTION.format(n=len(bodies)))
    print(md, end="")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
