"""The time written into files, fixed by ``SOURCE_DATE_EPOCH`` for reproducible outputs.

With the environment variable ``SOURCE_DATE_EPOCH`` set to a count of seconds
since 1970-01-01 UTC (the reproducible-builds convention), every writer that
stamps a date (DXF headers, STEP and IGES headers, PDF metadata, pattern
labels) writes that time instead of the clock's, so two runs on the same scan
give byte-identical files (Rhino .3dm excepted: openNURBS stamps its own
write time).
"""

from __future__ import annotations

import os
from datetime import datetime, timezone

from .errors import ParameterError


def source_date() -> datetime | None:
    """``SOURCE_DATE_EPOCH`` as an aware UTC time, or None when it is unset or empty.

    Raises:
        ParameterError: it is set but not a whole number of seconds.
    """
    text = os.environ.get("SOURCE_DATE_EPOCH", "").strip()
    if not text:
        return None
    try:
        return datetime.fromtimestamp(int(text), tz=timezone.utc)
    except (ValueError, OverflowError, OSError) as exc:
        raise ParameterError(f"SOURCE_DATE_EPOCH={text!r} is no whole number of seconds since 1970") from exc


def stamp_time() -> datetime:
    """The time to write into files: :func:`source_date`, else now (UTC)."""
    return source_date() or datetime.now(timezone.utc)


def step_timestamp() -> str:
    """:func:`stamp_time` as a STEP header's time stamp (ISO 8601, whole seconds)."""
    return stamp_time().strftime("%Y-%m-%dT%H:%M:%S")
