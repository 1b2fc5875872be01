"""The handlers of the ``scanblock`` commands (:data:`COMMANDS`): each takes the
parsed arguments of :mod:`scanblock.cli`, does the job and returns the exit
status; user errors are raised (``ScanblockError``) for ``cli.main`` to print
on one line."""

from __future__ import annotations

import sys


def _warn_scan(res) -> None:
    """Print the scan's and the body's own warnings (a tilted body, raised
    arms...) on standard error."""
    for w in (*res.scan.report.warnings, *res.body_warnings):
        print(f"scanblock: warning: {w}", file=sys.stderr)


def _landmark_kwargs(args) -> dict:
    """The scan and method options of a landmark command, as keyword arguments."""
    return {"units": args.units, "up": args.up, "facing": args.facing, "config": args.config,
            "overrides": args.set, "profile": args.profile, "weight_kg": args.weight, "strict": args.strict}


def _cmd_sections(args) -> int:
    from surfacing import FitParams, SectionParams

    from .sections import run_sections, write_sections

    res = run_sections(args.scan, units=args.units, up=args.up, facing=args.facing,
                       sections=SectionParams(spacing_mm=args.spacing),
                       fit=FitParams(knot_spacing_mm=args.knot_spacing))
    files = write_sections(res, args.out, picture=not args.no_picture)
    s = res.scan
    print(f"{s.source}: {res.scan.frame.units}, up {s.frame.up}, stature {s.stature:.1f} mm, "
          f"{len(res.curves)} torso sections ({sum(c.bridged for c in res.curves)} bridged)")
    for f in files:
        print(f"wrote {f}")
    return 0


def _cmd_run(args) -> int:
    from .run import run

    files, warnings = run(args.scan, args.out, args.seam_allowance, picture=not args.no_picture,
                          overwrite=args.overwrite, **_landmark_kwargs(args))
    for f in files:
        print(f"wrote {f}")
    for w in warnings:
        print(f"scanblock: warning: {w}", file=sys.stderr)
    return 0


def _cmd_block(args) -> int:
    from .files import parse_formats
    from .options import block_options
    from .run import run_block

    formats = parse_formats(args.format)
    opts = block_options(args.option)
    kw = {"units": args.units, "up": args.up, "facing": args.facing}
    kinds = _block_kinds(args.blocks)
    blocks, files = run_block(args.scan, args.out, formats, args.seam_allowance, opts, kinds, **kw)
    for w in (w for b in blocks for w in b.warnings):
        print(f"warning: {w}")
    for f in files:
        print(f"wrote {f}")
    return 0


def _cmd_landmarks(args) -> int:
    import json

    from .output import write_json, write_text
    from .run import run_landmarks

    res = run_landmarks(args.scan, **_landmark_kwargs(args))
    _warn_scan(res)
    data = res.to_dict()
    csv = res.to_csv()
    if args.json:
        write_json(args.json, data)
    if args.csv:
        write_text(args.csv, csv)
    if not args.json and not args.csv:
        print(json.dumps(data, indent=1))
    else:
        n = sum(l.found for l in res.landmarks.values())
        print(f"{res.scan.source}: {n} of {len(res.landmarks)} landmarks found; groups "
              + ", ".join(f"{k}={v}" for k, v in res.factors.groups.items()))
    return 0


def _cmd_report(args) -> int:
    from .run import run_report

    for f in run_report(args.scan, args.out, **_landmark_kwargs(args)):
        print(f"wrote {f}")
    return 0


def _cmd_export(args) -> int:
    from .files import parse_cad_formats, write_cad_files
    from .run import run_landmarks

    formats = parse_cad_formats(args.format)
    res = run_landmarks(args.scan, **_landmark_kwargs(args))
    for f in write_cad_files(res, args.out, formats, args.frame, args.with_scan):
        print(f"wrote {f}")
    return 0


def _cmd_measure(args) -> int:
    import json

    from .files import freesewing_set, seamly2d_text, valentina_text
    from .output import write_json, write_text
    from .run import run_measure

    res, ms = run_measure(args.scan, **_landmark_kwargs(args))
    _warn_scan(res)
    data = ms.to_dict()
    data["landmarks"] = res.to_dict()
    outputs = [(args.json, lambda f: write_json(f, data)), (args.csv, lambda f: write_text(f, ms.to_csv())),
               (args.seamly2d, lambda f: write_text(f, seamly2d_text(ms))),
               (args.valentina, lambda f: write_text(f, valentina_text(ms))),
               (args.freesewing, lambda f: write_json(f, freesewing_set(ms)))]
    if not any(f for f, _ in outputs):
        print(json.dumps(data, indent=1))
        return 0
    for f, write in outputs:
        if f:
            write(f)
    n = sum(m.found for m in ms.measurements.values())
    print(f"{res.scan.source}: {n} of {len(ms.measurements)} measurements taken")
    return 0


def _cmd_batch(args) -> int:
    from .batch import BatchOptions, run_batch
    from .files import parse_formats
    from .options import method_setup

    fmts = () if args.block_format.strip().lower() == "none" else tuple(parse_formats(args.block_format))
    opts = BatchOptions(args.units, args.up, args.facing, args.config, tuple(args.set), args.profile, fmts,
                        _block_kinds(args.blocks))
    method_setup(opts.config, opts.overrides, opts.profile)  # bad parameters fail before any scan
    s = run_batch(args.inputs, args.out, args.workers, args.scheduler, opts, progress=not args.no_progress)
    c = s.to_dict()["counts"]
    print(f"{len(s.scans)} inputs: {c['ok']} done, {c['skipped']} already done, {c['error']} failed "
          f"in {s.seconds:.1f} s; wrote {args.out}/measurements.csv and {args.out}/summary.json")
    for f in s.failed:
        err = f["error"]
        print(f"failed: {err}" if err.startswith(f["source"]) else f"failed: {f['source']}: {err}")
    return 1 if s.failed else 0


def _cmd_validate(args) -> int:
    from surfacing import ParameterError

    from .validation import run_validate

    tol = {}
    for t in args.tolerance:
        k, sep, v = t.partition("=")
        try:
            tol[k.strip()] = float(v)
        except ValueError:
            raise ParameterError(f"--tolerance takes COLUMN=VALUE, got {t!r}") from None
        if not sep:
            raise ParameterError(f"--tolerance takes COLUMN=VALUE, got {t!r}")
    md, files = run_validate(args.measured, args.reference, args.out, args.by, args.id_column, args.units,
                             args.default_tolerance, tol, plots=not args.no_plots, scans=args.scans)
    print(md, end="")
    for f in files:
        print(f"wrote {f}")
    return 0


def _cmd_calibrate(args) -> int:
    from landmarks.calibrate import CalibrationParams

    from .options import method_overrides
    from .tuning import run_calibrate

    md = run_calibrate(args.inputs, args.reference, args.out, args.id_column, args.units, args.name,
                       CalibrationParams(min_group_n=args.min_group, max_p=args.max_p, tune_together=args.tune_together,
                                         **({} if args.groupings is None else
                                            {"groupings": tuple(g.strip() for g in args.groupings.split(",") if g.strip())})),
                       overrides=method_overrides(args.set))
    print(md, end="")
    print(f"wrote {args.out}")
    return 0


def _cmd_info(args) -> int:
    import json

    from surfacing import prepare_scan

    s = prepare_scan(args.scan, units=args.units, up=args.up, facing=args.facing)
    info = {"source": s.source, "vertices": len(s.vertices), "faces": 0 if s.faces is None else len(s.faces),
            "stature_mm": round(s.stature, 2), "crotch_height_mm": round(s.crotch_height, 2),
            "frame": s.frame.to_dict(), "cleaning": s.report.to_dict()}
    print(json.dumps(info, indent=1))
    return 0


def _cmd_defaults(args) -> int:
    from landmarks import LandmarkParams

    print(LandmarkParams().to_toml())
    return 0


def _block_kinds(text: str) -> tuple[str, ...]:
    """``--blocks``: "all" or a comma list of block names."""
    from patterns import BLOCKS

    from .options import parse_choices

    return tuple(BLOCKS) if text.strip().lower() == "all" else tuple(parse_choices(text, BLOCKS, "--blocks"))


def _cmd_grade(args) -> int:
    from .grading import run_grade
    from .options import block_options

    if args.table is None and args.chart is None:
        from surfacing import ParameterError

        raise ParameterError("grade needs a measurement table (a batch folder) or --chart")
    files = run_grade(args.table, args.out, _block_kinds(args.blocks), args.sizes, args.key, args.chart,
                      args.seam_allowance, block_options(args.option))
    for f in files:
        print(f"wrote {f}")
    return 0


def _cmd_torso(args) -> int:
    from .torso import parse_sets, run_torso

    sets = parse_sets(args.set)
    torso, files = run_torso(args.scan, args.out, sets, units=args.units, up=args.up, facing=args.facing)
    if "not followed" in torso.source:
        print(f"warning: {torso.source}")
    for f in files:
        print(f"wrote {f}")
    return 0


COMMANDS = {"sections": _cmd_sections, "torso": _cmd_torso, "grade": _cmd_grade, "run": _cmd_run, "block": _cmd_block, "landmarks": _cmd_landmarks,
             "measure": _cmd_measure, "export": _cmd_export, "report": _cmd_report, "validate": _cmd_validate,
             "calibrate": _cmd_calibrate, "batch": _cmd_batch, "defaults": _cmd_defaults, "info": _cmd_info}
