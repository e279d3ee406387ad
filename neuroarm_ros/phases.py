# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""Start-up and shut-down phases of a run, as timestamps several processes append to one file.

With ``NEUROARM_PHASES=<file>`` in its environment, every process of ``neuroarm run``
(the run itself and each node, forked or not) appends a line ``<monotonic s> <pid> <who>
<phase>`` to that file at each phase it passes (:func:`mark`): the run's imports, its plan,
the preload, the forks, each node's ``rclpy.init``, construction and first spin, the plant's
start gate and first step, each node's stop, flush and exit. The clock is
``CLOCK_MONOTONIC``, one for all processes of the machine, so the lines of several processes
compare. ``neuroarm bench startup --phases`` reads them (:func:`read`). Without the variable
:func:`mark` does nothing. No rclpy, no numpy: the run marks its first phase before it
imports either.
"""

from __future__ import annotations

import os
import time
from typing import NamedTuple

__all__ = ['ENV', 'mark', 'Mark', 'read']

#: The environment variable naming the file the phases go to (unset: none are written).
ENV = 'NEUROARM_PHASES'


class Mark(NamedTuple):
    """One phase passed: when (monotonic s), by which process, named how."""

    t: float
    pid: int
    who: str
    phase: str


def mark(who: str, phase: str) -> None:
    """Append ``phase`` of process ``who`` to the file of ``NEUROARM_PHASES``, if set.

    One ``write`` of one line to a file opened for appending: lines of several processes
    never interleave. A file that cannot be written costs the run nothing (no error).
    """
    path = os.environ.get(ENV)
    if not path:
        return
    line = f'{time.monotonic():.6f} {os.getpid()} {who} {phase.replace(" ", "_")}\n'
    try:
        fd = os.open(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)
        try:
            os.write(fd, line.encode())
        finally:
            os.close(fd)
    except OSError:
        pass


def read(path: str) -> list[Mark]:
    """The marks of ``path`` in time order (none if it does not exist; bad lines skipped)."""
    try:
        with open(path) as stream:
            lines = stream.read().splitlines()
    except OSError:
        return []
    out = []
    for line in lines:
        parts = line.split()
        if len(parts) != 4:
            continue
        try:
            out.append(Mark(float(parts[0]), int(parts[1]), parts[2], parts[3]))
        except ValueError:
            continue
    return sorted(out)
