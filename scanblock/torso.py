"""``scanblock torso``: a parametric torso from a scan or a measurement table,
edited by measurement, written as its parameters, its NURBS surface and a
dress-form solid (STEP, STL).

A measurement table is a ``scanblock measure`` JSON, a Seamly2D ``.smis`` or
Valentina ``.vit`` (the known names and custom ``@id`` ones), a FreeSewing
set (JSON ``{"measurements": {name: mm}}``) or a CSV of ``id,value`` rows.
"""

from __future__ import annotations

import csv
import json
import os
from pathlib import Path
from xml.etree import ElementTree as ET

from landmarks import CATALOGUE
from landmarks.parametric import ParametricTorso
from landmarks.torso_scan import torso_from_result
from surfacing import ParameterError, ScanNotFoundError

from .options import measurement_values
from .output import atomic_write, write_json

#: Files a torso run writes.
TORSO_FILES = ("torso.json", "torso_surface.step", "dressform.step", "dressform.stl", "torso_measurements.json")


def read_measurement_table(path: str | os.PathLike) -> dict[str, float]:
    """``{measurement id: mm}`` from a measurement file (see the module)."""
    p = Path(path)
    if not p.is_file():
        raise ScanNotFoundError(f"{p}: no such file")
    ext = p.suffix.lower()
    by_s2d = {d.seamly2d: k for k, d in CATALOGUE.items() if d.seamly2d}
    by_fs = {d.freesewing: k for k, d in CATALOGUE.items() if d.freesewing}
    try:
        if ext in (".smis", ".vit"):
            out = {}
            for m in ET.parse(p).getroot().iter("m"):
                name = m.get("name", "")
                mid = name[1:] if name.startswith("@") else by_s2d.get(name)
                if mid in CATALOGUE:
                    out[mid] = float(m.get("value"))
            return out
        if ext == ".json":
            data = json.loads(p.read_text(encoding="utf-8"))
            if str(data.get("schema", "")).startswith("scanblock.measurements/"):
                return {k: v for k, v in measurement_values(p)[0].items() if v is not None}
            return {by_fs[k]: float(v) for k, v in data["measurements"].items() if k in by_fs}
        if ext == ".csv":
            with open(p, newline="", encoding="utf-8") as fh:
                rows = [r for r in csv.reader(fh) if r]
            return {r[0]: float(r[1]) for r in rows if r[0] in CATALOGUE and len(r) > 1 and r[1].strip()}
    except (ValueError, KeyError, TypeError, AttributeError, UnicodeDecodeError, ET.ParseError) as exc:
        raise ParameterError(f"{p}: not a measurement table ({exc})") from None
    raise ParameterError(f"{p}: a measurement table is a .json, .smis, .vit or .csv file")


def parse_sets(items: list[str]) -> list[tuple[str, float]]:
    """``["waist_girth=700", ...]`` -> [("waist_girth", 700.0), ...]."""
    out = []
    for it in items:
        name, sep, value = it.partition("=")
        try:
            out.append((name.strip(), float(value)))
        except ValueError:
            sep = ""
        if not sep:
            raise ParameterError(f"--set {it!r}: expected MEASUREMENT=MM, e.g. waist_girth=700")
    return out


def run_torso(source: str, out: str | os.PathLike, sets: list[tuple[str, float]] = (),
              **scan_kwargs) -> tuple[ParametricTorso, list[Path]]:
    """The parametric torso of a scan (or the template morphed to a measurement
    table), the edits applied in order, and its files in ``out``.

    Returns:
        (the edited torso, the files written).
    """
    from landmarks.dressform import dress_form, solid_volume, write_dress_form, write_stl
    from landmarks.torso_template import from_measurements

    from .run import run_measure

    src = Path(source)
    if src.suffix.lower() in (".json", ".smis", ".vit", ".csv"):
        torso = from_measurements(read_measurement_table(src))
    else:
        res, ms = run_measure(source, **scan_kwargs)
        torso = torso_from_result(res, ms)
    before = torso.measure()
    for name, value in sets:
        torso = torso.set(name, value)
    surf = torso.to_surface()
    solid = dress_form(surf)
    d = Path(out)
    d.mkdir(parents=True, exist_ok=True)
    files = [d / f for f in TORSO_FILES]
    write_json(files[0], torso.to_dict())
    atomic_write(files[1], lambda tmp: _write_surface(surf, tmp))
    atomic_write(files[2], lambda tmp: write_dress_form(solid, tmp))
    v, f = torso.mesh(surf)
    atomic_write(files[3], lambda tmp: write_stl(v, f, tmp))
    write_json(files[4], {"source": str(source), "edits": [{"set": k, "to": v} for k, v in sets],
                          "before": before, "after": torso.measure(), "volume_mm3": solid_volume(solid)})
    return torso, files


def _write_surface(surf, path: str) -> None:
    from surfacing import CadDocument, CadSurface, write_cad

    write_cad(CadDocument(name="torso", units="mm", surfaces=(CadSurface("torso", surf),)), path, "step")
