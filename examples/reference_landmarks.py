#!/usr/bin/env python3
"""Reference ("ground-truth") positions of the upper-body landmarks on anny bodies.

scanblock's landmark stage finds the upper-body landmarks of the published
method on a scan. To test how accurate it is, this module gives, for each of
the 18 landmark points below, the vertex (or the few vertices to average) of the anny body model
that marks it. Because anny bodies of every shape and pose share one mesh
topology, the same vertex indices give a reference position on any anny body:
thin or heavy, neck forward, shoulders raised, leaning, and so on.

Indices are into anny's ``anny-noeyes-notongue`` template (13348 vertices),
the topology that ``examples/make_sample_scans.py`` builds its meshes from.
That script then cuts away the mouth and eye-socket cavities and renumbers the
remaining vertices. It keeps anny vertex ``SkinSurface.source_index[k]`` as
vertex ``k`` (sorted, so the order is kept) and adds three cap centres at the
end (12167 vertices). ``SAMPLE_INDICES`` gives the same landmarks as vertex
indices of those meshes: of ``examples/data/female_*.ply``, and of the clean
meshes that ``examples/make_test_bodies.py`` writes.

How the vertices were chosen (on the three committed samples, then checked
by rendering them). The subject's left is +X, front -Y, up +Z:

* Neck: the front and back neck points lie on the mid-sagittal line (vertices
  that the MakeHuman mirror table maps to themselves). ``front_neck`` is the
  deepest (most posterior) point of the front profile between chin and
  sternum, where the neck meets the chest. ``back_neck`` is where the back
  profile turns from the upper-back slope into the straighter neck
  (cervicale). They lie at 0.82 and 0.85 of stature, close to the mean
  suprasternale and cervicale heights of adult women in anthropometric
  surveys (about 0.82 and 0.86 of stature). ``side_neck`` is on the first edge loop of the neck above the
  shoulder flare, at mid depth of the neck, where the front view outline of
  the neck turns into the shoulder line.
* ``shoulder``: on the shoulder line in the coronal plane through the
  shoulder joint (anny bone ``upperarm01``), where the line bends down into
  the deltoid (tangent about 40 deg). It is at 0.81 of stature, and the two
  points are 356-368 mm apart on the samples (surveys of adult women: mean
  biacromial breadth about 360-365 mm). On a heavy body it stays over the bone, about 20 mm
  medial to the deltoid's bend.
* ``axilla``: the apex of the gap between arm and chest. It is the saddle of
  the underside of the armpit, found by casting rays up between arm and
  torso: the highest point across the gap and the lowest along it, front to
  back.
* ``front_axilla_fold`` / ``back_axilla_fold``: the upper end of the crease
  between arm and chest (at the front) and between arm and back (at the
  back). There, horizontal sections still show a notch a few mm deep
  between arm and torso; above it the crease fades out (checked in oblique
  views).
* ``bust``: the centroid of the 16-vertex nipple ring (the nipple cap of the
  MakeHuman mesh). The nipple points a little outward, so it lies 3-5 mm
  behind and ~20 mm lateral to the most anterior point of the breast.
* Waist: ``back_waist`` is the deepest point of the lumbar curve on the back
  mid-line. ``front_waist`` and ``side_waist`` are on the torso edge loop
  through it. On the thin and average samples that loop lies at the level of
  the smallest torso girth (within 25 mm), and its front is ~25 mm higher than
  its back. On female_high_bmi the girth hardly changes from 1010 to 1070 mm,
  and the loop (1000-1010 mm) stays at the anatomical level. ``side_waist`` is
  the mean of the loop's two most lateral vertices.

Running this file writes ``examples/data/reference_landmarks.json``, the
reference positions on the three committed sample meshes (it needs only
numpy and trimesh). With ``--check`` it also rebuilds the kept-vertex map
with anny and checks ``SAMPLE_INDICES`` against it.

Usage::

    python examples/reference_landmarks.py [--check] [--out PATH]
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

ANNY_TOPOLOGY = "anny-noeyes-notongue"
N_ANNY_VERTICES = 13348  # vertices of the anny template in that topology
N_SAMPLE_VERTICES = 12167  # 12164 kept anny vertices + 3 cavity cap centres

# id -> one-line anatomical definition, in the order the method lists them.
DEFINITIONS: dict[str, str] = {
    "back_neck": "cervicale: tip of the C7 spinous process, back of the neck base on the centre back line",
    "front_neck": "front neck point: where the neck base meets the centre front, top of the jugular notch (suprasternale)",
    "side_neck_left": "side neck point: on the neck base line where the trapezius top meets the neck, mid depth of the neck",
    "side_neck_right": "side neck point: on the neck base line where the trapezius top meets the neck, mid depth of the neck",
    "shoulder_left": "acromion / shoulder point: lateral end of the shoulder line, top of the armscye",
    "shoulder_right": "acromion / shoulder point: lateral end of the shoulder line, top of the armscye",
    "axilla_left": "armpit: lowest point of the armscye, apex of the armpit hollow between arm and chest",
    "axilla_right": "armpit: lowest point of the armscye, apex of the armpit hollow between arm and chest",
    "front_axilla_fold_left": "top of the front armpit fold, where the arm joins the chest at the front",
    "front_axilla_fold_right": "top of the front armpit fold, where the arm joins the chest at the front",
    "back_axilla_fold_left": "top of the back armpit fold, where the arm joins the back",
    "back_axilla_fold_right": "top of the back armpit fold, where the arm joins the back",
    "bust_left": "bust point: the nipple (centroid of the nipple cap)",
    "bust_right": "bust point: the nipple (centroid of the nipple cap)",
    "back_waist": "natural waist on the centre back line: deepest point of the lumbar curve",
    "front_waist": "natural waist on the centre front line, on the waist loop through the back waist point",
    "side_waist_left": "natural waist at the side: most lateral point of the waist loop",
    "side_waist_right": "natural waist at the side: most lateral point of the waist loop",
}
LANDMARK_IDS: tuple[str, ...] = tuple(DEFINITIONS)

_NIPPLE_LEFT = tuple(range(8418, 8434))
_NIPPLE_RIGHT = tuple(range(1762, 1778))  # mirror images of _NIPPLE_LEFT

# id -> anny template vertex indices (averaged). Right = MakeHuman mirror of left.
TEMPLATE_INDICES: dict[str, tuple[int, ...]] = {
    "back_neck": (858,),
    "front_neck": (1522,),
    "side_neck_left": (7463,),
    "side_neck_right": (760,),
    "shoulder_left": (8220,),
    "shoulder_right": (1558,),
    "axilla_left": (8320,),
    "axilla_right": (1664,),
    "front_axilla_fold_left": (8106,),
    "front_axilla_fold_right": (1434,),
    "back_axilla_fold_left": (10415,),
    "back_axilla_fold_right": (3765,),
    "bust_left": _NIPPLE_LEFT,
    "bust_right": _NIPPLE_RIGHT,
    "back_waist": (4029,),
    "front_waist": (4138,),
    "side_waist_left": (10753, 10754),
    "side_waist_right": (4126, 4127),
}

# The same vertices as indices of the cleaned sample meshes (12167 vertices):
# sample index = position of the anny index in SkinSurface.source_index.
SAMPLE_INDICES: dict[str, tuple[int, ...]] = {
    "back_neck": (654,),
    "front_neck": (1018,),
    "side_neck_left": (6679,),
    "side_neck_right": (556,),
    "shoulder_left": (7136,),
    "shoulder_right": (1054,),
    "axilla_left": (7236,),
    "axilla_right": (1160,),
    "front_axilla_fold_left": (7022,),
    "front_axilla_fold_right": (930,),
    "back_axilla_fold_left": (9307,),
    "back_axilla_fold_right": (3237,),
    "bust_left": tuple(range(7334, 7350)),
    "bust_right": tuple(range(1258, 1274)),
    "back_waist": (3501,),
    "front_waist": (3610,),
    "side_waist_left": (9645, 9646),
    "side_waist_right": (3598, 3599),
}

# Where the reference is less certain than a few millimetres.
CAVEATS: dict[str, str] = {
    "front_neck": "anny bodies have no jugular notch: on thin and heavy bodies the front profile runs "
                  "nearly straight for about 50 mm below the neck, and the vertex (the deepest point on "
                  "the average sample) lies in its upper part, so a hollow criterion finds a point "
                  "20-30 mm lower there",
    "front_axilla_fold": "the crease fades out gradually; its top is uncertain by about +/-10 mm in height",
    "back_axilla_fold": "the crease fades out gradually; its top is uncertain by about +/-10 mm in height",
    "axilla": "where the arm skin runs into the chest skin (female_high_bmi, arms pressed on the torso) the "
              "vertex lies under the other surface, up to ~35 mm above the visible apex of the gap",
    "shoulder": "anatomical (over the acromion); on heavy bodies it lies ~20 mm medial to the deltoid bend",
    "waist": "on flat-sided or heavy torsos the narrowest level is ill-defined (+/-20 mm); the loop "
             "stays at the anatomical level",
}


def _as_index_map(n_vertices: int, index_map) -> dict[str, tuple[int, ...]]:
    """Resolve ``index_map`` into {landmark id: vertex indices into the given vertices}."""
    if index_map is None:
        if n_vertices == N_ANNY_VERTICES:
            return TEMPLATE_INDICES
        if n_vertices == N_SAMPLE_VERTICES:
            return SAMPLE_INDICES
        raise ValueError(
            f"{n_vertices} vertices: neither an anny {ANNY_TOPOLOGY} body ({N_ANNY_VERTICES}) nor a "
            f"cleaned sample mesh ({N_SAMPLE_VERTICES}); pass index_map"
        )
    if isinstance(index_map, str):
        maps = {"anny": TEMPLATE_INDICES, "template": TEMPLATE_INDICES, "sample": SAMPLE_INDICES}
        if index_map not in maps:
            raise ValueError(f"index_map {index_map!r}: use 'anny' or 'sample'")
        return maps[index_map]
    if isinstance(index_map, dict):
        return {k: tuple(int(i) for i in np.atleast_1d(v)) for k, v in index_map.items()}
    # An array: anny template index -> row in the given vertices (-1: not present).
    m = np.asarray(index_map, dtype=np.int64)
    if m.shape != (N_ANNY_VERTICES,):
        raise ValueError(f"an index_map array must have shape ({N_ANNY_VERTICES},)")
    out = {}
    for k, idx in TEMPLATE_INDICES.items():
        rows = m[list(idx)]
        if (rows < 0).any():
            raise ValueError(f"{k}: anny vertices {np.asarray(idx)[rows < 0].tolist()} are not in the mesh")
        out[k] = tuple(int(r) for r in rows)
    return out


def landmark_indices(n_vertices: int, index_map=None) -> dict[str, tuple[int, ...]]:
    """Vertex indices of each landmark in a mesh with ``n_vertices`` vertices.

    ``index_map`` as for :func:`reference_points`.
    """
    return _as_index_map(n_vertices, index_map)


def reference_points(vertices_mm_canonical, index_map=None) -> dict[str, tuple[float, float, float]]:
    """Reference landmark positions of a (posed) anny body.

    Args:
        vertices_mm_canonical: (N, 3) vertices, in any frame; in the canonical
            frame (mm, Z up, facing -Y, left at +X) the results are too.
        index_map: how rows of ``vertices_mm_canonical`` relate to anny vertices:

            * ``None``: decided by N. 13348 rows are anny template order (the
              raw output of ``anny.Anny(topology="anny-noeyes-notongue")``).
              12167 rows are a cleaned sample mesh (``examples/data/*.ply``, the
              clean meshes of ``make_test_bodies.py``).
            * ``"anny"`` or ``"sample"``: either of these explicitly.
            * an int array of shape (13348,) mapping each anny index to a row
              (-1 where it was removed), e.g. the inverse of
              ``SkinSurface.source_index``.
            * a dict {landmark id: row indices}.

    Returns:
        {landmark id: (x, y, z)}, the mean of each landmark's vertices, for every
        id in ``LANDMARK_IDS`` that the map covers.
    """
    v = np.asarray(vertices_mm_canonical, dtype=np.float64)
    if v.ndim != 2 or v.shape[1] != 3:
        raise ValueError("vertices must have shape (N, 3)")
    idx = _as_index_map(len(v), index_map)
    out = {}
    for k in LANDMARK_IDS:
        if k in idx:
            p = v[list(idx[k])].mean(axis=0)
            out[k] = (float(p[0]), float(p[1]), float(p[2]))
    return out


def sample_index_map_from_anny():
    """Rebuild the anny -> sample-mesh vertex map the way make_sample_scans.py
    does (needs anny). Returns an int array of shape (13348,), -1 = removed."""
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    import make_sample_scans as mss

    surface = mss.SkinSurface(mss.load_model())
    remap = -np.ones(surface.n_anny_vertices, dtype=np.int64)
    remap[surface.source_index] = np.arange(len(surface.source_index))
    return remap


def check_sample_indices() -> None:
    """Raise if SAMPLE_INDICES disagrees with the map rebuilt from anny."""
    derived = _as_index_map(N_SAMPLE_VERTICES, sample_index_map_from_anny())
    bad = [k for k in LANDMARK_IDS if derived[k] != SAMPLE_INDICES[k]]
    if bad:
        raise AssertionError(f"SAMPLE_INDICES out of date for {bad}: {[derived[k] for k in bad]}")


def sample_reference(ply_path) -> dict:
    """Reference positions and vertex indices on one committed sample mesh."""
    import trimesh

    mesh = trimesh.load(ply_path, process=False)
    v = np.asarray(mesh.vertices, dtype=np.float64)
    pts = reference_points(v)
    return {
        k: {"position_mm": [round(c, 2) for c in pts[k]], "vertices": list(SAMPLE_INDICES[k])}
        for k in LANDMARK_IDS
    }


def main(argv=None) -> int:
    here = Path(__file__).resolve().parent
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, default=here / "data" / "reference_landmarks.json")
    parser.add_argument("--check", action="store_true", help="check SAMPLE_INDICES against anny")
    args = parser.parse_args(argv)
    if args.check:
        check_sample_indices()
        print("SAMPLE_INDICES agree with the map rebuilt from anny")
    samples = json.loads((here / "data" / "samples.json").read_text())["samples"]
    doc = {
        "generator": "examples/reference_landmarks.py",
        "frame": "canonical: mm, +Z up, floor z = 0, facing -Y, subject's left +X; "
                 "the frame of the PLY files (origin on the floor midway between the ankle joints)",
        "definition": (
            "Each landmark is the mean of the listed vertices of the sample mesh (vertex indices of "
            "examples/data/female_*.ply). They are fixed anny template vertices "
            f"({ANNY_TOPOLOGY}; template indices in reference_landmarks.TEMPLATE_INDICES), chosen "
            "on the three samples by profile, section and ray analysis and checked by rendering; "
            "see the module docstring. Expect a few mm of definition uncertainty, +/-10 mm for the "
            "armpit folds and the waist level."
        ),
        "definitions": DEFINITIONS,
        "caveats": CAVEATS,
        "samples": {},
    }
    for s in samples:
        doc["samples"][s["file"]] = {
            "stature_mm": s["stature_mm"],
            "bmi": s["bmi"],
            "landmarks": sample_reference(here / "data" / s["file"]),
        }
    text = json.dumps(doc, indent=1)
    # one landmark per line keeps the file small and readable
    args.out.write_text(_compact(doc) + "\n")
    print(f"wrote {args.out} ({args.out.stat().st_size} bytes; indented it would be {len(text)})")
    return 0


def _compact(doc: dict) -> str:
    """JSON with one landmark per line."""
    lines = ["{"]
    top = list(doc.items())
    for i, (k, v) in enumerate(top):
        end = "," if i < len(top) - 1 else ""
        if k != "samples":
            if isinstance(v, dict):
                lines.append(f"  {json.dumps(k)}: {{")
                items = list(v.items())
                for j, (kk, vv) in enumerate(items):
                    lines.append(f"    {json.dumps(kk)}: {json.dumps(vv)}" + ("," if j < len(items) - 1 else ""))
                lines.append("  }" + end)
            else:
                lines.append(f"  {json.dumps(k)}: {json.dumps(v)}{end}")
            continue
        lines.append('  "samples": {')
        names = list(v)
        for j, name in enumerate(names):
            s = v[name]
            lines.append(f"    {json.dumps(name)}: {{")
            lines.append(f'      "stature_mm": {json.dumps(s["stature_mm"])}, "bmi": {json.dumps(s["bmi"])},')
            lines.append('      "landmarks": {')
            lms = list(s["landmarks"].items())
            for m, (lk, lv) in enumerate(lms):
                lines.append(f"        {json.dumps(lk)}: {json.dumps(lv)}" + ("," if m < len(lms) - 1 else ""))
            lines.append("      }")
            lines.append("    }" + ("," if j < len(names) - 1 else ""))
        lines.append("  }" + end)
    lines.append("}")
    return "\n".join(lines)


if __name__ == "__main__":
    sys.exit(main())
