"""``scanblock calibrate``: a correction profile for your scanner from landmark
files or scans and reference heights (your measurers' or a survey's).

Landmark files give offsets only.  Scans are landmarked here, and their back
and side neck points are also found with every girth deviation of
``CalibrationParams.deviation_grid``, and their axillae at every armpit
crease fraction of ``CalibrationParams.notch_grid``, so the profile can set
the value that fits your reference (as the study did for its thin group)
where that predicts better than offsets alone."""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np

from landmarks.calibrate import (TUNABLE, CalibrationParams, Sample, apply_heights, calibrate, profile_to_toml,
                                 scan_variants, tunable_points, tuned_sets)
from landmarks.params import ArmscyeParams, LandmarkParams, NeckParams
from landmarks.results import LANDMARK_IDS
from landmarks import find_landmarks
from surfacing import ParameterError, ScanNotFoundError, prepare_scan

from .output import write_text
from .reference import detect_format, read_reference, subject_id
from .reference_frame import SCAN_FILES, canonical_points, height_row, json_canonical_points, landmark_json_names, read_landmark_json
from .validation import UNIT_MM, read_table

#: Files taken as scans (CSV and TXT point clouds are not: a CSV is more likely a table).
SCAN_SUFFIXES = SCAN_FILES


def landmark_files(inputs: list[str | os.PathLike]) -> list[Path]:
    """Landmark JSON files: the files given, and every ``landmarks.json`` or
    ``*.json`` landmark file under the folders given (``scanblock batch`` output)."""
    out: list[Path] = []
    for i in inputs:
        p = Path(i)
        if p.is_dir():
            out += sorted(q for q in p.rglob("*.json") if q.name != "summary.json")
        elif p.is_file():
            out.append(p)
        else:
            raise ScanNotFoundError(f"{p}: no such file or folder")
    return out


def calibration_inputs(inputs: list[str | os.PathLike]) -> tuple[list[Path], list[Path]]:
    """(scans, landmark files): scan files given, landmark files given or
    under the folders given, and the scans under a folder that holds no
    landmark file."""
    scans: list[Path] = []
    files: list[Path] = []
    for i in inputs:
        p = Path(i)
        if p.is_file() and p.suffix.lower() in SCAN_SUFFIXES:
            scans.append(p)
            continue
        found = landmark_files([p])
        if p.is_dir() and not found:
            scans += sorted(q for q in p.rglob("*") if q.is_file() and q.suffix.lower() in SCAN_SUFFIXES)
        files += found
    return scans, files


def scan_sample(path: Path, ids: set[str], params: CalibrationParams,
                method: LandmarkParams = LandmarkParams()) -> Sample | None:
    """A scan's uncorrected heights, groups and girth-deviation variants (None
    when its stem is no reference ID).  The scan is landmarked as
    ``scanblock landmarks`` does with its defaults: units, up and facing
    detected, default method parameters, no profile."""

    if path.stem not in ids:
        return None
    res = find_landmarks(prepare_scan(path), method, profile="none")
    z = {k: float(l.position[2]) for k, l in res.landmarks.items() if l.found}
    return Sample(path.stem, dict(res.factors.groups), z, {}, scan_variants(res, params))


def read_sample(path: Path, ids: set[str]) -> Sample | None:
    """The uncorrected heights and groups of a landmark JSON, named by the first
    of its scan's stem, its own stem and its folder that is a reference ID
    (None when the file is no landmark file or has no reference)."""
    try:
        d = json.loads(path.read_text(encoding="utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ParameterError(f"{path}: not a JSON file ({exc})") from exc
    if not str(d.get("schema", "")).startswith("scanblock.landmarks/"):
        return None
    names = [Path(str(d.get("source", ""))).stem, path.stem, path.parent.name]
    name = next((n for n in names if n in ids), None)
    if name is None:
        return None
    z = {k: float(v["uncorrected_canonical_mm"][2]) for k, v in d.get("details", {}).items()
         if v.get("uncorrected_canonical_mm") is not None}
    return Sample(name, dict(d.get("shape", {}).get("groups", {})), z, {})


def reference_samples(reference: str | os.PathLike, scans: list[Path], files: list[Path],
                      params: CalibrationParams, method: LandmarkParams = LandmarkParams()) -> list[Sample]:
    """Samples against a Size Stream export or a CAESAR .lnd file
    (:mod:`scanblock.reference`): each subject's reference points are mapped
    through the frame of its own scan (a scan given: the frame detected when it
    is landmarked here; a landmark file: the frame it records), and their
    heights above the floor are the reference.  Only the reference's rows of
    the subjects given are read."""
    jsons = [(f, d) for f in files if (d := read_landmark_json(f)) is not None]
    names = [f.name for f in scans] + [n for f, d in jsons for n in landmark_json_names(f, d)]
    ref = read_reference(reference, {subject_id(n) for n in names})
    samples: list[Sample] = []
    seen: set[str] = set()
    for f in scans:
        key = ref.key_for(f.name)
        if key is None or key in seen:
            continue
        res = find_landmarks(prepare_scan(f), method, profile="none")
        found = {k: l.position for k, l in res.landmarks.items() if l.found}
        pts = canonical_points(ref, key, scan=res.scan)
        samples.append(_point_sample(key, dict(res.factors.groups), found, pts, scan_variants(res, params)))
        seen.add(key)
    for f, d in jsons:
        key = next((k for k in map(ref.key_for, landmark_json_names(f, d)) if k is not None), None)
        if key is None or key in seen:
            continue
        found = {k: v["uncorrected_canonical_mm"] for k, v in d.get("details", {}).items()
                 if v.get("uncorrected_canonical_mm") is not None}
        pts = json_canonical_points(ref, key, f, d)
        samples.append(_point_sample(key, dict(d.get("shape", {}).get("groups", {})), found, pts))
        seen.add(key)
    return samples


def _point_sample(key: str, groups: dict, found: dict, ref_points: dict, variants: dict | None = None) -> Sample:
    """A sample against reference points: the heights, and the horizontal
    positions the horizontal offsets are fitted from (canonical mm)."""
    z = {k: float(p[2]) for k, p in found.items()}
    refz = {k: v for k, v in height_row(ref_points).items() if k in LANDMARK_IDS}
    ref_xy = {k: (float(p[0]), float(p[1])) for k, p in ref_points.items() if k in LANDMARK_IDS}
    xy = {k: (float(p[0]), float(p[1])) for k, p in found.items()}
    return Sample(key, groups, z, refz, variants or {}, xy, ref_xy)


def run_calibrate(inputs: list[str | os.PathLike], reference: str | os.PathLike, out: str | os.PathLike,
                  id_column: str | None = None, units: str = "mm", name: str | None = None,
                  params: CalibrationParams = CalibrationParams(), description: str | None = None,
                  overrides: dict | None = None) -> str:
    """Calibrate a profile and write it as TOML.

    Args:
        inputs: landmark JSON files or folders of them, or scan files or a
            folder of them (named by their stem; these also tune the girth
            deviation).
        reference: CSV, one row per subject (IDs: scan file stems), one column
            per landmark ID with its reference height above the floor; or a
            Size Stream landmark export or a CAESAR .lnd file
            (:func:`reference_samples`; ``id_column`` and ``units`` do not apply).
        out: the profile file to write.
        id_column, units: of the CSV.
        name: the profile's name (default: the output file's stem).
        params: calibration thresholds.
        description: the profile's description (default: what it was
            calibrated on).
        overrides: method parameters ("group.name" -> value) the scans are
            landmarked with; the profile keeps them (scans only: a landmark
            file was found with its own).

    Returns:
        A Markdown summary: the rules and each landmark's differences before
        and after (in-sample).
    """
    method = LandmarkParams().with_overrides(overrides or {})
    if overrides and calibration_inputs(inputs)[1]:
        raise ParameterError("--set applies to scans: landmark files were found with parameters of their own")
    if detect_format(reference) is not None:
        if not Path(reference).is_file():
            raise ScanNotFoundError(f"{reference}: no such file")
        scans, files = calibration_inputs(inputs)
        samples = reference_samples(reference, scans, files, params, method)
        cols = [c for c in LANDMARK_IDS if any(c in s.reference for s in samples)]
    else:
        table = read_table(reference, id_column)
        scale = UNIT_MM[units]
        cols = [c for c in table.columns if c in LANDMARK_IDS]
        if not cols:
            raise ParameterError(f"{reference}: no landmark columns (expected IDs such as back_neck, bust_left)")
        samples = []
        scans, files = calibration_inputs(inputs)
        for f in scans + files:
            s = scan_sample(f, set(table.values), params, method) if f in scans else read_sample(f, set(table.values))
            if s is not None:
                ref = {c: v * scale for c, v in table.values[s.name].items() if c in cols and v is not None}
                samples.append(Sample(s.name, s.groups, s.measured, ref, s.variants))
    if len(samples) < params.min_group_n:
        raise ParameterError(f"only {len(samples)} landmark files or scans match subjects of {reference}; "
                             f"calibration needs at least {params.min_group_n}")
    prof = calibrate(samples, cols, params, name or Path(out).stem,
                     description or f"calibrated on {len(samples)} subjects against {Path(reference).name}",
                     dict(overrides or {}))
    write_text(out, profile_to_toml(prof))
    tuned = _tuned_text(prof, params, samples, cols)
    lines = [f"# Calibration profile {prof.name!r} ({len(samples)} subjects)", "",
             f"Parameters set: {tuned}", "",
             "| landmark | n | mean dif before | SD before | rules | mean dif after | SD after |",
             "| --- | --- | --- | --- | --- | --- | --- |"]
    for lid in cols:
        rows = [s for s in samples if s.measured.get(lid) is not None and s.reference.get(lid) is not None]
        if not rows:
            continue
        d0 = np.array([s.measured[lid] - s.reference[lid] for s in rows])
        d1 = np.array([apply_heights(prof, s.groups, s.measured, s.variants)[lid] - s.reference[lid] for s in rows])
        rules = ", ".join(_rule_text(r) for r in prof.rules if lid in r.landmarks)
        sd = (lambda x: f"{np.std(x, ddof=1):.1f}" if len(x) > 1 else "-")
        lines.append(f"| {lid} | {len(rows)} | {d0.mean():+.1f} | {sd(d0)} | {rules or 'none'} | "
                     f"{d1.mean():+.1f} | {sd(d1)} |")
    return "\n".join(lines) + "\n"


def _found_with(par: str) -> str:
    """What the points a tunable parameter moves were found with, in words."""
    if par == "neck.girth_deviation":
        return f"the {NeckParams().girth_deviation:.0%}"
    fraction = ArmscyeParams().axilla_notch_fraction
    return f"the crease at {fraction:g}" if fraction > 0 else "the lowest point of the armscye curve"


def _tuned_text(prof, params: CalibrationParams, samples: list[Sample], cols: list[str]) -> str:
    """The report's line on the method parameters the profile sets."""
    par = [r for r in prof.rules if r.parameter is not None]
    parts = [f"{r.parameter} = {r.value:g} ({', '.join(r.landmarks)})" for r in par]
    for name in TUNABLE:
        if not any(r.parameter == name for r in par):
            continue
        parts += [f"{', '.join(x)}: kept {_found_with(name)} they were found with" for x in tuned_sets(name, params)
                  if set(x) & set(cols) and all(r.landmarks != x for r in par)]
    if parts:
        return "; ".join(parts)
    if not all(s.variants for s in samples):
        return "none (method parameters are tuned only when every input is a scan)"
    if not any(set(tunable_points(name)) & set(cols) for name in TUNABLE):
        return "none (the reference has no heights of the points a method parameter moves)"
    return "none (no value of a tunable method parameter predicts better than the one the points were found with)"


def _rule_text(r) -> str:
    """A profile rule as the report's rules column shows it."""
    if r.offset_mm is None:
        return f"{r.parameter} = {r.value:g}"
    if r.offset_mm[0] == 0.0 and r.offset_mm[1] == 0.0:
        return f"{r.factor}={r.group} {r.offset_mm[2]:+.1f}"
    return f"{r.factor}={r.group} x {r.offset_mm[0]:+.1f}, y {r.offset_mm[1]:+.1f}"
