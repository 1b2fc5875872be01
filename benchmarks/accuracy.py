"""Landmark accuracy against vertex-defined ground truth on generated bodies,
reported like the study (its Tables 5-10) and per ISO 20685-1.

The bodies and their truth come from ``examples/make_test_bodies.py`` (anny
bodies: BMI groups, neck forward/backward, shoulders raised/sloped, upper body
leaning, arms touching, and scan-like variants: point clouds, noise, holes, m,
Y-up, yaw).  For every landmark height and group: n, mean of truth and of the
algorithm, mean difference (B - A), SD, paired t-test p, the 95 % CI of the
mean difference and whether it lies inside +-4 mm; then the 3D error.

Heights are compared in the study's sense; where the study defines a point by
another one, the truth follows that definition: front and side waist at the
back waist's height, mid-axilla points at half the height between the shoulder
and the fold.  Scapular and back protrusion points have no anatomical truth.

    python examples/make_test_bodies.py --out /tmp/scanblock_bodies   # needs anny + torch
    python benchmarks/accuracy.py --bodies /tmp/scanblock_bodies [--profile none] [--out report.md]
        [--calibrate-cv]   # heights corrected by profiles calibrated on the other bodies
        [--config FILE] [--set neck.girth_deviation=0.11]   # score a parameter variant
"""

from __future__ import annotations

import argparse
import json
import time
from collections import defaultdict
from pathlib import Path

import numpy as np
from landmarks import LANDMARK_IDS, LandmarkParams, find_landmarks
from scanblock.validation import compare
from scanblock.options import method_setup
from surfacing import ReconstructParams, ScanError, ScanParams, prepare_scan
from surfacing.reconstruct import MESH_MODES

TOLERANCE_MM = 4.0  # ISO 20685-1 maximum allowable error for heights
FACTORS = ("bmi", "neck", "shoulder", "upper_body", "arms", "input")


def truth_heights(t: dict[str, np.ndarray]) -> dict[str, float]:
    """Reference heights under the study's definitions."""
    z = {k: float(v[2]) for k, v in t.items()}
    if "back_waist" in z:
        for k in ("front_waist", "side_waist_left", "side_waist_right"):
            z[k] = z["back_waist"]
    for side in ("left", "right"):
        for kind in ("front", "back"):
            sh, fold = f"shoulder_{side}", f"{kind}_axilla_fold_{side}"
            if sh in z and fold in z:
                z[f"{kind}_mid_axilla_{side}"] = 0.5 * (z[sh] + z[fold])
    return z


def run(bodies_dir: Path, profile: str, params: LandmarkParams = LandmarkParams(), sweep: bool = False,
        meshes: str = ReconstructParams().meshes) -> list[dict]:
    """Landmarks of every body against its truth (with ``sweep``, also the back
    and side neck heights for each girth deviation that calibration may choose)."""
    from landmarks.calibrate import scan_variants

    truth = json.loads((bodies_dir / "truth.json").read_text())
    records = truth["bodies"]
    rows = []
    for b in records:
        path = bodies_dir / b["file"]
        t0 = time.perf_counter()
        try:
            scan = prepare_scan(path, params=ScanParams(reconstruct=ReconstructParams(meshes=meshes)))
            res = find_landmarks(scan, params, profile=profile)
        except ScanError as exc:
            rows.append({"name": b["name"], "error": str(exc), "groups": b.get("groups", {})})
            continue
        dt = time.perf_counter() - t0
        variants = scan_variants(res) if sweep else {}
        tf = {k: np.asarray(v, dtype=float) for k, v in b["landmarks_file"].items()}
        tc = {k: scan.frame.to_canonical(v[None])[0] for k, v in tf.items()}
        for k, v in b.get("auxiliary_canonical_mm", {}).items():
            tc.setdefault(k, np.asarray(v))  # no file-frame version: only for clean bodies
        th = truth_heights(tc)
        found = {k: l.found for k, l in res.landmarks.items()}
        alg = {k: np.asarray(l.position) for k, l in res.landmarks.items() if l.found}
        raw = {k: float(l.uncorrected[2]) for k, l in res.landmarks.items() if l.found}
        ranges = {k: l.height_range for k, l in res.landmarks.items() if l.height_range is not None}
        groups = dict(b.get("groups", {}))
        groups["input"] = "point cloud" if "point" in str(b.get("kind", "")) else "mesh"
        rows.append({"name": b["name"], "groups": groups, "kind": b.get("kind", ""),
                     "corruption": b.get("corruption"), "found": found, "alg": alg, "ranges": ranges, "truth": tc,
                     "truth_z": th, "seconds": dt, "bmi_group": res.factors.groups.get("bmi"),
                     "alg_groups": dict(res.factors.groups), "variants": variants, "uncorrected_z": raw})
    return rows


def height_table(rows: list[dict], lid: str, factor: str | None) -> list[str]:
    out = []
    groups = defaultdict(list)
    for r in rows:
        if "error" in r or lid not in r["alg"] or lid not in r["truth_z"]:
            continue
        g = "all" if factor is None else r["groups"].get(factor, "?")
        groups[g].append((r["truth_z"][lid], r["alg"][lid][2]))
    for g, pairs in sorted(groups.items()):
        if len(pairs) < 2:
            continue
        a = np.array([p[0] for p in pairs])
        b = np.array([p[1] for p in pairs])
        r = compare(a, b, TOLERANCE_MM, lid, g)  # the same statistics as `scanblock validate`
        out.append(f"| {lid} | {factor or '-'} | {g} | {r.n} | {r.mean_reference:.1f} | {r.mean_measured:.1f} | "
                   f"{r.mean_difference:+.1f} | {r.sd_difference:.1f} | {r.p_value:.3f} | "
                   f"[{r.ci_low:+.1f}, {r.ci_high:+.1f}] | {'yes' if r.inside else 'no'} |")
    return out


def report(rows: list[dict], profile: str) -> str:
    ok = [r for r in rows if "error" not in r]
    lines = [f"# Landmark accuracy ({len(ok)} of {len(rows)} bodies processed, profile `{profile}`)", ""]
    for r in rows:
        if "error" in r:
            lines.append(f"- {r['name']}: error: {r['error']}")
    n_found = sum(sum(r["found"].values()) for r in ok)
    lines += [f"Landmarks found: {n_found} of {26 * len(ok)}.", ""]
    missing = defaultdict(list)
    for r in ok:
        for k, f in r["found"].items():
            if not f:
                missing[k].append(r["name"])
    for k, names in missing.items():
        lines.append(f"- missing {k}: {', '.join(names)}")
    secs = [r["seconds"] for r in ok]
    if secs:
        lines += ["", f"Time per body (load + landmarks): median {np.median(secs):.2f} s, max {max(secs):.2f} s", ""]
    lines += ["## Heights: algorithm (B) - reference (A), mm", "",
              "| landmark | factor | group | n | mean A | mean B | mean dif | SD | p | 95 % CI | inside ±4 |",
              "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for lid in LANDMARK_IDS:
        if lid.startswith(("scapular", "back_protrusion")):
            continue
        for f in (None, *FACTORS):
            lines += height_table(ok, lid, f)
    lines += ["", "## Height ranges: how often the reference lies where the criterion is flat", "",
              "Each hollow or prominence landmark reports the heights where its criterion is within "
              "`confidence.flat_tolerance_mm` of the optimum.", "",
              "| landmark | n | reference inside | median width | max width |", "| --- | --- | --- | --- | --- |"]
    for lid in LANDMARK_IDS:
        pairs = [(r["ranges"][lid], r["truth_z"][lid]) for r in ok if lid in r["ranges"] and lid in r["truth_z"]]
        if pairs:
            inside = sum(lo <= z <= hi for (lo, hi), z in pairs)
            widths = [hi - lo for (lo, hi), _ in pairs]
            lines.append(f"| {lid} | {len(pairs)} | {inside} | {np.median(widths):.1f} | {max(widths):.1f} |")
    lines += ["", "## 3D error, mm (reference points with an anatomical truth)", "",
              "| landmark | input | n | mean | p95 | max |", "| --- | --- | --- | --- | --- | --- |"]
    for lid in LANDMARK_IDS:
        for kind in ("mesh", "point cloud"):
            e = [float(np.linalg.norm(r["alg"][lid] - r["truth"][lid])) for r in ok
                 if lid in r["alg"] and lid in r["truth"] and r["groups"]["input"] == kind]
            if e:
                lines.append(f"| {lid} | {kind} | {len(e)} | {np.mean(e):.1f} | {np.percentile(e, 95):.1f} | {max(e):.1f} |")
    return "\n".join(lines) + "\n"


def cross_validated(rows: list[dict]) -> tuple[list[dict], str]:
    """Each body's heights corrected by a profile calibrated on the others
    (:func:`landmarks.calibrate.calibrate`), every variant of its base body left
    out: how a calibration profile performs on bodies it has not seen.
    Returns the rows and which parameter values the profiles chose."""
    from landmarks.calibrate import Sample, apply_heights, calibrate

    ok = [r for r in rows if "error" not in r]
    base = [r["name"].split("__")[0] for r in ok]
    # calibration starts from the uncorrected heights (as `scanblock calibrate`),
    # whatever profile the run applied
    samples = [Sample(r["name"], r["alg_groups"], r["uncorrected_z"], r["truth_z"], r.get("variants", {})) for r in ok]
    out, chosen = [], defaultdict(int)
    profiles: dict[str, object] = {}
    for i, r in enumerate(ok):
        if base[i] not in profiles:  # one profile per left-out base body
            profiles[base[i]] = calibrate([s for s, b in zip(samples, base) if b != base[i]])
            for rule in profiles[base[i]].rules:
                if rule.parameter is not None:
                    chosen[f"{rule.parameter} = {rule.value:g} for {', '.join(rule.landmarks)}"] += 1
        z = apply_heights(profiles[base[i]], r["alg_groups"], samples[i].measured, samples[i].variants)
        out.append({**r, "alg": {k: np.array([v[0], v[1], z[k]]) for k, v in r["alg"].items()}})
    return out, ", ".join(f"{k} in {n} of {len(profiles)} profiles" for k, n in sorted(chosen.items())) or "none"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bodies", default="/tmp/scanblock_bodies")
    ap.add_argument("--profile", default="none")
    ap.add_argument("--out", help="also write the report here")
    ap.add_argument("--calibrate-cv", action="store_true",
                    help="report heights corrected by leave-one-body-out calibration profiles")
    ap.add_argument("--config", help="TOML file of method parameters (as `scanblock landmarks --config`)")
    ap.add_argument("--set", action="append", default=[], metavar="GROUP.NAME=VALUE",
                    help="override one method parameter (as `scanblock landmarks --set`)")
    ap.add_argument("--meshes", default=ReconstructParams().meshes, choices=MESH_MODES,
                    help="which scanner meshes are meshed again from their vertices "
                         "(surfacing.ReconstructParams.meshes; default %(default)s)")
    args = ap.parse_args()
    try:
        params, _ = method_setup(args.config, args.set, args.profile)
    except (ScanError, ValueError, OSError) as exc:
        raise SystemExit(f"accuracy: {exc}") from None
    rows = run(Path(args.bodies), args.profile, params, sweep=args.calibrate_cv, meshes=args.meshes)
    if args.calibrate_cv:
        rows, chosen = cross_validated(rows)
    label = args.profile + (f" + leave-one-body-out calibration (parameters chosen: {chosen})"
                            if args.calibrate_cv else "")
    changed = (([f"config {args.config}"] if args.config else []) + list(args.set)
               + ([f"meshes {args.meshes}"] if args.meshes != ReconstructParams().meshes else []))
    text = report(rows, label + (f"`, parameters `{'; '.join(changed)}" if changed else ""))
    print(text)
    if args.out:
        Path(args.out).write_text(text)


if __name__ == "__main__":
    main()
