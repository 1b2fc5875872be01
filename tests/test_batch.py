"""Batch processing: errors listed not fatal, resumable, parallel and Dask runs
equal to the serial run."""

import csv
import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from scanblock.batch import BatchOptions, run_batch


@pytest.fixture(scope="module")
def scans(tmp_path_factory, sample_paths):
    d = tmp_path_factory.mktemp("scans")
    for p in sample_paths:
        shutil.copy(p, d / p.name)
    (d / "broken.ply").write_text("not a scan\n")
    return d


@pytest.fixture(scope="module")
def serial(scans, tmp_path_factory):
    out = tmp_path_factory.mktemp("serial")
    s = run_batch([str(scans), str(scans / "missing.obj")], out, workers=1, progress=False)
    return out, s


def _rows(out):
    with open(out / "measurements.csv", newline="") as fh:
        return list(csv.DictReader(fh))


def test_bad_scans_are_listed_and_the_rest_is_done(serial, sample_paths):
    out, s = serial
    errors = {f["source"].rsplit("/", 1)[-1]: f["error"] for f in s.failed}
    assert set(errors) == {"broken.ply", "missing.obj"}
    assert "no such file" in errors["missing.obj"]
    rows = _rows(out)
    assert [r["status"] for r in rows].count("ok") == len(sample_paths)
    assert {r["name"] for r in rows if r["status"] == "error"} == {"broken"}
    for p in sample_paths:
        m = json.loads((out / p.stem / "measurements.json").read_text())
        row = next(r for r in rows if r["name"] == p.stem)
        assert float(row["bust_girth"]) == pytest.approx(m["measurements"]["bust_girth"]["value"], abs=1e-3)
        assert row["group_bmi"] == m["groups"]["bmi"]
        assert (out / p.stem / f"{p.stem}.smis").read_text().startswith("<?xml")
        assert "<vit>" in (out / p.stem / f"{p.stem}.vit").read_text()
    summary = json.loads((out / "summary.json").read_text())
    assert summary["counts"] == {"ok": 3, "skipped": 0, "error": 2}


def test_rerun_skips_finished_scans(serial, scans):
    out, _ = serial
    before = (out / "measurements.csv").read_text()
    stamp = (out / "female_thin" / "measurements.json").stat().st_mtime_ns
    s = run_batch([str(scans)], out, workers=1, progress=False)
    assert sum(x["status"] == "skipped" for x in s.scans) == 3
    assert (out / "female_thin" / "measurements.json").stat().st_mtime_ns == stamp
    after = _rows(out)
    assert [r for r in after if r["status"] != "error"] == [
        {**r, "status": "skipped"} for r in csv.DictReader(before.splitlines()) if r["status"] == "ok"]


def test_same_names_in_two_folders_never_mix_up_people(tmp_path, sample_paths):
    """Two inputs called scan.ply: each keeps its own folder whatever the input
    order, a rerun in the other order skips both and keeps each person's data
    under their own path, and a replaced file is measured again."""
    by = {p.stem: p for p in sample_paths}
    a, b = tmp_path / "a" / "scan.ply", tmp_path / "b" / "scan.ply"
    for f, src in ((a, by["female_thin"]), (b, by["female_average"])):
        f.parent.mkdir()
        shutil.copy(src, f)
    out = tmp_path / "out"

    def stature_by_source(summary):
        rows = {r["source"]: r for r in _rows(out)}
        return {Path(s["source"]).parent.name: float(rows[s["source"]]["stature_mm"]) for s in summary.scans}

    first = run_batch([str(a), str(b)], out, workers=1, progress=False)
    assert len({s["name"] for s in first.scans}) == 2 and all(s["status"] == "ok" for s in first.scans)
    heights = stature_by_source(first)
    again = run_batch([str(b), str(a)], out, workers=1, progress=False)
    assert all(s["status"] == "skipped" for s in again.scans)
    assert {s["source"]: s["name"] for s in again.scans} == {s["source"]: s["name"] for s in first.scans}
    assert stature_by_source(again) == heights and heights["a"] != heights["b"]
    shutil.copy(by["female_high_bmi"], a)  # replaced under the same name
    third = run_batch([str(a), str(b)], out, workers=1, progress=False)
    assert {Path(s["source"]).parent.name: s["status"] for s in third.scans} == {"a": "ok", "b": "skipped"}


def test_rerun_with_other_options_processes_again(scans, tmp_path):
    from scanblock.batch import BatchOptions

    one = scans / "female_thin.ply"
    run_batch([str(one)], tmp_path, workers=1, progress=False, options=BatchOptions(block_formats=()))
    s = run_batch([str(one)], tmp_path, workers=1, progress=False,
                  options=BatchOptions(profile="study", block_formats=()))
    # another profile: not the earlier run's results
    assert [x["status"] for x in s.scans] == ["ok"]
    lm = json.loads((tmp_path / "female_thin" / "landmarks.json").read_text())
    assert lm["profile"] == "study"
    s = run_batch([str(one)], tmp_path, workers=1, progress=False,
                  options=BatchOptions(profile="study", block_formats=()))
    assert [x["status"] for x in s.scans] == ["skipped"]


def _same(out_a, out_b):
    # "skipped" (done by an earlier run) and "ok" are the same result
    a = [{**r, "status": r["status"].replace("skipped", "ok")} for r in _rows(out_a)]
    b = [{**r, "status": r["status"].replace("skipped", "ok")} for r in _rows(out_b)]
    assert a == b and len(a) == 4


def test_two_local_workers_equal_the_serial_run(serial, scans, tmp_path):
    s = run_batch([str(scans), str(scans / "missing.obj")], tmp_path, workers=2, progress=False)
    assert len(s.failed) == 2
    _same(serial[0], tmp_path)


def test_dask_cluster_equals_the_serial_run(serial, scans, tmp_path):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cl:
        s = run_batch([str(scans), str(scans / "missing.obj")], tmp_path, scheduler=cl.scheduler_address,
                      progress=False)
    assert s.scheduler == cl.scheduler_address and len(s.failed) == 2
    _same(serial[0], tmp_path)


def test_cli_batch_rejects_bad_parameters_before_any_work(scans, tmp_path):
    out = tmp_path / "o"
    p = subprocess.run([sys.executable, "-m", "scanblock.cli", "batch", str(scans), "--out", str(out),
                        "--set", "neck.nonsense=3"], capture_output=True, text=True)
    assert p.returncode == 2 and p.stderr.count("\n") == 1 and "nonsense" in p.stderr
    assert not out.exists()
    p = subprocess.run([sys.executable, "-m", "scanblock.cli", "batch", str(scans / "*.ply"), "--out", str(out),
                        "--workers", "1", "--no-progress"], capture_output=True, text=True)
    assert p.returncode == 1 and "failed: " in p.stdout and "broken.ply" in p.stdout
    assert len(_rows(out)) == 4


def test_options_reach_the_workers(scans, tmp_path):
    s = run_batch([str(scans / "female_thin.ply")], tmp_path, workers=1, progress=False,
                  options=BatchOptions(profile="study"))
    lm = json.loads((tmp_path / "female_thin" / "landmarks.json").read_text())
    assert lm["profile"] == "study" and s.scans[0]["status"] == "ok"


def test_the_block_is_drafted_per_scan(serial, scans, tmp_path):
    out, _ = serial
    for name in ("block_aama.dxf", "block.dxf", "block.svg", "block.json"):
        assert (out / "female_average" / name).is_file(), name
    blk = json.loads((out / "female_average" / "block.json").read_text())
    m = json.loads((out / "female_average" / "measurements.json").read_text())["measurements"]
    assert blk["checks"]["bust_line_girth"] == pytest.approx(m["bust_girth"]["value"] + 60.0, abs=0.1)
    run_batch([str(scans / "female_thin.ply")], tmp_path, workers=1, progress=False,
              options=BatchOptions(block_formats=()))
    assert not list((tmp_path / "female_thin").glob("block*"))


def test_a_killed_batch_leaves_no_workers(scans, tmp_path):
    """SIGKILL to the batch's own process: its workers notice and end."""
    import signal
    import time

    psutil = pytest.importorskip("psutil")
    code = ("from scanblock.batch import run_batch; "
            f"run_batch([{str(scans)!r}], {str(tmp_path / 'out')!r}, workers=2, progress=False)")
    main = subprocess.Popen([sys.executable, "-c", code])
    proc = psutil.Process(main.pid)
    deadline = time.time() + 60
    kids = []
    while time.time() < deadline and len(kids) < 2:
        time.sleep(0.2)
        kids = proc.children(recursive=True)
    assert len(kids) >= 2, "the workers never started"
    main.send_signal(signal.SIGKILL)
    main.wait(timeout=30)
    gone, alive = psutil.wait_procs(kids, timeout=10)
    assert not alive, [p.pid for p in alive]


def test_batch_writes_the_blocks_asked_for(measurement_sets):
    from scanblock.batch import _block_files

    files, warnings = _block_files(measurement_sets["female_high_bmi"], "hb", ("svg",), ("bodice", "sleeve", "skirt"))
    assert {"block.svg", "block.json", "sleeve.svg", "sleeve.json", "skirt.svg", "skirt.json"} <= set(files)
    assert json.loads(files["sleeve.json"])["checks"]["estimated"]  # its hands hide the wrists: estimated, and said
    assert any(w.startswith("sleeve block: ") and "estimated" in w for w in warnings)
    assert _block_files(measurement_sets["female_thin"], "t", ())[0] == {}
