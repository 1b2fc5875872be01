"""``scanblock sections``: the torso section curves of a scan, and their files
(sections.json, sections.csv, sections.png)."""

from __future__ import annotations

import os
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from surfacing import FitParams, Scan, SectionCurve, SectionParams, body_sections, prepare_scan, tape_lengths

from .output import atomic_write, write_json, write_text

#: Version of the JSON files written by scanblock.
SCHEMA_VERSION = "0.1"
#: Decimals (of a mm) of the lengths in sections.json: 0.1 micrometre, as the
#: control points; a tape girth computed another way then reads the same.
LENGTH_DECIMALS = 4
#: The lengths of each section that are rounded so.
LENGTHS_ROUNDED = ("height_mm", "girth_mm", "tape_girth_mm", "noise_mm")


@dataclass(frozen=True, eq=False)
class SectionsResult:
    """The section stage's result: the canonical scan and its torso curves."""

    scan: Scan
    curves: list[SectionCurve]
    timings: dict[str, float] = field(default_factory=dict)

    def to_dict(self) -> dict:
        """JSON-ready result; every curve also in the scan's own frame and units."""
        fr = self.scan.frame
        # 0.1 micrometre in either frame
        dec_scan = int(np.clip(round(LENGTH_DECIMALS + np.log10(fr.scale)), 4, 12))
        tape_lengths([c.curve for c in self.curves])  # every section's hull in one call
        out = []
        for c in self.curves:
            d = c.to_dict()
            d.pop("control_points_2d")
            d["height_mm"] = float(c.plane.origin[2])
            for k in LENGTHS_ROUNDED:
                d[k] = round(d[k], LENGTH_DECIMALS)
            ctrl = c.ctrl3d
            d["control_points"] = np.round(ctrl, LENGTH_DECIMALS).tolist()
            d["control_points_scan"] = np.round(fr.to_scan(ctrl), dec_scan).tolist()
            out.append(d)
        return {
            "schema": f"scanblock.sections/{SCHEMA_VERSION}",
            "source": self.scan.source,
            "units": fr.units,
            "frame": fr.to_dict(),
            "canonical_frame": "mm, Z up, floor z=0, subject facing -Y, subject's left +X",
            "stature_mm": self.scan.stature,
            "crotch_height_mm": self.scan.crotch_height,
            "cleaning": self.scan.report.to_dict(),
            "sections_note": "periodic cubic B-splines on uniform knots 0..1: control_points "
                             "(canonical mm) and control_points_scan (scan frame and units) "
                             "are the K poles; repeat the first three to get the unclamped form",
            "sections": out,
        }


def run_sections(path: str | os.PathLike, units: str | None = None, up: str | None = None,
                 facing: str | None = None, sections: SectionParams = SectionParams(),
                 fit: FitParams = FitParams()) -> SectionsResult:
    """Load a scan and fit its torso sections from crotch to head top.

    Raises:
        surfacing.ScanError subclasses on user errors.
    """
    t0 = time.perf_counter()
    scan = prepare_scan(path, units=units, up=up, facing=facing)
    t1 = time.perf_counter()
    _, curves = body_sections(scan, sections, fit)
    t2 = time.perf_counter()
    return SectionsResult(scan, curves, {"load_frame_s": t1 - t0, "sections_fit_s": t2 - t1})


def sections_of(result) -> SectionsResult:
    """The torso sections of a landmark run (its 2 mm stack, already cut and
    partly fitted) as a :class:`SectionsResult`, without loading the scan again."""
    body = result.body
    curves = [c for c in body.torsos(range(len(body.stack))) if c is not None]
    return SectionsResult(result.scan, curves, {})


def sections_csv(result: SectionsResult) -> str:
    """One row per torso section: height, girth, tape girth, bridged flag."""
    rows = ["height_mm,girth_mm,tape_girth_mm,bridged,noise_mm"]
    tape_lengths([c.curve for c in result.curves])  # every section's hull in one call
    for c in result.curves:
        rows.append(f"{c.plane.origin[2]:.2f},{c.girth:.2f},{c.tape_girth:.2f},{int(c.bridged)},{c.curve.noise:.3f}")
    return "\n".join(rows) + "\n"


#: Margins of sections.png, fractions of the figure (fixed: a tight layout would
#: cost more than the drawing).
SECTIONS_MARGINS = {"left": 0.04, "right": 0.99, "bottom": 0.06, "top": 0.92, "wspace": 0.12}
#: Most scan points drawn in each view of sections.png (every k-th, deterministic).
SECTIONS_MAX_POINTS = 30_000
#: Diameter of a scan point in sections.png, points (drawn as one batch of markers,
#: faster than a scatter).
SECTIONS_POINT_SIZE = 1.5
#: About this many sections are drawn in the top view of sections.png.
TOP_VIEW_CURVES = 12


def plot_sections(result: SectionsResult, path: str | os.PathLike, every: int = 5) -> None:
    """Front and side views of the torso curves over the scan, and a top view of
    a dozen of them, written as PNG (matplotlib without pyplot)."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib import colormaps
    from matplotlib.collections import LineCollection
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D

    v = result.scan.vertices
    sub = v[:: max(1, len(v) // SECTIONS_MAX_POINTS)]
    fig = Figure(figsize=(15, 9), dpi=110)
    axes = fig.subplots(1, 3)
    views = [(0, 2, "front (x, z)"), (1, 2, "side (y, z)")]
    u = np.linspace(0, 1, 200)
    drawn = result.curves[::every]
    pts = [c.points3d(u) for c in drawn]
    colours = ["tab:red" if c.bridged else "tab:blue" for c in drawn]
    for ax, (i, j, title) in zip(axes[:2], views):
        ax.plot(sub[:, i], sub[:, j], linestyle="none", marker="o", markersize=SECTIONS_POINT_SIZE,
                markeredgewidth=0, color="0.8")
        ax.add_collection(LineCollection([p[:, [i, j]] for p in pts], colors=colours, linewidths=0.6))
        ax.set_aspect("equal")
        ax.set_title(title)
        ax.set_xlabel("mm")
    ax = axes[2]
    cmap = colormaps["viridis"]
    n = len(result.curves)
    top = result.curves[:: max(1, n // TOP_VIEW_CURVES)]
    tints = [cmap(k / TOP_VIEW_CURVES) for k in range(len(top))]
    ax.add_collection(LineCollection([c.curve.sample(300)[:, :2] for c in top], colors=tints, linewidths=1.0))
    ax.autoscale_view()
    ax.legend(handles=[Line2D([], [], color=t, lw=1.0, label=f"z={c.plane.origin[2]:.0f}") for t, c in zip(tints, top)],
              fontsize=6, loc="upper right")
    ax.set_aspect("equal")
    ax.set_title("top view (x, y), torso B-splines")
    fig.suptitle(f"{Path(result.scan.source).name}: {n} torso sections (blue; red = bridged over a hole)")
    fig.subplots_adjust(**SECTIONS_MARGINS)
    atomic_write(path, lambda tmp: fig.savefig(tmp, format="png"))


def write_sections(result: SectionsResult, out_dir: str | os.PathLike, picture: bool = True) -> list[Path]:
    """Write sections.json, sections.csv and (optionally) sections.png."""
    out = Path(out_dir)
    data = result.to_dict()
    csv = sections_csv(result)
    files = [out / "sections.json", out / "sections.csv"]
    write_json(files[0], data, indent=None)
    write_text(files[1], csv)
    if picture:
        files.append(out / "sections.png")
        plot_sections(result, files[-1])
    return files
