# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""Errors of live inspection, each shown to the user as one line."""

from __future__ import annotations

__all__ = [
    'InspectError',
    'UnknownTopicError',
    'UnknownTypeError',
    'UnknownFieldError',
    'InspectTimeoutError',
]


class InspectError(RuntimeError):
    """Base class of the errors ``neuroarm inspect`` reports in one line."""


class UnknownTopicError(InspectError, LookupError):
    """The topic is not in the graph (no publisher was discovered in time)."""


class UnknownTypeError(InspectError, LookupError):
    """A message type name is malformed, or its Python package is not installed."""


class UnknownFieldError(InspectError, AttributeError):
    """A ``--field`` path names no field of the message type."""


class InspectTimeoutError(InspectError, TimeoutError):
    """What was asked for did not happen before ``--timeout`` expired."""
