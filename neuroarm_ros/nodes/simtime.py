# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""Simulation time: tick k <-> integer nanoseconds <-> builtin_interfaces/Time.

Tick k of the plant happens at t_k = k * dt. Stamps are compared as integer nanoseconds
(``stamp_ns``), never as floats, so matching messages by stamp is exact.
"""

from __future__ import annotations

import time

from builtin_interfaces.msg import Time

__all__ = ['dt_ns', 'set_stamp', 'stamp_ns', 'stamp_s', 'to_time', 'wall_ns']

#: Monotonic wall clock in ns, for rates, latencies and timeouts.
wall_ns = time.monotonic_ns


def dt_ns(dt: float) -> int:
    """The tick period in integer ns (5 ms -> 5_000_000)."""
    return int(round(dt * 1e9))


def stamp_ns(stamp: Time) -> int:
    """A builtin_interfaces/Time as integer nanoseconds."""
    return stamp.sec * 1_000_000_000 + stamp.nanosec


def stamp_s(stamp: Time) -> float:
    """A builtin_interfaces/Time in seconds."""
    return stamp.sec + stamp.nanosec * 1e-9


def set_stamp(stamp: Time, ns: int) -> None:
    """Write integer nanoseconds into an existing Time message (no allocation)."""
    stamp.sec, stamp.nanosec = divmod(ns, 1_000_000_000)


def to_time(ns: int) -> Time:
    """A new builtin_interfaces/Time for integer nanoseconds."""
    sec, nanosec = divmod(ns, 1_000_000_000)
    return Time(sec=sec, nanosec=nanosec)
