# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The watchdog of ``neuroarm run``: SIGINT to the groups it watches, SIGKILL to the rest."""

from __future__ import annotations

import io
import signal
import sys
import time

from neuroarm_ros.cli.reporter import Reporter
from neuroarm_ros.cli.supervisor import Child, Watchdog

__all__: list[str] = []

#: Prints 'up' once its SIGINT handler is set (ignored, or exit 7), then waits.
CHILD = r"""
import signal, sys, time
if sys.argv[1] == 'ignore':
    signal.signal(signal.SIGINT, signal.SIG_IGN)
else:
    signal.signal(signal.SIGINT, lambda *_: sys.exit(7))
print('up', flush=True)
time.sleep(60)
"""


def _child(name: str, how: str, out: io.StringIO) -> Child:
    return Child(name, [sys.executable, '-c', CHILD, how], {}, Reporter(out))


def test_the_watchdog_interrupts_its_groups_and_kills_what_stays():
    out = io.StringIO()
    polite, stubborn = _child('polite', 'exit', out), _child('stubborn', 'ignore', out)
    watchdog = Watchdog()
    try:
        for child in (polite, stubborn):
            watchdog.watch(child)
        # both handlers set before the pipe closes
        deadline = time.monotonic() + 30.0
        while out.getvalue().count('up') < 2 and time.monotonic() < deadline:
            time.sleep(0.02)
        assert out.getvalue().count('up') == 2, out.getvalue()
        watchdog.close()
        assert polite.proc.wait(timeout=10.0) == 7
        assert stubborn.proc.wait(timeout=10.0) == -signal.SIGKILL
        assert watchdog.proc.returncode == 0
    finally:
        for child in (polite, stubborn):
            if child.proc.poll() is None:
                child.proc.kill()
                child.proc.wait()
            child.join_output()
