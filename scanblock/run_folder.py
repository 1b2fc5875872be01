"""The output folder of ``scanblock run``: what a run owns in it.

A run lists the files it wrote in :data:`MANIFEST`.  A later run into the same
folder refuses (:class:`UsedFolderError`) unless told to overwrite; then it
first removes the files the earlier run listed, so no file of the previous
subject (a block this subject does not get, a picture skipped) stays beside
the new results.  Files the folder holds that no run wrote are never removed.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

from surfacing import ScanblockError

from .output import write_json

#: The run's list of the files it wrote, in the output folder.
MANIFEST = ".scanblock-run.json"


class UsedFolderError(ScanblockError, FileExistsError):
    """The output folder already holds results and overwriting was not asked for."""


def _owned(folder: Path) -> tuple[dict | None, list[Path]]:
    """The earlier run's manifest (None: none) and the files it lists that still exist."""
    path = folder / MANIFEST
    if not path.is_file():
        return None, []
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
        names = [str(n) for n in data.get("files", [])]
    except (ValueError, AttributeError, OSError):
        raise UsedFolderError(f"{path}: unreadable run manifest; remove it or choose another --out") from None
    files = [folder / n for n in names if Path(n).name == n and (folder / n).is_file()]  # no paths out of it
    return data, files


def prepare_folder(out: str | os.PathLike, overwrite: bool = False) -> None:
    """Make ``out`` ready for a run: refuse a used folder unless ``overwrite``;
    with it, remove what the earlier run wrote.

    Raises:
        UsedFolderError: the folder holds an earlier run's results, or other
            files, and ``overwrite`` is False.
    """
    folder = Path(out)
    if not folder.exists():
        return
    if not folder.is_dir():
        raise UsedFolderError(f"{folder}: exists and is not a folder")
    data, files = _owned(folder)
    if not overwrite:
        if data is not None:
            raise UsedFolderError(f"{folder}: holds the results of a run on {data.get('scan', '?')}; "
                                  "pass --overwrite to replace them, or choose another --out")
        if any(folder.iterdir()):
            raise UsedFolderError(f"{folder}: is not empty; pass --overwrite to write into it anyway "
                                  "(its other files stay), or choose another --out")
        return
    for f in files:
        f.unlink()
    (folder / MANIFEST).unlink(missing_ok=True)


def record_run(out: str | os.PathLike, scan: str | os.PathLike, files: list[Path]) -> None:
    """Write the folder's manifest: the scan and the files this run wrote."""
    folder = Path(out)
    names = sorted({Path(f).name for f in files if Path(f).parent.resolve() == folder.resolve()})
    write_json(folder / MANIFEST, {"scan": str(Path(scan).resolve()), "files": names})
