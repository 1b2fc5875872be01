"""scanblock: 3D body scan to CAD-ready geometry.

The thin facade over the stages ``surfacing`` (scan to smooth geometry),
``landmarks`` and ``patterns``: the pipeline functions and the ``scanblock``
command line.
"""

__version__ = "0.1.0"

from .pipeline import SCHEMA_VERSION, SectionsResult, run_sections

__all__ = ["SCHEMA_VERSION", "SectionsResult", "__version__", "run_sections"]
