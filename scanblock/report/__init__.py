"""The report of one scan: pictures (:mod:`.pictures`) and one self-contained
HTML page (:mod:`.page`, ``report.html``)."""

from __future__ import annotations

import os
from pathlib import Path

from patterns import to_svg

from ..output import write_text
from .page import page
from .pictures import write_pictures


def write_report(result, ms, block, warnings: list[str], out: str | os.PathLike) -> list[Path]:
    """views.png, closeups.png, block.png (with a block) and report.html in ``out``."""
    d = Path(out)
    pics = write_pictures(result, block, d)
    svg = to_svg(block).split("?>", 1)[-1] if block is not None else None
    write_text(d / "report.html", page(result, ms, block, pics, svg, warnings))
    return [*pics, d / "report.html"]


__all__ = ["write_report"]
