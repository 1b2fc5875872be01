"""patterns: a close-fitting bodice block drafted from a scan's measurements,
and its export for CAD pattern making (AAMA/ASTM and plain DXF, STEP, SVG, PDF).

A piece (:class:`Part`) is a closed outline of named edges with named points,
darts, notches, a grainline and a label, and declares the measurements and
options it was drafted from.
"""

from .bodice import REQUIRED, Block, BlockError, BlockOptions, draft_block
from .drawing import to_svg, write_pdf, write_pdf_tiled
from .dxf import AAMA_LAYERS, write_aama, write_plain
from .geometry import Path, Segment
from .layout import laid_out
from .part import Dart, Notch, Part

__all__ = ["AAMA_LAYERS", "REQUIRED", "Block", "BlockError", "BlockOptions", "Dart", "Notch", "Part", "Path",
           "Segment", "draft_block", "laid_out", "to_svg", "write_aama", "write_pdf", "write_pdf_tiled",
           "write_plain", "write_step"]


def write_step(block, path) -> None:
    """STEP export (imports the CAD kernel only when called)."""
    from .step import write_step as _w

    _w(block, path)
