# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The CPU-bound process of ``neuroarm bench graph --load``, and CPU time from /proc."""

from __future__ import annotations

import os
from pathlib import Path
import sys
import time

__all__ = ['BUSY_LOOP', 'cpu_seconds', 'CpuLoad']

_CLK_TCK = os.sysconf('SC_CLK_TCK')


def cpu_seconds(pid: int) -> float:
    """User + system CPU seconds of process ``pid`` (/proc), NaN if it is gone."""
    try:
        fields = Path(f'/proc/{pid}/stat').read_text().rsplit(')', 1)[1].split()
    except OSError:
        return float('nan')
    return (int(fields[11]) + int(fields[12])) / _CLK_TCK

#: The busy loop of ``--load``: killed with its parent (PR_SET_PDEATHSIG), pinned to argv[1]
#: (``any``: not pinned).


BUSY_LOOP = r"""
import ctypes, os, signal, sys
ctypes.CDLL(None).prctl(1, signal.SIGKILL)
if os.getppid() != int(sys.argv[2]):
    sys.exit(0)
if sys.argv[1] != 'any':
    os.sched_setaffinity(0, {int(sys.argv[1])})
while True:
    pass
"""


class CpuLoad:
    """An unrelated CPU-bound process, pinned to one core or not, while the context lasts.

    The process (``while True: pass`` in a Python child, the niceness of this process) is
    stopped on leaving the context however it is left (an error, Ctrl-C), and is killed by
    the kernel if this process dies first. :meth:`report` says what ran where.
    """

    def __init__(self, cpu: int | None):
        """Load core ``cpu`` (one this process may run on); None: any core (not pinned)."""
        self.cpu = cpu
        self.proc = None
        self.affinity: list[int] = []
        self.niceness = 0
        self._cpu0 = self._wall0 = 0.0
        self.cpu_percent = float('nan')

    def __enter__(self) -> CpuLoad:
        """Start the process; return self once it runs pinned."""
        import subprocess
        self.proc = subprocess.Popen(
            [sys.executable, '-c', BUSY_LOOP, 'any' if self.cpu is None else str(self.cpu),
             str(os.getpid())],
            stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        want = sorted(os.sched_getaffinity(0)) if self.cpu is None else [self.cpu]
        try:
            deadline = time.monotonic() + 10.0
            while self.affinity != want:       # set by the child itself, before the loop
                if self.proc.poll() is not None or time.monotonic() > deadline:
                    raise RuntimeError(f'--load: the CPU-bound process did not start on CPU '
                                       f'{self.cpu} (status {self.proc.poll()})')
                time.sleep(0.01)
                self.affinity = sorted(os.sched_getaffinity(self.proc.pid))
            self.niceness = os.getpriority(os.PRIO_PROCESS, self.proc.pid)
            self._cpu0, self._wall0 = cpu_seconds(self.proc.pid), time.monotonic()
        except BaseException:
            self._stop()
            raise
        return self

    def __exit__(self, *exc) -> None:
        """Stop the process (SIGKILL: it holds nothing), and reap it."""
        if self.proc is not None and self.proc.poll() is None:
            self.cpu_percent = 100.0 * (cpu_seconds(self.proc.pid) - self._cpu0) / max(
                time.monotonic() - self._wall0, 1e-9)
        self._stop()

    def _stop(self) -> None:
        if self.proc is None:
            return
        self.proc.kill()
        self.proc.wait()

    @property
    def pid(self) -> int:
        """The process id of the load."""
        return self.proc.pid

    def report(self) -> dict:
        """What ran where: ``on``, ``mode``, ``cpu`` (None: unpinned), ``affinity``, its CPU %.

        Also ``niceness``, ``pid`` and ``during``; the affinity as read back.
        """
        return {'on': True, 'mode': 'unpinned' if self.cpu is None else 'pinned',
                'cpu': self.cpu, 'affinity': self.affinity,
                'niceness': self.niceness, 'pid': self.pid, 'cpu_percent': self.cpu_percent,
                'during': 'realtime'}
