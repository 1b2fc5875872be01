"""Measurement files for pattern software: Seamly2D individual measurements
(``.smis``, format 0.3.4), Valentina individual measurements (``.vit``, format
0.3.3: the same elements under another root; Valentina 0.7 refuses ``.smis``)
and FreeSewing measurement sets (JSON, mm; ``shoulderSlope`` in degrees).

All take a plain ``{id: value}`` mapping and a catalogue that names each ID
in Seamly2D's and FreeSewing's vocabularies (:data:`landmarks.CATALOGUE`
fits), so they know nothing of scans.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Mapping, Protocol


class MeasurementNames(Protocol):
    """What the writers need to know of a measurement ID."""

    seamly2d: str | None
    freesewing: str | None
    definition: str

#: Seamly2D individual measurement format version written.
SEAMLY2D_FORMAT = "0.3.4"
#: Valentina individual measurement format version written.
VALENTINA_FORMAT = "0.3.3"
#: Seamly2D's (and Valentina's) code for "no pattern-making system".
SEAMLY2D_NO_SYSTEM = "998"


def to_seamly2d(values: Mapping[str, float | None], catalogue: Mapping[str, MeasurementNames], source: str = "",
                given_name: str = "", family_name: str = "", gender: str = "female", custom: bool = False) -> str:
    """The measurements with a Seamly2D name as a Seamly2D individual
    measurement file (XML text, millimetres).

    Args:
        values: ``{id: value}`` (None: not measured), in file order.
        catalogue: the names and definition of every ID.
        source: where the measurements come from (written in the notes).
        given_name, family_name: written in the file's personal section.
        gender: "female", "male" or "unknown".
        custom: the measurements without a Seamly2D name too, as custom
            measurements named ``@id`` (:func:`valentina_names`).

    Returns:
        The file's text; missing measurements are left out.
    """
    return _individual("smis", SEAMLY2D_FORMAT, values, catalogue, source, given_name, family_name, gender, custom)


def to_valentina(values: Mapping[str, float | None], catalogue: Mapping[str, MeasurementNames], source: str = "",
                 given_name: str = "", family_name: str = "", gender: str = "female", custom: bool = False) -> str:
    """The measurements with a Seamly2D name as a Valentina individual
    measurement file (``.vit``, XML text, millimetres); arguments as for
    :func:`to_seamly2d` (Valentina knows the same names).  With ``custom``,
    the others too, as custom measurements named ``@id`` (:func:`valentina_names`)."""
    return _individual("vit", VALENTINA_FORMAT, values, catalogue, source, given_name, family_name, gender, custom)


def valentina_names(catalogue: Mapping[str, MeasurementNames]) -> dict[str, str]:
    """``{id: name in a .vit}``: the known Seamly2D/Valentina name, else the
    custom name ``@id``."""
    return {k: v.seamly2d or f"@{k}" for k, v in catalogue.items()}


def _individual(tag: str, version: str, values: Mapping[str, float | None],
                catalogue: Mapping[str, MeasurementNames], source: str, given_name: str, family_name: str,
                gender: str, custom: bool = False) -> str:
    if gender not in ("female", "male", "unknown"):
        raise ValueError(f"gender must be female, male or unknown, not {gender!r}")
    root = ET.Element(tag)
    ET.SubElement(root, "version").text = version
    ET.SubElement(root, "read-only").text = "false"
    ET.SubElement(root, "notes").text = f"Measured by scanblock from {source}"
    ET.SubElement(root, "unit").text = "mm"
    ET.SubElement(root, "pm_system").text = SEAMLY2D_NO_SYSTEM
    pers = ET.SubElement(root, "personal")
    ET.SubElement(pers, "family-name").text = family_name
    ET.SubElement(pers, "given-name").text = given_name
    ET.SubElement(pers, "birth-date").text = "1800-01-01"
    ET.SubElement(pers, "gender").text = gender
    ET.SubElement(pers, "email").text = ""
    body = ET.SubElement(root, "body-measurements")
    seen = set()
    for mid, value in values.items():
        name = catalogue[mid].seamly2d or (f"@{mid}" if custom else None)
        if name is None or value is None or name in seen:
            continue
        seen.add(name)
        ET.SubElement(body, "m", {"name": name, "value": f"{value:.1f}",
                                  "description": f"scanblock {mid}: {catalogue[mid].definition}"})
    ET.indent(root)
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def to_freesewing(values: Mapping[str, float | None], catalogue: Mapping[str, MeasurementNames], source: str = "",
                  name: str = "") -> dict:
    """The measurements with a FreeSewing name as a FreeSewing measurement set:
    ``{"name", "units", "measurements": {name: mm}}`` (angles in degrees).

    Args:
        values: ``{id: value}`` (None: not measured).
        catalogue: the names of every ID.
        source: where the measurements come from (notes; the default name).
        name: the set's name (default: the source's file stem).

    Returns:
        The set, JSON-ready; missing measurements are left out and listed in
        ``notes``.
    """
    meas, missing = {}, []
    for mid, value in values.items():
        fs = catalogue[mid].freesewing
        if fs is None:
            continue
        if value is None:
            missing.append(fs)
        else:
            meas[fs] = round(float(value), 1)
    notes = f"Measured by scanblock from {source}"
    if missing:
        notes += "; not measured: " + ", ".join(missing)
    return {"name": name or Path(source).stem, "type": "measurementsSet", "units": "metric",
            "about": "Contains measurements in mm as well as metadata", "notes": notes, "measurements": meas}
