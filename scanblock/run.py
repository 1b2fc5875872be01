"""The jobs of the ``scanblock`` commands: scan file in, results and files out.

:func:`run` is the main job (``scanblock run``): sections, landmarks,
measurements, the blocks (bodice, skirt, torso), the CAD files and the report of one scan, in
one folder.  The others are its stages on their own.
"""

from __future__ import annotations

import os
from pathlib import Path

from landmarks import LandmarkResult, MeasurementSet, find_landmarks, measure
from patterns import BLOCKS, Block, BlockError, BlockOptions
from surfacing import ParameterError, ScanblockError, prepare_scan

from .files import BLOCK_STEMS, RUN_FORMATS, write_block_files, write_cad_files, write_measurement_files
from .options import check_seam_allowance, check_weight, measurement_values, method_setup
from .report import write_report
from .run_folder import prepare_folder, record_run
from .sections import sections_of, write_sections


class StrictError(ScanblockError, ValueError):
    """With ``strict``: a result that carries a warning or misses a value."""


def _doubts(items: dict) -> list[str]:
    """``id: first warning or missing reason`` of each doubtful landmark or measurement."""
    return [f"{k}: {v.warnings[0] if v.warnings else v.missing_reason}" for k, v in items.items()
            if v.warnings or not v.found]


def check_strict(doubts: list[str], source) -> None:
    """Raise :class:`StrictError` naming the first doubtful items, if any."""
    if doubts:
        more = f" (and {len(doubts) - 2} more)" if len(doubts) > 2 else ""
        raise StrictError(f"{source}: --strict: {'; '.join(doubts[:2])}{more}")


def run_landmarks(path: str | os.PathLike, units: str | None = None, up: str | None = None,
                  facing: str | None = None, config: str | None = None, overrides: list[str] = (),
                  profile: str = "none", weight_kg: float | None = None, strict: bool = False) -> LandmarkResult:
    """Load a scan and find its landmarks (:func:`landmarks.find_landmarks`).

    Args:
        path: the scan file.
        units, up, facing: the scan's units and axes (None: detected).
        config: a TOML file of method parameters.
        overrides: ``group.name=value`` parameter overrides.
        profile: the correction profile (none, study, anny or a TOML file).
        weight_kg: body weight for the BMI (None: from the scan volume).
        strict: a landmark with a warning, or missing, is an error
            (:class:`StrictError`), for pipelines that must not guess.

    Raises:
        surfacing.ScanblockError subclasses on user errors (bad parameters included).
    """
    params, prof = method_setup(config, overrides, profile)
    check_weight(weight_kg)
    scan = prepare_scan(path, units=units, up=up, facing=facing)
    res = find_landmarks(scan, params, prof, weight_kg)
    if strict:
        check_strict([f"scan: {w}" for w in scan.report.warnings] + [f"body: {w}" for w in res.body_warnings]
                     + _doubts(res.landmarks), path)
    return res


def run_measure(path: str | os.PathLike, **kwargs) -> tuple[LandmarkResult, MeasurementSet]:
    """Load a scan, find its landmarks and take its measurements.

    Args:
        path: the scan file.
        **kwargs: as for :func:`run_landmarks`.
    """
    res = run_landmarks(path, **kwargs)
    ms = measure(res)
    if kwargs.get("strict"):
        check_strict(_doubts(ms.measurements), path)
    return res, ms


def draft_blocks(ms: MeasurementSet, subject: str) -> tuple[dict[str, Block], list[str]]:
    """(blocks, warnings): every block of :data:`patterns.BLOCKS` that the
    measurements make, by name; why each other one cannot be drafted, and
    each drafted one's own warnings (an estimated sleeve length, ...)."""
    blocks, warnings = {}, []
    for name, draft in BLOCKS.items():
        try:
            blocks[name] = draft(ms.flat(), BlockOptions(), subject)
        except BlockError as exc:
            warnings.append(f"no {name} block: {exc}")
            continue
        warnings += [f"{name} block: {w}" for w in blocks[name].warnings]
    return blocks, warnings


def run_block(source: str, out: str | os.PathLike, formats: list[str], seam_allowance_mm: float = 0.0,
              options: BlockOptions | None = None, kinds: tuple[str, ...] = ("bodice",),
              **scan_kwargs) -> tuple[list[Block], list[Path]]:
    """Draft blocks from a scan (landmarks and measurements first) or from a
    ``scanblock measure`` JSON file, and write them.  Returns (blocks, files).

    Args:
        kinds: names of :data:`patterns.BLOCKS` to draft.
    """
    check_seam_allowance(seam_allowance_mm)
    unknown = [k for k in kinds if k not in BLOCKS]
    if unknown:
        raise ParameterError(f"unknown block {unknown[0]!r}: choose from " + ", ".join(BLOCKS))
    if str(source).lower().endswith(".json"):
        values, subject = measurement_values(source)
    else:
        _, ms = run_measure(source, **scan_kwargs)
        values, subject = ms.flat(), Path(source).stem
    blocks = []
    for kind in kinds:
        try:
            blocks.append(BLOCKS[kind](values, options or BlockOptions(), subject))
        except BlockError as exc:
            raise ParameterError(f"{source}: {exc}") from None
    files = []
    for kind, block in zip(kinds, blocks):
        files += write_block_files(block, out, formats, seam_allowance_mm, BLOCK_STEMS[kind])
    return blocks, files


def run_report(scan: str | os.PathLike, out: str | os.PathLike, **kwargs) -> list[Path]:
    """Landmarks, measurements and block of a scan, drawn: views.png,
    closeups.png, block.png and report.html in ``out``.

    Args:
        scan: the scan file.
        out: output folder.
        **kwargs: as for :func:`run_landmarks`.
    """
    res, ms = run_measure(scan, **kwargs)
    blocks, warnings = draft_blocks(ms, Path(scan).stem)
    return write_report(res, ms, blocks, warnings, out)


def run(scan: str | os.PathLike, out: str | os.PathLike, seam_allowance_mm: float = 0.0, picture: bool = True,
        overwrite: bool = False, **scan_kwargs) -> tuple[list[Path], list[str]]:
    """The whole job: sections, landmarks, measurements (JSON, CSV, Seamly2D,
    FreeSewing), the blocks in every format, the CAD files and the report.

    A block that cannot be drafted (a landmark or measurement it needs is
    missing, as on some point clouds) is left out with a warning; everything
    else is written.

    Args:
        scan: the scan file.
        out: output folder.
        seam_allowance_mm: around the block pieces (0: net).
        picture: write sections.png.
        overwrite: write into a folder that holds results: an earlier run's
            files are removed first (:mod:`scanblock.run_folder`); without it
            such a folder is refused.
        **scan_kwargs: as for :func:`run_landmarks`.

    Returns:
        (files written, warnings)
    """
    check_seam_allowance(seam_allowance_mm)
    d = Path(out)
    subject = Path(scan).stem
    prepare_folder(d, overwrite)
    res, ms = run_measure(scan, **scan_kwargs)
    blocks, warnings = draft_blocks(ms, subject)
    warnings = list(res.scan.report.warnings) + list(res.body_warnings) + warnings
    if scan_kwargs.get("strict"):
        check_strict(warnings, scan)
    files = write_sections(sections_of(res), d, picture=picture)
    files += write_cad_files(res, d, ["json", "csv"])
    files += write_measurement_files(ms, d, subject)
    for name, block in blocks.items():
        files += write_block_files(block, d, list(RUN_FORMATS), seam_allowance_mm, BLOCK_STEMS[name])
    files += write_cad_files(res, d, ["step", "iges", "3dm"])
    files += write_report(res, ms, blocks, warnings, d)
    record_run(d, scan, files)
    return files, warnings
