# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""Shared pytest configuration: the launch-free ROS fixtures of neuroarm_ros.testing."""

import os
from pathlib import Path
import signal
import subprocess
import sys
import time

import pytest

from neuroarm_ros.model.config import config_dir

pytest_plugins = ['neuroarm_ros.testing']


def pytest_collection_modifyitems(config, items):
    """Run the files that hold a ``slow`` test first, each file's tests still together.

    ``make test`` spreads whole files over the cores (pytest-xdist, ``--dist loadfile``).
    A long file started last would run alone at the end; started first, the short files
    fill the other core beside it. The order within a file, and of the files within each
    group, is the collection's.
    """
    slow = {item.path for item in items if item.get_closest_marker('slow')}
    items.sort(key=lambda item: item.path not in slow)


@pytest.fixture
def damped_network(tmp_path) -> Path:
    """config/network.yaml with the velocity term of N on: damping b = 1 N m s/rad."""
    text = (config_dir() / 'network.yaml').read_text()
    damped = text.replace('damping: {value: 0.0,', 'damping: {value: 1.0,')
    assert damped != text
    path = tmp_path / 'network_damping.yaml'
    path.write_text(damped)
    return path


#: ``python -c _STOPPING KIND SPEC OUT N``: a sweep or fit (KIND) that stops itself (SIGSTOP)
#: once its N-th task is done, so that a test SIGKILLs it mid-run whatever the machine's speed.
_STOPPING = """
import os, signal, sys
from neuroarm_ros.research.engine import Engine
from neuroarm_ros.research.fit import run_fit
from neuroarm_ros.research.progress import Progress
from neuroarm_ros.research.spec import load_spec
from neuroarm_ros.research.sweep import run_sweep
kind, spec, out, stop = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4])
class Stop(Progress):
    done = 0
    def advance(self, note=''):
        self.done += 1
        if self.done == stop:
            os.kill(os.getpid(), signal.SIGSTOP)
with Engine(workers=0) as engine:
    (run_sweep if kind == 'sweep' else run_fit)(load_spec(spec, kind), out, engine,
                                                progress=Stop.quiet())
"""


@pytest.fixture
def killed_mid_run():
    """``kill(kind, spec, out, n)``: run the sweep or fit until its n-th task, then SIGKILL it.

    It fails the test if the run ended before it stopped itself there (within 300 s).
    """
    def kill(kind: str, spec: Path, out: Path, n: int) -> None:
        proc = subprocess.Popen([sys.executable, '-c', _STOPPING, kind, str(spec), str(out),
                                 str(n)], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        deadline = time.monotonic() + 300
        stopped = False
        while time.monotonic() < deadline:
            pid, status = os.waitpid(proc.pid, os.WNOHANG | os.WUNTRACED)
            if pid:
                stopped = os.WIFSTOPPED(status)
                break
            time.sleep(0.01)
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
        err = proc.stderr.read()
        proc.stderr.close()
        assert stopped, f'the {kind} must stop itself mid-run: {err}'
    return kill


@pytest.fixture
def posture_steps():
    """One posture step of an arm from a held posture, compiled and numpy (Eq. 10*, RK4).

    ``posture_steps(arm, goal)`` yields ``(t, args, fast, slow)`` at t = 0, 0.1 and 0.4 s
    since the goal: ``args`` those of :meth:`CompiledSteps.posture_step`, ``fast`` its
    result, ``slow`` one :func:`rk4_step` of :meth:`PostureNetwork.rate` with them.
    """
    import numpy as np

    from neuroarm_ros.model.compiled_step import CompiledSteps
    from neuroarm_ros.model.integrate import rk4_step

    def steps(arm, goal, w: float = 14.7):
        q = arm.rest_state().q + np.array([0.2, 0.3, -0.1])
        u = q + np.array([0.05, -0.02, 0.03])
        hand = arm.skeleton.hand(q)
        t_fb = np.array([1.0, -0.5, 0.2])
        goal = np.array(goal, dtype=float)
        compiled = CompiledSteps(arm)
        for t in (0.0, 0.1, 0.4):
            args = (u, q, hand, t_fb, goal, t, w, arm.dt)
            slow = rk4_step(lambda tt, x: arm.posture.rate(x, q, hand, t_fb, goal, tt, w),
                            t, u, arm.dt)
            yield t, args, compiled.posture_step(*args), slow
    return steps
