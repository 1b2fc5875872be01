"""``scanblock report``: every result of one scan as pictures and one
self-contained HTML page (``report.html``)."""

from __future__ import annotations

import os
from pathlib import Path

from .output import write_text


def draft_or_warn(ms, subject: str):
    """(block, warnings): the default block, or None and why it cannot be drafted."""
    from patterns import BlockError, BlockOptions, draft_block

    try:
        return draft_block(ms.flat(), BlockOptions(), subject), []
    except BlockError as exc:
        return None, [f"no bodice block: {exc}"]


def write_report(result, ms, block, warnings: list[str], out: str | os.PathLike) -> list[Path]:
    """views.png, closeups.png, block.png (with a block) and report.html in ``out``."""
    from patterns import to_svg

    from .report_html import page
    from .report_plots import write_pictures

    d = Path(out)
    pics = write_pictures(result, block, d)
    svg = to_svg(block).split("?>", 1)[-1] if block is not None else None
    write_text(d / "report.html", page(result, ms, block, pics, svg, warnings))
    return [*pics, d / "report.html"]


def run_report(scan: str | os.PathLike, out: str | os.PathLike, **kwargs) -> list[Path]:
    """Landmarks, measurements and block of a scan, drawn: views.png,
    closeups.png, block.png and report.html in ``out``.

    Args:
        scan: the scan file.
        out: output folder.
        **kwargs: as for :func:`scanblock.pipeline.run_landmarks`.
    """
    from .pipeline import run_measure

    res, ms = run_measure(scan, **kwargs)
    block, warnings = draft_or_warn(ms, Path(scan).stem)
    return write_report(res, ms, block, warnings, out)
