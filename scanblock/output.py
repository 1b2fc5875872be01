"""Atomic output files: a result is either written whole or not at all."""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path
from typing import Callable


def atomic_write(path: str | os.PathLike, write: Callable[[str], None]) -> None:
    """Call ``write(tmp_path)`` and move the finished file to ``path``.

    The temporary file sits in the target folder, so the final rename is
    atomic; on any error it is removed and ``path`` is left untouched.  An
    OSError names ``path``, never the temporary file.
    """
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    tmp = ""
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=target.suffix, dir=target.parent)
        os.close(fd)
        write(tmp)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, target)
    except OSError as exc:
        _remove(tmp)
        if exc.errno is not None:
            raise OSError(exc.errno, exc.strerror, str(target)) from exc
        raise OSError(str(exc).replace(tmp, str(target)) if tmp else str(exc)) from exc
    except BaseException:
        _remove(tmp)
        raise


def _remove(tmp: str) -> None:
    """Remove the temporary file ``tmp`` if there is one."""
    if tmp and os.path.exists(tmp):
        os.unlink(tmp)


def write_json(path: str | os.PathLike, data, indent: int | None = 1) -> None:
    """Write ``data`` as JSON, atomically (``indent=None`` for compact files)."""
    # one dumps, not dump: json.dump streams through the pure-Python encoder, dumps
    # uses the C one for compact files (the same bytes, ~8x faster on sections.json)
    text = json.dumps(data, separators=(",", ":")) if indent is None else json.dumps(data, indent=indent)

    def w(tmp: str) -> None:
        with open(tmp, "w", encoding="utf-8") as fh:
            fh.write(text)
            fh.write("\n")

    atomic_write(path, w)


def write_text(path: str | os.PathLike, text: str) -> None:
    """Write text, atomically."""
    def w(tmp: str) -> None:
        with open(tmp, "w", encoding="utf-8") as fh:
            fh.write(text)

    atomic_write(path, w)
