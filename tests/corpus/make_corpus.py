"""The corpus of bad and awkward scans, each with the outcome it must have.

Two kinds of case:

* made from the bundled average sample by geometry (:func:`build`): holes,
  outliers, a platform, two people, a seated pose, tilts, inverted normals,
  non-manifold edges...  The suite builds them afresh in a temporary folder
  (``tests/test_corpus.py``); nothing of them is committed.
* generated bodies made with the ``anny`` body model (:func:`make_anny_bodies`):
  a T-pose, a man, a child and a 12-year-old.  ``tests/setup.sh`` installs
  anny (the ``bodies`` extra) and the suite makes them afresh; no body is
  committed.

Run ``python tests/corpus/make_corpus.py --out DIR`` to write every case into
DIR (to look at them; ``--no-anny`` leaves the generated bodies out).

Each case's outcome (:data:`CASES`):

* ``same``: every landmark found, each within ``tol_mm`` of the clean
  sample's, no warning;
* ``warn``: the command succeeds, its status is "warning", and the given
  words are in the scan's, the body's or a landmark's warnings or missing
  reasons, each prefixed with its landmark's ID (a doubtful result is never
  silent);
* ``error``: exit 2 with one line naming the given error words, and no output
  file written;
* ``found``: the command succeeds with every landmark found (a body unlike
  the samples: the comparison with them means nothing).
"""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
SAMPLE = ROOT / "examples" / "data" / "female_average.ply"


@dataclass(frozen=True)
class Case:
    """One input and the outcome it must have."""

    name: str
    outcome: str  # "same" | "warn" | "error" | "found"
    words: str = ""  # in the warning or the error message
    tol_mm: float = 0.0  # "same": the largest landmark move allowed
    args: tuple[str, ...] = ()  # extra command-line arguments
    anny: bool = False  # a generated body (make_anny_bodies)


CASES = (
    Case("inverted_normals", "same", tol_mm=6.0),
    # every point within 2 mm but the right back protrusion (a shallow prominence), 16 mm
    Case("faces_5pc_removed", "same", tol_mm=20.0),
    Case("faces_15pc_removed", "warn", "holes left open"),
    Case("non_manifold_fin", "warn", "too sparse to mesh again"),
    Case("platform_box_60mm", "same", tol_mm=0.5),
    Case("platform_disc_40mm", "same", tol_mm=0.5),
    Case("dense_cloud", "same", tol_mm=12.0),
    Case("dense_cloud_5pc_outliers", "same", tol_mm=12.0),
    Case("sparse_cloud", "error", "too sparse to mesh whole"),
    Case("two_people", "error", "mm wide"),  # "not a standing person: 1625 mm tall but 1180 mm wide"
    Case("seated", "error", "seated?"),
    Case("tilted_10deg", "warn", "soles lie"),
    Case("upside_down_told_up", "error", "upside down", args=("--up", "+z")),
    Case("hole_at_the_front_neck", "warn", "front_neck"),
    Case("vertical_plane", "error", "no solid to measure"),
    Case("t_pose", "warn", "arm is raised", anny=True),
    Case("male", "found", anny=True),
    Case("child", "error", "no adult stature", anny=True),
    Case("age_12", "found", anny=True),
)


def _load(path: Path):
    import trimesh

    m = trimesh.load(path, process=False)
    return np.asarray(m.vertices, dtype=float), np.asarray(m.faces)


def _mesh(path: Path, v, f) -> Path:
    import trimesh

    trimesh.Trimesh(v, f, process=False).export(path, file_type="ply", encoding="binary")
    return path


def _cloud(path: Path, points) -> Path:
    import trimesh

    trimesh.PointCloud(points).export(path, file_type="ply", encoding="binary")
    return path


def _rot_x(deg: float) -> np.ndarray:
    a = np.radians(deg)
    return np.array([[1, 0, 0], [0, np.cos(a), -np.sin(a)], [0, np.sin(a), np.cos(a)]])


def _seated(v: np.ndarray) -> np.ndarray:
    """The sample sitting (without a chair): thighs turned forward about the
    hips, shins hanging from the knees."""
    hip, knee = 0.52 * v[:, 2].max(), 0.28 * v[:, 2].max()
    out = v.copy()
    thigh = (v[:, 2] < hip) & (v[:, 2] >= knee)
    shin = v[:, 2] < knee
    pivot = np.array([0.0, 0.0, hip])
    out[thigh] = (v[thigh] - pivot) @ _rot_x(-90.0).T + pivot  # the knee comes forward (-y)
    out[shin] = v[shin] + [0.0, -(hip - knee), hip - knee]
    return out


def build(out: Path, sample: Path = SAMPLE, anny: bool = True) -> dict[str, Path]:
    """Write every case into ``out`` (the generated bodies too unless ``anny``
    is False): ``{case name: file}``."""
    import trimesh

    out.mkdir(parents=True, exist_ok=True)
    v, f = _load(sample)
    rng = np.random.default_rng(7)
    files: dict[str, Path] = {}
    files["inverted_normals"] = _mesh(out / "inverted_normals.ply", v, f[:, ::-1])
    files["faces_5pc_removed"] = _mesh(out / "faces_5pc_removed.ply", v, f[rng.random(len(f)) > 0.05])
    f15 = f[rng.random(len(f)) > 0.15]
    files["faces_15pc_removed"] = _mesh(out / "faces_15pc_removed.ply", v, f15)
    files["faces_15pc_removed_lenient"] = files["faces_15pc_removed"]
    a, b, p = f[0, 0], f[0, 1], len(v)
    files["non_manifold_fin"] = _mesh(out / "non_manifold_fin.ply", np.vstack([v, v[f[0]].mean(axis=0) + [0, 0, 5]]),
                                      np.vstack([f, [[a, b, p], [b, a, p]]]))
    box = trimesh.creation.box(extents=[900.0, 900.0, 60.0])
    box.apply_translation([0.0, -40.0, 30.0])
    files["platform_box_60mm"] = _mesh(out / "platform_box_60mm.ply", np.vstack([v + [0, 0, 60], box.vertices]),
                                       np.vstack([f, box.faces + len(v)]))
    disc = trimesh.creation.cylinder(radius=500.0, height=40.0, sections=64)
    disc.apply_translation([0.0, -40.0, 20.0])
    files["platform_disc_40mm"] = _mesh(out / "platform_disc_40mm.ply", np.vstack([v + [0, 0, 40], disc.vertices]),
                                        np.vstack([f, disc.faces + len(v)]))
    m = trimesh.Trimesh(v, f, process=False)
    dense = trimesh.sample.sample_surface_even(m, 60000, seed=1)[0]
    files["dense_cloud"] = _cloud(out / "dense_cloud.ply", dense)
    junk = rng.uniform(dense.min(axis=0) - 300.0, dense.max(axis=0) + 300.0, (3000, 3))
    files["dense_cloud_5pc_outliers"] = _cloud(out / "dense_cloud_5pc_outliers.ply", np.vstack([dense, junk]))
    files["sparse_cloud"] = _cloud(out / "sparse_cloud.ply", v)
    files["two_people"] = _mesh(out / "two_people.ply", np.vstack([v, v + [900.0, 0, 0]]), np.vstack([f, f + len(v)]))
    files["seated"] = _mesh(out / "seated.ply", _seated(v), f)
    files["tilted_10deg"] = _mesh(out / "tilted_10deg.ply", v @ _rot_x(10.0).T, f)
    files["upside_down_told_up"] = _mesh(out / "upside_down_told_up.ply", v * [1, -1, -1], f)
    # a scanner hole where the chin hides the front of the neck (0.818 of stature on this body)
    z0 = 0.818 * v[:, 2].max()
    strip = v[(np.abs(v[:, 0]) < 15.0) & (np.abs(v[:, 2] - z0) < 10.0)]
    neck = np.array([0.0, strip[:, 1].min(), z0])
    files["hole_at_the_front_neck"] = _mesh(out / "hole_at_the_front_neck.ply", v,
                                            f[np.linalg.norm(m.triangles_center - neck, axis=1) > 50.0])
    plane = trimesh.creation.box(extents=[600.0, 0.0, 1650.0])
    plane.apply_translation([0.0, 0.0, 825.0])
    files["vertical_plane"] = _mesh(out / "vertical_plane.ply", plane.vertices, plane.faces)
    if anny:
        files.update(make_anny_bodies(out))
    return files


def make_anny_bodies(out: Path) -> dict[str, Path]:
    """Generate the bodies of the ``anny`` cases into ``out``, in the samples'
    topology: ``{case name: file}``."""
    sys.path.insert(0, str(ROOT / "examples"))
    import torch

    import make_sample_scans as mss
    import make_test_bodies as mtb

    torch.set_grad_enabled(False)
    model = mss.load_model()
    maker = mtb.Maker(model)
    samples = json.loads((ROOT / "examples" / "data" / "samples.json").read_text())["samples"]
    # anny's age: 0 = 1 year, 1/3 = 11 years, 2/3 = 25 years (make_sample_scans.ANNY_AGE_30)
    specs = {
        "t_pose": ({}, mtb.BodySpec("t_pose", "normal", arm_abduction_deg=85.0)),
        "male": ({"gender": 0.0}, mtb.BodySpec("male", "normal")),
        "child": ({"age": 0.24}, mtb.BodySpec("child", "normal")),
        "age_12": ({"age": 0.36}, mtb.BodySpec("age_12", "normal")),
    }
    out.mkdir(parents=True, exist_ok=True)
    files = {}
    for name, (ph, spec) in specs.items():
        body = maker.build({**samples[1]["phenotypes"], **ph}, mss.SAMPLES[1], spec)
        files[name] = _mesh(out / f"{name}.ply", np.asarray(body.vertices, dtype=np.float32), body.faces)
    return files


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", type=Path, required=True, help="write the cases here")
    ap.add_argument("--no-anny", action="store_true", help="leave out the bodies made with anny")
    args = ap.parse_args(argv)
    for name, path in build(args.out, anny=not args.no_anny).items():
        print(f"{name}: {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
