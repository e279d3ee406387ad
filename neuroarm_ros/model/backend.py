# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The step backend: how one sample is stepped a tick, numpy or numba-compiled.

An :class:`~neuroarm_ros.model.arm.Arm` computes with numpy, on one sample or a batch:
importing or building it loads no compiler. What steps one sample a tick at 200 Hz holds a
:class:`Steps`, chosen once where it is made by :func:`steps_for`:

* the nodes (:class:`neuroarm_ros.nodes.common.ArmNode`; the plant and the posture network
  take the default, the others numpy);
* the pipeline of stamped ticks they are checked against
  (:func:`neuroarm_ros.model.pipeline.simulate_pipeline`), with the same default, so that
  lockstep and the pipeline compute alike.

The one protocol, :class:`Steps`: ``plant_step`` (Eq. 1-6, y held), ``posture_step``
(Eq. 10*, q, x, T_fb and a goal held) and ``plant_outputs`` (hand, F, T, joints), which
take and return for one sample what the Arm methods of those names do. Two backends
implement it: ``numpy`` (:class:`NumpySteps`, the Arm's own methods) and ``compiled``
(:class:`~neuroarm_ros.model.compiled_step.CompiledSteps`, the same Eq. 1-6 and 10* to
rounding, 7 to 45 times faster on one sample: docs/TIMING.md). :func:`default` is
``compiled`` where numba is installed and the environment variable
``NEUROARM_COMPILED_STEPS`` is not ``0``: that variable thus runs a whole graph on numpy.
:func:`warm_up` compiles (or loads from numba's cache) the single steps and, if asked, the
batch solver (:mod:`neuroarm_ros.model.compiled`).
"""

from __future__ import annotations

from collections.abc import Iterator
import contextlib
import importlib.util
import os
import sys
import time
from typing import Protocol

import numpy as np

from neuroarm_ros.model.arm import Arm, load_arm, PlantOutputs, PlantState

__all__ = ['BACKENDS', 'ENV', 'NumpySteps', 'Steps', 'available', 'default', 'steps_for',
           'warm_up']

#: The backends, by name.
BACKENDS = ('numpy', 'compiled')
#: The environment variable that switches the default to numpy: ``0``.
ENV = 'NEUROARM_COMPILED_STEPS'


class Steps(Protocol):
    """One arm's single-sample steps: what a node computes per tick (one sample each).

    Each method takes and returns what the :class:`Arm` method of the same name does, for
    one sample ((3,) q, (8,) y, (2,) goal); ``dt`` None is the arm's tick.
    """

    def plant_step(self, state: PlantState, y: np.ndarray,
                   dt: float | None = None) -> PlantState:
        """One RK4 step of Eq. 1 and 6 with the motor command y held (:meth:`Arm.plant_step`)."""

    def posture_step(self, u: np.ndarray, q: np.ndarray, hand: np.ndarray, t_fb: np.ndarray,
                     goal: np.ndarray, t_goal: float, w: float, dt: float | None = None,
                     origin: np.ndarray | None = None, elapsed: float = 0.0,
                     qd: np.ndarray | None = None) -> np.ndarray:
        """One RK4 step of Eq. 10* with a goal in force (:meth:`Arm.posture_step`)."""

    def plant_outputs(self, state: PlantState) -> PlantOutputs:
        """Hand point, muscle forces and torques, joint points (:meth:`Arm.plant_outputs`)."""


class NumpySteps:
    """The ``numpy`` backend: the :class:`Arm`'s own methods."""

    def __init__(self, arm: Arm):
        """Step with ``arm``'s methods."""
        self.arm = arm

    def plant_step(self, state: PlantState, y: np.ndarray,
                   dt: float | None = None) -> PlantState:
        """:meth:`Arm.plant_step` (Eq. 1-6, y held)."""
        return self.arm.plant_step(state, y, dt)

    def posture_step(self, u: np.ndarray, q: np.ndarray, hand: np.ndarray, t_fb: np.ndarray,
                     goal: np.ndarray, t_goal: float, w: float, dt: float | None = None,
                     origin: np.ndarray | None = None, elapsed: float = 0.0,
                     qd: np.ndarray | None = None) -> np.ndarray:
        """:meth:`Arm.posture_step` (Eq. 10*)."""
        return self.arm.posture_step(u, q, hand, t_fb, goal, t_goal, w, dt, origin, elapsed, qd)

    def plant_outputs(self, state: PlantState) -> PlantOutputs:
        """:meth:`Arm.plant_outputs` (hand, F, T, joints)."""
        return self.arm.plant_outputs(state)


def available() -> bool:
    """Whether the compiled backend can be used (numba is installed; not imported here)."""
    return importlib.util.find_spec('numba') is not None


def default() -> str:
    """``compiled`` where :func:`available` and ``NEUROARM_COMPILED_STEPS`` is not 0."""
    off = os.environ.get(ENV, '1').strip() == '0'
    return 'compiled' if available() and not off else 'numpy'


def steps_for(arm: Arm, backend: str | None = None) -> Steps:
    """The single-sample steps of ``arm`` with ``backend`` (None: :func:`default`).

    The arm is not changed: it goes on computing with numpy.

    Raises:
        ValueError: An unknown backend, or ``compiled`` without numba.
    """
    name = default() if backend is None else backend
    if name not in BACKENDS:
        raise ValueError(f'unknown step backend {name!r} (one of {", ".join(BACKENDS)})')
    if name == 'numpy':
        return NumpySteps(arm)
    if not available():
        raise ValueError('the compiled step backend needs numba, which is not installed')
    from neuroarm_ros.model.compiled_step import CompiledSteps
    return CompiledSteps(arm)


def warm_up(arm: Arm | None = None, steps: bool = True, batch: bool = False) -> float:
    """Compile the single steps (if ``steps``) and the batch solver (if ``batch``).

    Returns the seconds it took: loaded from numba's cache after the first time, nothing to
    do without numba. ``arm``: whose constants to run them on (None: the shipped arm).
    """
    if not available():
        return 0.0
    t0 = time.perf_counter()
    with _no_blas_probe(steps and not batch):
        from neuroarm_ros.model import compiled, compiled_step
        arm = load_arm() if arm is None else arm
        if steps:
            compiled_step.compile_steps(arm)
        if batch:
            compiled.compile_solver(arm)
    return time.perf_counter() - t0


#: What numba imports to learn whether BLAS is there, when its array-math registry is first
#: loaded (numba/np/arraymath.py ``_check_blas``): it brings in all of scipy.linalg.
_BLAS_PROBE = 'scipy.linalg.cython_blas'


@contextlib.contextmanager
def _no_blas_probe(wanted: bool) -> Iterator[None]:
    """Load numba's registries, if ``wanted`` and not yet done, without its BLAS probe.

    The step kernels call no BLAS routine (no ``np.dot``, ``@`` or ``np.linalg``), and the
    probe's import of scipy.linalg was 0.3-0.5 s of the 1.3 s in which a node process (the
    run's zygote) loaded the compiled steps (2026-12-21, this 2-core machine). Within the
    block the probe finds no module and numba goes without BLAS in this process: a kernel
    compiled here later that calls BLAS is refused ("scipy 0.16+ is required"), so only the
    steps' warm-up asks for it. scipy.linalg itself imports as ever after the block.
    """
    if not wanted or 'numba.np.arraymath' in sys.modules or 'scipy.linalg' in sys.modules:
        yield
        return
    sys.modules.setdefault(_BLAS_PROBE, None)
    try:
        import numba.np.arraymath  # noqa: F401  (the registry that probes)
        yield
    finally:
        if sys.modules.get(_BLAS_PROBE, False) is None:
            del sys.modules[_BLAS_PROBE]
