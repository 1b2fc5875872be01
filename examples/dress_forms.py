#!/usr/bin/env python3
"""Dress forms of a size chart's five sizes: for each size the template
torso morphed to the size's measurements, closed into a solid and written
as STEP and STL, with each form's measurements.

    python examples/dress_forms.py [--out DIR] [--chart CHART.csv | --table BATCH/measurements.csv]

The chart: your own (``--chart``: a ``size`` column, then measurement IDs:
``bust_girth``, ``waist_girth``, ``hip_girth``, ``underbust_girth``,
``stature``, ``LEVEL_height``); or made from a ``scanblock batch`` table
(``--table``: the bust girth spaced at the 10th-90th percentiles, every
other measurement on its line, :func:`patterns.grading.size_chart`); or, by
default, five sizes spanning the three bundled sample bodies (thin, between,
average, between, high-BMI).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
#: What the forms follow.
IDS = ("stature", "bust_girth", "underbust_girth", "waist_girth", "hip_girth", "hip_height", "waist_height",
       "bust_height", "axilla_height")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="dress_forms", help="output folder (default %(default)s)")
    ap.add_argument("--chart", help="a size chart CSV")
    ap.add_argument("--table", help="a scanblock batch measurements.csv to make the chart from")
    args = ap.parse_args()

    import scanblock
    from landmarks import dress_form, from_measurements, solid_volume, write_dress_form, write_stl
    from patterns.grading import SizeChart, size_chart

    if args.chart:
        chart = SizeChart.from_csv(Path(args.chart).read_text(encoding="utf-8"))
    elif args.table:
        import csv

        with open(args.table, newline="", encoding="utf-8") as fh:
            rows = [{k: float(r[k]) if r.get(k) not in (None, "") else None for k in IDS} for r in csv.DictReader(fh)]
        chart = size_chart(rows, IDS, key="bust_girth", n_sizes=5)
    else:
        bodies = []
        for name in ("female_thin", "female_average", "female_high_bmi"):
            ms = scanblock.measure(scanblock.find_landmarks(scanblock.prepare_scan(ROOT / "examples" / "data" /
                                                                                  f"{name}.ply")))
            bodies.append({k: ms.value(k) for k in IDS})
        mid = [{k: 0.5 * (a[k] + b[k]) for k in IDS} for a, b in zip(bodies, bodies[1:])]
        values = dict(zip(("XS", "S", "M", "L", "XL"), (bodies[0], mid[0], bodies[1], mid[1], bodies[2])))
        chart = SizeChart(tuple(values), "M", "bust_girth", values)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    summary = {}
    for size in chart.sizes:
        torso = from_measurements(chart.values[size])
        surf = torso.to_surface()
        solid = dress_form(surf)
        write_dress_form(solid, out / f"dress_form_{size}.step")
        write_stl(*torso.mesh(surf), out / f"dress_form_{size}.stl")
        summary[size] = {"wanted": chart.values[size], "measured": torso.measure(),
                         "volume_litres": solid_volume(solid) / 1e6, "valid": bool(solid.is_valid)}
        m = summary[size]["measured"]
        print(f"size {size}: bust {m['bust_girth']:.1f}, waist {m['waist_girth']:.1f}, hip {m['hip_girth']:.1f} mm, "
              f"{summary[size]['volume_litres']:.2f} l -> {out}/dress_form_{size}.step, .stl")
    (out / "dress_forms.json").write_text(json.dumps(summary, indent=1), encoding="utf-8")


if __name__ == "__main__":
    main()
