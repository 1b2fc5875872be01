"""The error family of scanblock.

Every error scanblock raises on purpose derives from :class:`ScanblockError`;
each subclass also derives from the built-in exception it means (as ezdxf's
``DXFValueError(DXFError, ValueError)``), so ``except ValueError`` still
catches a bad value.  The command line turns any of them into one line
``scanblock: error: …`` and exit status 2.

The family lives here, in the lowest package, so that every package can raise
it; :mod:`landmarks` adds :class:`landmarks.Missing` and :mod:`patterns`
:class:`patterns.BlockError`.
"""

from __future__ import annotations


class ScanblockError(Exception):
    """Root of every error scanblock raises on purpose."""


class ParameterError(ScanblockError, ValueError):
    """A parameter value is impossible (negative spacing, unknown axis name...)."""


class ScanError(ScanblockError):
    """A scan that cannot be used: the base of the scan-input errors below."""


class ScanNotFoundError(ScanError, FileNotFoundError):
    """The scan file does not exist or is not a regular file."""


class UnknownFormatError(ScanError, ValueError):
    """The file extension is not a supported scan format."""


class CorruptScanError(ScanError, ValueError):
    """The file could not be parsed: garbage bytes or a truncated file."""


class EmptyScanError(ScanError, ValueError):
    """The file parsed but holds no usable vertices."""


class SparseScanError(ScanError, ValueError):
    """A point cloud too sparse or broken to mesh whole (a limb would be lost)."""


class NotAPersonError(ScanError, ValueError):
    """The geometry is not a standing person (a cube, a sphere, a head only...)."""
