"""The block as a Valentina pattern (and as a Seamly2D one, in the format
both programs read): opened and exported by Valentina's own command line,
its pieces are scanblock's to 0.5 mm; with a measurement changed in the
.vit, Valentina redraws them from the formulas and they are scanblock's new
draft to 0.5 mm."""

import re

from pathlib import Path

import numpy as np
import pytest
from shapely.geometry import Polygon

from clients import run_valentina_export
from landmarks import CATALOGUE
from patterns import draft_block, draft_skirt, to_valentina, to_valentina_pattern, valentina_names


def _pieces(dxf: Path) -> list[np.ndarray]:
    import ezdxf

    return [np.array([(x, y) for x, y, *_ in e.get_points()]) for e in ezdxf.readfile(dxf).modelspace()
            if e.dxftype() == "LWPOLYLINE"]


def _match(exported: list[np.ndarray], block) -> dict[str, float]:
    """{piece: Hausdorff distance (mm) of its exported outline from ours}, both
    moved to their lower left corners (Valentina lays its pieces out)."""
    out = {}
    for p in exported:
        g = Polygon(p - p.min(axis=0))
        part = min(block.parts, key=lambda q: abs(Polygon(q.polygon()).area - g.area))
        q = part.polygon(0.2)
        out[part.name] = g.exterior.hausdorff_distance(Polygon(q - q.min(axis=0)).exterior)
    return out


@pytest.mark.parametrize("draft,kind", [(draft_block, "val"), (draft_skirt, "val"), (draft_block, "sm2d")],
                         ids=["bodice", "skirt", "bodice-sm2d"])
def test_valentina_draws_the_block_and_follows_a_changed_measurement(values, tmp_path, draft, kind):
    v = values["female_average"]
    block = draft(v, subject="female_average")
    names = {k: n for k, n in valentina_names(CATALOGUE).items() if k in block.measurements}
    assert "bust_circ" in names.values() or "hip_circ" in names.values()
    (tmp_path / "m.vit").write_text(to_valentina(block.measurements, CATALOGUE, "test", custom=True))
    text = to_valentina_pattern(block, draft, block.measurements, names, "m.vit", block.options, kind)
    assert "bust_circ" in text or "hip_circ" in text  # the points are formulas of the measurements
    assert re.search(r"<version>([0-9.]+)</version>", text).group(1) == {"val": "0.8.0", "sm2d": "0.6.0"}[kind]
    pattern = tmp_path / f"p.{kind}"
    pattern.write_text(text)
    got = _match(_pieces(run_valentina_export(pattern, tmp_path / "out", tmp_path)[0]), block)
    assert set(got) == {p.name for p in block.parts}
    assert max(got.values()) < 0.5, got
    # change the key girth by 40 mm in the measurement file only: Valentina redraws from the formulas
    key = "bust_girth" if draft is draft_block else "hip_girth"
    v2 = {**block.measurements, key: block.measurements[key] + 40.0}
    (tmp_path / "m.vit").write_text(to_valentina(v2, CATALOGUE, "test", custom=True))
    got = _match(_pieces(run_valentina_export(pattern, tmp_path / "out2", tmp_path)[0]), draft(v2))
    assert max(got.values()) < 0.5, got


def test_block_sm2d_refers_to_a_smis_holding_every_name_its_formulas_use(values, tmp_path):
    from lxml import etree

    from scanblock.files import write_block_files

    block = draft_block(values["female_average"], subject="someone")
    files = write_block_files(block, tmp_path, ["sm2d"])
    pattern, smis = tmp_path / "block.sm2d", tmp_path / "someone.smis"
    assert pattern in files and smis in files
    root = etree.parse(str(pattern)).getroot()
    assert root.findtext("measurements") == "someone.smis" and root.findtext("version") == "0.6.0"
    assert root.find("previewCalculations") is None  # not in format 0.6.0
    known = {m.get("name") for m in etree.parse(str(smis)).getroot().iter("m")}
    used = set()
    for el in root.iter("point"):
        used |= set(re.findall(r"[@A-Za-z_][A-Za-z0-9_]*", el.get("length", "")))
    assert used and used <= known, used - known
    assert any(n.startswith("@") for n in used)  # custom ones too
