# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The processes of ``neuroarm run``: starting, watching and stopping them.

Each node runs as a :class:`Child` in a session (process group) of its own, in the
environment of :func:`child_env`, its output relayed line by line. :func:`stop_children`
sends SIGINT to every group, then SIGKILL after :data:`STOP_GRACE` to what is left; a
:class:`Watchdog` process kills the groups if this process dies without doing so.
:func:`start_ros` starts rclpy in this process (for the run's own node, and the nodes of
``--in-process``), and :class:`StopSignals` turns SIGINT / SIGTERM into a request to stop.
``neuroarm bench graph`` starts and stops its processes with these too.
"""

from __future__ import annotations

import collections
import importlib.util
import os
from pathlib import Path
import signal
import subprocess
import sys
import threading
import time
from typing import TYPE_CHECKING

from neuroarm_ros import interface
from neuroarm_ros import network as net

if TYPE_CHECKING:
    from neuroarm_ros.cli.reporter import Reporter

__all__ = ['check_boundary', 'Child', 'child_env', 'recorder_available', 'start_ros',
           'RECORDER_STOP_GRACE', 'STOP_GRACE', 'stop_children', 'StopSignals', 'Watchdog']

#: Seconds between SIGINT and SIGKILL when stopping the children: a node waits up to 2 s
#: for its last messages to be acknowledged (``nodes.common.FLUSH_TIMEOUT``); the recorder
#: takes what is in flight (up to 3 s) and then closes its bag, which it must not lose.
STOP_GRACE = 3.0
RECORDER_STOP_GRACE = 8.0

_WATCHDOG = r"""
import os, signal, sys, time
groups = []
for line in sys.stdin:
    line = line.strip()
    if line.isdigit():
        groups.append(int(line))
def alive(pgid):
    try:
        os.killpg(pgid, 0)
    except OSError:
        return False
    return True
for pgid in groups:
    try:
        os.killpg(pgid, signal.SIGINT)
    except OSError:
        pass
deadline = time.monotonic() + 1.0
while time.monotonic() < deadline and any(alive(pgid) for pgid in groups):
    time.sleep(0.02)
for pgid in groups:
    try:
        os.killpg(pgid, signal.SIGKILL)
    except OSError:
        pass
"""


class Child:
    """A node process in a session of its own; its output relayed line by line."""

    def __init__(self, name: str, argv: list[str], env: dict, reporter: Reporter):
        """Start ``argv``; each line it prints goes to ``reporter.line`` as ``[name] line``."""
        self.name = name
        self.proc = subprocess.Popen(
            argv, env=env, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT, start_new_session=True, text=True, bufsize=1)
        self.tail: collections.deque[str] = collections.deque(maxlen=20)
        self._reporter = reporter
        self._thread = threading.Thread(target=self._relay, daemon=True)
        self._thread.start()

    def _relay(self) -> None:
        for line in self.proc.stdout:
            line = line.rstrip('\n')
            self.tail.append(line)
            self._reporter.line(f'[{self.name}] {line}')

    @property
    def pgid(self) -> int:
        """The process group (= pid, a session leader)."""
        return self.proc.pid

    def signal(self, sig: int) -> None:
        """Signal the child's whole process group."""
        try:
            os.killpg(self.pgid, sig)
        except OSError:
            pass

    def join_output(self) -> None:
        """Wait for the relay of the child's last lines."""
        self._thread.join(timeout=0.5)


class Watchdog:
    """A process that kills the watched groups if this one dies without stopping them.

    It reads process group ids from a pipe; when the pipe closes (this process stopped its
    children and called :meth:`close`, or died), it sends SIGINT to each, then SIGKILL to
    those still there after a second (at once if none is: a clean stop does not wait).
    """

    def __init__(self):
        """Start the watchdog process, in a session of its own."""
        self.proc = subprocess.Popen([sys.executable, '-c', _WATCHDOG], stdin=subprocess.PIPE,
                                     text=True, start_new_session=True)

    def watch(self, child: Child) -> None:
        """Add ``child``'s process group."""
        self.proc.stdin.write(f'{child.pgid}\n')
        self.proc.stdin.flush()

    def close(self) -> None:
        """Close the pipe and wait for the watchdog to finish."""
        self.proc.stdin.close()
        self.proc.wait(timeout=3.0)


def child_env(network: net.Network = net.DEFAULT_NETWORK) -> dict:
    """The environment of a child: this one in ``network``'s, unbuffered, this tree first."""
    env = net.environment(network).applied_to(os.environ)
    env['PYTHONUNBUFFERED'] = '1'
    root = str(Path(__file__).resolve().parents[2])
    env['PYTHONPATH'] = root + (os.pathsep + env['PYTHONPATH'] if env.get('PYTHONPATH') else '')
    return env


def stop_children(children: list[Child]) -> None:
    """SIGINT to every group, SIGKILL after STOP_GRACE (the recorder's: longer) to the rest."""
    live = [c for c in children if c.proc.poll() is None]
    for child in live:
        child.signal(signal.SIGINT)
    start = time.monotonic()
    for child in live:
        grace = RECORDER_STOP_GRACE if child.name == interface.RECORDER else STOP_GRACE
        try:
            child.proc.wait(timeout=max(start + grace - time.monotonic(), 0.01))
        except subprocess.TimeoutExpired:
            pass
    for child in children:
        if child.proc.poll() is None:
            child.signal(signal.SIGKILL)
            child.proc.wait(timeout=1.0)
        else:
            child.signal(signal.SIGKILL)   # grandchildren, if any
        child.join_output()


def start_ros(log_level: str):
    """An rclpy context of its own, initialised at ``log_level``, without signal handlers."""
    import rclpy
    from rclpy.context import Context
    from rclpy.signals import SignalHandlerOptions
    context = Context()
    rclpy.init(args=['--ros-args', '--log-level', log_level], context=context,
               signal_handler_options=SignalHandlerOptions.NO)
    return context


def check_boundary(network: net.Network, reporter: Reporter) -> None:
    """Warn if, in localhost mode, this process has a socket bound beyond loopback.

    Checked once its first node exists. The children share its environment; a socket on
    another address means the Fast DDS profile did not take (a user's configuration, a
    damaged profile file).
    """
    if network.mode != 'localhost':
        return
    try:
        outside = net.non_loopback(net.bound_sockets(os.getpid()))
    except OSError:
        return
    if outside:
        shown = ', '.join(f'{s.address}:{s.port}' for s in outside[:3])
        reporter.line(f'neuroarm run: warning: sockets bound beyond loopback ({shown}): '
                      'the graph may be reachable from other hosts (see SECURITY.md)')


def recorder_available() -> bool:
    """Whether the bag recorder's module is installed."""
    return importlib.util.find_spec(interface.RECORDER_NODE.module) is not None


class StopSignals:
    """Records SIGINT / SIGTERM instead of raising, until :meth:`restore`."""

    def __init__(self):
        """Install the handlers."""
        self.signum = 0
        self._old = {}
        for sig in (signal.SIGINT, signal.SIGTERM):
            self._old[sig] = signal.signal(sig, self._handler)

    def _handler(self, signum, _frame) -> None:
        self.signum = signum

    def exit_status(self) -> int:
        """128 + the signal number if one came, else 0."""
        return 128 + self.signum if self.signum else 0

    def restore(self) -> None:
        """Put the previous handlers back."""
        for sig, handler in self._old.items():
            signal.signal(sig, handler)
