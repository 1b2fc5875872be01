"""``scanblock batch``: landmarks and measurements of many scans, in parallel on
local cores or on a Dask distributed cluster; resumable; one bad scan never
stops the batch.

For each scan ``NAME`` the folder ``OUT/NAME/`` receives ``landmarks.json``,
``measurements.json`` (written last: its presence marks the scan done, and a
rerun with the same options, ``batch_options.json``, skips it), ``measurements.csv``, ``NAME.smis`` (Seamly2D), ``NAME.vit`` (Valentina) and
``freesewing.json`` and the blocks (the bodice's ``block.json``, DXF and
SVG by default; ``--blocks`` adds the sleeve's ``sleeve.*``, the skirt's and the torso's).  ``OUT/measurements.csv`` aggregates every scan's
measurements, shape factors and groups; ``OUT/summary.json`` lists each
scan's status and the errors.  Workers only compute; every file is written
atomically by the process that runs the batch, so a remote cluster needs no
shared file system.
"""

from __future__ import annotations

import contextlib
import csv
import glob
import hashlib
import multiprocessing as mp
import io
import json
import os
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures import as_completed as done_first
from dataclasses import asdict, dataclass, field
from pathlib import Path

from landmarks import CATALOGUE
from patterns import BLOCKS, BlockError, BlockOptions
from surfacing import ParameterError, ScanblockError

from .files import BLOCK_STEMS, freesewing_set, seamly2d_text, valentina_text, write_block_files
from .output import atomic_write, write_json, write_text
from .run import run_measure

#: File extensions a folder given as input is searched for.
SCAN_EXTENSIONS = (".obj", ".ply", ".stl", ".off", ".glb", ".gltf", ".xyz", ".csv", ".txt")
#: Shape-factor columns of the aggregated CSV (after source and status).
SHAPE_COLUMNS = ("stature_mm", "bmi", "bmi_source", "neck_slope", "shoulder_slope_deg", "upper_body_slope_deg",
                 "arm_gap_mm", "group_bmi", "group_neck", "group_shoulder", "group_upper_body", "group_arms")


@dataclass(frozen=True)
class BatchOptions:
    """How every scan of a batch is processed (as for ``scanblock measure``)."""

    units: str | None = None
    up: str | None = None
    facing: str | None = None
    config: str | None = None
    overrides: tuple[str, ...] = ()
    profile: str = "none"
    block_formats: tuple[str, ...] = ("dxf", "svg")
    blocks: tuple[str, ...] = ("bodice",)


def process_scan(path: str, options: BatchOptions = BatchOptions()) -> dict:
    """Landmarks and measurements of one scan, as JSON-ready dicts; never raises.

    Returns:
        ``{"source", "status": "ok" | "error", "error", "seconds", "landmarks",
        "measurements", "seamly2d", "valentina", "freesewing"}``.
    """
    t0 = time.perf_counter()
    try:
        with _one_thread():  # one scan, one core: parallelism is across scans
            res, ms = run_measure(path, units=options.units, up=options.up, facing=options.facing,
                                  config=options.config, overrides=list(options.overrides), profile=options.profile)
            files, warn = _block_files(ms, Path(path).stem, options.block_formats, options.blocks)
        return {"source": str(path), "status": "ok", "error": "", "seconds": time.perf_counter() - t0,
                "landmarks": res.to_dict(), "measurements": ms.to_dict(), "measurements_csv": ms.to_csv(),
                "seamly2d": seamly2d_text(ms), "valentina": valentina_text(ms), "freesewing": freesewing_set(ms), "block_files": files,
                "warnings": warn}
    except Exception as exc:  # noqa: BLE001 -- one bad scan must never stop the batch
        msg = " ".join(str(exc).split()) if isinstance(exc, ScanblockError) else f"{type(exc).__name__}: {exc}"
        return {"source": str(path), "status": "error", "error": msg, "seconds": time.perf_counter() - t0}


def _block_files(ms, subject: str, formats: tuple[str, ...],
                 blocks: tuple[str, ...] = ("bodice",)) -> tuple[dict[str, bytes], list[str]]:
    """The blocks' files as bytes (drafted in the worker, written by the batch
    process); a block that cannot be drafted is a warning, not a failure."""
    if not formats:
        return {}, []
    out, warnings = {}, []
    for name in blocks:
        try:
            block = BLOCKS[name](ms.flat(), BlockOptions(), subject)
        except BlockError as exc:
            warnings.append(f"no {name} block: {exc}")
            continue
        warnings += [f"{name} block: {w}" for w in block.warnings]
        with tempfile.TemporaryDirectory(prefix="scanblock_block_") as d:
            files = write_block_files(block, d, list(formats), stem=BLOCK_STEMS[name])
            out.update({f.name: f.read_bytes() for f in files})
    return out, warnings


def expand_inputs(inputs: list[str]) -> tuple[list[Path], list[tuple[str, str]]]:
    """Files, folders (their scan files) and glob patterns -> (scan paths, unusable inputs with reasons)."""
    paths: list[Path] = []
    bad: list[tuple[str, str]] = []
    for item in inputs:
        p = Path(item)
        if p.is_dir():
            found = sorted(f for f in p.iterdir() if f.is_file() and f.suffix.lower() in SCAN_EXTENSIONS)
            if not found:
                bad.append((item, "folder holds no scan files"))
            paths += found
        elif p.is_file():
            paths.append(p)
        elif any(ch in item for ch in "*?["):
            found = sorted(Path(f) for f in glob.glob(item, recursive=True) if Path(f).is_file())
            if not found:
                bad.append((item, "pattern matches no files"))
            paths += found
        else:
            bad.append((item, "no such file or folder"))
    seen, unique = set(), []
    for p in paths:
        r = p.resolve()
        if r not in seen:
            seen.add(r)
            unique.append(p)
    return unique, bad


def output_names(paths: list[Path]) -> list[str]:
    """A distinct folder name per scan: its file stem, and where stems repeat,
    the stem and a hash of the full path (the same name whatever the order)."""
    count: dict[str, int] = {}
    for p in paths:
        count[p.stem] = count.get(p.stem, 0) + 1
    return [p.stem if count[p.stem] == 1 else
            f"{p.stem}__{hashlib.sha1(str(p.resolve()).encode()).hexdigest()[:8]}" for p in paths]


def _content_hash(path: Path) -> str:
    """SHA-256 of a file's bytes, hex."""
    h = hashlib.sha256()
    try:
        with open(path, "rb") as fh:
            for chunk in iter(lambda: fh.read(1 << 20), b""):
                h.update(chunk)
    except OSError:  # unreadable: never taken as done; the worker reports the error
        return ""
    return h.hexdigest()


@dataclass
class BatchSummary:
    """What a batch did."""

    out: str
    scans: list[dict] = field(default_factory=list)
    seconds: float = 0.0
    workers: int = 1
    scheduler: str | None = None

    @property
    def failed(self) -> list[dict]:
        return [s for s in self.scans if s["status"] == "error"]

    def to_dict(self) -> dict:
        d = asdict(self)
        d["counts"] = {k: sum(s["status"] == k for s in self.scans) for k in ("ok", "skipped", "error")}
        return d


def _options_stamp(options: BatchOptions, source: Path) -> dict:
    """What a scan's outputs were made from, as JSON reads it back: the options,
    the input's full path and the SHA-256 of its bytes."""
    return {**json.loads(json.dumps(asdict(options))), "source": str(source.resolve()),
            "source_sha256": _content_hash(source)}


def _finished(folder: Path, stamp: dict) -> dict | None:
    """The measurements of a scan an earlier run finished from the same input
    with the same options (None: not finished, unreadable, another input, a
    changed file or other options)."""
    try:
        if json.loads((folder / "batch_options.json").read_text()) != stamp:
            return None
        meas = json.loads((folder / "measurements.json").read_text())
    except (OSError, json.JSONDecodeError):
        return None
    return meas if isinstance(meas, dict) and isinstance(meas.get("measurements"), dict) else None


def _write_scan(folder: Path, r: dict, stamp: dict) -> None:
    name = folder.name
    write_json(folder / "batch_options.json", stamp)
    write_json(folder / "landmarks.json", r["landmarks"])
    write_text(folder / "measurements.csv", r["measurements_csv"])
    write_text(folder / f"{name}.smis", r["seamly2d"])
    write_text(folder / f"{name}.vit", r["valentina"])
    write_json(folder / "freesewing.json", r["freesewing"])
    for fname, data in r.get("block_files", {}).items():
        atomic_write(folder / fname, lambda tmp, data=data: Path(tmp).write_bytes(data))
    write_json(folder / "measurements.json", r["measurements"])  # last: marks the scan done


def _row(name: str, source: str, status: str, meas: dict | None, ids: list[str]) -> dict:
    row = {"name": name, "source": source, "status": status}
    if meas is not None:
        sh, g = meas.get("shape", {}), meas.get("groups", {})
        row.update({"stature_mm": meas.get("stature_mm")})
        row.update({k: (g.get(k[6:]) if k.startswith("group_") else sh.get(k)) for k in SHAPE_COLUMNS[1:]})
        row.update({k: meas["measurements"].get(k, {}).get("value") for k in ids})
    return row


def aggregate_csv(rows: list[dict], ids: list[str]) -> str:
    """One row per scan: name, source, status, shape factors, groups, measurements."""

    buf = io.StringIO()
    cols = ["name", "source", "status", *SHAPE_COLUMNS, *ids]
    w = csv.DictWriter(buf, fieldnames=cols, lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow({k: ("" if r.get(k) is None else (f"{r[k]:.3f}" if isinstance(r.get(k), float) else r[k]))
                    for k in cols})
    return buf.getvalue()


def _progress(done: int, total: int, failed: int, t0: float, enabled: bool) -> None:
    if not enabled:
        return
    width = 30
    k = int(width * done / max(total, 1))
    rate = done / max(time.perf_counter() - t0, 1e-9)
    line = f"[{'#' * k}{'.' * (width - k)}] {done}/{total} scans, {failed} failed, {rate:.2f} scans/s"
    end = "\n" if done == total or not sys.stderr.isatty() else ""
    print(("\r" if sys.stderr.isatty() else "") + line, end=end, file=sys.stderr, flush=True)


def _one_thread():
    """A context limiting BLAS/OpenMP to one thread (a no-op without threadpoolctl)."""
    try:
        from threadpoolctl import threadpool_limits

        return threadpool_limits(1)
    except ImportError:  # pragma: no cover

        return contextlib.nullcontext()


def _exit_with_parent(parent: int, every_s: float = 0.5) -> None:
    """Worker initializer: a daemon thread ends the worker once the process
    that started it is gone (a killed batch leaves no orphaned workers)."""
    import threading

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(every_s)
        os._exit(1)

    threading.Thread(target=watch, name="scanblock-parent-watch", daemon=True).start()


def _results(todo: list[tuple[str, Path]], options: BatchOptions, workers: int, scheduler):
    """Yield (name, result) as scans finish, serially, on local processes or on Dask."""
    if scheduler is not None:
        try:
            from distributed import Client, as_completed
        except ImportError:
            raise ParameterError("--scheduler needs Dask: pip install 'scanblock[dask]'") from None
        own = not hasattr(scheduler, "submit")
        try:
            client = Client(scheduler, timeout="10s") if own else scheduler
        except (OSError, TimeoutError, ValueError) as exc:
            raise ParameterError(f"cannot reach the Dask scheduler {scheduler} ({exc})") from None
        try:
            futs = {client.submit(process_scan, str(p), options, pure=False, key=f"scanblock-{name}-{time.time_ns()}"):
                    name for name, p in todo}
            for fut in as_completed(futs):
                yield futs[fut], fut.result()
        finally:
            if own:
                client.close()
        return
    if workers <= 1 or len(todo) <= 1:
        for name, p in todo:
            yield name, process_scan(str(p), options)
        return

    # fork where the platform has it: workers start at once with everything imported
    ctx = mp.get_context("fork" if "fork" in mp.get_all_start_methods() and sys.platform == "linux" else "spawn")
    with ProcessPoolExecutor(max_workers=workers, mp_context=ctx, initializer=_exit_with_parent,
                             initargs=(os.getpid(),)) as pool:
        futs = {pool.submit(process_scan, str(p), options): name for name, p in todo}
        for fut in done_first(futs):
            yield futs[fut], fut.result()


def run_batch(inputs: list[str], out: str | os.PathLike, workers: int | None = None, scheduler=None,
              options: BatchOptions = BatchOptions(), progress: bool = True) -> BatchSummary:
    """Process many scans; finished ones (``OUT/NAME/measurements.json``, made
    with the same options: ``OUT/NAME/batch_options.json``) are skipped.

    Args:
        inputs: scan files, folders and glob patterns.
        out: output folder.
        workers: local worker processes (default: all cores; 1 = in this process).
        scheduler: a Dask scheduler address (or a ``distributed.Client``) to run on instead.
        options: processing options for every scan.
        progress: print a progress bar on standard error.

    Returns:
        The summary; ``OUT/summary.json`` and ``OUT/measurements.csv`` are written.
    """

    paths, bad = expand_inputs(list(inputs))
    if not paths and not bad:
        raise ParameterError("no inputs")
    if workers is not None and workers < 1:
        raise ParameterError("--workers must be at least 1")
    workers = workers or os.cpu_count() or 1
    outd = Path(out)
    names = output_names(paths)
    ids = list(CATALOGUE)
    rows: dict[str, dict] = {}
    summary = BatchSummary(str(outd), workers=workers, scheduler=None if scheduler is None else str(scheduler))
    t0 = time.perf_counter()
    todo, stamps = [], {}
    for name, p in zip(names, paths):
        stamps[name] = _options_stamp(options, p)
        meas = _finished(outd / name, stamps[name])
        if meas is not None:
            rows[name] = _row(name, str(p), "skipped", meas, ids)
            summary.scans.append({"name": name, "source": str(p), "status": "skipped", "error": "", "seconds": 0.0})
            continue
        todo.append((name, p))
    for item, why in bad:
        summary.scans.append({"name": "", "source": item, "status": "error", "error": why, "seconds": 0.0})
    total, n_done = len(todo), 0
    _progress(0, total, 0, t0, progress and total > 0)
    for name, r in _results(todo, options, workers, scheduler):
        src = r["source"]
        if r["status"] == "ok":
            _write_scan(outd / name, r, stamps[name])
            rows[name] = _row(name, src, "ok", r["measurements"], ids)
        else:
            rows[name] = _row(name, src, "error", None, ids)
        summary.scans.append({"name": name, "source": src, "status": r["status"], "error": r["error"],
                              "seconds": round(r["seconds"], 3), "warnings": r.get("warnings", [])})
        n_done += 1
        _progress(n_done, total, len(summary.failed), t0, progress)
    summary.seconds = time.perf_counter() - t0
    summary.scans.sort(key=lambda d: (d["name"], d["source"]))
    order = [rows[n] for n in names if n in rows]
    write_text(outd / "measurements.csv", aggregate_csv(order, ids))
    write_json(outd / "summary.json", summary.to_dict())
    return summary
