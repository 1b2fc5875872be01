"""Validation of measurements against reference data, as the study did it
(its Tables 5-10) and as ISO 20685-1 asks: per measurement and group, n, both
means, the mean difference (measured - reference), its SD, the paired t-test
p, the 95 % confidence interval of the mean difference, and whether that
interval lies inside the maximum allowable error of the measurement's type.

Inputs are two CSV files with one row per subject: a subject ID column
(default: the first column) and one column per measurement, in the same
units.  Columns whose names are measurement IDs of the catalogue get their
ISO tolerance; others take ``default_tolerance_mm`` unless given one.

The reference may also be another scanner's landmarks (a Size Stream export
or a CAESAR ``.lnd`` file, :mod:`scanblock.reference`): they become a table
of heights above the floor (one column per landmark ID and per height
measurement, such as ``back_neck_height``), each subject's points mapped
through the frame of its scan (the scans or landmark files given, or those of
the ``scanblock batch`` folder the measured CSV lies in).
"""

from __future__ import annotations

import csv
import html
import math
import os
import re
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
from scipy import stats

from surfacing import UNIT_SCALE, ParameterError, ScanNotFoundError

from landmarks.measurements import CATALOGUE, ISO_TOLERANCE_MM

from .output import atomic_write, write_text
from .reference import detect_format, read_reference, subject_id
from .reference_frame import height_row, source_points

#: Maximum allowable error of columns that are not catalogue measurements (mm):
#: ISO 20685-1's for heights.
DEFAULT_TOLERANCE_MM = ISO_TOLERANCE_MM["height"]

#: mm per unit of the CSV values.
UNIT_MM = UNIT_SCALE


@dataclass(frozen=True)
class Table:
    """Measurements of several subjects: ``values[subject][column]`` (None where blank)."""

    id_column: str
    columns: tuple[str, ...]
    values: dict[str, dict[str, float | None]]
    labels: dict[str, dict[str, str]]


def read_table(path: str | Path, id_column: str | None = None) -> Table:
    """Read a CSV of one row per subject; non-numeric columns are kept as labels."""
    p = Path(path)
    if not p.is_file():
        raise ScanNotFoundError(f"{p}: no such file")
    try:
        with open(p, newline="", encoding="utf-8-sig") as fh:
            rows = list(csv.DictReader(fh))
    except (UnicodeDecodeError, csv.Error) as exc:
        raise ParameterError(f"{p}: not a readable CSV file ({exc})") from exc
    if not rows:
        raise ParameterError(f"{p}: no rows")
    cols = list(rows[0].keys())
    idc = id_column or cols[0]
    if idc not in cols:
        raise ParameterError(f"{p}: no column {idc!r} (columns: {', '.join(cols)})")
    values, labels = {}, {}
    numeric = {c: True for c in cols if c != idc}
    for r in rows:
        for c in numeric:
            v = (r.get(c) or "").strip()
            if v and numeric[c]:
                try:
                    float(v)
                except ValueError:
                    numeric[c] = False
    for r in rows:
        sid = (r.get(idc) or "").strip()
        if not sid:
            continue
        values[sid] = {c: (float(r[c]) if (r.get(c) or "").strip() else None) for c in numeric if numeric[c]}
        labels[sid] = {c: (r.get(c) or "").strip() for c in numeric if not numeric[c]}
    return Table(idc, tuple(c for c in numeric if numeric[c]), values, labels)


@dataclass(frozen=True)
class Row:
    """One line of a validation table (values in the files' units)."""

    measurement: str
    group: str
    n: int
    mean_reference: float
    mean_measured: float
    mean_difference: float
    sd_difference: float
    p_value: float
    ci_low: float
    ci_high: float
    tolerance: float
    inside: bool


def compare(a: np.ndarray, b: np.ndarray, tolerance: float, measurement: str, group: str,
            confidence: float = 0.95) -> Row:
    """Paired comparison of reference ``a`` and measured ``b``."""
    d = b - a
    n = len(d)
    md = float(d.mean())
    sd = float(d.std(ddof=1)) if n > 1 else float("nan")
    if n > 1 and sd > 0:
        p = float(stats.ttest_rel(b, a).pvalue)
        h = float(stats.t.ppf(0.5 + confidence / 2, n - 1) * sd / math.sqrt(n))
    elif n > 1:  # identical differences: exact
        p, h = (1.0 if md == 0 else 0.0), 0.0
    else:
        p, h = float("nan"), float("inf")
    lo, hi = md - h, md + h
    return Row(measurement, group, n, float(a.mean()), float(b.mean()), md, sd, p, lo, hi, tolerance,
               bool(-tolerance <= lo and hi <= tolerance))


def tolerance_of(column: str, units: str, default_mm: float, given: dict[str, float]) -> float:
    """A column's maximum allowable error, in the files' units."""
    if column in given:
        return given[column]
    d = CATALOGUE.get(column)
    mm = d.tolerance_mm if d is not None and d.tolerance_mm is not None else default_mm
    return mm / UNIT_MM[units]


def validate(measured: Table, reference: Table, by: str | None = None, units: str = "mm",
             default_tolerance_mm: float = DEFAULT_TOLERANCE_MM, tolerances: dict[str, float] | None = None,
             confidence: float = 0.95) -> tuple[list[Row], dict]:
    """Compare every measurement the two tables share, overall and per group.

    Args:
        measured, reference: the two tables (subjects matched by ID).
        by: a label (or numeric) column of either table whose values are the groups.
        units: the tables' units (tolerances are converted to them).
        default_tolerance_mm: for columns that are not catalogue measurements.
        tolerances: per-column tolerances in the tables' units.
        confidence: of the interval of the mean difference.

    Returns:
        (rows, pairs): the table rows, and ``pairs[measurement]`` =
        (reference, measured, group) arrays for plots.
    """
    if units not in UNIT_MM:
        raise ParameterError(f"units must be one of {', '.join(UNIT_MM)}")
    if not 0.5 <= confidence < 1.0:
        raise ParameterError("confidence must be between 0.5 and 1")
    ids = [s for s in reference.values if s in measured.values]
    if not ids:
        raise ParameterError("the two files share no subject IDs")
    cols = [c for c in reference.columns if c in measured.columns and c != by]
    if not cols:
        raise ParameterError("the two files share no measurement columns")
    group_of = {}
    if by is not None:
        for s in ids:
            g = reference.labels.get(s, {}).get(by) or measured.labels.get(s, {}).get(by)
            if g is None:
                v = reference.values[s].get(by, measured.values[s].get(by))
                g = None if v is None else f"{v:g}"
            if g is None:
                raise ParameterError(f"no group column {by!r} in either file")
            group_of[s] = g
    rows, pairs = [], {}
    tol = tolerances or {}
    for c in cols:
        ok = [s for s in ids if reference.values[s][c] is not None and measured.values[s][c] is not None]
        if len(ok) < 2:
            continue
        a = np.array([reference.values[s][c] for s in ok])
        b = np.array([measured.values[s][c] for s in ok])
        g = np.array([group_of.get(s, "all") for s in ok])
        t = tolerance_of(c, units, default_tolerance_mm, tol)
        pairs[c] = (a, b, g)
        rows.append(compare(a, b, t, c, "all", confidence))
        if by is not None:
            for grp in sorted(set(g)):
                sel = g == grp
                if sel.sum() >= 2:
                    rows.append(compare(a[sel], b[sel], t, c, grp, confidence))
    if not rows:
        raise ParameterError("no measurement has two or more subjects with values in both files")
    return rows, pairs


HEADER = ("measurement", "group", "n", "mean reference", "mean measured", "mean dif", "SD", "p",
          "95 % CI", "tolerance", "inside")


def _cells(r: Row) -> list[str]:
    return [r.measurement, r.group, str(r.n), f"{r.mean_reference:.2f}", f"{r.mean_measured:.2f}",
            f"{r.mean_difference:+.2f}", f"{r.sd_difference:.2f}", f"{r.p_value:.3f}",
            f"[{r.ci_low:+.2f}, {r.ci_high:+.2f}]", f"±{r.tolerance:g}", "yes" if r.inside else "no"]


def to_markdown(rows: list[Row], title: str = "Validation") -> str:
    """The table as Markdown."""
    out = [f"# {title}", "", "| " + " | ".join(HEADER) + " |", "|" + " --- |" * len(HEADER)]
    out += ["| " + " | ".join(_cells(r)) + " |" for r in rows]
    n_in = sum(r.inside for r in rows)
    return "\n".join(out + ["", f"{n_in} of {len(rows)} rows inside the maximum allowable error."]) + "\n"


def to_csv(rows: list[Row]) -> str:
    """The table as CSV (one column per field of :class:`Row`)."""
    names = list(asdict(rows[0]))
    lines = [",".join(names)]
    for r in rows:
        lines.append(",".join(str(v) if not isinstance(v, float) else f"{v:.6g}" for v in asdict(r).values()))
    return "\n".join(lines) + "\n"


def to_html(rows: list[Row], plots: list[str], title: str = "Validation") -> str:
    """A small self-contained HTML page: the table and the Bland-Altman plots."""

    head = "".join(f"<th>{html.escape(h)}</th>" for h in HEADER)
    body = []
    for r in rows:
        cls = "ok" if r.inside else "bad"
        body.append(f'<tr class="{cls}">' + "".join(f"<td>{html.escape(c)}</td>" for c in _cells(r)) + "</tr>")
    imgs = "".join(f'<figure><img src="{html.escape(p)}" alt="Bland-Altman plot {html.escape(p)}"></figure>'
                   for p in plots)
    return (f"<!doctype html><html><head><meta charset='utf-8'><title>{html.escape(title)}</title><style>"
            "body{font-family:sans-serif;margin:2em}table{border-collapse:collapse}td,th{border:1px solid #ccc;"
            "padding:3px 8px;text-align:right}tr.bad td:last-child{color:#b00;font-weight:bold}"
            "tr.ok td:last-child{color:#070}figure{display:inline-block;margin:1em}img{width:420px}"
            f"</style></head><body><h1>{html.escape(title)}</h1><table><tr>{head}</tr>{''.join(body)}</table>"
            f"{imgs}</body></html>\n")


def bland_altman(path: str | Path, measurement: str, a: np.ndarray, b: np.ndarray, groups: np.ndarray,
                 tolerance: float, units: str) -> None:
    """Bland-Altman plot (PNG): difference against mean, with the mean
    difference, its limits of agreement (+-1.96 SD) and the allowed error."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    m, d = 0.5 * (a + b), b - a
    fig, ax = plt.subplots(figsize=(6, 4.2), dpi=100)
    for g in sorted(set(groups)):
        sel = groups == g
        ax.scatter(m[sel], d[sel], s=14, label=str(g))
    md, sd = d.mean(), d.std(ddof=1)
    ax.axhline(md, color="k", lw=1, label=f"mean {md:+.2f}")
    for s in (-1.96, 1.96):
        ax.axhline(md + s * sd, color="k", lw=0.8, ls="--")
    ax.axhspan(-tolerance, tolerance, color="g", alpha=0.12, label=f"±{tolerance:g} allowed")
    ax.set_xlabel(f"mean of measured and reference ({units})")
    ax.set_ylabel(f"measured − reference ({units})")
    ax.set_title(f"{measurement} (n = {len(d)})")
    ax.legend(fontsize=7, loc="best")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def reference_landmark_table(reference: str | os.PathLike, measured: Table, sources: list | None = None,
                             measured_path: str | os.PathLike | None = None, units: str = "mm") -> Table:
    """Reference heights from a Size Stream export or a CAESAR .lnd file, as a
    table keyed by the measured table's subject IDs.

    Args:
        reference: the landmark file.
        measured: the measured table (its IDs name the subjects: scan stems).
        sources: scans, landmark JSON files or folders of them giving each
            subject's frame; default: ``NAME/landmarks.json`` beside the
            measured CSV (a ``scanblock batch`` output folder).
        measured_path: the measured CSV (for that default).
        units: of the measured table: the heights are converted to them.

    Raises:
        ParameterError: no subject of the measured table could be placed.
    """
    ref = read_reference(reference, {subject_id(k) for k in measured.values})
    by_key = {}
    for mid in measured.values:
        k = ref.key_for(mid)
        if k is not None:
            by_key.setdefault(k, mid)
    if sources is None:
        base = Path(measured_path).parent if measured_path is not None else Path(".")
        sources = [f for f in (base / mid / "landmarks.json" for mid in by_key.values()) if f.is_file()]
    pts = source_points(ref, list(sources), set(by_key)) if sources else {}
    if not pts:
        raise ParameterError(f"{reference}: no subject of the measured file could be placed in the canonical frame "
                             "(give its scans or landmark files with --scans)")
    scale = UNIT_MM[units]
    values = {by_key[k]: {c: v / scale for c, v in height_row(p).items()} for k, p in pts.items()}
    cols = tuple(dict.fromkeys(c for row in values.values() for c in row))
    values = {k: {c: row.get(c) for c in cols} for k, row in values.items()}
    return Table(measured.id_column, cols, values, {k: {} for k in values})


def run_validate(measured: str | os.PathLike, reference: str | os.PathLike, out: str | os.PathLike | None = None,
                 by: str | None = None, id_column: str | None = None, units: str = "mm",
                 default_tolerance_mm: float = DEFAULT_TOLERANCE_MM, tolerances: dict[str, float] | None = None,
                 plots: bool = True, scans: list | None = None) -> tuple[str, list[Path]]:
    """Compare two CSV files and write the report.

    Args:
        measured, reference: CSV files, one row per subject; the reference
            may be a Size Stream export or a CAESAR .lnd file instead
            (:func:`reference_landmark_table`).
        out: folder for validation.md, validation.csv, validation.html and one
            Bland-Altman PNG per measurement (None: nothing written).
        by: group column; id_column: subject ID column (default: the first).
        units, default_tolerance_mm, tolerances: see :func:`validate`.
        plots: write the Bland-Altman plots.
        scans: for a landmark-file reference: scans, landmark JSON files or
            folders of them giving each subject's frame.

    Returns:
        (the Markdown report, the files written)
    """
    m = read_table(measured, id_column)
    if detect_format(reference) is not None:
        r = reference_landmark_table(reference, m, scans, measured, units)
    else:
        r = read_table(reference, id_column)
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
