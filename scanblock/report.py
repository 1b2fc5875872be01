"""``scanblock report``: every result of one scan as pictures and one
self-contained HTML page (``report.html``)."""

from __future__ import annotations

import os
from pathlib import Path

from .output import write_text


def run_report(scan: str | os.PathLike, out: str | os.PathLike, **kwargs) -> list[Path]:
    """Landmarks, measurements and block of a scan, drawn: views.png,
    closeups.png, block.png and report.html in ``out``.

    Args:
        scan: the scan file.
        out: output folder.
        **kwargs: as for :func:`scanblock.pipeline.run_landmarks`.
    """
    from patterns import BlockError, BlockOptions, draft_block, to_svg

    from .pipeline import run_measure
    from .report_html import page
    from .report_plots import write_pictures

    res, ms = run_measure(scan, **kwargs)
    warnings = []
    try:
        block = draft_block(ms.flat(), BlockOptions(), Path(scan).stem)
    except BlockError as exc:
        block = None
        warnings.append(f"no bodice block: {exc}")
    d = Path(out)
    pics = write_pictures(res, block, d)
    svg = to_svg(block) if block is not None else None
    if svg is not None and svg.startswith("<?xml"):
        svg = svg.split("?>", 1)[1]
    write_text(d / "report.html", page(res, ms, block, pics, svg, warnings))
    return [*pics, d / "report.html"]
