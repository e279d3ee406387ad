# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""One sample, one step, compiled: what the nodes compute per tick, by numba.

The nodes advance one part of the model by one RK4 step per tick (:class:`Arm`'s
``*_step`` methods). On 3- and 8-element arrays numpy spends almost all of such a step in
call overhead (~440 us for the plant step, ~345 us for the posture step, measured); here
each is one call of a compiled kernel. The kernels are those of the compiled reference
solver (:mod:`neuroarm_ros.model.compiled`) run on a one-lane block: its plant part
(Eq. 1-6, with the motor command held) and its network part (Eq. 10*, 11) are evaluated at
the RK4 stages by the solver's own stage functions, so the formulas live once.

* :meth:`CompiledSteps.plant_step`: :meth:`Arm.plant_step` (Eq. 1-6, y held).
* :meth:`CompiledSteps.posture_step`: :meth:`Arm.posture_step` (Eq. 10* with q, x, T_fb,
  goal held; delta and kappa at the stage times, with ``delta_clock`` goal or sequence and
  the ``kappa_max`` cap; the delta origin; the damping term b qd of N).
* :meth:`CompiledSteps.plant_outputs`: :meth:`Arm.plant_outputs` (hand, F, T, joints).

**The switch.** Every :class:`Arm` takes its ``steps`` from :func:`steps_for`: a
:class:`CompiledSteps` when numba is installed and the environment variable
``NEUROARM_COMPILED_STEPS`` is not ``0``, else None; with None (or for batched arguments,
or before any goal) the Arm computes with numpy as before. ``NEUROARM_COMPILED_STEPS=0``
thus runs a whole graph on numpy; ``arm.steps = None`` does it for one arm.

The results equal numpy's to rounding (the compiled exp, sin and cos are within 1 ulp of
libm; ``test/test_model_compiled_step.py``). numba caches the kernels (``cache=True``) in
this module's ``__pycache__``; it checks only this file's time stamp, so after an edit of
the kernels of compiled.py delete ``__pycache__/compiled_step.*.nb?`` (or touch this file).
"""

from __future__ import annotations

import os

import numpy as np

from neuroarm_ros.model import compiled
from neuroarm_ros.model.compiled import (
    _B_L0, _B_L1, _B_L2, _B_VMAX, _combine, _GOAL, _HELD, _jit, _link_sincos, _M_FMAX, _M_G,
    _M_LEN0, _M_OPT, _NARROW, _network_rate, _ORIG, _plant_rate, _QT, _R_FB, _R_HAND, _R_Q,
    _R_QT, _ROWS, _stage, _W, _Y, kernel_parameters, muscle_force)
from neuroarm_ros.model.state import A, OFFSETS, SIZE

__all__ = ['AVAILABLE', 'CompiledSteps', 'ENV', 'enabled', 'steps_for', 'warm_up']

#: Whether the compiled steps can be used (numba is installed).
AVAILABLE = compiled.AVAILABLE
#: The environment variable that switches them off: ``0`` means numpy.
ENV = 'NEUROARM_COMPILED_STEPS'

_Q, _QD, _A, _U = (OFFSETS[name] for name in ('q', 'qd', 'a', 'u'))
#: Length of the plant's part of the packed state: q, qd, a.
_PLANT = A.stop
# The packed inputs of the posture kernel.
_P_U, _P_Q, _P_HAND, _P_FB, _P_GOAL, _P_ORIG, _P_QD, _P_SIZE = 0, 3, 6, 8, 11, 13, 16, 19
# The time functions' constants (Sec. 3; PostureNetwork.delta, .kappa, .delta_time).
_C_DELTA, _C_DEXP, _C_KAPPA, _C_KEXP, _C_KMAX, _C_SEQUENCE = range(6)


def enabled() -> bool:
    """Whether new arms get compiled steps: numba there, ``NEUROARM_COMPILED_STEPS`` not 0."""
    return AVAILABLE and os.environ.get(ENV, '1').strip() != '0'


def steps_for(arm) -> CompiledSteps | None:
    """Return the compiled steps of ``arm``, or None where they are off (:func:`enabled`)."""
    return CompiledSteps(arm) if enabled() else None


# --- kernels ----------------------------------------------------------------------------
@_jit(error_model='numpy')
def _plant_step(x, dt, body, joints, muscles, network):
    """One RK4 step (integrate.rk4_step) of Eq. 1-6 with the motor command held.

    x (22,): q, qd, a, then y. Returns q, qd, a after dt (14,).
    """
    buf = np.zeros(_ROWS)
    state = np.zeros(SIZE)
    acc = np.empty(SIZE)
    clamp = np.zeros(SIZE)
    for j in range(_PLANT):
        buf[j] = x[j]
        state[j] = x[j]
        clamp[j] = 1.0
    for i in range(8):
        buf[_Y + i] = x[_PLANT + i]
    for s in range(4):
        _plant_rate(_NARROW, buf, body, joints, muscles, network, True)
        if s < 3:
            _stage(buf, state, acc, s, clamp, 1, dt if s == 2 else 0.5 * dt)
        else:
            _combine(buf, state, acc, clamp, 1, dt / 6.0)
    return state[:_PLANT].copy()


@_jit(inline='always', error_model='numpy')
def _clocks(t, elapsed, clock):
    """Return delta and kappa at t s after the goal was set (PostureNetwork.delta_time, Sec. 3)."""
    td = t + elapsed if clock[_C_SEQUENCE] == 1.0 else t
    delta = clock[_C_DELTA] * (max(td, 0.0) + 1.0) ** clock[_C_DEXP]
    kappa = min(clock[_C_KAPPA] * (max(t, 0.0) + 1.0) ** clock[_C_KEXP], clock[_C_KMAX])
    return delta, kappa


@_jit(error_model='numpy')
def _posture_step(x, t, w, elapsed, dt, clock, body, joints, muscles, network):
    """One RK4 step (integrate.rk4_step) of Eq. 10* from t, q, x, T_fb and the goal held.

    x (19,): u, q, hand, T_fb, goal, origin, qd (the layout _P_*); t: s since the goal was
    set; w: N m/rad; elapsed: the delta clock at the goal, s; clock: the constants of
    delta(t) and kappa(t). Returns u after dt (3,).
    """
    buf = np.zeros(_ROWS)
    # g(q) - alpha(q) - b qd, held with q (Eq. 11): the plant part's _QT rows of (q, qd).
    for j in range(3):
        buf[_Q + j] = x[_P_Q + j]
        buf[_QD + j] = x[_P_QD + j]
    _plant_rate(_NARROW, buf, body, joints, muscles, network, True)
    for j in range(3):
        buf[_HELD + _R_Q + j] = x[_P_Q + j]
        buf[_HELD + _R_FB + j] = x[_P_FB + j]
        buf[_HELD + _R_QT + j] = buf[_QT + j]
        buf[_ORIG + j] = x[_P_ORIG + j]
    for j in range(2):
        buf[_HELD + _R_HAND + j] = x[_P_HAND + j]
        buf[_GOAL + j] = x[_P_GOAL + j]
    buf[_W] = w
    state = np.zeros(SIZE)
    acc = np.empty(SIZE)
    clamp = np.zeros(SIZE)          # only u moves; the rest of the rows is scratch
    for j in range(3):
        buf[_U + j] = x[_P_U + j]
        state[_U + j] = x[_P_U + j]
        clamp[_U + j] = 1.0
    half = 0.5 * dt
    for s in range(4):
        delta, kappa = _clocks(t if s == 0 else (t + dt if s == 3 else t + half), elapsed,
                               clock)
        _network_rate(_NARROW, buf, delta, kappa, body, joints, muscles, network, True,
                      False)
        if s < 3:
            _stage(buf, state, acc, s, clamp, 1, dt if s == 2 else half)
        else:
            _combine(buf, state, acc, clamp, 1, dt / 6.0)
    return state[_U:_U + 3].copy()


@_jit(error_model='numpy')
def _plant_outputs(x, body, muscles):
    """Return F (8), T = -G^T F (3) and the joint points (4, 2) of x (14,): q, qd, a."""
    out = np.zeros(19)
    vmax = body[_B_VMAX]
    for i in range(8):
        f = muscle_force(muscles[i, _M_G], muscles[i, _M_G + 1], muscles[i, _M_G + 2],
                         muscles[i, _M_FMAX], muscles[i, _M_LEN0], muscles[i, _M_OPT], vmax,
                         x[0], x[1], x[2], x[3], x[4], x[5], x[_A + i])
        out[i] = f
        for j in range(3):
            out[8 + j] -= f * muscles[i, _M_G + j]
    s0, c0, s1, c1, s2, c2, _, _, _, _ = _link_sincos(x[0], x[1], x[2])
    out[13] = body[_B_L0] * s0
    out[14] = -(body[_B_L0] * c0)
    out[15] = out[13] + body[_B_L1] * s1
    out[16] = out[14] - body[_B_L1] * c1
    out[17] = out[15] + body[_B_L2] * s2
    out[18] = out[16] - body[_B_L2] * c2
    return out


# --- what an Arm holds ------------------------------------------------------------------
class CompiledSteps:
    """An arm's constants as the kernels read them, and its steps on single samples.

    Each method takes and returns what the Arm method of the same name does, for one sample
    ((3,) q, (8,) y, ...); the Arm calls them (docs in :mod:`neuroarm_ros.model.arm`).
    """

    def __init__(self, arm):
        """Pack the arm's constants (:func:`compiled.kernel_parameters`, the time functions)."""
        self.params = kernel_parameters(arm)
        p = arm.network
        self.clock = np.array([p.delta, p.delta_exponent, p.kappa, p.kappa_exponent,
                               p.kappa_max, 1.0 if p.delta_clock == 'sequence' else 0.0])

    def plant_step(self, q, qd, a, y, dt: float) -> np.ndarray:
        """Return q, qd, a (14,) one RK4 step of Eq. 1-6 later, y held (:meth:`Arm.plant_step`)."""
        return _plant_step(np.concatenate((q, qd, a, y)).astype(float, copy=False),
                           float(dt), *self.params)

    def posture_step(self, u, q, hand, t_fb, goal, t_goal: float, w, dt: float,
                     origin=None, elapsed: float = 0.0, qd=None) -> np.ndarray:
        """Return u one RK4 step of Eq. 10* later (:meth:`Arm.posture_step`, a goal set)."""
        x = np.concatenate((u, q, hand, t_fb, goal, _ZERO3 if origin is None else origin,
                            _ZERO3 if qd is None else qd)).astype(float, copy=False)
        body, joints, muscles, network = self.params
        return _posture_step(x, float(t_goal), float(w), float(elapsed), float(dt),
                             self.clock, body, joints, muscles, network)

    def plant_outputs(self, q, qd, a) -> tuple[np.ndarray, ...]:
        """(hand (2,), F (8,), T (3,), joints (4, 2)) of a state (:meth:`Arm.plant_outputs`)."""
        out = _plant_outputs(np.concatenate((q, qd, a)).astype(float, copy=False),
                             self.params[0], self.params[2])
        joints = np.zeros((4, 2))
        joints[1:] = out[13:19].reshape(3, 2)
        return out[17:19].copy(), out[0:8], out[8:11], joints


_ZERO3 = np.zeros(3)


def warm_up(arm=None) -> float:
    """Compile the kernels (or load them from numba's cache); return the seconds it took."""
    import time
    from neuroarm_ros.model.arm import load_arm
    t0 = time.perf_counter()
    arm = load_arm() if arm is None else arm
    steps = CompiledSteps(arm)
    state = arm.rest_state()
    y = np.zeros(8)
    steps.plant_step(state.q, state.qd, state.a, y, arm.dt)
    steps.plant_outputs(state.q, state.qd, state.a)
    hand = arm.skeleton.hand(state.q)
    steps.posture_step(state.q, state.q, hand, np.zeros(3), hand, 0.0, 1.0, arm.dt)
    return time.perf_counter() - t0
