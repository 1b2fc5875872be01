"""Plausibility of a result: each landmark and the body as a whole checked.

Each landmark gets a status (``ok``, ``warning`` with reasons, ``missing`` with
its reason) from checks that do not depend on how it was found:

* anatomical order of heights (side neck over shoulder over axilla over bust
  over waist over crotch, back neck over front neck);
* its own side of the body, and left-right symmetry of height;
* agreement with the body's proportions (height as a fraction of stature);
* distance to the scan's surface, and the share of surface missing around it
  (a scanner hole under the point).

The body as a whole: the main chain back neck > shoulders > axillae > waist >
crotch must hold, or the scan is no standing person
(:class:`surfacing.NotAPersonError`); arms raised far from the body give a
body warning.  A tilted body is the scan's own warning
(:func:`surfacing.sole_tilt_deg`).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from surfacing import NotAPersonError, Scan
from surfacing.frame import face_cross

from .params import CheckParams
from .results import Landmark

#: Landmark families (ID without _left/_right) whose fraction-of-stature range
#: is the CheckParams field ``<family>_fraction``.
FAMILIES = {
    "back_neck": "back_neck", "front_neck": "front_neck", "side_neck": "side_neck", "shoulder": "shoulder",
    "axilla": "axilla", "front_axilla_fold": "axilla_fold", "back_axilla_fold": "axilla_fold",
    "front_mid_axilla": "mid_axilla", "back_mid_axilla": "mid_axilla", "scapular": "mid_axilla",
    "back_protrusion": "back_protrusion", "bust": "bust", "back_waist": "waist", "front_waist": "waist",
    "side_waist": "waist",
}
#: Bilateral families held to ``symmetry_max_mm``; the others to ``derived_symmetry_max_mm``.
PRIMARY = ("side_neck", "shoulder", "axilla", "bust", "side_waist")
#: (upper, lower) pairs of the same side, or of the midline: upper lies above lower.
ORDER = (
    ("back_neck", "front_neck"), ("side_neck_{s}", "shoulder_{s}"), ("shoulder_{s}", "axilla_{s}"),
    ("axilla_{s}", "bust_{s}"), ("bust_{s}", "side_waist_{s}"), ("bust_{s}", "back_waist"),
)


def family(lid: str) -> str:
    """A landmark ID without its side."""
    return lid.rsplit("_", 1)[0] if lid.endswith(("_left", "_right")) else lid


def check_landmarks(scan: Scan, lm: dict[str, Landmark], p: CheckParams,
                    inside: frozenset[str] = frozenset()) -> dict[str, Landmark]:
    """The landmarks with the warnings of every failed check added.

    Args:
        scan: the canonical scan they were found on.
        lm: ``{id: Landmark}``.
        p: the checks' thresholds.
        inside: IDs of points that lie inside the body by definition (the
            armpit's crease): no surface checks.

    Returns:
        A new dict; a landmark that passes every check is returned as it was.
    """
    extra: dict[str, list[str]] = {k: [] for k in lm}
    z = {k: l.position[2] for k, l in lm.items() if l.found}
    stature = scan.stature
    for k, h in z.items():
        lo, hi = getattr(p, f"{FAMILIES[family(k)]}_fraction")
        if not lo * stature <= h <= hi * stature:
            extra[k].append(f"at {h / stature:.3f} of stature, outside the {lo:g}-{hi:g} of adult bodies")
    pairs = dict.fromkeys((up.format(s=s), down.format(s=s)) for up, down in ORDER for s in ("left", "right"))
    for a, b in pairs:  # each pair once (the midline ones come out the same for both sides)
        if a in z and b in z and z[a] < z[b] - p.order_slack_mm:
            extra[a].append(f"lies {z[b] - z[a]:.0f} mm below {b}")
            extra[b].append(f"lies {z[b] - z[a]:.0f} mm above {a}")
    if "back_waist" in z and z["back_waist"] < scan.crotch_height:
        extra["back_waist"].append("lies below the crotch")
    for k, l in lm.items():
        if l.found and k.endswith(("_left", "_right")):
            lateral = l.position[0] if k.endswith("_left") else -l.position[0]
            if lateral <= 0:
                extra[k].append(f"lies on the other half of the body ({abs(lateral):.0f} mm across the midline)")
    for f in {family(k) for k in lm if k.endswith("_left")}:
        a, b = f"{f}_left", f"{f}_right"
        if a in z and b in z:
            limit = p.symmetry_max_mm if f in PRIMARY else p.derived_symmetry_max_mm
            if abs(z[a] - z[b]) > limit:
                for k in (a, b):
                    extra[k].append(f"left and right lie {abs(z[a] - z[b]):.0f} mm apart in height (over {limit:g})")
    on_surface = [k for k in z if k not in inside]
    if on_surface and scan.faces is not None:
        pts = np.array([lm[k].position for k in on_surface])
        dist, missing = surface_near(scan, pts, p.surface_radius_mm)
        for k, d, m in zip(on_surface, dist, missing):
            if d > p.surface_max_mm:
                extra[k].append(f"lies {d:.0f} mm off the scan's surface" if np.isfinite(d)
                                else f"no scan surface within {p.surface_radius_mm:g} mm")
            elif m > p.max_missing_fraction:
                extra[k].append(f"{100 * m:.0f} % of the surface within {p.surface_radius_mm:g} mm is missing "
                                "(a hole in the scan)")
    return {k: (replace(l, warnings=l.warnings + tuple(extra[k])) if extra[k] else l) for k, l in lm.items()}


def surface_near(scan: Scan, points: np.ndarray, radius: float) -> tuple[np.ndarray, np.ndarray]:
    """Distance from each point to the scan's surface, and the share of the
    surface missing within ``radius`` of it.

    The share missing is ``1 - A / (pi r^2)`` (at least 0), ``A`` the area of
    the faces whose centroids lie within ``radius`` of the surface point
    nearest the point: a smooth surface without holes has ``A`` near
    ``pi r^2`` or more.

    Args:
        scan: a canonical scan with faces.
        points: (n, 3) float canonical points, mm.
        radius: the neighbourhood's radius, mm.

    Returns:
        (dist, missing): (n,) float each; dist is inf where no face centroid
        lies within ``radius`` (then missing is 1).
    """
    from trimesh.triangles import closest_point

    v, f = scan.vertices, scan.faces
    fz = v[f[:, 0], 2]
    order = np.argsort(fz, kind="stable")
    fz_sorted = fz[order]
    area = 0.5 * np.linalg.norm(face_cross(v, f) if scan.face_cross is None else scan.face_cross, axis=1)
    dist = np.full(len(points), np.inf)
    missing = np.ones(len(points))
    for i, q in enumerate(np.asarray(points, dtype=float)):
        lo, hi = np.searchsorted(fz_sorted, [q[2] - 2 * radius, q[2] + 2 * radius])
        idx = order[lo:hi]
        if not len(idx):
            continue
        tri = v[f[idx]]
        centre = tri.mean(axis=1)
        near = np.linalg.norm(centre - q, axis=1) < radius
        if not near.any():
            continue
        cp = closest_point(tri[near], np.repeat(q[None], int(near.sum()), axis=0))
        d = np.linalg.norm(cp - q, axis=1)
        j = int(np.argmin(d))
        dist[i] = d[j]
        s = cp[j]
        within = np.linalg.norm(centre - s, axis=1) < radius
        missing[i] = max(0.0, 1.0 - float(area[idx][within].sum()) / (np.pi * radius**2))
    return dist, missing


def arm_abduction_deg(scan: Scan, shoulder: np.ndarray, side: str, margin_mm: float) -> float | None:
    """Angle of the arm from hanging straight down, degrees: the direction from
    the shoulder point to the farthest vertex lateral of it by ``margin_mm``
    (the fingertips); None when nothing lies out there."""
    v = scan.vertices
    sgn = 1.0 if side == "left" else -1.0
    out = v[sgn * (v[:, 0] - shoulder[0]) > margin_mm]
    if not len(out):
        return None
    d = out - shoulder
    tip = d[int(np.argmax(np.einsum("ij,ij->i", d, d)))]
    return float(np.degrees(np.arctan2(abs(tip[0]), -tip[2])))


def check_body(scan: Scan, lm: dict[str, Landmark], p: CheckParams) -> tuple[str, ...]:
    """The body-level checks: warnings, or NotAPersonError when the main chain
    of heights is out of order (back neck > shoulders > axillae > back waist >
    crotch, each pair where both are found)."""
    def mean_z(*ids):
        zs = [lm[k].position[2] for k in ids if k in lm and lm[k].found]
        return float(np.mean(zs)) if zs else None

    chain = [("back neck", mean_z("back_neck")), ("shoulders", mean_z("shoulder_left", "shoulder_right")),
             ("axillae", mean_z("axilla_left", "axilla_right")), ("waist", mean_z("back_waist")),
             ("crotch", scan.crotch_height)]
    known = [(n, h) for n, h in chain if h is not None]
    for (n1, h1), (n2, h2) in zip(known, known[1:]):
        if h1 <= h2:
            raise NotAPersonError(f"not a standing person, or a scan too broken to measure: the {n1} "
                                  f"({h1:.0f} mm) lie no higher than the {n2} ({h2:.0f} mm)")
    warnings = []
    for side in ("left", "right"):
        sh = lm.get(f"shoulder_{side}")
        if sh is None or not sh.found:
            continue
        a = arm_abduction_deg(scan, np.asarray(sh.position), side, p.arm_lateral_mm)
        if a is not None and a > p.max_arm_abduction_deg:
            warnings.append(f"the {side} arm is raised {a:.0f} deg from the body (over {p.max_arm_abduction_deg:g}): "
                            "the axilla, armscye and shoulder points follow the raised arm")
    return tuple(warnings)
