"""Sensitivity of the landmarks on real scans to each parameter of the method.

Every numeric parameter of the landmark groups (stack, neck, armscye, waist,
bust, back) is moved by ``--factor`` down and up from its default (a
``(from, to)`` range is widened and narrowed by that fraction of its width,
any other tuple scaled; a value of 0 moves by that fraction of 10), each
choice is tried in turn, one parameter at a time; a variant outside its range
is clipped to it, and one the range checks refuse is listed as skipped.  Every variant
runs on the same scans (``--every N``: every N-th of the sorted scans) with
the default profile, against the reference (a Size Stream export or CAESAR
``.lnd`` files), and the table lists, per variant, the landmarks whose
height SD moved by at least ``--sd-step`` mm, whose gross failures (a height
more than 40 mm beyond the landmark's median offset) or missing points
changed:

    python benchmarks/sensitivity_real.py --scans DIR --reference FILE --out FILE.md
        [--every 5] [--factor 0.3] [--workers 2] [--only neck,waist]

A variant that is clearly better on the real scans than the default marks a
constant the real scans disagree with.  The data stay where they are: only
aggregates go to ``--out``.
"""

from __future__ import annotations

import argparse
import multiprocessing as mp
import sys
import time
from dataclasses import fields
from pathlib import Path

import numpy as np

import accuracy_real  # the reference loaded once per worker, the gross-failure distance
from scanblock.reference import SIZESTREAM_IDS

GROUPS = ("stack", "neck", "armscye", "waist", "bust", "back")
#: The landmarks compared: those Size Stream's export names, in its order.
IDS = tuple(dict.fromkeys(SIZESTREAM_IDS.values()))
GROSS_MM = accuracy_real.GROSS_MM


def _spec(group, name: str):
    """The range declared on a parameter's field (:mod:`surfacing.params`)."""
    from surfacing.params import spec_of

    return spec_of(type(group), name)


def _bounds(group, name: str) -> tuple[float, float]:
    """The numeric range of a scalar parameter (inf where open)."""
    b = _spec(group, name)
    lo = None if b is None else (b.ge if b.ge is not None else b.gt)
    hi = None if b is None else (b.le if b.le is not None else b.lt)
    return (-np.inf if lo is None else float(lo)), (np.inf if hi is None else float(hi))


def variants(factor: float, only: tuple[str, ...] = GROUPS) -> tuple[list[tuple[str, object]], list[str]]:
    """The variants of the parameters of the groups ``only``.

    Args:
        factor: relative move of each value.
        only: parameter groups.

    Returns:
        ((group.name, value) of every variant, in the defaults' order;
        "group.name = value" of each variant the range checks refused)
    """
    from landmarks import LandmarkParams
    from surfacing import ParameterError

    p = LandmarkParams()
    out: list[tuple[str, object]] = []
    skipped: list[str] = []
    for gname in only:
        g = getattr(p, gname)
        for f in fields(g):
            key, v = f"{gname}.{f.name}", getattr(g, f.name)
            choices = getattr(_spec(g, f.name), "choices", None)
            cands: list[object] = []
            if isinstance(v, str):
                cands = [c for c in (choices or ()) if c != v]
            elif isinstance(v, bool):
                cands = [not v]
            elif isinstance(v, (int, float)):
                lo, hi = _bounds(g, f.name)
                step = factor * abs(v) if v else factor * 10.0
                for x in (v - step, v + step):
                    x = float(np.clip(x, lo, hi))
                    cands.append(int(round(x)) if isinstance(v, int) else x)
            elif isinstance(v, tuple) and len(v) == 2 and getattr(_spec(g, f.name), "ordered", False):
                w = factor * 0.5 * (v[1] - v[0])
                cands = [(v[0] - w, v[1] + w), (v[0] + w, v[1] - w)]
            elif isinstance(v, tuple):
                cands = [tuple(x * (1 - factor) for x in v), tuple(x * (1 + factor) for x in v)]
            for c in cands:
                if c == v or any(k == key and c == x for k, x in out):
                    continue
                try:
                    p.with_overrides({key: c})
                except ParameterError:
                    skipped.append(f"{key} = {c}")
                    continue
                out.append((key, c))
    return out, skipped


def process(args: tuple[str, str, list]) -> dict:
    """One scan: the reference heights and, per variant (None: the defaults), the
    landmark heights (NaN where missing); never raises."""
    path, key, vars_ = args
    from landmarks import LandmarkParams, find_landmarks
    from scanblock.reference_frame import canonical_points
    from surfacing import ScanblockError, prepare_scan

    rec: dict = {"key": key, "heights": {}}
    try:
        scan = prepare_scan(path)
        ref = canonical_points(accuracy_real._REF, key, scan=scan)
    except Exception as exc:  # noqa: BLE001 -- a scan that fails is reported, not fatal
        rec["error"] = f"{type(exc).__name__}: {exc}"
        return rec
    rec["reference"] = [float(ref[k][2]) if k in ref else np.nan for k in IDS]
    for i, var in enumerate([None, *vars_]):
        try:
            params = LandmarkParams() if var is None else LandmarkParams().with_overrides({var[0]: var[1]})
            lm = find_landmarks(scan, params, profile="none").landmarks
            rec["heights"][i] = [float(lm[k].position[2]) if lm[k].found else np.nan for k in IDS]
        except ScanblockError:
            rec["heights"][i] = [np.nan] * len(IDS)
        except Exception as exc:  # noqa: BLE001 -- a variant that crashes is reported, not fatal
            rec.setdefault("crashed", {})[i] = f"{type(exc).__name__}: {exc}"
            rec["heights"][i] = [np.nan] * len(IDS)
    return rec


def scores(records: list[dict], i: int) -> dict[str, tuple[float, int, int]]:
    """Per landmark: (height SD, gross failures, missing) of variant ``i``
    against the reference; a landmark the reference lacks is not counted."""
    out = {}
    for j, lid in enumerate(IDS):
        rows = [r for r in records if "reference" in r and np.isfinite(r["reference"][j])]
        d = np.array([r["heights"][i][j] - r["reference"][j] for r in rows])
        ok = np.isfinite(d)
        med = np.median(d[ok]) if ok.any() else np.nan
        out[lid] = (float(np.std(d[ok], ddof=1)) if ok.sum() > 1 else np.nan,
                    int(np.sum(np.abs(d[ok] - med) > GROSS_MM)), int(np.sum(~ok)))
    return out


def table(records: list[dict], vars_: list, sd_step: float) -> str:
    """The Markdown tables: the defaults' scores, every variant's changes, the
    variants better than the defaults.

    Args:
        records: :func:`process` of each scan.
        vars_: the variants, in the records' order (after the defaults).
        sd_step: the smallest height SD change listed, mm.
    """
    base = scores(records, 0)
    lines = ["| parameter | value | landmarks that moved: SD default -> variant (gross, missing) | SD sum change |",
             "| --- | --- | --- | --- |"]
    better = []
    for i, (key, val) in enumerate(vars_, 1):
        s = scores(records, i)
        moved, dsum = [], 0.0
        for lid in IDS:
            (sd0, g0, m0), (sd1, g1, m1) = base[lid], s[lid]
            dsum += (sd1 - sd0) if np.isfinite(sd1) and np.isfinite(sd0) else 0.0
            if abs(sd1 - sd0) >= sd_step or g1 != g0 or m1 != m0:
                extra = "".join([f", gross {g0}->{g1}" if g1 != g0 else "", f", missing {m0}->{m1}" if m1 != m0 else ""])
                moved.append(f"{lid} {sd0:.1f}->{sd1:.1f}{extra}")
        crashed = sum(1 for r in records if i in r.get("crashed", {}))
        if crashed:
            moved.append(f"crashed on {crashed} scans")
        val_s = f"({', '.join(f'{x:g}' for x in val)})" if isinstance(val, tuple) else (
            f"{val:g}" if isinstance(val, float) else str(val))
        lines.append(f"| `{key}` | {val_s} | {'; '.join(moved) or 'none'} | {dsum:+.1f} |")
        gross = sum(s[l][1] - base[l][1] for l in IDS)
        miss = sum(s[l][2] - base[l][2] for l in IDS)
        if moved and dsum < -sd_step and gross <= 0 and miss <= 0:
            better.append(f"- `{key}` = {val_s}: SD sum {dsum:+.1f} mm, gross {gross:+d}, missing {miss:+d}")
    head = ["| landmark | height SD | gross | missing |", "| --- | --- | --- | --- |"]
    head += [f"| {lid} | {base[lid][0]:.1f} | {base[lid][1]} | {base[lid][2]} |" for lid in IDS]
    return "\n".join(["## Defaults", "", *head, "", "## Variants", "", *lines, "",
                      "## Variants better on these scans (SD sum down, no more gross or missing)", "",
                      *(better or ["none"]), ""])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--scans", required=True, help="folder of scans")
    ap.add_argument("--reference", required=True, help="Size Stream export or CAESAR .lnd file(s)")
    ap.add_argument("--out", required=True, help="markdown file for the table")
    ap.add_argument("--every", type=int, default=5, help="every N-th scan of the sorted folder (default 5)")
    ap.add_argument("--factor", type=float, default=0.3, help="relative move of each parameter (default 0.3)")
    ap.add_argument("--sd-step", type=float, default=0.5, help="height SD change listed, mm (default 0.5)")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--only", default=",".join(GROUPS), help="comma-separated parameter groups")
    a = ap.parse_args()
    from scanblock.reference import read_reference, subject_id
    from scanblock.reference_frame import SCAN_FILES

    scans = sorted(p for p in Path(a.scans).iterdir() if p.suffix.lower() in SCAN_FILES)[:: a.every]
    subjects = sorted({subject_id(p.name) for p in scans})
    ref = read_reference(a.reference, set(subjects))
    vars_, skipped = variants(a.factor, tuple(a.only.split(",")))
    jobs = [(str(p), ref.key_for(p.name), vars_) for p in scans if ref.key_for(p.name) is not None]
    print(f"{len(jobs)} scans x {len(vars_) + 1} parameter sets", file=sys.stderr)
    t0 = time.perf_counter()
    with mp.get_context("spawn").Pool(a.workers, initializer=accuracy_real._init, initargs=(a.reference, subjects)) as pool:
        records = []
        for k, rec in enumerate(pool.imap_unordered(process, jobs), 1):
            records.append(rec)
            print(f"\r{k}/{len(jobs)} scans, {time.perf_counter() - t0:.0f} s", end="", file=sys.stderr, flush=True)
    print(file=sys.stderr)
    refused = sorted(r["key"] for r in records if "error" in r)
    text = "\n".join([
        f"<!-- made by: python benchmarks/sensitivity_real.py --scans DEV --reference REF --every {a.every} "
        f"--factor {a.factor:g} --sd-step {a.sd_step:g} --only {a.only} --out FILE; aggregates only "
        f"(data licence) -->", "",
        "# Sensitivity of the landmarks on real scans to each parameter", "",
        f"{len(records)} scans (1 in {a.every} of {Path(a.scans).name}, sorted), {len(vars_)} variants, "
        f"one parameter "
        f"moved at a time by {a.factor:g} (pairs widened and narrowed), default profile `none`. Height SD against "
        f"the reference (mm), gross: a height more than {GROSS_MM:g} mm beyond the landmark's median offset. "
        f"Scans that failed: {', '.join(refused) or 'none'}. Variants the range checks refused: "
        f"{'; '.join(skipped) or 'none'}. A scan refused with a variant counts its landmarks as missing. "
        f"{time.perf_counter() - t0:.0f} s.", "",
        table([r for r in records if "error" not in r], vars_, a.sd_step)])
    Path(a.out).write_text(text)
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
