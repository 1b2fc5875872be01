"""``scanblock block`` and ``scanblock run``: the bodice block from a scan or a
measurement file, and the whole pipeline in one command."""

from __future__ import annotations

import json
import os
from pathlib import Path

from surfacing import ParameterError, ScanNotFoundError

from .output import atomic_write, write_json, write_text

#: Output formats of ``scanblock block`` and the files each writes.
FORMATS = {
    "dxf": ("block_aama.dxf", "block.dxf"),
    "step": ("block.step",),
    "svg": ("block.svg",),
    "pdf": ("block.pdf", "block_a4.pdf"),
}


#: Largest seam allowance accepted (mm).
MAX_SEAM_ALLOWANCE_MM = 50.0


def check_seam_allowance(mm: float) -> None:
    """A seam allowance outside 0..MAX_SEAM_ALLOWANCE_MM is a user error."""
    if not 0.0 <= mm <= MAX_SEAM_ALLOWANCE_MM:
        raise ParameterError(f"--seam-allowance must be between 0 and {MAX_SEAM_ALLOWANCE_MM:g} mm, got {mm}")


def parse_choices(text: str, choices, option: str = "--format") -> list[str]:
    """``"dxf,svg"`` -> ["dxf", "svg"]; names not in ``choices`` are a user error."""
    items = [t.strip().lower() for t in text.split(",") if t.strip()]
    bad = [t for t in items if t not in choices]
    if bad or not items:
        raise ParameterError(f"{option} takes a comma list of {', '.join(choices)}; got {text!r}")
    return items


def parse_formats(text: str) -> list[str]:
    """Block formats: ``"dxf,svg"`` -> ["dxf", "svg"]."""
    return parse_choices(text, FORMATS)


def block_options(assignments: list[str]):
    """BlockOptions with ``name=value`` overrides (user errors as ParameterError)."""
    from dataclasses import fields, replace

    from patterns import BlockError, BlockOptions

    names = {f.name for f in fields(BlockOptions)}
    kw = {}
    for a in assignments:
        k, sep, v = a.partition("=")
        k = k.strip()
        if not sep or k not in names:
            raise ParameterError(f"--option takes NAME=VALUE with NAME one of {', '.join(sorted(names))}; got {a!r}")
        try:
            kw[k] = float(v)
        except ValueError:
            raise ParameterError(f"--option {k}: {v!r} is not a number") from None
    try:
        return replace(BlockOptions(), **kw)
    except BlockError as exc:
        raise ParameterError(str(exc)) from None


def measurement_values(path: str | os.PathLike) -> tuple[dict, str]:
    """``{id: value}`` and the subject name from a ``scanblock measure`` JSON file."""
    p = Path(path)
    if not p.is_file():
        raise ScanNotFoundError(f"{p}: no such file")
    try:
        data = json.loads(p.read_text(encoding="utf-8"))
        if not str(data.get("schema", "")).startswith("scanblock.measurements/"):
            raise ValueError("not a scanblock measurement file (no schema scanblock.measurements/...)")
        values = {k: v.get("value") for k, v in data["measurements"].items()}
    except (ValueError, KeyError, AttributeError, UnicodeDecodeError) as exc:
        raise ParameterError(f"{p}: {exc}") from None
    return values, Path(str(data.get("source") or p.stem)).stem


def write_block_files(block, out: str | os.PathLike, formats: list[str], seam_allowance_mm: float = 0.0) -> list[Path]:
    """Write the block in the given formats (each file atomically) and block.json."""
    from patterns import to_svg, write_aama, write_pdf, write_pdf_tiled, write_plain, write_step

    d = Path(out)
    files = []
    writers = {
        "block_aama.dxf": lambda f: write_aama(block, f, seam_allowance_mm),
        "block.dxf": lambda f: write_plain(block, f, seam_allowance_mm),
        "block.step": lambda f: write_step(block, f),
        "block.svg": lambda f: Path(f).write_text(to_svg(block, seam_allowance_mm), encoding="utf-8"),
        "block.pdf": lambda f: write_pdf(block, f, seam_allowance_mm),
        "block_a4.pdf": lambda f: write_pdf_tiled(block, f, seam_allowance_mm),
    }
    for fmt in formats:
        for name in FORMATS[fmt]:
            atomic_write(d / name, writers[name])
            files.append(d / name)
    write_json(d / "block.json", block_to_dict(block, seam_allowance_mm))
    files.append(d / "block.json")
    return files


def block_to_dict(block, seam_allowance_mm: float = 0.0) -> dict:
    """The block's pieces (named points, dart, notch and edge lengths) and checks, JSON-ready."""
    from dataclasses import asdict

    import numpy as np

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


def run_block(source: str, out: str | os.PathLike, formats: list[str], seam_allowance_mm: float = 0.0,
              options=None, **scan_kwargs):
    """Draft the block from a scan (landmarks and measurements first) or from a
    ``scanblock measure`` JSON file, and write it.  Returns (block, files)."""
    from patterns import BlockError, BlockOptions, draft_block

    check_seam_allowance(seam_allowance_mm)
    if str(source).lower().endswith(".json"):
        values, subject = measurement_values(source)
    else:
        from .pipeline import run_measure

        _, ms = run_measure(source, **scan_kwargs)
        values, subject = ms.flat(), Path(source).stem
    try:
        block = draft_block(values, options or BlockOptions(), subject)
    except BlockError as exc:
        raise ParameterError(f"{source}: {exc}") from None
    return block, write_block_files(block, out, formats, seam_allowance_mm)


def run_all(scan: str, out: str | os.PathLike, seam_allowance_mm: float = 0.0, picture: bool = True,
            **scan_kwargs) -> tuple[list[Path], list[str]]:
    """The whole pipeline: sections, landmarks, measurements (JSON, CSV, Seamly2D,
    FreeSewing), the block in every format, the CAD files and the report.

    A block that cannot be drafted (a landmark the block needs is missing, as on
    some point clouds) is left out with a warning; everything else is written.

    Returns:
        (files written, warnings)
    """
    from landmarks.measurement_files import to_freesewing, to_seamly2d

    from .cadfiles import write_cad_files
    from .pipeline import run_measure, sections_of, write_sections
    from .report import draft_or_warn, write_report

    check_seam_allowance(seam_allowance_mm)
    d = Path(out)
    res, ms = run_measure(scan, **scan_kwargs)
    block, warnings = draft_or_warn(ms, Path(scan).stem)
    files = write_sections(sections_of(res), d, picture=picture)
    write_json(d / "landmarks.json", res.to_dict())
    write_text(d / "landmarks.csv", res.to_csv())
    write_json(d / "measurements.json", ms.to_dict())
    write_text(d / "measurements.csv", ms.to_csv())
    write_text(d / f"{Path(scan).stem}.smis", to_seamly2d(ms))
    write_json(d / "freesewing.json", to_freesewing(ms))
    files += [d / n for n in ("landmarks.json", "landmarks.csv", "measurements.json", "measurements.csv",
                              f"{Path(scan).stem}.smis", "freesewing.json")]
    if block is not None:
        files += write_block_files(block, d, list(FORMATS), seam_allowance_mm)
    files += write_cad_files(res, d, ["step", "iges", "3dm"])
    files += write_report(res, ms, block, warnings, d)
    return files, warnings
