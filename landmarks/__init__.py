"""landmarks: the study's 15 upper-body landmarks, body-shape factors and groups,
and group corrections, found on the B-spline section curves of :mod:`surfacing`.

Each landmark is a small function beside the study's definition it implements
(:mod:`.neck`, :mod:`.armscye`, :mod:`.waist`, :mod:`.bust`, :mod:`.back`);
every number of the method is a field of :class:`LandmarkParams`.  The
measurements are the sub-package :mod:`.measurements`; calibration profiles
are :mod:`.corrections` and :mod:`.calibrate`; the body surfaces and their CAD
document are :mod:`.body_cad`.
"""

from .body import Body
from .corrections import Profile, builtin_profiles, load_profile
from .params import (
    ArmscyeParams,
    BackParams,
    BustParams,
    CheckParams,
    LandmarkParams,
    MeasureParams,
    NeckParams,
    ShapeParams,
    StackParams,
    WaistParams,
    parse_assignments,
)
from .body_cad import BodySurfaceParams, body_surfaces, cad_document
from .finder import LandmarkResult, find_landmarks
from .measurements import (
    CATALOGUE,
    ISO_TOLERANCE_MM,
    MEASUREMENT_SCHEMA,
    Measurement,
    MeasurementDef,
    MeasurementSet,
    Missing,
    Taken,
    measure,
)
from .results import LANDMARK_IDS, LANDMARK_SCHEMA, Correction, Landmark, ShapeFactors
from .parametric import ParametricTorso
from .torso_scan import torso_from_result
from .torso_template import from_measurements, template_torso
from .dressform import dress_form, solid_volume, write_dress_form, write_stl

__all__ = [
    "CATALOGUE", "ISO_TOLERANCE_MM", "MEASUREMENT_SCHEMA", "MeasureParams", "Measurement", "MeasurementDef",
    "MeasurementSet", "measure",
    "ArmscyeParams", "BackParams", "Body", "BustParams", "CheckParams", "Correction", "LANDMARK_IDS", "LANDMARK_SCHEMA",
    "Landmark", "LandmarkParams", "LandmarkResult", "NeckParams", "Profile", "ShapeFactors",
    "ShapeParams", "StackParams", "WaistParams", "builtin_profiles", "find_landmarks", "load_profile",
    "parse_assignments", "BodySurfaceParams", "Missing", "Taken", "body_surfaces", "cad_document",
    "ParametricTorso", "torso_from_result", "from_measurements", "template_torso", "dress_form", "solid_volume", "write_dress_form",
    "write_stl",
]
