"""``scanblock validate``: the study's Tables 5-10 for any two measurement files."""

from __future__ import annotations

import os
import re
from pathlib import Path

from landmarks.validate import DEFAULT_TOLERANCE_MM, bland_altman, read_table, to_csv, to_html, to_markdown, validate

from .output import atomic_write, write_text


def run_validate(measured: str | os.PathLike, reference: str | os.PathLike, out: str | os.PathLike | None = None,
                 by: str | None = None, id_column: str | None = None, units: str = "mm",
                 default_tolerance_mm: float = DEFAULT_TOLERANCE_MM, tolerances: dict[str, float] | None = None,
                 plots: bool = True) -> tuple[str, list[Path]]:
    """Compare two CSV files and write the report.

    Args:
        measured, reference: CSV files, one row per subject.
        out: folder for validation.md, validation.csv, validation.html and one
            Bland-Altman PNG per measurement (None: nothing written).
        by: group column; id_column: subject ID column (default: the first).
        units, default_tolerance_mm, tolerances: see :func:`landmarks.validate.validate`.
        plots: write the Bland-Altman plots.

    Returns:
        (the Markdown report, the files written)
    """
    m, r = read_table(measured, id_column), read_table(reference, id_column)
    rows, pairs = validate(m, r, by, units, default_tolerance_mm, tolerances)
    title = f"Validation of {Path(measured).name} against {Path(reference).name}"
    md = to_markdown(rows, title)
    if out is None:
        return md, []
    d = Path(out)
    files: list[Path] = []
    pngs: list[str] = []
    if plots:
        tol = {row.measurement: row.tolerance for row in rows if row.group == "all"}
        for name, (a, b, g) in pairs.items():
            f = d / f"bland_altman_{re.sub(r'[^A-Za-z0-9_.-]+', '_', name)}.png"
            atomic_write(f, lambda tmp, name=name, a=a, b=b, g=g: bland_altman(tmp, name, a, b, g, tol[name], units))
            files.append(f)
            pngs.append(f.name)
    for name, text in (("validation.md", md), ("validation.csv", to_csv(rows)),
                       ("validation.html", to_html(rows, pngs, title))):
        write_text(d / name, text)
        files.append(d / name)
    return md, files
