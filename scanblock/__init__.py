"""scanblock: 3D body scan to CAD-ready geometry.

The facade over the stages: ``surfacing`` (scan in, smooth geometry out),
``landmarks`` (the study's method, measurements) and ``patterns`` (drafting
and pattern interchange).  Names load on first use, so ``import scanblock``
(and ``scanblock --version``) stays fast.

=================  ==========================================================
``prepare_scan``   load a scan into the canonical frame (:mod:`surfacing`)
``find_landmarks`` the 15 landmarks (26 points) of a scan (:mod:`landmarks`)
``measure``        every measurement of a landmark result
``draft_block``    the bodice block from ``{measurement: mm}`` (:mod:`patterns`)
``export``         a landmark result as CAD files (STEP, IGES, .3dm, JSON, CSV)
``run``            the whole job of ``scanblock run`` into one folder
=================  ==========================================================
"""

from __future__ import annotations

import importlib

__version__ = "0.1.0"

_LAZY = {
    "prepare_scan": ("surfacing", "prepare_scan"),
    "find_landmarks": ("landmarks", "find_landmarks"),
    "measure": ("landmarks", "measure"),
    "draft_block": ("patterns", "draft_block"),
    "export": ("scanblock.files", "write_cad_files"),
    "run": ("scanblock.run", "run"),
    "SCHEMA_VERSION": ("scanblock.sections", "SCHEMA_VERSION"),
    "SectionsResult": ("scanblock.sections", "SectionsResult"),
    "run_sections": ("scanblock.sections", "run_sections"),
}

__all__ = ["__version__", *_LAZY]


def __getattr__(name: str):
    if name in _LAZY:
        module, attr = _LAZY[name]
        value = getattr(importlib.import_module(module), attr)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'scanblock' has no attribute {name!r}")
