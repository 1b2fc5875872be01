"""The files of one scan's results: the blocks in every pattern format,
the body as CAD files, and the measurement files for pattern software.
Each file is written atomically (:mod:`.output`)."""

from __future__ import annotations

import os
from dataclasses import asdict
from pathlib import Path
from typing import Callable

import numpy as np

from landmarks import CATALOGUE, LandmarkResult, MeasurementSet, body_surfaces, cad_document
from patterns import (
    BLOCKS,
    Block,
    to_freesewing,
    to_seamly2d,
    to_valentina,
    to_valentina_pattern,
    valentina_names,
    to_svg,
    write_aama,
    write_block_step,
    write_pdf,
    write_pdf_tiled,
    write_plain,
)
from surfacing import WRITERS, BSplineSurface, ParameterError

from .options import parse_choices
from .output import atomic_write, write_json, write_text

#: Block format -> the files it writes (named from the block's file stem), each with its
#: writer(block, path, seam_allowance_mm).
BLOCK_FORMATS: dict[str, dict[str, Callable[[Block, str, float], None]]] = {
    "dxf": {"{stem}_aama.dxf": write_aama, "{stem}.dxf": write_plain},
    "step": {"{stem}.step": lambda block, f, sa: write_block_step(block, f)},
    "svg": {"{stem}.svg": lambda block, f, sa: Path(f).write_text(to_svg(block, sa), encoding="utf-8")},
    "pdf": {"{stem}.pdf": write_pdf, "{stem}_a4.pdf": write_pdf_tiled},
    # patterns whose points are formulas of the measurements: written by write_block_files (they need the block's kind)
    "val": {"{stem}.val": None},  # Valentina
    "sm2d": {"{stem}.sm2d": None},  # Seamly2D
}
#: The formats ``scanblock run`` writes (a pattern takes a few seconds a block: ``scanblock block --format val,sm2d``).
RUN_FORMATS = ("dxf", "step", "svg", "pdf")
#: Block name (:data:`patterns.BLOCKS`) -> the stem of its files ("block" for
#: the bodice: block.dxf, block_aama.dxf, ...).
BLOCK_STEMS = {"bodice": "block", "sleeve": "sleeve", "skirt": "skirt", "torso": "torso"}
#: CAD format of ``scanblock export`` -> its file name (the CAD writers are :data:`surfacing.WRITERS`).
CAD_FILES = {"step": "body.step", "iges": "body.igs", "3dm": "body.3dm", "json": "landmarks.json",
             "csv": "landmarks.csv"}


def parse_formats(text: str) -> list[str]:
    """Block formats: ``"dxf,svg"`` -> ["dxf", "svg"]."""
    return parse_choices(text, BLOCK_FORMATS)


def parse_cad_formats(text: str) -> list[str]:
    """CAD formats: ``"step,3dm"`` -> ["step", "3dm"]."""
    return parse_choices(text, CAD_FILES)


def write_block_files(block: Block, out: str | os.PathLike, formats: list[str],
                      seam_allowance_mm: float = 0.0, stem: str = "block") -> list[Path]:
    """Write the block in the given formats (each file atomically) and
    ``STEM.json``, the files named from ``stem`` (:data:`BLOCK_STEMS`).  The
    ``val`` (``sm2d``) format writes a Valentina (Seamly2D) pattern whose
    points are formulas of the measurements of ``SUBJECT.vit``
    (``SUBJECT.smis``), which it writes beside it."""
    d = Path(out)
    files = []
    for fmt in formats:
        for name, writer in BLOCK_FORMATS[fmt].items():
            f = d / name.format(stem=stem)
            if fmt in ("val", "sm2d"):
                files += _write_pattern(block, f, stem, fmt)
                continue
            atomic_write(f, lambda tmp, writer=writer: writer(block, tmp, seam_allowance_mm))
            files.append(f)
    write_json(d / f"{stem}.json", block_to_dict(block, seam_allowance_mm))
    files.append(d / f"{stem}.json")
    return files


def _write_pattern(block: Block, f: Path, stem: str, fmt: str) -> list[Path]:
    """``STEM.val`` and the ``SUBJECT.vit`` its formulas refer to, or
    ``STEM.sm2d`` and ``SUBJECT.smis``; a measurement file already there (a
    run's) is kept: it holds every measurement, the unknown ones as custom."""
    kind = {v: k for k, v in BLOCK_STEMS.items()}[stem]
    m = f.parent / f"{block.subject or 'measurements'}.{'vit' if fmt == 'val' else 'smis'}"
    names = {k: n for k, n in valentina_names(CATALOGUE).items() if k in block.measurements}
    text = to_valentina_pattern(block, BLOCKS[kind], block.measurements, names, m.name, block.options, fmt)
    if not m.exists():
        write = to_valentina if fmt == "val" else to_seamly2d
        write_text(m, write(block.measurements, CATALOGUE, block.subject, custom=True))
    write_text(f, text)
    return [f, m]


def block_to_dict(block: Block, seam_allowance_mm: float = 0.0) -> dict:
    """The block's pieces (named points, dart, notch and edge lengths) and checks, JSON-ready."""
    def clean(v):
        if isinstance(v, dict):
            return {k: clean(x) for k, x in v.items()}
        if isinstance(v, (np.floating, float)):
            return float(v)
        return v

    parts = {}
    for p in block.parts:
        parts[p.name] = {
            "points_mm": {k: [float(v[0]), float(v[1])] for k, v in p.points.items()},
            "edges_mm": {k: e.length for k, e in p.edges.items()},
            "darts": {dd.name: {"intake_mm": dd.intake, "length_mm": dd.length, "angle_deg": dd.angle_deg}
                      for dd in p.darts},
            "notches": [n.name for n in p.notches], "quantity": p.quantity, "on_fold": p.on_fold,
            "area_mm2": p.area, "measurements": list(p.measurements)}
    return {"schema": "scanblock.block/0.1", "subject": block.subject, "seam_allowance_mm": seam_allowance_mm,
            "options": asdict(block.options), "measurements": block.measurements, "parts": parts,
            "checks": clean(block.checks), "warnings": list(block.warnings)}


def write_cad_files(result: LandmarkResult, out: str | os.PathLike, formats: list[str], frame: str = "canonical",
                    with_scan: bool = False, surfaces: dict[str, BSplineSurface] | None = None) -> list[Path]:
    """Write the chosen CAD files of a landmark result (and surfaces.json); returns the paths."""
    if frame not in ("canonical", "scan"):
        raise ParameterError("--frame must be canonical or scan")
    d = Path(out)
    need_geometry = any(f in WRITERS for f in formats)
    surfs = surfaces if surfaces is not None else (body_surfaces(result) if need_geometry else {})
    doc = cad_document(result, surfs, frame, with_scan=with_scan) if need_geometry else None
    files = []
    for fmt in formats:
        f = d / CAD_FILES[fmt]
        if fmt in WRITERS:
            atomic_write(f, lambda tmp, fmt=fmt: WRITERS[fmt][1](doc, tmp))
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


def seamly2d_text(ms: MeasurementSet) -> str:
    """The measurements as a Seamly2D individual measurement file (text):
    those Seamly2D knows by name, and the others as custom ``@id`` ones."""
    return to_seamly2d(ms.flat(), CATALOGUE, ms.source, custom=True)


def valentina_text(ms: MeasurementSet) -> str:
    """The measurements as a Valentina individual measurement file (text):
    those Valentina knows by name, and the others as custom ``@id`` ones."""
    return to_valentina(ms.flat(), CATALOGUE, ms.source, custom=True)


def freesewing_set(ms: MeasurementSet) -> dict:
    """The measurements as a FreeSewing measurement set (JSON-ready)."""
    return to_freesewing(ms.flat(), CATALOGUE, ms.source)


def write_measurement_files(ms: MeasurementSet, out: str | os.PathLike, subject: str) -> list[Path]:
    """measurements.json, measurements.csv, SUBJECT.smis (Seamly2D), SUBJECT.vit
    (Valentina) and freesewing.json in ``out``."""
    d = Path(out)
    files = [d / "measurements.json", d / "measurements.csv", d / f"{subject}.smis", d / f"{subject}.vit",
             d / "freesewing.json"]
    write_json(files[0], ms.to_dict())
    write_text(files[1], ms.to_csv())
    write_text(files[2], seamly2d_text(ms))
    write_text(files[3], valentina_text(ms))
    write_json(files[4], freesewing_set(ms))
    return files
