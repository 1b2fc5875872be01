"""landmarks.measurements.catalogue: every measurement's kind, unit, ISO
tolerance and pattern-software names."""

from landmarks import CATALOGUE, ISO_TOLERANCE_MM


def test_catalogue_types_and_names():
    assert len(CATALOGUE) >= 30
    for mid, d in CATALOGUE.items():
        assert d.kind in ISO_TOLERANCE_MM and d.definition, mid
        assert d.unit == ("deg" if d.kind == "angle" else "mm")
    assert CATALOGUE["bust_girth"].tolerance_mm == 9.0
    assert CATALOGUE["shoulder_length"].tolerance_mm == 5.0
    assert CATALOGUE["bust_height"].tolerance_mm == 4.0
    fs = {d.freesewing for d in CATALOGUE.values()}
    for name in ("highBust", "chest", "underbust", "waist", "waistBack", "bustSpan", "neck", "hpsToBust",
                 "hpsToWaistFront", "hpsToWaistBack", "shoulderToShoulder", "shoulderSlope"):
        assert name in fs
