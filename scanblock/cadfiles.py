"""``scanblock export``: the landmarks, curves and body surfaces as CAD files."""

from __future__ import annotations

import os
from pathlib import Path

from surfacing import ParameterError

from .output import atomic_write, write_json, write_text

#: Formats of ``scanblock export`` and their file names.
CAD_FORMATS = {"step": "body.step", "iges": "body.igs", "3dm": "body.3dm", "json": "landmarks.json",
               "csv": "landmarks.csv"}


def parse_cad_formats(text: str) -> list[str]:
    """CAD formats: ``"step,3dm"`` -> ["step", "3dm"]."""
    from .blocks import parse_choices

    return parse_choices(text, CAD_FORMATS)


def write_cad_files(result, out: str | os.PathLike, formats: list[str], frame: str = "canonical",
                    with_scan: bool = False, surfaces: dict | None = None) -> list[Path]:
    """Write the chosen CAD files of a landmark result; returns the paths."""
    from landmarks.cad import body_surfaces, export_items, write_3dm, write_iges, write_step

    if frame not in ("canonical", "scan"):
        raise ParameterError("--frame must be canonical or scan")
    d = Path(out)
    need_geometry = any(f in formats for f in ("step", "iges", "3dm"))
    surfs = surfaces if surfaces is not None else (body_surfaces(result) if need_geometry else {})
    items = export_items(result, surfs, frame) if need_geometry else None
    units = result.scan.frame.units if frame == "scan" else "mm"
    mesh = None
    if with_scan and result.scan.faces is not None:
        v = result.scan.vertices if frame == "canonical" else result.scan.frame.to_scan(result.scan.vertices)
        mesh = (v, result.scan.faces)
    files = []
    for fmt in formats:
        f = d / CAD_FORMATS[fmt]
        if fmt == "step":
            atomic_write(f, lambda tmp: write_step(items, tmp, Path(result.scan.source).stem))
        elif fmt == "iges":
            atomic_write(f, lambda tmp: write_iges(items, tmp))
        elif fmt == "3dm":
            atomic_write(f, lambda tmp: write_3dm(items, tmp, units, mesh))
        elif fmt == "json":
            write_json(f, result.to_dict())
        else:
            write_text(f, result.to_csv())
        files.append(f)
    if surfs:
        write_json(d / "surfaces.json", {k: {"label": s.label, "z_range_mm": list(s.z_range),
                                             "control_points": list(s.ctrl.shape[:2]),
                                             "bridged_sections": s.bridged_sections,
                                             "deviation_mm": s.deviation} for k, s in surfs.items()})
        files.append(d / "surfaces.json")
    return files
