"""landmarks.calibrate: known offsets, groupings and girth deviations
recovered from synthetic height differences, and the held-out error."""

import numpy as np
import pytest

from landmarks import load_profile
from landmarks.calibrate import GROUPINGS, CalibrationParams, Sample, apply_heights, calibrate, profile_to_toml
from surfacing import ParameterError


def _samples(seed=0):
    rng = np.random.default_rng(seed)
    out = []
    for i in range(15):
        bmi = ("thin", "normal", "obese")[i % 3]
        ref = {"back_neck": 1360.0 + rng.normal(0, 20), "bust_left": 1150.0 + rng.normal(0, 20),
               "shoulder_left": 1300.0 + rng.normal(0, 20)}
        meas = {"back_neck": ref["back_neck"] + 12.0 + rng.normal(0, 1.0),
                "bust_left": ref["bust_left"] + {"thin": 10.0, "normal": 0.0, "obese": -8.0}[bmi] + rng.normal(0, 0.5),
                "shoulder_left": ref["shoulder_left"] + rng.normal(0, 1.0)}
        out.append(Sample(f"s{i}", {"bmi": bmi, "neck": ("forward", "normal")[i % 2]}, meas, ref))
    return out


def test_known_offsets_are_recovered():
    prof = calibrate(_samples())
    rules = {(r.landmarks[0], r.factor, r.group): r.offset_mm for r in prof.rules}
    # one offset for every body where the difference is the same for all
    assert rules[("back_neck", "all", "all")][2] == pytest.approx(-12.0, abs=1.0)
    # per BMI group where it depends on BMI; the normal group has none to correct
    assert rules[("bust_left", "bmi", "thin")][2] == pytest.approx(-10.0, abs=0.6)
    assert rules[("bust_left", "bmi", "obese")][2] == pytest.approx(8.0, abs=0.6)
    assert ("bust_left", "bmi", "normal") not in rules
    # no significant difference, no rule
    assert not [k for k in rules if k[0] == "shoulder_left"]
    # corrected heights: the group differences are gone
    for s in _samples(1):
        z = apply_heights(prof, s.groups, s.measured)
        assert abs(z["bust_left"] - s.reference["bust_left"]) < 3.0
        assert abs(z["back_neck"] - s.reference["back_neck"]) < 4.0


def test_thresholds_and_toml_round_trip(tmp_path):
    # a stricter p keeps fewer rules; groups smaller than min_group_n get none
    loose = calibrate(_samples(), params=CalibrationParams(max_p=0.5))
    strict = calibrate(_samples(), params=CalibrationParams(max_p=1e-12))
    assert len(strict.rules) < len(loose.rules)
    assert not calibrate(_samples(), params=CalibrationParams(min_group_n=20)).rules
    f = tmp_path / "p.toml"
    f.write_text(profile_to_toml(loose))
    back = load_profile(str(f))
    assert back.rules == loose.rules and back.name == loose.name


def _variant_samples(best=0.17, seed=2):
    """Heights found with several girth deviations: the one at ``best`` is
    the reference plus a constant 3 mm, the others scatter by 8 mm."""
    rng = np.random.default_rng(seed)
    out = []
    for i in range(12):
        ref = {k: 1360.0 + rng.normal(0, 20) for k in ("back_neck", "side_neck_left", "side_neck_right")}
        ref["bust_left"] = 1150.0 + rng.normal(0, 20)
        var = {}
        for v in (0.09, 0.13, 0.17, 0.21):
            sd = 0.3 if v == best else 8.0
            var[v] = {k: ref[k] + 3.0 + rng.normal(0, sd) for k in ("back_neck", "side_neck_left", "side_neck_right")}
        meas = {**var[0.09], "bust_left": ref["bust_left"] + rng.normal(0, 1)}
        out.append(Sample(f"v{i}", {"bmi": "normal"}, meas, ref, {"neck.girth_deviation": var}))
    return out


def test_the_girth_deviation_that_predicts_best_is_chosen_and_applied():
    samples = _variant_samples()
    prof = calibrate(samples)
    par = [r for r in prof.rules if r.parameter is not None]
    # one rule per point set: the back neck, and both side neck points together
    assert [(r.parameter, r.value) for r in par] == [("neck.girth_deviation", 0.17)] * 2
    assert [set(r.landmarks) for r in par] == [{"back_neck"}, {"side_neck_left", "side_neck_right"}]
    # the offsets are fitted to the heights found with 0.17: the constant 3 mm
    offs = {r.landmarks[0]: r.offset_mm[2] for r in prof.rules if r.offset_mm is not None}
    assert offs["back_neck"] == pytest.approx(-3.0, abs=0.5)
    for s in _variant_samples(seed=3):
        z = apply_heights(prof, s.groups, s.measured, s.variants)
        assert abs(z["side_neck_left"] - s.reference["side_neck_left"]) < 1.5
        # without the variants the parameter rule cannot move the heights
        assert apply_heights(prof, s.groups, s.measured)["back_neck"] == pytest.approx(s.measured["back_neck"] - 3.0,
                                                                                       abs=0.6)
    # no value better than the heights found: no parameter rule
    flat = [Sample(s.name, s.groups, s.measured, s.reference,
                   {"neck.girth_deviation": {v: s.measured for v in (0.09, 0.13)}}) for s in samples]
    assert not [r for r in calibrate(flat).rules if r.parameter is not None]
    # chosen on the back neck alone, the rule moves the back neck alone; tuned
    # together (the study's coupling), it moves the side neck points with it
    only = [r for r in calibrate(samples, ["back_neck"]).rules if r.parameter is not None]
    assert len(only) == 1 and only[0].value == 0.17 and only[0].landmarks == ("back_neck",)
    joint = [r for r in calibrate(samples, ["back_neck"], CalibrationParams(tune_together=True)).rules
             if r.parameter is not None]
    assert len(joint) == 1 and joint[0].value == 0.17
    assert set(joint[0].landmarks) == {"back_neck", "side_neck_left", "side_neck_right"}
    # the rule survives the TOML round trip
    f = profile_to_toml(prof)
    assert 'parameter = "neck.girth_deviation"' in f and "value = 0.17" in f


def test_held_out_error_from_group_sums_equals_refitting_without_each_body():
    from landmarks.calibrate import _loo_error, _offsets

    def refit(d, g, p):
        sse = 0.0
        for i in range(len(d)):
            keep = np.arange(len(d)) != i
            sse += (d[i] + _offsets(d[keep], g[keep], p).get(str(g[i]), 0.0)) ** 2
        return sse

    rng = np.random.default_rng(0)
    for trial in range(60):
        n = int(rng.integers(3, 30))
        d = rng.normal(rng.normal(0, 3), rng.uniform(0.1, 5), n)
        if trial % 10 == 0:
            d[:] = 2.0  # no spread: the t-test is decided by the mean alone
        g = np.array([str(x) for x in rng.integers(0, 3, n)])
        p = CalibrationParams(min_group_n=int(rng.integers(2, 5)))
        assert _loo_error(d, g, p) == pytest.approx(refit(d, g, p), rel=1e-9, abs=1e-9)


def test_a_missing_point_neither_blocks_nor_forces_the_girth_deviation():
    samples = _variant_samples()
    # one body without a side neck point, measured and in every variant: still tuned
    s0 = samples[0]
    gone = {v: {k: z for k, z in h.items() if k != "side_neck_left"} for v, h in s0.variants["neck.girth_deviation"].items()}
    samples[0] = Sample(s0.name, s0.groups, {k: z for k, z in s0.measured.items() if k != "side_neck_left"},
                        s0.reference, {"neck.girth_deviation": gone})
    par = [r for r in calibrate(samples).rules if r.parameter is not None]
    assert par and par[0].value == 0.17
    # variants equal to the heights found, one point missing from those: no rule
    flat = [Sample(s.name, s.groups, s.measured, s.reference,
                   {"neck.girth_deviation": {v: dict(s.measured) for v in (0.09, 0.13)}}) for s in samples]
    flat[1] = Sample(flat[1].name, flat[1].groups, {k: z for k, z in flat[1].measured.items() if k != "back_neck"},
                     flat[1].reference, flat[1].variants)
    assert not [r for r in calibrate(flat).rules if r.parameter is not None]
    # a value that loses a point the heights found have is not chosen
    lossy = _variant_samples()
    v17 = lossy[2].variants["neck.girth_deviation"][0.17]
    del v17["back_neck"]
    par = {r.landmarks: r.value for r in calibrate(lossy).rules if r.parameter is not None}
    assert par.get(("back_neck",)) != 0.17 and par[("side_neck_left", "side_neck_right")] == 0.17
    for bad in ((), (0.09, 0.09), (0.0, 0.1)):
        with pytest.raises(ParameterError):
            CalibrationParams(deviation_grid=bad)


def _two_factor_samples(seed=0, n=30):
    """Front neck heights off by BMI group and, on top, by 10 mm for necks held forward."""
    rng = np.random.default_rng(seed)
    out = []
    for i in range(n):
        bmi = ("thin", "normal", "obese")[i % 3]
        neck = "forward" if i % 5 == 0 else "normal"
        ref = {"front_neck": 1310.0 + rng.normal(0, 20)}
        off = {"thin": -25.0, "normal": -6.0, "obese": -20.0}[bmi] + (10.0 if neck == "forward" else 0.0)
        out.append(Sample(f"s{i}", {"bmi": bmi, "neck": neck}, {"front_neck": ref["front_neck"] + off + rng.normal(0, 1.0)},
                          ref))
    return out


def test_a_second_grouping_adds_to_the_first():
    prof = calibrate(_two_factor_samples())
    rules = {(r.factor, r.group): r.offset_mm[2] for r in prof.rules}
    assert rules[("bmi", "thin")] == pytest.approx(25.0 - 2.0, abs=1.5)  # the forward bodies pull each BMI mean
    # one pass: the second grouping corrects what the BMI offsets leave (8 of the 10 mm)
    assert rules[("neck", "forward")] == pytest.approx(-8.0, abs=1.5)
    held_out = _two_factor_samples(seed=1)
    for p, bound in ((CalibrationParams(), 3.5), (CalibrationParams(second_grouping_min_gain=1.0), None)):
        prof = calibrate(_two_factor_samples(), params=p)
        err = [apply_heights(prof, s.groups, s.measured)["front_neck"] - s.reference["front_neck"] for s in held_out]
        fwd = [e for e, s in zip(err, held_out) if s.groups["neck"] == "forward"]
        if bound is not None:  # both corrections: every body within a few mm
            assert max(abs(e) for e in err) < bound
        else:  # BMI alone leaves the forward necks 8 mm high
            assert np.mean(fwd) > 6.0
    with pytest.raises(ParameterError):
        CalibrationParams(second_grouping_min_gain=1.5)


def _neck_samples(seed, grid, sd):
    """Twelve bodies' back and side neck heights found with each girth
    deviation of ``grid``: the reference plus noise of SD ``sd(value, landmark)``
    (measured: the heights at 9 %)."""
    rng = np.random.default_rng(seed)
    samples = []
    for i in range(12):
        ref = {k: 1360.0 + rng.normal(0, 20) for k in ("back_neck", "side_neck_left", "side_neck_right")}
        var = {v: {k: ref[k] + rng.normal(0, sd(v, k)) for k in ref} for v in grid}
        samples.append(Sample(f"s{i}", {"bmi": "normal"}, dict(var[0.09]), ref, {"neck.girth_deviation": var}))
    return samples


def test_back_and_side_neck_points_get_a_girth_deviation_each():
    """The back neck predicted best by one deviation, the side neck points by
    another: each set gets its own rule by default, one compromise together."""
    good = {"back_neck": 0.13, "side_neck_left": 0.21, "side_neck_right": 0.21}
    samples = _neck_samples(5, (0.09, 0.13, 0.17, 0.21), lambda v, k: 0.3 if v == good[k] else 8.0)
    par = {r.landmarks: r.value for r in calibrate(samples).rules if r.parameter is not None}
    assert par == {("back_neck",): 0.13, ("side_neck_left", "side_neck_right"): 0.21}
    for s in samples[:3]:
        z = apply_heights(calibrate(samples), s.groups, s.measured, s.variants)
        assert all(abs(z[k] - s.reference[k]) < 1.5 for k in s.reference)
    joint = [r for r in calibrate(samples, params=CalibrationParams(tune_together=True)).rules
             if r.parameter is not None]
    # together: the value that suits two points of three
    assert len(joint) == 1 and joint[0].value == 0.21 and len(joint[0].landmarks) == 3


def test_the_back_neck_keeps_to_its_deviation_limit_and_the_side_necks_do_not():
    """Heights found best at 41 % for every neck point: the side neck points
    take it, the back neck the best value up to back_neck_max_deviation."""
    sd = {0.09: 9.0, 0.17: 6.0, 0.25: 3.0, 0.41: 0.3}
    samples = _neck_samples(7, tuple(sd), lambda v, k: sd[v])
    par = {r.landmarks: r.value for r in calibrate(samples).rules if r.parameter is not None}
    assert par == {("back_neck",): 0.25, ("side_neck_left", "side_neck_right"): 0.41}
    free = CalibrationParams(back_neck_max_deviation=0.45)
    assert {r.value for r in calibrate(samples, params=free).rules if r.parameter is not None} == {0.41}
    # tuned together, the limit holds for the side neck points too, also where
    # the set's value is chosen on the side neck points alone
    joint = CalibrationParams(tune_together=True)
    assert [r.value for r in calibrate(samples, params=joint).rules if r.parameter is not None] == [0.25]
    sides = calibrate(samples, ["side_neck_left", "side_neck_right"], joint)
    assert [(len(r.landmarks), r.value) for r in sides.rules if r.parameter is not None] == [(3, 0.25)]
    # a grid wholly above the limit tunes the side neck points only
    high = [Sample(s.name, s.groups, s.measured, s.reference,
                   {"neck.girth_deviation": {v: s.variants["neck.girth_deviation"][v] for v in (0.41,)}})
            for s in samples]
    par = {r.landmarks: r.value for r in calibrate(high, params=CalibrationParams(deviation_grid=(0.41,))).rules
           if r.parameter is not None}
    assert par == {("side_neck_left", "side_neck_right"): 0.41}
    for bad in (0.0, float("nan")):
        with pytest.raises(ParameterError):
            CalibrationParams(back_neck_max_deviation=bad)


def test_calibration_learns_offsets_for_arms_held_close():
    rng = np.random.default_rng(3)
    samples = []
    for i in range(16):
        arms = ("close", "apart", "apart", "apart")[i % 4]
        ref = {"shoulder_left": 1300.0 + rng.normal(0, 20)}
        meas = {"shoulder_left": ref["shoulder_left"] + (4.0 if arms == "close" else 0.0) + rng.normal(0, 0.7)}
        samples.append(Sample(f"s{i}", {"bmi": ("thin", "normal")[i % 2], "arms": arms}, meas, ref))
    params = CalibrationParams(groupings=GROUPINGS + ("arms",))
    rules = {(r.factor, r.group): r.offset_mm[2] for r in calibrate(samples, params=params).rules}
    assert rules.keys() == {("arms", "close")}
    assert rules[("arms", "close")] == pytest.approx(-4.0, abs=0.8)
    # not a study factor: the default groupings leave it out
    assert all(r.factor != "arms" for r in calibrate(samples).rules)
    # bodies whose gap was not measured (or landmark files without the factor)
    # get no offset and no rule of their own
    for s in samples[1:3]:  # two bodies with arms apart
        s.groups["arms"] = None
    samples[3].groups.pop("arms")
    got = calibrate(samples, params=params).rules
    assert {(r.factor, r.group) for r in got} == {("arms", "close")}
    # one grouping only: no second one to try
    assert calibrate(samples, params=CalibrationParams(groupings=("arms",))).rules
    with pytest.raises(ParameterError):
        CalibrationParams(groupings=("all", "posture"))


def _point_samples(seed=3):
    """Samples with reference points: the side waist found 15 mm in front of
    the reference (-y) on every body, the bust 6 mm further out (+x) on the
    heavy ones only, the shoulder where the reference is."""
    rng = np.random.default_rng(seed)
    out = []
    for i in range(18):
        bmi = ("normal", "obese")[i % 2]
        ref = {k: (float(rng.normal(100, 30)), float(rng.normal(0, 20)), float(rng.normal(1100, 30)))
               for k in ("side_waist_left", "bust_left", "shoulder_left")}
        shift = {"side_waist_left": (0.0, -15.0), "bust_left": (6.0 if bmi == "obese" else 0.0, 0.0),
                 "shoulder_left": (0.0, 0.0)}
        meas = {k: (p[0] + shift[k][0] + rng.normal(0, 1.0), p[1] + shift[k][1] + rng.normal(0, 1.0), p[2])
                for k, p in ref.items()}
        out.append(Sample(f"p{i}", {"bmi": bmi}, {k: p[2] for k, p in meas.items()}, {k: p[2] for k, p in ref.items()},
                          {}, {k: p[:2] for k, p in meas.items()}, {k: p[:2] for k, p in ref.items()}))
    return out


def test_horizontal_offsets_are_fitted_from_reference_points():
    from landmarks.calibrate import horizontal_offsets

    samples = _point_samples()
    prof = calibrate(samples)
    hz = {(r.landmarks[0], r.factor, r.group): r.offset_mm for r in prof.rules
          if r.offset_mm is not None and (r.offset_mm[0] or r.offset_mm[1])}
    assert hz[("side_waist_left", "all", "all")] == pytest.approx((0.0, 15.0, 0.0), abs=0.8)
    assert hz[("bust_left", "bmi", "obese")] == pytest.approx((-6.0, 0.0, 0.0), abs=0.8)
    assert ("bust_left", "bmi", "normal") not in hz and not [k for k in hz if k[0] == "shoulder_left"]
    for s in _point_samples(4):  # held out: the offsets remove the differences
        off = horizontal_offsets(prof, s.groups)
        for k in ("side_waist_left", "bust_left"):
            got = np.add(s.measured_xy[k], off.get(k, (0.0, 0.0)))
            assert np.linalg.norm(got - np.asarray(s.reference_xy[k])) < 4.0
    # heights alone (a CSV reference), or horizontal offsets switched off: none
    heights = [Sample(s.name, s.groups, s.measured, s.reference) for s in samples]
    for p in (calibrate(heights), calibrate(samples, params=CalibrationParams(horizontal=False))):
        assert all(r.offset_mm is None or r.offset_mm[:2] == (0.0, 0.0) for r in p.rules)
