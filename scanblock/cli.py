"""The ``scanblock`` command line."""

from __future__ import annotations

import argparse
import importlib
import os
import sys

from . import __version__


class _Default:
    """An option's default read from the library only when it is used or shown
    (``--help``), so that building the parser imports no package of the method.

    Args:
        module: the module holding the value.
        name: the value's name there, or ``Class.field`` for a field of a
            parameter class's defaults.
    """

    def __init__(self, module: str, name: str) -> None:
        self.module, self.name = module, name

    def value(self):
        """The default value."""
        obj = importlib.import_module(self.module)
        head, _, field = self.name.partition(".")
        obj = getattr(obj, head)
        return getattr(obj(), field) if field else obj

    def __str__(self) -> str:
        return f"{self.value():g}"

    def __float__(self) -> float:
        return float(self.value())


class OneLineParser(argparse.ArgumentParser):
    """An argument parser whose errors are one line, ``scanblock: error: ...``
    (the subcommand's usage is on ``--help``), exit status 2."""

    def error(self, message: str):  # noqa: D102 -- argparse's hook
        name = self.prog.split()[-1]
        where = "" if name == "scanblock" else f"{name}: "
        sys.stderr.write(f"scanblock: error: {where}{' '.join(message.split())} (see --help)\n")
        sys.exit(2)


def _add_frame_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--units", choices=["mm", "cm", "m", "in"], help="scan units (default: detected from stature)")
    p.add_argument("--up", help="scan axis pointing up, e.g. +z or y (default: detected)")
    p.add_argument("--facing", help="scan axis the subject faces, e.g. -y (default: detected)")


def _add_scan_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("scan", help="scan file: OBJ, PLY, STL, OFF, GLB/GLTF mesh or PLY/XYZ/CSV point cloud")
    _add_frame_options(p)


def _add_method_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--config", help="TOML file overriding method parameters ([neck] tilt_max_deg = 25 ...)")
    p.add_argument("--set", action="append", default=[], metavar="GROUP.NAME=VALUE",
                   help="override one method parameter, e.g. --set bust.contour_angle_deg=30")
    p.add_argument("--profile", default="none",
                   help="group corrections: none, study (the published ones), anny (calibrated on generated "
                        "bodies against anatomical landmarks), or a TOML profile file (default %(default)s)")


def _add_landmark_options(p: argparse.ArgumentParser) -> None:
    _add_scan_options(p)
    _add_method_options(p)
    p.add_argument("--weight", type=float, help="body weight in kg for the BMI (default: from scan volume)")
    p.add_argument("--strict", action="store_true", help="a warning or a missing value is an error (exit 2)")


def _parser() -> argparse.ArgumentParser:
    ap = OneLineParser(
        prog="scanblock",
        description="3D body scan to CAD-ready geometry: B-spline sections, landmarks, measurements, bodice block.",
    )
    ap.add_argument("--version", action="version", version=f"scanblock {__version__}")
    sub = ap.add_subparsers(dest="command", metavar="COMMAND")

    p = sub.add_parser("run", help="the whole pipeline: sections, landmarks, measurements and the bodice block",
                       description="Sections, landmarks, measurements (JSON, CSV, Seamly2D, FreeSewing) and the "
                                   "bodice block (DXF, STEP, SVG, PDF) of one scan, in one folder.")
    _add_landmark_options(p)
    p.add_argument("--out", required=True, help="output folder")
    p.add_argument("--seam-allowance", type=float, default=0.0, help="mm around the block pieces (default 0: net)")
    p.add_argument("--no-picture", action="store_true", help="skip sections.png")
    p.add_argument("--overwrite", action="store_true", help="replace the results of an earlier run in --out")

    helptext = "torso section curves from crotch to head top, as B-splines"
    p = sub.add_parser("sections", help=helptext, description=helptext)
    _add_scan_options(p)
    p.add_argument("--out", required=True, help="output folder")
    p.add_argument("--spacing", type=float, default=_Default("surfacing.sections", "SectionParams.spacing_mm"),
                   help="distance between horizontal sections in mm (default %(default)s)")
    p.add_argument("--knot-spacing", type=float, default=_Default("surfacing.fitting", "FitParams.knot_spacing_mm"),
                   help="arc length between B-spline knots in mm (default %(default)s)")
    p.add_argument("--no-picture", action="store_true", help="skip sections.png")

    p = sub.add_parser("block", help="the bodice, skirt or torso block from a scan or a measurement file",
                       description="Draft blocks (back and front: the close-fitting bodice, the straight skirt, the "
                                   "close-fitting torso to the hip) from a scan, or from the JSON of scanblock "
                                   "measure, and export them.")
    p.add_argument("scan", metavar="SCAN|MEASUREMENTS.json", help="a scan file or a scanblock measure JSON")
    _add_frame_options(p)
    p.add_argument("--out", required=True, help="output folder")
    p.add_argument("--format", default="dxf,step,svg,pdf", help="comma list of dxf, step, svg, pdf, val, sm2d (a Valentina or Seamly2D pattern of formulas of the measurements, with its .vit or .smis; default dxf,step,svg,pdf)")
    p.add_argument("--seam-allowance", type=float, default=0.0, help="mm around the pieces (default 0: net block)")
    p.add_argument("--blocks", default="bodice",
                   help="comma list of bodice, sleeve, skirt, torso, or all (default %(default)s); files block.*, "
                        "sleeve.*, skirt.*, torso.*")
    p.add_argument("--option", action="append", default=[], metavar="NAME=VALUE",
                   help="a block option, e.g. --option bust_ease_mm=70 (see patterns.BlockOptions)")

    p = sub.add_parser("landmarks", help="the 15 upper-body landmarks, shape groups and corrections",
                       description="Find the study's 15 upper-body landmarks (left and right) on a scan.")
    _add_landmark_options(p)
    p.add_argument("--json", help="write the landmark JSON here (default: print it)")
    p.add_argument("--csv", help="write one CSV row per landmark here")

    p = sub.add_parser("report", help="pictures and one self-contained HTML page of a scan's results",
                       description="Views of the scan with its curves and labelled landmarks, close-ups, the "
                                   "measurement and shape tables and the block, as PNGs and report.html "
                                   "(interactive 3D view, works offline).")
    _add_landmark_options(p)
    p.add_argument("--out", required=True, help="output folder")

    p = sub.add_parser("export", help="landmarks, curves and torso/neck surfaces as STEP, IGES and Rhino .3dm",
                       description="Write the landmarks (named points), the landmark and section curves (exact "
                                   "B-splines) and the torso and neck B-spline surfaces for CAD.")
    _add_landmark_options(p)
    p.add_argument("--out", required=True, help="output folder")
    p.add_argument("--format", default="step,iges,3dm,json,csv",
                   help="comma list of step, iges, 3dm, json, csv (default: all)")
    p.add_argument("--frame", choices=["canonical", "scan"], default="canonical",
                   help="canonical mm (default) or the scan's own frame and units")
    p.add_argument("--with-scan", action="store_true", help="put the scan mesh in the .3dm file too")

    p = sub.add_parser("measure", help="body measurements for pattern making and sizing surveys",
                       description="Take the bodice measurements and the study's heights from a scan's landmarks.")
    _add_landmark_options(p)
    p.add_argument("--json", help="write the measurement JSON here (landmarks included); default: print it")
    p.add_argument("--csv", help="write one CSV row per measurement here")
    p.add_argument("--seamly2d", metavar="SMIS", help="write a Seamly2D individual measurement file (.smis)")
    p.add_argument("--valentina", metavar="VIT", help="write a Valentina individual measurement file (.vit)")
    p.add_argument("--freesewing", metavar="JSON", help="write a FreeSewing measurement set (JSON, mm)")

    p = sub.add_parser("batch", help="landmarks and measurements of many scans, in parallel, resumable",
                       description="Process scan files, folders and glob patterns; finished scans are skipped "
                                   "on a rerun; errors are listed in OUT/summary.json. Exit status 1 if any scan failed.")
    p.add_argument("inputs", nargs="+", help="scan files, folders or glob patterns")
    p.add_argument("--out", required=True, help="output folder")
    p.add_argument("--workers", type=int, help="local worker processes (default: all cores)")
    p.add_argument("--scheduler", metavar="ADDRESS", help="run on this Dask distributed scheduler, e.g. tcp://host:8786")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    _add_frame_options(p)
    _add_method_options(p)
    p.add_argument("--block-format", default="dxf,svg",
                   help="block files per scan: comma list of dxf, step, svg, pdf, or none (default %(default)s)")
    p.add_argument("--blocks", default="bodice",
                   help="comma list of bodice, sleeve, skirt, torso, or all (default %(default)s)")

    p = sub.add_parser("grade", help="a size chart from a batch's measurements, and the blocks graded in every size",
                       description="Make a size chart from a scanblock batch folder (or its measurements.csv): the "
                                   "key measurement at evenly spaced percentiles, every other from its line on the "
                                   "key, or take your own chart (--chart); draft each size and write the graded nest "
                                   "as one AAMA/ASTM DXF with every size, its ASTM D6673 rule table (.rul), the chart "
                                   "and a picture.")
    p.add_argument("table", nargs="?", help="a scanblock batch folder or a measurements.csv")
    p.add_argument("--out", required=True, help="output folder")
    p.add_argument("--chart", metavar="CSV", help="your size chart: a 'size' column, then measurement IDs")
    p.add_argument("--sizes", type=int, default=5, help="number of sizes of the chart (2-9, default %(default)s)")
    p.add_argument("--key", default="bust_girth", help="the measurement the sizes are spaced on (default %(default)s)")
    p.add_argument("--blocks", default="bodice",
                   help="comma list of bodice, sleeve, skirt, torso, or all (default %(default)s)")
    p.add_argument("--seam-allowance", type=float, default=0.0, help="mm around the pieces (default 0: net)")
    p.add_argument("--option", action="append", default=[], metavar="NAME=VALUE",
                   help="a block option, e.g. --option bust_ease_mm=70 (see patterns.BlockOptions)")

    p = sub.add_parser("torso", help="a parametric torso and dress-form solid from a scan or a measurement table",
                       description="Build the parametric torso (control sections at the landmark levels, the scan's "
                                   "shape between them) of a scan, or morph the template torso to a measurement "
                                   "table (a scanblock measure JSON, .smis, .vit, FreeSewing JSON or id,value CSV); "
                                   "edit it by measurement (--set, in order, each exact when measured again) and "
                                   "write its parameters (torso.json), its NURBS surface (torso_surface.step), the "
                                   "dress-form solid closed at the hip cut and the neck base (dressform.step, "
                                   "dressform.stl) and the measurements before and after "
                                   "(torso_measurements.json).")
    p.add_argument("scan", metavar="SCAN|MEASUREMENTS", help="a scan file or a measurement table")
    _add_frame_options(p)
    p.add_argument("--out", required=True, help="output folder")
    p.add_argument("--set", action="append", default=[], metavar="MEASUREMENT=MM",
                   help="an edit, e.g. --set waist_girth=700 or --set bust_height=1150 (girths: hip_girth, "
                        "waist_girth, bust_girth, underbust_girth; heights: LEVEL_height)")

    p = sub.add_parser("calibrate", help="a correction profile for your scanner from reference landmark heights",
                       description="Compare landmark files (scanblock landmarks/batch output) or scans with reference "
                                   "heights and write a profile of the significant per-group offsets, as the study "
                                   "derived its corrections; pass it to --profile. Scans (slower: they are landmarked "
                                   "here with the default parameters, units and orientation detected) also tune "
                                   "the girth deviation of the back neck and of the side neck points, and whether the "
                                   "axillae sit at the armpit's crease (armscye.axilla_notch_fraction).")
    p.add_argument("inputs", nargs="+",
                   help="landmark JSON files or folders of them, or scans or a folder of them "
                        "(ID: the file's stem)")
    p.add_argument("--reference", required=True,
                   help="CSV, one row per subject (ID: the scan file's stem), one column per landmark ID "
                        "holding its height above the floor; or another scanner's landmarks: a Size Stream "
                        "landmark export, a CAESAR .lnd file or a folder of them (mapped through each scan's "
                        "frame; --id and --units do not apply)")
    p.add_argument("--out", required=True, help="the profile TOML to write")
    p.add_argument("--id", dest="id_column", help="subject ID column (default: the first column)")
    p.add_argument("--units", choices=["mm", "cm", "m", "in"], default="mm", help="units of the reference heights")
    p.add_argument("--name", help="profile name (default: the output file's stem)")
    p.add_argument("--max-p", type=float, default=0.05,
                   help="keep an offset only where the paired t-test p is below this (default %(default)g)")
    p.add_argument("--min-group", type=int, default=3,
                   help="bodies a group needs for an offset of its own (default %(default)d)")
    p.add_argument("--groupings",
                   help="comma-separated groupings the offsets may follow (default: the study's factors, "
                        "all,bmi,neck,shoulder,upper_body); add 'arms' (arms close to / apart from the body, "
                        "not a study factor) for scans whose arm posture varies")
    p.add_argument("--set", action="append", default=[], metavar="GROUP.NAME=VALUE",
                   help="a method parameter the scans are landmarked with, kept in the profile (repeatable; "
                        "e.g. waist.side_points=widest for a scanner whose side waist is the widest point)")
    p.add_argument("--tune-together", action="store_true",
                   help="one girth deviation for the back and side neck points, as the study's thin-group 11 %% "
                        "(default: one for the back neck point, one for the two side neck points)")

    p = sub.add_parser("validate", help="compare measurements with reference data (study Tables 5-10, ISO 20685-1)",
                       description="Per measurement and group: n, means, mean difference, SD, paired t-test, "
                                   "95 % CI and whether it lies inside the ISO 20685-1 maximum allowable error.")
    p.add_argument("measured", help="CSV of measured values, one row per subject")
    p.add_argument("reference", help="CSV of reference values, same subject IDs and column names; or a Size "
                                     "Stream landmark export, a CAESAR .lnd file or a folder of them (heights "
                                     "above the floor of the landmarks and of the height measurements)")
    p.add_argument("--scans", nargs="+", metavar="PATH",
                   help="for a landmark-file reference: the scans, landmark JSON files or folders of them whose "
                        "frames place each subject's reference points (default: NAME/landmarks.json beside the "
                        "measured CSV, a scanblock batch folder)")
    p.add_argument("--by", help="group column (in either file)")
    p.add_argument("--id", dest="id_column", help="subject ID column (default: the first column)")
    p.add_argument("--units", choices=["mm", "cm", "m", "in"], default="mm", help="units of both files")
    p.add_argument("--tolerance", action="append", default=[], metavar="COLUMN=VALUE",
                   help="maximum allowable error of a column, in the files' units (default: its ISO type, "
                        "else --default-tolerance)")
    p.add_argument("--default-tolerance", type=float, default=_Default("scanblock.validation", "DEFAULT_TOLERANCE_MM"),
                   help="mm, for columns that are not catalogue measurements (default %(default)g: ISO heights)")
    p.add_argument("--out", help="folder for validation.md/.csv/.html and Bland-Altman PNGs (default: print)")
    p.add_argument("--no-plots", action="store_true", help="skip the Bland-Altman plots")

    sub.add_parser("defaults", help="print the default landmark parameters as a TOML file for --config")

    p = sub.add_parser("info", help="units, frame and cleaning report of a scan")
    _add_scan_options(p)
    return ap


def main(argv: list[str] | None = None) -> int:
    """Entry point; returns the exit status (2 on user errors)."""
    ap = _parser()
    args = ap.parse_args(argv)
    if not args.command:
        ap.print_help()
        return 2
    from surfacing import ScanblockError, source_date

    for k, v in vars(args).items():
        if isinstance(v, _Default):
            setattr(args, k, v.value())
    try:
        source_date()  # a malformed SOURCE_DATE_EPOCH is refused before any file is written
        from .commands import COMMANDS

        return COMMANDS[args.command](args)
    except ScanblockError as exc:
        msg = " ".join(str(exc).split())
        print(f"scanblock: error: {msg}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # the reader stopped early (| head): not an error; silence the exit flush
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except OSError as exc:  # unwritable output folder and the like
        print(f"scanblock: error: {exc.strerror or exc}: {exc.filename or ''}".rstrip(": "), file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
