"""Measurement files for pattern software: Seamly2D individual measurements
(``.smis``, format 0.3.4, read by Seamly2D and Valentina as ``.vit`` too) and
FreeSewing measurement sets (JSON, mm; ``shoulderSlope`` in degrees)."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

from .measure import MeasurementSet
from .measurements import CATALOGUE

#: Seamly2D individual measurement format version written.
SEAMLY2D_FORMAT = "0.3.4"
#: Seamly2D's code for "no pattern-making system".
SEAMLY2D_NO_SYSTEM = "998"


def to_seamly2d(ms: MeasurementSet, given_name: str = "", family_name: str = "",
                gender: str = "female") -> str:
    """The measurements with a Seamly2D name as a Seamly2D individual
    measurement file (XML text, millimetres).

    Args:
        ms: the measurements of one scan.
        given_name, family_name: written in the file's personal section.
        gender: "female", "male" or "unknown".

    Returns:
        The file's text; missing measurements are left out.
    """
    if gender not in ("female", "male", "unknown"):
        raise ValueError(f"gender must be female, male or unknown, not {gender!r}")
    root = ET.Element("smis")
    ET.SubElement(root, "version").text = SEAMLY2D_FORMAT
    ET.SubElement(root, "read-only").text = "false"
    ET.SubElement(root, "notes").text = f"Measured by scanblock from {ms.source}"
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
    for mid, m in ms.measurements.items():
        name = CATALOGUE[mid].seamly2d
        if name is None or m.value is None or name in seen:
            continue
        seen.add(name)
        ET.SubElement(body, "m", {"name": name, "value": f"{m.value:.1f}",
                                  "description": f"scanblock {mid}: {CATALOGUE[mid].definition}"})
    ET.indent(root)
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def to_freesewing(ms: MeasurementSet, name: str = "") -> dict:
    """The measurements with a FreeSewing name as a FreeSewing measurement set:
    ``{"name", "units", "measurements": {name: mm}}`` (angles in degrees).

    Missing measurements are left out; ``notes`` lists them.
    """
    meas, missing = {}, []
    for mid, m in ms.measurements.items():
        fs = CATALOGUE[mid].freesewing
        if fs is None:
            continue
        if m.value is None:
            missing.append(fs)
        else:
            meas[fs] = round(float(m.value), 1)
    notes = f"Measured by scanblock from {ms.source}"
    if missing:
        notes += "; not measured: " + ", ".join(missing)
    return {"name": name or Path(ms.source).stem, "type": "measurementsSet", "units": "metric",
            "about": "Contains measurements in mm as well as metadata", "notes": notes, "measurements": meas}
