"""STEP export: each piece a planar face bounded by its exact outline (straight
edges and cubic Bézier edges), named after the piece.  build123d (OpenCascade)
is imported only here."""

from __future__ import annotations

import os
from typing import TYPE_CHECKING

from surfacing import stable_step_ids, step_timestamp

from .bodice import Block
from .layout import laid_out

if TYPE_CHECKING:
    from build123d import Face


def piece_faces(block: Block) -> list[Face]:
    """build123d faces of the laid-out pieces (z = 0), labelled with their names."""
    from build123d import Edge, Face, Wire

    faces = []
    for part in laid_out(block):
        edges = []
        for s in part.outline.segments:
            pts = [(float(c[0]), float(c[1]), 0.0) for c in s.ctrl]
            if s.length < 1e-6:
                continue
            edges.append(Edge.make_line(*pts) if s.is_line else Edge.make_bezier(*pts))
        face = Face(Wire(edges))
        face.label = part.name
        faces.append(face)
    return faces


def write_block_step(block: Block, path: str | os.PathLike) -> None:
    """Write the pieces as one STEP file (millimetres)."""
    from build123d import Compound, export_step

    comp = Compound(children=piece_faces(block), label=block.subject or "bodice block")
    if not export_step(comp, str(path), timestamp=step_timestamp()):
        raise OSError(f"could not write STEP file {path}")
    stable_step_ids(path)
