# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""Exceptions of the bag subpackage: one clear line each, no traceback needed.

Every class subclasses :class:`BagError`, itself a :class:`ValueError`, so a
command line verb can catch one type and print ``str(exc)``.
"""

from __future__ import annotations

__all__ = [
    'BagContentError',
    'BagError',
    'BagExistsError',
    'BagFormatError',
    'BagNotClosedError',
    'BagNotFoundError',
]


class BagError(ValueError):
    """A bag cannot be written, read or analysed; the message says why."""


class BagExistsError(BagError, FileExistsError):
    """The target path of a new bag exists already (bags are never overwritten)."""


class BagNotFoundError(BagError, FileNotFoundError):
    """The path does not exist, or is a directory holding no bag."""


class BagFormatError(BagError):
    """The bag files are damaged, truncated or of an unsupported format."""


class BagNotClosedError(BagFormatError):
    """The recorder was killed before closing: ``neuroarm bag repair PATH`` recovers it."""


class BagContentError(BagError):
    """The bag is readable but lacks expected topics or holds unexpected types."""
