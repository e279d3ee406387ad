# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""One sample, one step, compiled: what the nodes compute per tick, by numba.

The nodes advance one part of the model by one RK4 step per tick (:class:`Arm`'s
``*_step`` methods). On 3- and 8-element arrays numpy spends almost all of such a step in
call overhead (~440 us for the plant step, ~345 us for the posture step, measured); here
each is one call of a compiled kernel. The kernels live in :mod:`neuroarm_ros.model.compiled`
beside the reference solver's, whose parts they run on a one-lane block: its plant part
(Eq. 1-6, with the motor command held) and its network part (Eq. 10*, 11) are evaluated at
the RK4 stages by the solver's own stage functions, so the formulas live once.

* :meth:`CompiledSteps.plant_step`: :meth:`Arm.plant_step` (Eq. 1-6, y held).
* :meth:`CompiledSteps.posture_step`: :meth:`Arm.posture_step` (Eq. 10* with q, x, T_fb,
  goal held; delta and kappa at the stage times, with ``delta_clock`` goal or sequence and
  the ``kappa_max`` cap; the delta origin; the damping term b qd of N).
* :meth:`CompiledSteps.plant_outputs`: :meth:`Arm.plant_outputs` (hand, F, T, joints).

**The backend.** This is the ``compiled`` backend of :mod:`neuroarm_ros.model.backend`:
:class:`CompiledSteps` implements its :class:`~neuroarm_ros.model.backend.Steps` protocol,
and :func:`~neuroarm_ros.model.backend.steps_for` makes it where one sample is stepped a
tick (the nodes, the pipeline). An :class:`Arm` itself always computes with numpy.

The results equal numpy's to rounding (the compiled exp, sin and cos are within 1 ulp of
libm; ``test/test_model_compiled_step.py``). This module holds no kernel: numba's cache
(``cache=True``) checks only the time stamp of the file a kernel is defined in, so the step
kernels are defined in compiled.py with the parts they call, and an edit of those parts
recompiles them too.
"""

from __future__ import annotations

import numpy as np

from neuroarm_ros.model.arm import Arm, PlantOutputs, PlantState
from neuroarm_ros.model.compiled import (
    _plant_outputs, _plant_step, _posture_step, kernel_parameters)

__all__ = ['CompiledSteps', 'compile_steps']


# --- the compiled backend ---------------------------------------------------------------
class CompiledSteps:
    """An arm's constants as the kernels read them, and its steps on single samples.

    The ``compiled`` :class:`~neuroarm_ros.model.backend.Steps`: each method takes and
    returns what the Arm method of the same name does, for one sample ((3,) q, (8,) y, a
    (2,) goal); ``dt`` None is the arm's tick.
    """

    def __init__(self, arm: Arm):
        """Pack the arm's constants (:func:`compiled.kernel_parameters`, the time functions)."""
        self.params = kernel_parameters(arm)
        self.dt = float(arm.dt)
        p = arm.network
        self.clock = np.array([p.delta, p.delta_exponent, p.kappa, p.kappa_exponent,
                               p.kappa_max, 1.0 if p.delta_clock == 'sequence' else 0.0,
                               p.go_time, p.go_exponent])

    def plant_step(self, state: PlantState, y: np.ndarray,
                   dt: float | None = None) -> PlantState:
        """One RK4 step of Eq. 1-6 with y held (:meth:`Arm.plant_step`)."""
        x = _plant_step(np.concatenate((state.q, state.qd, state.a, y)).astype(float, copy=False),
                        self.dt if dt is None else float(dt), *self.params)
        return PlantState(x[0:3], x[3:6], x[6:14])

    def posture_step(self, u: np.ndarray, q: np.ndarray, hand: np.ndarray, t_fb: np.ndarray,
                     goal: np.ndarray, t_goal: float, w: float, dt: float | None = None,
                     origin: np.ndarray | None = None, elapsed: float = 0.0,
                     qd: np.ndarray | None = None) -> np.ndarray:
        """Return u one RK4 step of Eq. 10* later, a goal in force (:meth:`Arm.posture_step`)."""
        x = np.concatenate((u, q, hand, t_fb, goal, _ZERO3 if origin is None else origin,
                            _ZERO3 if qd is None else qd)).astype(float, copy=False)
        body, joints, muscles, network = self.params
        return _posture_step(x, float(t_goal), float(w), float(elapsed),
                             self.dt if dt is None else float(dt), self.clock, body, joints,
                             muscles, network)

    def plant_outputs(self, state: PlantState) -> PlantOutputs:
        """Hand (2,), F (8,), T (3,), joints (4, 2) of a state (:meth:`Arm.plant_outputs`)."""
        out = _plant_outputs(np.concatenate((state.q, state.qd, state.a)).astype(float,
                                                                                 copy=False),
                             self.params[0], self.params[2])
        joints = np.zeros((4, 2))
        joints[1:] = out[13:19].reshape(3, 2)
        return PlantOutputs(out[17:19].copy(), out[0:8], out[8:11], joints)


_ZERO3 = np.zeros(3)


def compile_steps(arm: Arm) -> None:
    """Compile the kernels on ``arm``'s constants (or load them from numba's cache)."""
    steps = CompiledSteps(arm)
    state = arm.rest_state()
    steps.plant_step(state, np.zeros(8))
    steps.plant_outputs(state)
    hand = arm.skeleton.hand(state.q)
    steps.posture_step(state.q, state.q, hand, np.zeros(3), hand, 0.0, 1.0)
