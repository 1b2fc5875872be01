"""Scan volume (for the BMI) from section areas, against the divergence-theorem
volume of the same closed mesh computed by trimesh."""

from pathlib import Path

import pytest
import trimesh

from landmarks.body import Body
from landmarks.params import ShapeParams
from landmarks.shape import scan_volume_l
from surfacing import prepare_scan

DATA = Path(__file__).resolve().parents[1] / "examples" / "data"


@pytest.mark.parametrize("name", ["female_thin", "female_high_bmi"])
def test_section_volume_matches_the_mesh_volume(name):
    scan = prepare_scan(DATA / f"{name}.ply")
    mesh = trimesh.Trimesh(scan.vertices, scan.faces, process=False)
    assert mesh.is_watertight
    v = scan_volume_l(Body(scan), ShapeParams())
    assert v == pytest.approx(mesh.volume / 1e6, abs=0.05)
    # coarser leg sections change the result only a little; a wrong slab join would not
    v10 = scan_volume_l(Body(scan), ShapeParams(volume_spacing_mm=10.0))
    assert v10 == pytest.approx(mesh.volume / 1e6, abs=0.1)
