"""Front, side and back pictures of real scans with scanblock's landmarks and a
reference scanner's (a Size Stream export or CAESAR .lnd files), to look at
where each point lands.

Canonical frame: the scan's vertices as small grey dots, scanblock's
landmarks as red dots, the reference's as blue crosses, a thin line between
counterparts; the title gives the subject, BMI group, detected frame and the
landmarks more than 40 mm from their counterpart.  With ``--records`` (the
``records.json`` of ``benchmarks/accuracy_real.py --out DIR``) the landmarks
are not searched again; scans refused as "not a standing person" are drawn
without the check, with the reference points only.

The pictures show the scans: keep them out of the repository when the data's
licence says so.

    python benchmarks/real_pictures.py --scans DIR --reference FILE --out /tmp/real_pics
        [--records DIR/records.json] [--only csr0014a,csr0052a] [--workers 2]
"""

from __future__ import annotations

import argparse
import json
import multiprocessing as mp
import sys
from pathlib import Path

import numpy as np

from scanblock.reference_frame import SCAN_FILES as SCAN_SUFFIXES

GROSS_MM = 40.0
SHORT = {"back_neck": "BN", "front_neck": "FN", "side_neck_left": "SNL", "side_neck_right": "SNR",
         "shoulder_left": "SHL", "shoulder_right": "SHR", "axilla_left": "AXL", "axilla_right": "AXR",
         "bust_left": "BPL", "bust_right": "BPR", "back_waist": "BW", "front_waist": "FW",
         "side_waist_left": "SWL", "side_waist_right": "SWR"}

_REF = None


def _init(ref_path: str, subjects: list[str]) -> None:
    global _REF
    from scanblock.reference import read_reference

    _REF = read_reference(ref_path, set(subjects))
    try:
        from threadpoolctl import threadpool_limits

        globals()["_LIMIT"] = threadpool_limits(1)
    except ImportError:  # pragma: no cover
        pass


def draw(job: tuple[str, str, dict | None, str]) -> str:
    """One picture; returns a one-line status."""
    path, key, rec, out = job
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from landmarks import find_landmarks
    from scanblock.reference_frame import canonical_points
    from surfacing import NotAPersonError, ScanblockError, ScanParams, prepare_scan

    note = ""
    try:
        try:
            scan = prepare_scan(path)
        except NotAPersonError as exc:
            scan = prepare_scan(path, params=ScanParams(check_person=False))
            note = "REFUSED: " + " ".join(str(exc).split())
            rec = {"landmarks": {}, "groups": {}}
        ref = {k: np.asarray(v) for k, v in canonical_points(_REF, key, scan=scan).items()}
        if rec is None or (rec.get("status") not in (None, "ok") and not note):
            try:
                res = find_landmarks(scan)
                alg = {k: np.asarray(l.position) for k, l in res.landmarks.items() if l.found}
                groups = dict(res.factors.groups)
            except ScanblockError as exc:
                alg, groups, note = {}, {}, "REFUSED: " + " ".join(str(exc).split())
        else:
            alg = {k: np.asarray(v) for k, v in rec.get("landmarks", {}).items()}
            groups = rec.get("groups", {})
    except ScanblockError as exc:
        return f"{key}: {exc}"
    v = scan.vertices
    rng = np.random.default_rng(0)
    if len(v) > 40000:
        v = v[rng.choice(len(v), 40000, replace=False)]
    bad = sorted(k for k in ref if k in alg and np.linalg.norm(alg[k] - ref[k]) > GROSS_MM)
    fig, axes = plt.subplots(1, 3, figsize=(15, 8.6), dpi=80)
    views = (("front (looking at -Y side; subject's left on the right)", 0, 1.0),
             ("left side (front on the left)", 1, 1.0),
             ("back (subject's left on the left)", 0, -1.0))
    for ax, (title, axis, sign) in zip(axes, views):
        ax.scatter(sign * v[:, axis], v[:, 2], s=0.25, c="0.6", alpha=0.5, linewidths=0)
        for k, p in ref.items():
            if k in alg:
                q = alg[k]
                ax.plot([sign * p[axis], sign * q[axis]], [p[2], q[2]], color="0.2", lw=0.6)
        if ref:
            r = np.array(list(ref.values()))
            ax.scatter(sign * r[:, axis], r[:, 2], marker="x", s=40, c="blue", linewidths=1.3, label="reference")
        if alg:
            a = np.array(list(alg.values()))
            ax.scatter(sign * a[:, axis], a[:, 2], s=14, c="red", label="scanblock")
        for k in bad:
            q = alg[k]
            ax.annotate(SHORT.get(k, k), (sign * q[axis], q[2]), fontsize=8, color="red",
                        xytext=(4, -8), textcoords="offset points")
        ax.set_aspect("equal")
        ax.set_title(title, fontsize=9)
        ax.grid(True, lw=0.3)
        ax.set_ylim(-20, v[:, 2].max() + 30)
    axes[0].legend(loc="lower right", fontsize=8)
    fr = scan.frame
    head = (f"{key}  BMI {groups.get('bmi', '?')}  up {fr.up}  facing "
            f"({fr.facing[0]:+.2f}, {fr.facing[1]:+.2f}, {fr.facing[2]:+.2f})  stature {scan.stature:.0f} mm")
    tail = note or ("> 40 mm: " + (", ".join(SHORT.get(k, k) for k in bad) if bad else "none"))
    fig.suptitle(head + "\n" + tail, fontsize=10)
    fig.tight_layout()
    f = Path(out) / f"{key}.png"
    fig.savefig(f)
    plt.close(fig)
    return f"{key}: {f}"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scans", required=True, help="folder of scans")
    ap.add_argument("--reference", required=True, help="Size Stream landmark export or CAESAR .lnd file(s)")
    ap.add_argument("--out", required=True, help="folder for the PNGs")
    ap.add_argument("--records", help="records.json of benchmarks/accuracy_real.py (landmarks not searched again)")
    ap.add_argument("--only", help="comma-separated subject keys")
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    from scanblock.reference import read_reference, subject_id

    scans = sorted(p for p in Path(args.scans).iterdir() if p.suffix.lower() in SCAN_SUFFIXES)
    subjects = sorted({subject_id(p.name) for p in scans})
    ref = read_reference(args.reference, set(subjects))
    recs = {}
    if args.records:
        recs = {r["scan"]: r for r in json.loads(Path(args.records).read_text())["records"]}
    only = set(args.only.split(",")) if args.only else None
    Path(args.out).mkdir(parents=True, exist_ok=True)
    jobs = []
    for p in scans:
        key = ref.key_for(p.name)
        if key is None or (only is not None and key not in only):
            continue
        jobs.append((str(p), key, recs.get(p.name), args.out))
    if args.workers <= 1:
        _init(args.reference, subjects)
        it = map(draw, jobs)
    else:
        pool = mp.get_context("spawn").Pool(args.workers, initializer=_init, initargs=(args.reference, subjects))
        it = pool.imap_unordered(draw, jobs)
    for i, line in enumerate(it, 1):
        print(f"{i}/{len(jobs)} {line}", file=sys.stderr)


if __name__ == "__main__":
    main()
