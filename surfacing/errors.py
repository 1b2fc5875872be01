"""User-facing error types.

Every kind of user error has its own exception class so that callers (and the
``scanblock`` command line) can tell them apart.  All derive from
:class:`ScanError`; the command line turns any of them into a one-line message
and exit status 2.
"""

from __future__ import annotations


class ScanError(Exception):
    """Base class of every user error raised by scanblock."""


class ScanNotFoundError(ScanError, FileNotFoundError):
    """The scan file does not exist or is not a regular file."""


class UnknownFormatError(ScanError):
    """The file extension is not a supported scan format."""


class CorruptScanError(ScanError):
    """The file could not be parsed: garbage bytes or a truncated file."""


class EmptyScanError(ScanError):
    """The file parsed but holds no usable vertices."""


class NotAPersonError(ScanError):
    """The geometry is not a standing person (a cube, a sphere, a head only...)."""


class ParameterError(ScanError, ValueError):
    """A parameter value is impossible (negative spacing, unknown axis name...)."""
