#!/usr/bin/env python3
"""Generate small sample "body scans" of adult women with the anny body model.

The meshes are synthetic stand-ins for booth scans, used to try out and test
scanblock. Three women, about 30 years old and 1600 mm tall, in the usual
scanning posture (upright, looking forward, arms held 18-30 degrees away from
the torso so that they clear it below the armpits and the hands clear the
hips, feet apart):

* ``female_thin.ply``      BMI ~17.5
* ``female_average.ply``   BMI ~22
* ``female_high_bmi.ply``  BMI ~29.5

plus ``samples.json`` listing how each one was made and what it measures.

Body mass is estimated as mesh volume x 1010 kg/m^3 and stature as the height
of the top of the head above the floor. For each sample the script searches
anny's ``height`` phenotype for the target stature and its ``weight``
phenotype for the target BMI (bisection, so the output is the same on every
run), rounds both to 4 decimals and builds the mesh from the rounded values.

Output frame: binary little-endian PLY triangle mesh in millimetres, +Z up,
floor at z = 0 (the lowest vertex is exactly at 0), the subject faces -Y
(face, toes and bust point to -Y) and the subject's left side is at +X. The
origin lies on the floor midway between the ankle joints. Only the outer skin
is kept: anny's eyeballs and tongue are left out, the mouth and eye-socket
cavities are cut away and their openings capped, and only the largest
connected component is kept. The result is a closed (watertight) surface.

anny (https://github.com/naver/anny, Apache-2.0) is built on the CC0
MakeHuman assets. The first time it runs it builds its model data (about a
minute and a half on a CPU) and caches it in ``~/.cache/anny``. After that a
run takes a few seconds.

Usage::

    python examples/make_sample_scans.py [--out examples/data]
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

DENSITY_KG_M3 = 1010.0  # whole-body density used to turn volume into mass
TARGET_STATURE_M = 1.600
AGE_YEARS = 30.0

# anny's age phenotype keeps MakeHuman's anchors: 0 = 1 year, 1/3 = 11 years,
# 2/3 = 25 years, 1 = 90 years, interpolated linearly in between.
ANNY_AGE_30 = round(2.0 / 3.0 + (AGE_YEARS - 25.0) / (90.0 - 25.0) / 3.0, 4)

# Bone groups of anny's default 104-bone "anny" rig, used to check the gaps
# between the arms and the body.
ARM_BONE_PREFIXES = ("upperarm", "lowerarm", "wrist", "finger", "metacarpal")
HAND_BONE_PREFIXES = ("wrist", "finger", "metacarpal")


@dataclass(frozen=True)
class Sample:
    """One body to generate."""

    filename: str
    target_bmi: float
    # Fixed phenotypes. height and weight are fitted.
    phenotypes: dict = field(default_factory=dict)
    arm_abduction_deg: float = 20.0  # angle of the upper arm from vertical, frontal plane
    elbow_flex_deg: float = 8.0  # forearm bent forward from the upper-arm line
    ankle_half_width_m: float = 0.10  # |x| of each ankle joint (feet slightly apart)


COMMON_PHENOTYPES = {
    "gender": 1.0,  # 1 = female
    "age": ANNY_AGE_30,
    "proportions": 0.5,
    "cupsize": 0.5,
    "firmness": 0.5,
    # Equal mix of anny's three ethnic shape targets (its default).
    "african": 0.5,
    "asian": 0.5,
    "caucasian": 0.5,
}

SAMPLES = [
    Sample(
        "female_thin.ply",
        target_bmi=17.5,
        phenotypes={**COMMON_PHENOTYPES, "muscle": 0.5},
        arm_abduction_deg=18.0,
        ankle_half_width_m=0.10,
    ),
    # At average muscle tone anny needs weight ~0.95 for BMI 22. A slightly
    # lower muscle tone keeps the weight phenotype away from its limit.
    Sample(
        "female_average.ply",
        target_bmi=22.0,
        phenotypes={**COMMON_PHENOTYPES, "muscle": 0.4},
        arm_abduction_deg=22.0,
        ankle_half_width_m=0.10,
    ),
    # With muscle >= 0.2 the weight phenotype tops out below BMI 29. A low
    # muscle tone lets the maximum-weight target add body fat. At 25 degrees
    # this body's upper arms touch the sides of its chest, and with the feet
    # closer than ~34 cm its inner thighs run into each other, so it stands
    # with its arms at 30 degrees and its feet wider apart.
    Sample(
        "female_high_bmi.ply",
        target_bmi=29.5,
        phenotypes={**COMMON_PHENOTYPES, "muscle": 0.1},
        arm_abduction_deg=30.0,
        ankle_half_width_m=0.17,
    ),
]


# --------------------------------------------------------------------------
# anny model and posing
# --------------------------------------------------------------------------


def load_model():
    """Load anny's full-body model with all phenotypes exposed.

    The ``anny-noeyes-notongue`` topology leaves out the separate eyeball and
    tongue meshes. Plain torch linear blend skinning ("lbs") is used so that
    NVIDIA Warp is not needed.
    """
    import anny

    return anny.Anny(
        phenotypes="all",
        topology="anny-noeyes-notongue",
        skinning_method="lbs",
        pose_parameterization="local-ref",
    )


def _rotation_between(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Smallest rotation matrix that takes direction ``a`` to direction ``b``."""
    a = a / np.linalg.norm(a)
    b = b / np.linalg.norm(b)
    axis = np.cross(a, b)
    s, c = np.linalg.norm(axis), float(a @ b)
    if s < 1e-12:
        return np.eye(3)
    k = np.array(
        [[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]]
    )
    return np.eye(3) + k + k @ k * ((1.0 - c) / s**2)


def scan_pose(model, phenotypes: dict, sample: Sample):
    """Pose parameters (1, n_bones, 4, 4) for the scanning posture.

    anny's reference pose (identity pose parameters) is an A-pose: arms about
    45 degrees from the body with the forearms bent forward, and the feet about
    35 cm apart. Here the pose parameters use anny's "local-ref"
    parameterization: each bone's delta rotation is given in world axes, and
    a bone's world rotation relative to its reference pose is its parent's
    times its own delta (G_c = G_parent @ D_c). We choose the world rotations
    G we want and convert them to deltas:

    * ``upperarm01.L/R``: turn the shoulder-to-elbow line so that it hangs
      ``arm_abduction_deg`` from vertical in the frontal (XZ) plane.
    * ``lowerarm01.L/R``: straighten the elbow to within ``elbow_flex_deg``
      (forearm tilted slightly forward, towards -Y).
    * ``upperleg01.L/R``: swing each leg about the hip so that the ankle joint
      sits at x = +/- ``ankle_half_width_m``.
    * ``foot.L/R``: undo the leg rotation so that the soles stay flat and the
      toes keep pointing forward.

    The joint positions come from the posed bone heads of this body, so the
    posture is the same whatever the phenotype.
    """
    head = bone_heads(model, phenotypes)
    return world_to_deltas(model, limb_rotations(head, sample))


def bone_heads(model, phenotypes: dict):
    """A function giving the reference-pose head position of a named bone."""
    import torch

    with torch.no_grad():
        reference = model(phenotype_kwargs=phenotypes)
    heads = reference["bone_poses"][0, :, :3, 3].double().cpu().numpy()
    labels = list(model.bone_labels)
    return lambda name: heads[labels.index(name)]


def limb_rotations(head, sample: Sample, arm_abduction_deg: float | None = None) -> dict:
    """World rotations of the arm, leg and foot bones for the scanning posture
    (``arm_abduction_deg`` overrides the sample's)."""
    wanted = {}
    abduction_deg = sample.arm_abduction_deg if arm_abduction_deg is None else arm_abduction_deg
    for sign, side in ((1.0, "L"), (-1.0, "R")):  # L is the subject's left, at +X
        shoulder = head(f"upperarm01.{side}")
        elbow = head(f"lowerarm01.{side}")
        wrist = head(f"wrist.{side}")
        abduction = np.radians(abduction_deg)
        upper_dir = np.array([sign * np.sin(abduction), 0.0, -np.cos(abduction)])
        r_upper = _rotation_between(elbow - shoulder, upper_dir)
        flex = np.radians(sample.elbow_flex_deg)
        fore_dir = np.cos(flex) * upper_dir + np.sin(flex) * np.array([0.0, -1.0, 0.0])
        r_fore = _rotation_between(r_upper @ (wrist - elbow), fore_dir)
        wanted[f"upperarm01.{side}"] = r_upper
        wanted[f"lowerarm01.{side}"] = r_fore @ r_upper

        hip = head(f"upperleg01.{side}")
        ankle = head(f"foot.{side}")
        ankle_target = np.array([sign * sample.ankle_half_width_m, ankle[1], ankle[2]])
        wanted[f"upperleg01.{side}"] = _rotation_between(ankle - hip, ankle_target - hip)
        wanted[f"foot.{side}"] = np.eye(3)
    return wanted


def world_to_deltas(model, wanted: dict):
    """local-ref pose parameters from chosen world rotations: D = G_parent^T G;
    bones without a choice inherit their parent's G."""
    import torch

    labels = list(model.bone_labels)
    world = [np.eye(3)] * len(labels)
    deltas = np.tile(np.eye(4), (len(labels), 1, 1))
    for i, name in enumerate(labels):  # parents come before their children
        parent = world[model.bone_parents[i]] if i > 0 else np.eye(3)
        world[i] = wanted.get(name, parent)
        deltas[i, :3, :3] = parent.T @ world[i]
    return torch.as_tensor(deltas, dtype=model.dtype)[None]


# --------------------------------------------------------------------------
# Mesh clean-up and measurements
# --------------------------------------------------------------------------


def cavity_face_mask(model) -> np.ndarray:
    """Faces of the mouth and eye-socket cavities (True = internal surface).

    anny ships, in ``data/template_mesh_internal_cavities.pth``, the MakeHuman
    base-mesh vertices that line those cavities. The file is not part of
    anny's public API. If it is missing, nothing is removed.
    """
    import torch
    import anny

    faces = model.faces.cpu().numpy()
    path = Path(anny.__file__).parent / "data" / "template_mesh_internal_cavities.pth"
    if not path.exists():
        print(f"warning: {path} not found, internal cavities are kept", file=sys.stderr)
        return np.zeros(len(faces), dtype=bool)
    cavity = torch.load(path, weights_only=False)["vertex_indices"]
    base_index = model.base_mesh_vertex_indices.cpu().numpy()
    vertex_in_cavity = np.isin(base_index, np.asarray(cavity))
    return vertex_in_cavity[faces].all(axis=1)


def boundary_loops(faces: np.ndarray) -> list[list[int]]:
    """Boundary loops of a consistently wound triangle mesh, each in the
    direction the faces traverse it."""
    half_edges = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    present = {tuple(e) for e in half_edges.tolist()}
    boundary = [(a, b) for a, b in half_edges.tolist() if (b, a) not in present]
    next_vertex = dict(boundary)
    if len(next_vertex) != len(boundary):
        raise ValueError("the boundary is not a set of simple loops")
    loops, visited = [], set()
    for start in sorted(next_vertex):
        if start in visited:
            continue
        loop = [start]
        while next_vertex[loop[-1]] != start:
            loop.append(next_vertex[loop[-1]])
        visited.update(loop)
        loops.append(loop)
    return loops


class SkinSurface:
    """The cleaned-up topology of the output mesh, worked out once per model.

    * the mouth and eye-socket cavity faces are removed;
    * each opening left behind (two eyes, the mouth) is capped with a fan of
      triangles around a new vertex at the centroid of its boundary loop;
    * only the largest connected component is kept (the body; with this
      topology there is only one).

    ``apply`` then maps posed anny vertices (metres) to output vertices.
    """

    def __init__(self, model):
        import trimesh

        faces = model.faces.cpu().numpy().astype(np.int64)
        self.n_anny_vertices = int(model.template_vertices.shape[0])
        keep = ~cavity_face_mask(model)
        self.removed_cavity_faces = int((~keep).sum())

        # Largest connected component of the remaining faces.
        kept = faces[keep]
        labels = trimesh.graph.connected_component_labels(
            trimesh.graph.face_adjacency(kept), len(kept)
        )
        self.components = int(labels.max() + 1)
        kept = kept[labels == np.bincount(labels).argmax()]

        self.source_index = np.unique(kept)  # output vertex -> anny vertex
        remap = -np.ones(self.n_anny_vertices, dtype=np.int64)
        remap[self.source_index] = np.arange(len(self.source_index))
        kept = remap[kept]
        self.loops = boundary_loops(kept)
        n = len(self.source_index)
        caps = []
        for i, loop in enumerate(self.loops):
            # The faces traverse the loop edge (a, b); its cap traverses (b, a).
            caps.append([[b, a, n + i] for a, b in zip(loop, loop[1:] + loop[:1])])
        self.faces = np.concatenate([kept] + [np.array(c) for c in caps]).astype(np.int64)
        self.n_vertices = n + len(self.loops)

    def apply(self, anny_vertices: np.ndarray) -> np.ndarray:
        v = anny_vertices[self.source_index]
        centres = np.array([v[loop].mean(axis=0) for loop in self.loops]).reshape(-1, 3)
        return np.concatenate([v, centres])


def to_scan_frame(vertices_m: np.ndarray, ankle_mid_m: np.ndarray) -> np.ndarray:
    """Metres -> millimetres, origin on the floor midway between the ankles.

    anny already uses +Z up, the body facing -Y and its left side at +X, so
    only a scale and a translation are needed. Returns float32 vertices (as
    written to the PLY) whose lowest z is exactly 0. Coordinates are rounded
    to 1 micrometre first, so that the files do not change with round-off
    noise (e.g. from the number of CPU threads torch uses).
    """
    v = (vertices_m - np.array([ankle_mid_m[0], ankle_mid_m[1], 0.0])) * 1000.0
    v[:, 2] -= v[:, 2].min()
    return (np.round(v, 3) + 0.0).astype(np.float32)  # + 0.0 turns -0.0 into 0.0


def mesh_volume(vertices: np.ndarray, faces: np.ndarray) -> float:
    """Enclosed volume of a closed, outward-wound triangle mesh (divergence theorem)."""
    v = vertices.astype(np.float64)
    a, b, c = v[faces[:, 0]], v[faces[:, 1]], v[faces[:, 2]]
    return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0)


def body_measures(stature_mm: float, volume_mm3: float) -> dict:
    """Volume (L), mass (kg) and BMI from stature (mm) and volume (mm^3)."""
    mass_kg = volume_mm3 * 1e-9 * DENSITY_KG_M3
    return {
        "stature_mm": stature_mm,
        "volume_l": volume_mm3 * 1e-6,
        "mass_kg": mass_kg,
        "bmi": mass_kg / (stature_mm / 1000.0) ** 2,
    }


def arm_clearances(model, vertices: np.ndarray, source_index: np.ndarray,
                   shoulder_z_mm: float) -> dict:
    """Smallest gaps (mm) between the arms and the rest of the body.

    Vertices are sorted by the bone that weighs most in their skinning:

    * ``arm_torso_below_axilla_mm``: from any arm vertex lower than 12 cm below
      the shoulder joint to the trunk and legs (all non-arm vertices);
    * ``hand_body_mm``: from any hand vertex to the trunk and legs.
    """
    from scipy.spatial import cKDTree

    weights = model.vertex_bone_weights.cpu().numpy()
    bones = model.vertex_bone_indices.cpu().numpy()
    main_bone = bones[np.arange(len(bones)), weights.argmax(axis=1)]
    name = [model.bone_labels[b] for b in main_bone]
    is_arm = np.array([n.startswith(ARM_BONE_PREFIXES) for n in name])
    is_hand = np.array([n.startswith(HAND_BONE_PREFIXES) for n in name])

    v = np.asarray(vertices, dtype=np.float64)
    valid = np.zeros(len(v), dtype=bool)
    valid[: len(source_index)] = True  # the cap centres come last
    arm = np.zeros(len(v), dtype=bool)
    hand = np.zeros(len(v), dtype=bool)
    arm[: len(source_index)] = is_arm[source_index]
    hand[: len(source_index)] = is_hand[source_index]
    tree = cKDTree(v[valid & ~arm])
    low_arm = arm & (v[:, 2] < shoulder_z_mm - 120.0)
    return {
        "arm_torso_below_axilla_mm": float(tree.query(v[low_arm])[0].min()),
        "hand_body_mm": float(tree.query(v[hand])[0].min()),
    }


# --------------------------------------------------------------------------
# Building and fitting
# --------------------------------------------------------------------------


@dataclass
class Body:
    vertices: np.ndarray  # (N, 3) float32, output frame (mm)
    faces: np.ndarray  # (M, 3) int64
    measures: dict
    shoulder_z_mm: float


class BodyMaker:
    """Build the posed, cleaned output mesh for a set of phenotypes."""

    def __init__(self, model):
        self.model = model
        self.surface = SkinSurface(model)
        self.labels = list(model.bone_labels)

    def build(self, phenotypes: dict, sample: Sample) -> Body:
        import torch

        with torch.no_grad():
            pose = scan_pose(self.model, phenotypes, sample)
            out = self.model(pose_parameters=pose, phenotype_kwargs=phenotypes)
        anny_vertices = out["vertices"][0].double().cpu().numpy()
        heads = out["bone_poses"][0, :, :3, 3].double().cpu().numpy()
        ankle_mid = 0.5 * (heads[self.labels.index("foot.L")] + heads[self.labels.index("foot.R")])
        vertices_m = self.surface.apply(anny_vertices)
        floor_m = vertices_m[:, 2].min()
        vertices = to_scan_frame(vertices_m, ankle_mid)
        stature_mm = float(vertices[:, 2].max() - vertices[:, 2].min())
        measures = body_measures(stature_mm, mesh_volume(vertices, self.surface.faces))
        shoulder_z_mm = float((heads[self.labels.index("upperarm01.L")][2] - floor_m) * 1000.0)
        return Body(vertices, self.surface.faces, measures, shoulder_z_mm)


def _bisect(f, target: float, lo: float, hi: float, iterations: int) -> float:
    """Solve f(x) = target on [lo, hi] for an increasing function f."""
    f_lo, f_hi = f(lo), f(hi)
    if not f_lo <= target <= f_hi:
        raise ValueError(f"target {target:.3f} outside [{f_lo:.3f}, {f_hi:.3f}] on [{lo}, {hi}]")
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        if f(mid) < target:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def fit_height_and_weight(maker: BodyMaker, sample: Sample, rounds: int = 3) -> dict:
    """The sample's phenotypes with ``height`` fitted to the target stature and
    ``weight`` to the target BMI, both rounded to 4 decimals.

    Stature depends almost only on ``height``, and BMI on both, so the two
    one-dimensional searches are alternated a few times.
    """
    ph = {**sample.phenotypes, "height": 0.5, "weight": 0.5}
    for _ in range(rounds):
        ph["height"] = _bisect(
            lambda h: maker.build({**ph, "height": h}, sample).measures["stature_mm"],
            TARGET_STATURE_M * 1000.0, 0.0, 1.0, iterations=16,
        )
        ph["weight"] = _bisect(
            lambda w: maker.build({**ph, "weight": w}, sample).measures["bmi"],
            sample.target_bmi, 0.0, 1.0, iterations=16,
        )
    ph["height"] = round(ph["height"], 4)
    ph["weight"] = round(ph["weight"], 4)
    return ph


# --------------------------------------------------------------------------
# Main
# --------------------------------------------------------------------------


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument(
        "--out",
        type=Path,
        default=Path(__file__).resolve().parent / "data",
        help="output folder (default: examples/data next to this script)",
    )
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)

    import anny
    import torch
    import trimesh

    torch.set_grad_enabled(False)
    t0 = time.perf_counter()
    model = load_model()
    t_model = time.perf_counter() - t0
    print(f"anny {anny.__version__}: model loaded in {t_model:.1f} s "
          f"({model.template_vertices.shape[0]} vertices, {len(model.bone_labels)} bones)")
    maker = BodyMaker(model)

    records = []
    for sample in SAMPLES:
        t1 = time.perf_counter()
        ph = fit_height_and_weight(maker, sample)
        body = maker.build(ph, sample)
        meas = body.measures
        gaps = arm_clearances(model, body.vertices, maker.surface.source_index, body.shoulder_z_mm)
        mesh = trimesh.Trimesh(body.vertices, body.faces, process=False)
        if not np.isclose(mesh.volume, meas["volume_l"] * 1e6, rtol=1e-6):
            raise RuntimeError("trimesh volume disagrees with the fitted volume")

        path = args.out / sample.filename
        mesh.export(path, file_type="ply", encoding="binary")
        written = trimesh.load(path, process=False)
        assert len(written.vertices) == len(mesh.vertices)
        assert len(written.faces) == len(mesh.faces)
        assert float(written.vertices[:, 2].min()) == 0.0

        record = {
            "file": sample.filename,
            "description": f"synthetic adult woman, ~{AGE_YEARS:.0f} years, "
                           f"target BMI {sample.target_bmi}",
            "phenotypes": {k: float(v) for k, v in ph.items()},
            "fitted_phenotypes": ["height", "weight"],
            "pose": {
                "arm_abduction_deg": sample.arm_abduction_deg,
                "elbow_flex_deg": sample.elbow_flex_deg,
                "ankle_joint_separation_mm": round(2000.0 * sample.ankle_half_width_m, 1),
                "posed_bones": ["upperarm01.L/R", "lowerarm01.L/R", "upperleg01.L/R", "foot.L/R"],
            },
            "stature_mm": round(meas["stature_mm"], 1),
            "volume_l": round(meas["volume_l"], 3),
            "mass_kg": round(meas["mass_kg"], 2),
            "bmi": round(meas["bmi"], 2),
            "vertices": int(len(mesh.vertices)),
            "faces": int(len(mesh.faces)),
            "watertight": "yes" if mesh.is_watertight else "no",
            "file_bytes": path.stat().st_size,
            "min_gap_arm_to_body_below_axilla_mm": round(gaps["arm_torso_below_axilla_mm"], 1),
            "min_gap_hand_to_body_mm": round(gaps["hand_body_mm"], 1),
            "made_with": "anny (Apache-2.0), built on CC0 MakeHuman assets",
        }
        records.append(record)
        print(
            f"{sample.filename:20s} height={ph['height']:.4f} weight={ph['weight']:.4f} "
            f"muscle={ph['muscle']:.2f} | stature {meas['stature_mm']:.1f} mm, "
            f"volume {meas['volume_l']:.2f} L, mass {meas['mass_kg']:.2f} kg, "
            f"BMI {meas['bmi']:.2f} | {len(mesh.vertices)} v, {len(mesh.faces)} f, "
            f"watertight={mesh.is_watertight}, {path.stat().st_size / 1e6:.2f} MB | "
            f"gaps: arm {gaps['arm_torso_below_axilla_mm']:.0f} mm, "
            f"hand {gaps['hand_body_mm']:.0f} mm | {time.perf_counter() - t1:.1f} s"
        )
        for key, minimum in (("arm_torso_below_axilla_mm", 5.0), ("hand_body_mm", 30.0)):
            if gaps[key] < minimum:
                print(f"warning: {sample.filename}: {key} = {gaps[key]:.1f} mm < {minimum} mm",
                      file=sys.stderr)

    summary = {
        "generator": "examples/make_sample_scans.py",
        "source": (
            f"Made with anny {anny.__version__} (https://github.com/naver/anny, Apache-2.0), "
            "a parametric human body model built on the CC0 MakeHuman assets. "
            "Synthetic bodies, not scans of real people."
        ),
        "anny_model": {
            "constructor": "anny.Anny(phenotypes='all', topology='anny-noeyes-notongue', "
                           "skinning_method='lbs', pose_parameterization='local-ref')",
            "age_phenotype": f"{ANNY_AGE_30} = {AGE_YEARS:.0f} years "
                             "(MakeHuman anchors: 0 = 1 y, 1/3 = 11 y, 2/3 = 25 y, 1 = 90 y)",
        },
        "frame": {
            "units": "mm",
            "up": "+Z",
            "floor": "z = 0 (lowest vertex)",
            "facing": "-Y",
            "subject_left": "+X",
            "origin": "on the floor midway between the ankle joints",
            "format": "binary little-endian PLY, float32 vertices, triangles",
        },
        "measurement": {
            "stature": "max z - min z of the mesh",
            "mass": f"mesh volume (trimesh) x {DENSITY_KG_M3:.0f} kg/m^3",
            "bmi": "mass_kg / (stature_m ** 2)",
        },
        "cleanup_details": {
            "cavity_faces_removed": maker.surface.removed_cavity_faces,
            "holes_capped": len(maker.surface.loops),
            "connected_components": maker.surface.components,
        },
        "cleanup": (
            "anny's eyeballs and tongue are not generated; the mouth and eye-socket cavity "
            "surfaces are cut away and each opening capped with a triangle fan around "
            "its centroid; only the largest connected component is kept."
        ),
        "samples": records,
    }
    (args.out / "samples.json").write_text(json.dumps(summary, indent=2) + "\n")
    print(f"wrote {len(records)} meshes and samples.json to {args.out} "
          f"in {time.perf_counter() - t0:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
