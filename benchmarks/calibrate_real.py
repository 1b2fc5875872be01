#!/usr/bin/env python3
"""Leave-one-subject-out calibration on real scans: how a profile calibrated
on the others does on a subject it has not seen.

Reads the ``records.json`` of ``benchmarks/accuracy_real.py --profile none
--sweep --out DIR`` (uncorrected heights, the heights found with each girth
deviation, the shape groups and the reference points of every scan).  For each
subject (scans of one person, e.g. ``csr0053a-F-LRSnp`` and
``csr0053a-F-LRSnp-Bust``, are left out together) a profile is calibrated on
all the other subjects with :func:`landmarks.calibrate.calibrate` (the
procedure of ``scanblock calibrate``) and applied to its heights
(:func:`landmarks.calibrate.apply_heights`, and its horizontal offsets
added: not put back on the surface as the pipeline puts them); the tables are those of
``accuracy_real.py``.  ``--profile-out`` also writes the profile calibrated on
every subject, which ``scanblock calibrate SCANS --reference FILE`` reproduces.

The data stay where they are: keep the tables out of the repository when
the data's licence forbids more than aggregates (per-scan rows name subjects:
``--aggregate`` leaves them out).

    python benchmarks/accuracy_real.py --scans DIR --reference FILE --sweep --out /tmp/real
    python benchmarks/calibrate_real.py --records /tmp/real/records.json [--out table.md] [--aggregate]
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
from accuracy_real import report  # noqa: E402


def samples_of(records: list[dict]) -> list:
    """Calibration samples of the processed scans that have reference points."""
    from landmarks.calibrate import Sample

    out = []
    for r in records:
        if r.get("status") != "ok" or not r.get("reference"):
            continue
        variants = {par: {float(v): h for v, h in vals.items()} for par, vals in r.get("variants", {}).items()}
        xy = {k: (float(p[0]), float(p[1])) for k, p in r["landmarks"].items() if p is not None}
        out.append(Sample(r["key"], r["groups"], dict(r["uncorrected_z"]),
                          {k: float(p[2]) for k, p in r["reference"].items()}, variants,
                          xy, {k: (float(p[0]), float(p[1])) for k, p in r["reference"].items()}))
    return out


def cross_validated(records: list[dict]) -> tuple[list[dict], dict[str, int]]:
    """The records with every height corrected by the profile of the other
    subjects; and how often each parameter rule was chosen."""
    from landmarks.calibrate import apply_heights, calibrate, horizontal_offsets
    from scanblock.reference import subject_id

    samples = samples_of(records)
    by_key = {s.name: s for s in samples}
    subject = {s.name: subject_id(s.name) for s in samples}
    chosen: dict[str, int] = {}
    profiles = {}
    out = []
    for r in records:
        s = by_key.get(r.get("key"))
        if s is None:
            out.append(r)
            continue
        sid = subject[s.name]
        if sid not in profiles:
            profiles[sid] = calibrate([q for q in samples if subject[q.name] != sid])
            for rule in profiles[sid].rules:
                if rule.parameter is not None:
                    k = f"{rule.parameter} = {rule.value:g} for {', '.join(rule.landmarks)}"
                    chosen[k] = chosen.get(k, 0) + 1
        z = apply_heights(profiles[sid], s.groups, s.measured, s.variants)
        dxy = horizontal_offsets(profiles[sid], s.groups)
        lm = {}
        for k, p in r["landmarks"].items():
            dx, dy = dxy.get(k, (0.0, 0.0))
            lm[k] = [p[0] + dx, p[1] + dy, float(z[k])] if k in z else p
        out.append({**r, "landmarks": lm})
    return out, chosen


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--records", required=True, help="records.json of accuracy_real.py --profile none --sweep")
    ap.add_argument("--out", help="also write the tables here (.md)")
    ap.add_argument("--aggregate", action="store_true", help="leave out the per-scan failure rows")
    ap.add_argument("--profile-out", help="write the profile calibrated on every subject here (TOML)")
    ap.add_argument("--name", default="sizestream", help="that profile's name (default %(default)s)")
    args = ap.parse_args()
    d = json.loads(Path(args.records).read_text())
    if d.get("profile") != "none":
        raise SystemExit("calibrate_real: the records must come from --profile none")
    records = d["records"]
    if not any(r.get("variants") for r in records):
        raise SystemExit("calibrate_real: the records hold no girth-deviation sweep (run accuracy_real.py --sweep)")
    cv, chosen = cross_validated(records)
    label = "none + leave-one-subject-out calibration (parameter rules chosen: " + (
        ", ".join(f"{k} in {n} profiles" for k, n in sorted(chosen.items())) or "none") + ")"
    text = report(cv, d["reference"], label, per_scan=not args.aggregate)
    print(text)
    if args.out:
        Path(args.out).write_text(text)
    if args.profile_out:
        from landmarks.calibrate import calibrate, profile_to_toml

        prof = calibrate(samples_of(records), name=args.name, parameters=d.get("parameters") or {})
        Path(args.profile_out).write_text(profile_to_toml(prof))


if __name__ == "__main__":
    main()
