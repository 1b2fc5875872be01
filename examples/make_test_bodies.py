#!/usr/bin/env python3
"""Generate a benchmark set of scan-like anny bodies with reference landmarks.

The bodies are for testing how accurately scanblock finds the 15 upper-body
landmarks. They are written OUTSIDE the repository (default
``/tmp/scanblock_bodies``), with a ``truth.json`` that gives for each file:

* the reference position of every landmark of ``reference_landmarks.py``, in
  canonical mm and in the frame of the written file;
* how the body was made (phenotypes, posture) and the shape groups it was
  built to fall into (``groups``, e.g. ``"neck": "forward"``);
* the shape factors of the study computed from the reference points
  (``factors``) and the groups that the study's cut-offs give for them
  (``groups_by_study_criteria``);
* for scan-like variants, the corruption applied (point sampling, noise,
  holes, units, up axis, yaw and offset) and the exact transform from
  canonical mm to the file.

The canonical frame is that of the committed samples: millimetres, +Z up,
floor at z = 0, facing -Y, the subject's left at +X, origin on the floor
midway between the ankle joints. scanblock's own canonical origin is the
torso-band centroid, so compare after mapping through its
``frame.scan_to_canonical``, or compare in the file frame.

Bodies (clean, watertight meshes in the sample topology, mm, Z up). The bases
are the three committed samples (``examples/data/samples.json``):

* BMI: ``thin`` (~17.5), ``normal`` (~22), ``obese`` (~29.5);
* neck forward / backward (``neck01``/``neck02`` flexed or extended, head
  kept level);
* shoulders raised / sloped (``clavicle.L/R`` elevated or depressed);
* upper body leaning forward / backward (``spine03..01`` bent about X);
* arms touching the torso (smaller abduction);
* statures 1500 and 1750 mm (``height`` fitted), cup sizes 0.1 and 0.9;
* two combined postures;
* more bodies in the posture groups (with the variants, at least five scans
  and four bodies in each).

Scan-like variants of some of them: a surface point cloud (trimesh sampling),
0.5-1.5 mm Gaussian vertex noise, holes where a booth scanner cannot see
(under the arms, between the legs, top of the head), metres instead of mm,
Y up instead of Z up, yaw of up to +/-10 deg, and an offset origin.

35 clean bodies and 15 variants, 50 files (~23 MB). Deterministic (fixed
seeds; the clean ``thin``/``normal``/``obese`` files are byte-identical to the
committed samples). Takes 15-20 s on 2 CPU cores once anny's model data
is cached.

Usage::

    python examples/make_test_bodies.py [--out DIR] [--only NAME ...]
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import make_sample_scans as mss  # noqa: E402  (the committed samples' generator)
import reference_landmarks as rl  # noqa: E402

# The study's group cut-offs (landmarks/params.py ShapeParams defaults).
STUDY_CRITERIA = {
    "bmi": (18.5, 25.0, ("thin", "normal", "obese")),  # < thin, >= obese
    "neck": (0.70, 0.89, ("forward", "normal", "backward")),  # <= forward, >= backward
    "shoulder": (21.5, 26.0, ("raised", "normal", "sloped")),
    "upper_body": (9.5, 13.6, ("forward", "normal", "backward")),
}


@dataclass(frozen=True)
class BodySpec:
    """One clean body: a committed sample's phenotypes plus changes and a posture."""

    name: str
    base: str  # "thin" | "normal" | "obese": which committed sample to start from
    phenotypes: dict = field(default_factory=dict)  # overrides of the base phenotypes
    stature_mm: float | None = None  # fit the height phenotype to this stature
    arm_abduction_deg: float | None = None  # None: the base sample's
    neck_flex_deg: float = 0.0  # + flexed forward, - extended backward (neck01 + neck02)
    clavicle_elev_deg: float = 0.0  # + shoulders raised, - sloped (both clavicles)
    lean_deg: float = 0.0  # + upper body leaning forward, - backward (spine03..01)
    groups: dict = field(default_factory=dict)  # shape groups changed by construction

    @property
    def all_groups(self) -> dict:
        """Every shape group: the upright posture's (N), the base's BMI group, the changes."""
        return {**N, "bmi": self.base, **self.groups}


@dataclass(frozen=True)
class Variant:
    """A scan-like copy of a clean body."""

    name: str
    body: str
    points: int = 0  # > 0: write a point cloud of this many surface samples
    noise_mm: float = 0.0  # Gaussian vertex (or point) noise, sigma per axis
    holes: bool = False  # delete faces a booth scanner cannot see
    units: str = "mm"  # "mm" | "m"
    up: str = "+Z"  # "+Z" | "+Y"
    yaw_deg: float = 0.0  # rotation about the up axis (subject turned left for +)
    offset_mm: tuple = (0.0, 0.0, 0.0)  # added after the rotation, canonical axes, mm


BASES = {"thin": 0, "normal": 1, "obese": 2}  # index in make_sample_scans.SAMPLES

# Shape groups of the upright scanning posture of the samples (BodySpec.all_groups).
N = {"neck": "normal", "shoulder": "normal", "upper_body": "normal", "arms": "apart",
     "stature": "medium", "cup": "medium"}

BODIES = [
    BodySpec("thin", "thin"),
    BodySpec("normal", "normal"),
    BodySpec("obese", "obese"),
    BodySpec("normal_neck_forward", "normal", neck_flex_deg=22.0, groups={"neck": "forward"}),
    BodySpec("normal_neck_backward", "normal", neck_flex_deg=-15.0, groups={"neck": "backward"}),
    BodySpec("thin_neck_forward", "thin", neck_flex_deg=22.0, groups={"neck": "forward"}),
    BodySpec("obese_neck_forward", "obese", neck_flex_deg=18.0, groups={"neck": "forward"}),
    BodySpec("normal_shoulders_raised", "normal", clavicle_elev_deg=10.0, groups={"shoulder": "raised"}),
    BodySpec("normal_shoulders_sloped", "normal", clavicle_elev_deg=-8.0, groups={"shoulder": "sloped"}),
    BodySpec("thin_shoulders_sloped", "thin", clavicle_elev_deg=-8.0, groups={"shoulder": "sloped"}),
    BodySpec("obese_shoulders_raised", "obese", clavicle_elev_deg=10.0, groups={"shoulder": "raised"}),
    BodySpec("normal_lean_forward", "normal", lean_deg=8.0, groups={"upper_body": "forward"}),
    BodySpec("normal_lean_backward", "normal", lean_deg=-8.0, groups={"upper_body": "backward"}),
    BodySpec("thin_lean_forward", "thin", lean_deg=8.0, groups={"upper_body": "forward"}),
    BodySpec("obese_lean_backward", "obese", lean_deg=-7.0, groups={"upper_body": "backward"}),
    BodySpec("normal_arms_touching", "normal", arm_abduction_deg=9.0, groups={"arms": "touching"}),
    BodySpec("obese_arms_touching", "obese", arm_abduction_deg=20.0, groups={"arms": "touching"}),
    BodySpec("normal_short", "normal", stature_mm=1500.0, groups={"stature": "short"}),
    BodySpec("normal_tall", "normal", stature_mm=1750.0, groups={"stature": "tall"}),
    BodySpec("normal_cup_small", "normal", phenotypes={"cupsize": 0.1}, groups={"cup": "small"}),
    BodySpec("normal_cup_large", "normal", phenotypes={"cupsize": 0.9}, groups={"cup": "large"}),
    BodySpec("thin_stooped", "thin", neck_flex_deg=18.0, clavicle_elev_deg=-7.0, lean_deg=7.0,
             groups={"neck": "forward", "shoulder": "sloped",
                     "upper_body": "forward"}),
    BodySpec("obese_tall_erect", "obese", stature_mm=1700.0, neck_flex_deg=-12.0,
             clavicle_elev_deg=8.0, lean_deg=-6.0, phenotypes={"cupsize": 0.8},
             groups={"neck": "backward", "shoulder": "raised",
                     "upper_body": "backward", "stature": "tall", "cup": "large"}),
    # more bodies in the posture groups: each has at least four bodies (five scans)
    BodySpec("thin_neck_backward", "thin", neck_flex_deg=-15.0, groups={"neck": "backward"}),
    BodySpec("obese_neck_backward", "obese", neck_flex_deg=-12.0, groups={"neck": "backward"}),
    BodySpec("normal_neck_backward_mild", "normal", neck_flex_deg=-9.0, groups={"neck": "backward"}),
    BodySpec("thin_shoulders_raised", "thin", clavicle_elev_deg=10.0, groups={"shoulder": "raised"}),
    BodySpec("normal_shoulders_raised_mild", "normal", clavicle_elev_deg=6.0, groups={"shoulder": "raised"}),
    BodySpec("obese_shoulders_sloped", "obese", clavicle_elev_deg=-8.0, groups={"shoulder": "sloped"}),
    BodySpec("normal_shoulders_sloped_mild", "normal", clavicle_elev_deg=-5.0, groups={"shoulder": "sloped"}),
    BodySpec("obese_lean_forward", "obese", lean_deg=7.0, groups={"upper_body": "forward"}),
    BodySpec("thin_lean_backward", "thin", lean_deg=-8.0, groups={"upper_body": "backward"}),
    BodySpec("normal_lean_backward_mild", "normal", lean_deg=-5.0, groups={"upper_body": "backward"}),
    BodySpec("thin_arms_touching", "thin", arm_abduction_deg=9.0, groups={"arms": "touching"}),
    BodySpec("normal_arms_touching_mild", "normal", arm_abduction_deg=12.0, groups={"arms": "touching"}),
]

VARIANTS = [
    Variant("normal__points", "normal", points=60000),
    Variant("normal__points_noise1.0", "normal", points=40000, noise_mm=1.0),
    Variant("normal__noise0.5", "normal", noise_mm=0.5),
    Variant("normal__noise1.5", "normal", noise_mm=1.5),
    Variant("normal__holes", "normal", holes=True),
    Variant("normal__m", "normal", units="m"),
    Variant("normal__yup", "normal", up="+Y"),
    Variant("normal__yaw+10_offset", "normal", yaw_deg=10.0, offset_mm=(180.0, -90.0, 40.0)),
    Variant("normal__yaw-10_holes_noise1.0", "normal", yaw_deg=-10.0, holes=True, noise_mm=1.0),
    Variant("thin__holes_noise1.0", "thin", holes=True, noise_mm=1.0),
    Variant("obese__holes", "obese", holes=True),
    Variant("obese__points_m_yup", "obese", points=60000, noise_mm=0.5, units="m", up="+Y"),
    Variant("normal_neck_forward__yaw-7_noise1.0", "normal_neck_forward", yaw_deg=-7.0, noise_mm=1.0),
    Variant("normal_lean_forward__points_yaw+5", "normal_lean_forward", points=50000, yaw_deg=5.0),
    Variant("obese_arms_touching__holes_m", "obese_arms_touching", holes=True, units="m"),
]


# --------------------------------------------------------------------------
# Posing
# --------------------------------------------------------------------------


def _rot_x(deg: float) -> np.ndarray:
    """Rotation about +X; positive tips whatever is above the joint forward (-Y)."""
    a = np.radians(deg)
    c, s = np.cos(a), np.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def _rot_y(deg: float) -> np.ndarray:
    a = np.radians(deg)
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def _rot_z(deg: float) -> np.ndarray:
    a = np.radians(deg)
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def pose_parameters(model, phenotypes: dict, sample: "mss.Sample", spec: BodySpec):
    """Pose parameters (1, n_bones, 4, 4): the samples' scanning posture plus
    the spec's neck, clavicle and spine rotations.

    Same "local-ref" scheme as ``make_sample_scans.scan_pose``: choose the
    world rotation G of some bones (relative to the reference pose) and turn
    them into deltas D = G_parent^T G. Bones without a choice inherit their
    parent's G. The arms and legs get the same world rotations as in the
    samples, so the arms still hang ``arm_abduction_deg`` from vertical
    whatever the trunk does. The head keeps G = identity, so the face stays
    level and looks forward.
    """
    head = mss.bone_heads(model, phenotypes)
    wanted = {}
    # Trunk: lean spread over three spine bones, neck flexion over two neck bones.
    g = np.eye(3)
    for bone in ("spine03", "spine02", "spine01"):
        g = g @ _rot_x(spec.lean_deg / 3.0)
        wanted[bone] = g
    spine01 = g
    for bone in ("neck01", "neck02"):
        g = g @ _rot_x(spec.neck_flex_deg / 2.0)
        wanted[bone] = g
    wanted["head"] = np.eye(3)
    # Clavicles: positive elevation turns the lateral end up (about -Y for the left).
    wanted["clavicle.L"] = spine01 @ _rot_y(-spec.clavicle_elev_deg)
    wanted["clavicle.R"] = spine01 @ _rot_y(spec.clavicle_elev_deg)
    wanted.update(mss.limb_rotations(head, sample, spec.arm_abduction_deg))
    return mss.world_to_deltas(model, wanted)


class Maker:
    """Build clean posed bodies in the sample topology and canonical frame."""

    def __init__(self, model):
        self.model = model
        self.surface = mss.SkinSurface(model)
        self.labels = list(model.bone_labels)

    def build(self, phenotypes: dict, sample, spec: BodySpec) -> mss.Body:
        import torch

        with torch.no_grad():
            pose = pose_parameters(self.model, phenotypes, sample, spec)
            out = self.model(pose_parameters=pose, phenotype_kwargs=phenotypes)
        v_anny = out["vertices"][0].double().cpu().numpy()
        heads = out["bone_poses"][0, :, :3, 3].double().cpu().numpy()
        ankle_mid = 0.5 * (heads[self.labels.index("foot.L")] + heads[self.labels.index("foot.R")])
        v_m = self.surface.apply(v_anny)
        floor_m = v_m[:, 2].min()
        v = mss.to_scan_frame(v_m, ankle_mid)
        stature = float(v[:, 2].max() - v[:, 2].min())
        measures = mss.body_measures(stature, mss.mesh_volume(v, self.surface.faces))
        shoulder_z = float((heads[self.labels.index("upperarm01.L")][2] - floor_m) * 1000.0)
        return mss.Body(v, self.surface.faces, measures, shoulder_z)


def fit_stature(maker: Maker, ph: dict, sample, spec: BodySpec) -> dict:
    """``ph`` with ``height`` bisected to the spec's stature (4 decimals)."""
    h = mss._bisect(lambda x: maker.build({**ph, "height": x}, sample, spec).measures["stature_mm"],
                    spec.stature_mm, 0.0, 1.0, iterations=16)
    return {**ph, "height": round(h, 4)}


# --------------------------------------------------------------------------
# Shape factors from the reference points
# --------------------------------------------------------------------------


def back_protrusions(v: np.ndarray, ref: dict) -> dict:
    """Auxiliary: most posterior skin point of each half of the upper back,
    between 60 mm below the axilla and the shoulder point, medial to the
    axilla (not one of the reference landmarks; used for the upper-body slope)."""
    out = {}
    for side, sign in (("left", 1.0), ("right", -1.0)):
        ax, sh = np.asarray(ref[f"axilla_{side}"]), np.asarray(ref[f"shoulder_{side}"])
        x = sign * v[:, 0]
        sel = (x > 15.0) & (x < 0.8 * abs(ax[0])) & (v[:, 2] > ax[2] - 60.0) & (v[:, 2] < sh[2])
        i = np.flatnonzero(sel)[np.argmax(v[sel, 1])]
        out[f"back_protrusion_{side}"] = v[i].astype(float)
    return out


def centre_back_length(mesh, bn: np.ndarray, bw: np.ndarray) -> float | None:
    """Back neck to back waist along the mid-sagittal section of the back (mm)."""
    sec = mesh.section(plane_origin=[0.0, 0.0, 0.0], plane_normal=[1.0, 0.0, 0.0])
    if sec is None:
        return None
    loop = max(sec.discrete, key=len)
    i, j = (int(np.argmin(np.linalg.norm(loop - p, axis=1))) for p in (bn, bw))
    i, j = min(i, j), max(i, j)
    a = loop[i:j + 1]
    b = np.concatenate([loop[j:], loop[1:i + 1]])  # discrete loops repeat their first point
    arc = a if a[:, 1].mean() > b[:, 1].mean() else b
    return float(np.linalg.norm(np.diff(arc, axis=0), axis=1).sum())


def shape_factors(mesh, ref: dict, bmi: float) -> tuple[dict, dict, dict]:
    """Factors as in landmarks/shape.py, from the reference points."""
    fn, bn, bw = (np.asarray(ref[k]) for k in ("front_neck", "back_neck", "back_waist"))
    ang = float(np.degrees(np.arctan2(bn[2] - fn[2], bn[1] - fn[1])))
    cbl = centre_back_length(mesh, bn, bw)
    sl = [float(np.degrees(np.arctan2(ref[f"side_neck_{s}"][2] - ref[f"shoulder_{s}"][2],
                                      abs(ref[f"shoulder_{s}"][0] - ref[f"side_neck_{s}"][0]))))
          for s in ("left", "right")]
    bp = back_protrusions(np.asarray(mesh.vertices), ref)
    ub = [float(np.degrees(np.arctan2(bp[f"back_protrusion_{s}"][1] - bw[1],
                                      bp[f"back_protrusion_{s}"][2] - bw[2]))) for s in ("left", "right")]
    factors = {
        "bmi": round(bmi, 2),
        "neck_angle_deg": round(ang, 2),
        "centre_back_length_mm": None if cbl is None else round(cbl, 1),
        "neck_slope": None if not cbl else round(ang / (cbl / 10.0), 3),
        "shoulder_slope_deg": round(float(np.mean(sl)), 2),
        "upper_body_slope_deg": round(float(np.mean(ub)), 2),
    }
    values = {"bmi": bmi, "neck": factors["neck_slope"], "shoulder": factors["shoulder_slope_deg"],
              "upper_body": factors["upper_body_slope_deg"]}
    groups = {}
    for k, (lo, hi, names) in STUDY_CRITERIA.items():
        x = values[k]
        if x is None:
            groups[k] = None
        elif (x < lo) if k == "bmi" else (x <= lo):
            groups[k] = names[0]
        else:
            groups[k] = names[2] if x >= hi else names[1]
    return factors, groups, {k: [round(float(c), 2) for c in p] for k, p in bp.items()}


def arm_penetration_mm(model, maker: "Maker", body: "mss.Body") -> float:
    """Deepest arm vertex (lower than 12 cm below the shoulder joint) inside
    the trunk surface, mm (0: the arms are clear of the trunk)."""
    import trimesh

    w = model.vertex_bone_weights.cpu().numpy()
    b = model.vertex_bone_indices.cpu().numpy()
    main_bone = b[np.arange(len(b)), w.argmax(axis=1)]
    is_arm = np.array([model.bone_labels[i].startswith(mss.ARM_BONE_PREFIXES) for i in main_bone])
    is_arm = np.concatenate([is_arm[maker.surface.source_index], np.zeros(len(maker.surface.loops), bool)])
    v = np.asarray(body.vertices, dtype=np.float64)
    f = body.faces
    trunk = trimesh.Trimesh(v, f[~is_arm[f].any(axis=1)], process=False)
    q = v[is_arm & (v[:, 2] < body.shoulder_z_mm - 120.0)]
    cp, d, tri = trimesh.proximity.closest_point(trunk, q)
    signed = d * np.sign(((q - cp) * trunk.face_normals[tri]).sum(axis=1))
    return float(max(0.0, -signed.min()))


# --------------------------------------------------------------------------
# Scan-like corruption
# --------------------------------------------------------------------------


def hole_face_mask(v: np.ndarray, f: np.ndarray, ref: dict) -> np.ndarray:
    """Faces a booth scanner would not see: under the arms, between the legs,
    on top of the head (True = delete)."""
    import trimesh

    c = v[f].mean(axis=1)
    nrm = np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])
    nrm /= np.linalg.norm(nrm, axis=1, keepdims=True) + 1e-12
    top = v[:, 2].max()
    hole = c[:, 2] > top - 22.0  # top of the head
    for side in ("left", "right"):
        ax = np.asarray(ref[f"axilla_{side}"])
        hole |= np.linalg.norm(c - ax, axis=1) < 32.0  # armpit
        # the narrow gap between the arm and the chest below it
        below = (c[:, 2] < ax[2]) & (c[:, 2] > ax[2] - 110.0)
        hole |= below & (np.linalg.norm(c[:, :2] - ax[:2], axis=1) < 22.0)
    # crotch: the lowest point of the mid-sagittal section (the legs are apart),
    # and the inner thighs where they are less than ~60 mm apart
    sec = trimesh.Trimesh(v, f, process=False).section(plane_origin=[0.0, 0.0, 0.0], plane_normal=[1.0, 0.0, 0.0])
    loop = max(sec.discrete, key=len)
    crotch = loop[np.argmin(loop[:, 2])]
    hole |= np.linalg.norm(c - crotch, axis=1) < 40.0
    inner = (np.abs(c[:, 0]) < 30.0) & (c[:, 2] < crotch[2]) & (c[:, 2] > crotch[2] - 200.0)
    hole |= inner & (-np.sign(c[:, 0]) * nrm[:, 0] > 0.5)
    return hole


def file_transform(var: Variant) -> np.ndarray:
    """4x4 matrix taking canonical mm to the file's frame and units."""
    m = np.eye(4)
    m[:3, :3] = _rot_z(var.yaw_deg)
    m[:3, 3] = var.offset_mm
    if var.up == "+Y":  # x' = x, y' = z (up), z' = -y (the subject faces +Z)
        axes = np.eye(4)
        axes[:3, :3] = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]])
        m = axes @ m
    elif var.up != "+Z":
        raise ValueError(var.up)
    scale = {"mm": 1.0, "m": 0.001}[var.units]
    return np.diag([scale, scale, scale, 1.0]) @ m


def apply(m: np.ndarray, p: np.ndarray) -> np.ndarray:
    return np.asarray(p, dtype=np.float64) @ m[:3, :3].T + m[:3, 3]


# --------------------------------------------------------------------------
# Main
# --------------------------------------------------------------------------


def _r(p, nd=2):
    return [round(float(c), nd) for c in p]


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, default=Path("/tmp/scanblock_bodies"))
    parser.add_argument("--only", nargs="*", help="only these body / variant names")
    args = parser.parse_args(argv)
    out_dir = args.out.resolve()
    if HERE.parent == out_dir or HERE.parent in out_dir.parents:
        parser.error(f"--out {out_dir} is inside the repository; write the bodies elsewhere")
    out_dir.mkdir(parents=True, exist_ok=True)

    import anny
    import torch
    import trimesh

    torch.set_grad_enabled(False)
    t0 = time.perf_counter()
    model = mss.load_model()
    maker = Maker(model)
    samples = json.loads((HERE / "data" / "samples.json").read_text())["samples"]
    print(f"anny {anny.__version__} loaded in {time.perf_counter() - t0:.1f} s")

    wanted_names = set(args.only or [])
    need = {b.name for b in BODIES} if not wanted_names else (
        wanted_names | {v.body for v in VARIANTS if v.name in wanted_names})
    records, clean = [], {}
    for spec in BODIES:
        if spec.name not in need:
            continue
        t1 = time.perf_counter()
        sample = mss.SAMPLES[BASES[spec.base]]
        ph = {**samples[BASES[spec.base]]["phenotypes"], **spec.phenotypes}
        if spec.stature_mm is not None:
            ph = fit_stature(maker, ph, sample, spec)
        body = maker.build(ph, sample, spec)
        mesh = trimesh.Trimesh(body.vertices, body.faces, process=False)
        mesh.export(out_dir / f"{spec.name}.ply", file_type="ply", encoding="binary")  # before normals exist
        v = np.asarray(mesh.vertices, dtype=np.float64)
        ref = rl.reference_points(v)
        idx = rl.landmark_indices(len(v))
        gaps = mss.arm_clearances(model, body.vertices, maker.surface.source_index, body.shoulder_z_mm)
        factors, study_groups, aux = shape_factors(mesh, ref, body.measures["bmi"])
        clean[spec.name] = (mesh, ref, idx)
        rec = {
            "name": spec.name,
            "file": f"{spec.name}.ply",
            "kind": "mesh",
            "source_body": spec.name,
            "base_sample": sample.filename,
            "phenotypes": {k: float(x) for k, x in ph.items()},
            "pose": {
                "arm_abduction_deg": sample.arm_abduction_deg if spec.arm_abduction_deg is None
                else spec.arm_abduction_deg,
                "elbow_flex_deg": sample.elbow_flex_deg,
                "ankle_joint_separation_mm": round(2000.0 * sample.ankle_half_width_m, 1),
                "neck_flex_deg": spec.neck_flex_deg,
                "clavicle_elevation_deg": spec.clavicle_elev_deg,
                "upper_body_lean_deg": spec.lean_deg,
                "head": "kept level (world rotation identity)",
            },
            "groups": spec.all_groups,
            "factors": factors,
            "groups_by_study_criteria": study_groups,
            "measures": {
                "stature_mm": round(body.measures["stature_mm"], 1),
                "volume_l": round(body.measures["volume_l"], 3),
                "bmi": round(body.measures["bmi"], 2),
                "min_gap_arm_to_body_below_axilla_mm": round(gaps["arm_torso_below_axilla_mm"], 1),
                "min_gap_hand_to_body_mm": round(gaps["hand_body_mm"], 1),
                "arm_into_trunk_mm": round(arm_penetration_mm(model, maker, body), 1),
            },
            "frame": {"units": "mm", "up": "+Z", "facing": "-Y", "yaw_deg": 0.0,
                      "canonical_to_file": np.eye(4).tolist()},
            "corruption": None,
            "vertices": int(len(v)),
            "landmark_vertices": {k: list(i) for k, i in idx.items()},
            "landmarks_canonical_mm": {k: _r(p) for k, p in ref.items()},
            "landmarks_file": {k: _r(p) for k, p in ref.items()},
            "auxiliary_canonical_mm": aux,
        }
        records.append(rec)
        print(f"{spec.name:28s} stature {rec['measures']['stature_mm']:6.1f} mm  BMI {rec['measures']['bmi']:5.2f}  "
              f"neck {factors['neck_slope']}  shoulder {factors['shoulder_slope_deg']:5.1f}  "
              f"upper {factors['upper_body_slope_deg']:5.1f}  arm into trunk {rec['measures']['arm_into_trunk_mm']:4.1f}  "
              f"{time.perf_counter() - t1:.1f} s")

    by_name = {r["name"]: r for r in records}
    for k, var in enumerate(VARIANTS):
        if wanted_names and var.name not in wanted_names:
            continue
        mesh, ref, idx = clean[var.body]
        rng = np.random.default_rng(1000 + k)
        v = np.asarray(mesh.vertices, dtype=np.float64)
        f = np.asarray(mesh.faces)
        in_holes = []
        if var.holes:
            drop = hole_face_mask(v, f, ref)
            kept_vertices = np.unique(f[~drop])
            in_holes = [lk for lk, vids in idx.items() if not np.isin(vids, kept_vertices).all()]
            cut = trimesh.Trimesh(v, f[~drop], process=False)
            cut.remove_unreferenced_vertices()
            v, f = np.asarray(cut.vertices, dtype=np.float64), np.asarray(cut.faces)
        if var.points:
            pts, _ = trimesh.sample.sample_surface(trimesh.Trimesh(v, f, process=False), var.points, seed=rng)
            v, f = np.asarray(pts, dtype=np.float64), None
        if var.noise_mm:
            v = v + rng.normal(0.0, var.noise_mm, v.shape)
        m = file_transform(var)
        v_file = apply(m, v)
        path = out_dir / f"{var.name}.ply"
        if f is None:
            trimesh.PointCloud(v_file.astype(np.float32)).export(path, file_type="ply", encoding="binary")
        else:
            trimesh.Trimesh(v_file.astype(np.float32), f, process=False).export(
                path, file_type="ply", encoding="binary")
        base = by_name[var.body]
        nd = 5 if var.units == "m" else 2
        rec = {
            **{k: base[k] for k in ("phenotypes", "pose", "groups", "factors", "groups_by_study_criteria",
                                    "measures", "base_sample")},
            "name": var.name,
            "file": path.name,
            "kind": "points" if f is None else "mesh",
            "source_body": var.body,
            "frame": {"units": var.units, "up": var.up, "facing": "+Z" if var.up == "+Y" else "-Y",
                      "yaw_deg": var.yaw_deg, "offset_mm": list(var.offset_mm),
                      "canonical_to_file": np.round(m, 9).tolist(),
                      "note": "file xyz = (canonical_to_file @ [x, y, z, 1])[:3] for canonical mm x, y, z; "
                              "it holds the yaw, the offset, the axis change and the unit scale"},
            "corruption": {"points": var.points, "noise_sigma_mm": var.noise_mm, "holes": var.holes,
                           "seed": 1000 + k, "landmarks_in_holes": in_holes},
            "vertices": int(len(v_file)),
            # same vertices as the clean mesh unless faces or vertices were removed or resampled
            "landmark_vertices": None if (var.holes or var.points) else base["landmark_vertices"],
            "landmarks_canonical_mm": base["landmarks_canonical_mm"],
            "landmarks_file": {lk: _r(apply(m, p), nd) for lk, p in ref.items()},
            "auxiliary_canonical_mm": base["auxiliary_canonical_mm"],
        }
        records.append(rec)
        print(f"{var.name:40s} {rec['kind']:6s} {len(v_file):6d} {'vertices' if f is not None else 'points'}"
              f"{'  holes at ' + ','.join(in_holes) if in_holes else ''}")

    truth = {
        "generator": "examples/make_test_bodies.py",
        "source": f"anny {anny.__version__} (Apache-2.0, on CC0 MakeHuman assets); synthetic bodies",
        "canonical_frame": "mm, +Z up, floor z = 0, facing -Y, subject's left +X, origin on the floor "
                           "midway between the ankle joints (the frame of examples/data/*.ply)",
        "landmarks": "reference_landmarks.py: fixed anny vertices per landmark (mean of the listed "
                     "vertices); landmark_vertices are indices of the clean meshes",
        "definitions": rl.DEFINITIONS,
        "caveats": rl.CAVEATS,
        "groups_note": ("groups: the shape groups each body was built for (posture relative to the "
                        "committed samples' upright posture). groups_by_study_criteria: the study's "
                        "cut-offs (landmarks/params.py ShapeParams) applied to factors computed from the "
                        "reference points as landmarks/shape.py does; the upper-body slope uses the "
                        "auxiliary back_protrusion points. measures.arm_into_trunk_mm: how deep the "
                        "arm (below 12 cm under the shoulder joint) runs into the trunk; where it does, "
                        "the axilla reference vertex is under the other skin."),
        "bodies": records,
    }
    (out_dir / "truth.json").write_text(json.dumps(truth, indent=1) + "\n")
    print(f"wrote {len(records)} files and truth.json to {out_dir} in {time.perf_counter() - t0:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
