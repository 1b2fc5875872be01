"""Landmark accuracy on real scans against another scanner's landmarks (a Size
Stream export) or palpated CAESAR landmarks (.lnd files), reported like the
study (its Tables 5-10) and per ISO 20685-1.

For every scan of ``--scans`` with a reference: the landmarks
(``landmarks.find_landmarks(surfacing.prepare_scan(path), profile=...)``); the
reference points mapped into the canonical frame through the scan's own
detected frame (``scanblock.reference.canonical_points``: the transform the
scan took, so a wrongly detected frame shows as a wrong point); then

* per landmark: height difference (scanblock - reference) mean, SD, 95 % CI,
  inside +-4 mm or not, n; the 3D distance median and p95; the mean 3D offset;
* the same per BMI group (``factors.groups['bmi']`` of each result);
* every gross failure, by scan: a point more than 40 mm from its counterpart
  in 3D, or a height more than 40 mm beyond that landmark's median offset;
* the scans refused (with the reason) and the landmarks missing.

Only rows of the reference whose scan is in ``--scans`` are read (the others
are skipped unparsed).  The data stay where they are: the tables go to stdout
and ``--out``; ``--out DIR`` also gets ``records.json`` (every point, for
``benchmarks/real_pictures.py``).  Keep both out of the repository when the
data's licence says so.

    python benchmarks/accuracy_real.py --scans DIR --reference FILE [--profile none] [--out DIR|FILE.md]
        [--workers 2] [--limit N]
"""

from __future__ import annotations

import argparse
import json
import multiprocessing as mp
import sys
import time
from collections import defaultdict
from pathlib import Path

import numpy as np

from surfacing.reconstruct import MESH_MODES, ReconstructParams

from scanblock.reference_frame import SCAN_FILES as SCAN_SUFFIXES
from scanblock.validation import DEFAULT_TOLERANCE_MM as TOLERANCE_MM  # ISO 20685-1, heights

GROSS_MM = 40.0

_REF = None  # the reference, loaded once per worker


_LIMIT = None  # one BLAS/OpenMP thread per worker: parallelism is across scans


def _init(ref_path: str, subjects: list[str]) -> None:
    global _REF, _LIMIT
    from scanblock.reference import read_reference

    _REF = read_reference(ref_path, set(subjects))
    try:
        from threadpoolctl import threadpool_limits

        _LIMIT = threadpool_limits(1)
    except ImportError:  # pragma: no cover
        pass


def process(args: tuple[str, str, str, str, bool, dict]) -> dict:
    """One scan: landmarks, reference points in the canonical frame (with
    ``sweep``, also the heights calibration chooses parameter values from); never raises."""
    path, key, profile, meshes, sweep, overrides = args
    from landmarks import LandmarkParams, find_landmarks
    from scanblock.reference_frame import canonical_points
    from surfacing import ScanblockError, ScanParams, prepare_scan

    t0 = time.perf_counter()
    rec: dict = {"scan": Path(path).name, "key": key}
    try:
        scan = prepare_scan(path, params=ScanParams(reconstruct=ReconstructParams(meshes=meshes)))
        fr = scan.frame
        rec.update(up=fr.up, facing=list(fr.facing), stature=float(scan.stature))
        try:
            ref = canonical_points(_REF, key, scan=scan)
            rec["reference"] = {k: [float(x) for x in v] for k, v in ref.items()}
        except ScanblockError as exc:
            rec["reference_error"] = str(exc)
            rec["reference"] = {}
        res = find_landmarks(scan, LandmarkParams().with_overrides(overrides), profile=profile)
        rec["status"] = "ok"
        rec["landmarks"] = {k: list(l.position) for k, l in res.landmarks.items() if l.found}
        rec["missing"] = {k: l.missing_reason for k, l in res.landmarks.items() if not l.found}
        rec["warnings"] = {k: list(l.warnings) for k, l in res.landmarks.items() if l.warnings}
        rec["uncorrected_z"] = {k: float(l.uncorrected[2]) for k, l in res.landmarks.items() if l.found}
        if sweep:
            from landmarks.calibrate import scan_variants

            rec["variants"] = {par: {str(v): h for v, h in vals.items()} for par, vals in scan_variants(res).items()}
        rec["groups"] = dict(res.factors.groups)
        rec["bmi"] = res.factors.bmi
    except ScanblockError as exc:
        rec.update(status="refused", error=" ".join(str(exc).split()))
        try:  # where the refused body stands: its frame without the person check
            from surfacing import ScanParams

            scan = prepare_scan(path, params=ScanParams(check_person=False))
            rec.update(up=scan.frame.up, facing=list(scan.frame.facing), stature=float(scan.stature),
                       reference={k: [float(x) for x in v] for k, v in canonical_points(_REF, key, scan=scan).items()})
        except ScanblockError:
            pass
    except Exception as exc:  # noqa: BLE001 -- one bad scan must not stop the run
        rec.update(status="crashed", error=f"{type(exc).__name__}: {exc}")
    rec["seconds"] = time.perf_counter() - t0
    return rec


def run(scans: list[Path], reference: str, profile: str, workers: int, meshes: str = ReconstructParams().meshes,
        sweep: bool = False, overrides: dict | None = None) -> list[dict]:
    from scanblock.reference import read_reference, subject_id

    subjects = sorted({subject_id(p.name) for p in scans})
    ref = read_reference(reference, set(subjects))
    jobs, records = [], []
    for p in scans:
        key = ref.key_for(p.name)
        if key is None:
            records.append({"scan": p.name, "key": None, "status": "no reference"})
        else:
            jobs.append((str(p), key, profile, meshes, sweep, dict(overrides or {})))
    t0 = time.perf_counter()
    if workers <= 1:
        _init(reference, subjects)
        it = map(process, jobs)
        pool = None
    else:
        pool = mp.get_context("spawn").Pool(workers, initializer=_init, initargs=(reference, subjects),
                                            maxtasksperchild=40)
        it = pool.imap_unordered(process, jobs)
    for i, rec in enumerate(it, 1):
        records.append(rec)
        print(f"\r{i}/{len(jobs)} scans, {time.perf_counter() - t0:.0f} s", end="", file=sys.stderr, flush=True)
    print(file=sys.stderr)
    if pool is not None:
        pool.close()
        pool.join()
    records.sort(key=lambda r: r["scan"])
    return records


# --- tables ------------------------------------------------------------------------


def pairs(records: list[dict], lid: str) -> list[tuple[dict, np.ndarray, np.ndarray]]:
    return [(r, np.asarray(r["landmarks"][lid]), np.asarray(r["reference"][lid])) for r in records
            if r.get("status") == "ok" and lid in r["landmarks"] and lid in r.get("reference", {})]


def _stats(a: np.ndarray, b: np.ndarray, lid: str, group: str):
    from scanblock.validation import compare

    return compare(a, b, TOLERANCE_MM, lid, group)


def gross_failures(records: list[dict], ids: list[str]) -> tuple[list[dict], dict[str, float]]:
    """Points more than 40 mm from their counterpart, or heights more than 40 mm
    beyond the landmark's median height offset; and those median offsets."""
    out, med = [], {}
    for lid in ids:
        pr = pairs(records, lid)
        if not pr:
            continue
        dz = np.array([p[2] - q[2] for _, p, q in pr])
        med[lid] = float(np.median(dz))
        for (r, p, q), z in zip(pr, dz):
            d3 = float(np.linalg.norm(p - q))
            why = []
            if d3 > GROSS_MM:
                why.append("3D")
            if abs(z - med[lid]) > GROSS_MM:
                why.append("height")
            if why:
                out.append({"scan": r["key"], "file": r["scan"], "landmark": lid, "dz": float(z),
                            "dz_from_median": float(z - med[lid]), "d3": d3, "d": [float(x) for x in p - q],
                            "why": "+".join(why), "bmi": r.get("groups", {}).get("bmi", "?")})
    return out, med


def height_table(records: list[dict], ids: list[str], med: dict[str, float], n_gross: dict | None) -> list[str]:
    """The study's table: per landmark, height difference statistics and 3D distances."""
    lines = ["| landmark | n | mean dif | SD | 95 % CI | inside ±4 | median dif | 3D median | 3D p95 | "
             "mean offset x, y, z |" + (" gross (3D / height) |" if n_gross is not None else ""),
             "|" + " --- |" * (10 + (n_gross is not None))]
    for lid in ids:
        pr = pairs(records, lid)
        if len(pr) < 2:
            continue
        a = np.array([q[2] for _, _, q in pr])
        b = np.array([p[2] for _, p, _ in pr])
        s = _stats(a, b, lid, "all")
        d3 = np.array([np.linalg.norm(p - q) for _, p, q in pr])
        off = np.mean([p - q for _, p, q in pr], axis=0)
        row = (f"| {lid} | {s.n} | {s.mean_difference:+.1f} | {s.sd_difference:.1f} | "
               f"[{s.ci_low:+.1f}, {s.ci_high:+.1f}] | {'yes' if s.inside else 'no'} | {med[lid]:+.1f} | "
               f"{np.median(d3):.1f} | {np.percentile(d3, 95):.1f} | {off[0]:+.0f}, {off[1]:+.0f}, {off[2]:+.0f} |")
        if n_gross is not None:
            g = n_gross[lid]
            row += f" {g[0]} ({g[1]} / {g[2]}) |"
        lines.append(row)
    return lines


def report(records: list[dict], reference: str, profile: str, per_scan: bool = True) -> str:
    """The tables as markdown; ``per_scan=False`` leaves out the rows of the
    gross failures by scan (aggregates only, for data whose licence asks it)."""
    from landmarks import LANDMARK_IDS

    ok = [r for r in records if r.get("status") == "ok"]
    ids = [k for k in LANDMARK_IDS if any(k in r.get("reference", {}) for r in ok)]
    refused = [r for r in records if r.get("status") in ("refused", "crashed")]
    noref = [r for r in records if r.get("status") == "no reference"]
    lines = [f"# Landmarks on real scans against {Path(reference).name} (profile `{profile}`)", "",
             f"{len(records)} scans: {len(ok)} processed, {len(refused)} refused or crashed, "
             f"{len(noref)} without a reference row.  Differences are scanblock - reference, canonical frame "
             f"(mm; x: subject's left, y: back, z: up).", ""]
    secs = [r["seconds"] for r in ok]
    if secs:
        lines += [f"Time per scan (load + landmarks): median {np.median(secs):.2f} s, max {max(secs):.2f} s.", ""]
    frames = defaultdict(list)
    for r in ok + refused:
        if "up" in r:
            frames[(r["up"], "facing " + "".join(f"{x:+.0f}" for x in np.round(r["facing"]) + 0.0))].append(r["key"])
    lines += ["Detected frames (scan up axis, facing): " +
              "; ".join(f"{u} {f}: {len(v)}" for (u, f), v in sorted(frames.items(), key=lambda t: -len(t[1]))), ""]
    flipped = []
    for r in ok + refused:
        ref = r.get("reference", {})
        if "back_neck" in ref and ref["back_neck"][2] < 0.5 * r["stature"]:
            flipped.append(r["key"])
    if flipped:
        lines += [f"Reference neck below mid-height after the scan's frame (upside down; processed or refused): "
                  f"{', '.join(flipped)}", ""]
    bad_ref = [r for r in ok if r.get("reference_error")]
    for r in bad_ref:
        lines.append(f"- {r['key']}: reference not mapped: {r['reference_error']}")

    lines += ["## Refused scans", ""]
    lines += [f"- {r['key']} ({r['scan']}): {r['status']}: {r['error']}"
              + (f" [frame without the check: up {r['up']}{', upside down' if r['key'] in flipped else ''}]"
                 if "up" in r else "") for r in refused] or ["none"]
    lines += [""]
    miss = defaultdict(list)
    for r in ok:
        for k, why in r.get("missing", {}).items():
            miss[k].append(f"{r['key']} ({why})")
    lines += ["## Landmarks missing", ""]
    lines += [f"- {k} ({len(v)}): {'; '.join(v)}" for k, v in miss.items()] or ["none"]
    lines += [""]

    gross, med = gross_failures(records, ids)
    n_gross = defaultdict(lambda: [0, 0, 0])
    for g in gross:
        n_gross[g["landmark"]][0] += 1
        n_gross[g["landmark"]][1] += "3D" in g["why"]
        n_gross[g["landmark"]][2] += "height" in g["why"]
    upright = [r for r in records if r.get("key") not in set(flipped)]
    lines += ["## Heights and 3D distances, all scans", ""] + height_table(records, ids, med, n_gross)
    if flipped:
        _, med_up = gross_failures(upright, ids)
        n_up = sum(r.get("status") == "ok" for r in records if r.get("key") in set(flipped))
        lines += ["", f"## Heights and 3D distances without the {n_up} processed upside-down scans", ""]
        lines += height_table(upright, ids, med_up, None)
    lines += ["", "## Per BMI group" + (" (without the upside-down scans)" if flipped else ""), "",
              "| landmark | BMI group | n | mean dif | SD | 95 % CI | inside ±4 | 3D median | 3D p95 |",
              "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for lid in ids:
        by = defaultdict(list)
        for t in pairs(upright, lid):
            by[t[0].get("groups", {}).get("bmi", "?")].append(t)
        for grp in sorted(by):
            pr = by[grp]
            if len(pr) < 2:
                continue
            a = np.array([q[2] for _, _, q in pr])
            b = np.array([p[2] for _, p, _ in pr])
            s = _stats(a, b, lid, grp)
            d3 = np.array([np.linalg.norm(p - q) for _, p, q in pr])
            lines.append(f"| {lid} | {grp} | {s.n} | {s.mean_difference:+.1f} | {s.sd_difference:.1f} | "
                         f"[{s.ci_low:+.1f}, {s.ci_high:+.1f}] | {'yes' if s.inside else 'no'} | "
                         f"{np.median(d3):.1f} | {np.percentile(d3, 95):.1f} |")
    groups = defaultdict(int)
    for r in (r for r in upright if r.get("status") == "ok"):
        groups[r.get("groups", {}).get("bmi", "?")] += 1
    lines += ["", "Scans per BMI group: " + ", ".join(f"{g} {n}" for g, n in sorted(groups.items())), ""]

    lines += ["## Gross failures", "",
              f"A point more than {GROSS_MM:.0f} mm from its counterpart (3D), or a height more than "
              f"{GROSS_MM:.0f} mm beyond the landmark's median offset (height).", "",
              "| landmark | failures | 3D | height | scans |", "| --- | --- | --- | --- | --- |"]
    for lid in ids:
        g = [x for x in gross if x["landmark"] == lid]
        if g:
            lines.append(f"| {lid} | {len(g)} | {sum('3D' in x['why'] for x in g)} | "
                         f"{sum('height' in x['why'] for x in g)} | {len({x['scan'] for x in g})} |")
    by_scan = defaultdict(list)
    for x in gross:
        by_scan[x["scan"]].append(x)
    lines += ["", f"{len(gross)} failures on {len(by_scan)} of {len(ok)} scans."]
    if not per_scan:
        return "\n".join(lines) + "\n"
    lines += ["", "| scan | BMI | landmark | height dif | beyond median | 3D | offset x, y, z | criterion |",
              "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for sc in sorted(by_scan, key=lambda s: (-len(by_scan[s]), s)):
        for x in by_scan[sc]:
            lines.append(f"| {sc} | {x['bmi']} | {x['landmark']} | {x['dz']:+.0f} | {x['dz_from_median']:+.0f} | "
                         f"{x['d3']:.0f} | {x['d'][0]:+.0f}, {x['d'][1]:+.0f}, {x['d'][2]:+.0f} | {x['why']} |")
    return "\n".join(lines) + "\n"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scans", help="folder of scans")
    ap.add_argument("--reference", help="Size Stream landmark export, CAESAR .lnd file or folder of .lnd files")
    ap.add_argument("--profile", default="none", help="correction profile (default %(default)s)")
    ap.add_argument("--out", help="folder for accuracy_real.md and records.json, or a .md file")
    ap.add_argument("--workers", type=int, default=2, help="worker processes (default %(default)d)")
    ap.add_argument("--limit", type=int, help="only the first N scans (a quick look)")
    ap.add_argument("--aggregate", action="store_true", help="leave out the per-scan failure rows")
    ap.add_argument("--sweep", action="store_true",
                    help="also record the heights calibration tunes parameters from "
                         "(for benchmarks/calibrate_real.py)")
    ap.add_argument("--meshes", default=ReconstructParams().meshes, choices=MESH_MODES,
                    help="which scanner meshes are meshed again from their vertices "
                         "(surfacing.ReconstructParams.meshes; default %(default)s)")
    ap.add_argument("--set", action="append", default=[], metavar="GROUP.NAME=VALUE",
                    help="a method parameter (repeatable), recorded with the records")
    ap.add_argument("--records", help="report the records.json of an earlier run instead of running again")
    args = ap.parse_args()
    from surfacing import ScanblockError

    if args.records:
        d = json.loads(Path(args.records).read_text())
        print(report(d["records"], d["reference"], d["profile"], per_scan=not args.aggregate), end="")
        return
    if not args.scans or not args.reference:
        ap.error("--scans and --reference are needed (or --records)")

    folder = Path(args.scans)
    if not folder.is_dir():
        raise SystemExit(f"accuracy_real: {folder}: no such folder")
    scans = sorted(p for p in folder.iterdir() if p.suffix.lower() in SCAN_SUFFIXES)
    if args.limit:
        scans = scans[:args.limit]
    try:
        from scanblock.options import method_overrides

        overrides = method_overrides(args.set)  # typed; a bad name or value fails before any scan
        records = run(scans, args.reference, args.profile, args.workers, args.meshes, args.sweep, overrides)
    except ScanblockError as exc:
        raise SystemExit(f"accuracy_real: {exc}") from None
    md = report(records, args.reference, args.profile, per_scan=not args.aggregate)
    print(md, end="")
    if args.out:
        out = Path(args.out)
        if out.suffix.lower() == ".md":
            out.parent.mkdir(parents=True, exist_ok=True)
            out.write_text(md)
            rec_path = out.with_suffix(".records.json")
        else:
            out.mkdir(parents=True, exist_ok=True)
            (out / "accuracy_real.md").write_text(md)
            rec_path = out / "records.json"
        rec_path.write_text(json.dumps({"reference": str(args.reference), "profile": args.profile,
                                        "parameters": overrides, "records": records}, indent=1))
        print(f"wrote {out} and {rec_path}", file=sys.stderr)


if __name__ == "__main__":
    main()
