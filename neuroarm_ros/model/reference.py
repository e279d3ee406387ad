# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The reference solver: the 25 ODEs (Eq. 1, 6, 10*, 13) integrated jointly by RK4 (Sec. 3).

State layout of the packed vector: q (3), qd (3), a (8), u (3), v (8). Every signal
is computed from the same instant's state (no loop delay), as in the paper.
:func:`simulate` runs one reach, :func:`simulate_batch` many at once, vectorised
over the batch. Both run the compiled path (:mod:`neuroarm_ros.model.compiled`, the same
equations, held to this module's :func:`coupled_rate` by the tests) when numba is installed
and ``solver='auto'`` or ``'compiled'``; ``solver='numpy'`` integrates :func:`coupled_rate`.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from neuroarm_ros.model import compiled
from neuroarm_ros.model.arm import Arm, PlantState
from neuroarm_ros.model.errors import ModelError
from neuroarm_ros.model.integrate import rk4_step

__all__ = ['HOLD', 'SOLVERS', 'Trajectory', 'coupled_rate', 'final_state', 'held_state',
           'initial_state', 'resolve_solver', 'scenario_start', 'simulate', 'simulate_batch',
           'start_elapsed']

#: The integrators of the coupled system: 'auto' is 'compiled' where numba is installed.
SOLVERS = ('auto', 'compiled', 'numpy')

Q, QD, A, U, V = slice(0, 3), slice(3, 6), slice(6, 14), slice(14, 17), slice(17, 25)

#: s a posture given as joint angles has been held when a reach starts from it (held_state).
HOLD = 4.0


class Trajectory(NamedTuple):
    """A simulated reach, sampled every RK4 step (time along the first axis, batch after)."""

    t: np.ndarray      #: (n,) s since the goal was set
    q: np.ndarray      #: (n, ..., 3) rad
    qd: np.ndarray     #: (n, ..., 3) rad/s
    a: np.ndarray      #: (n, ..., 8) activations
    u: np.ndarray      #: (n, ..., 3) rad, neural joint angles
    v: np.ndarray      #: (n, ..., 8) motoneuron inner states
    y: np.ndarray      #: (n, ..., 8) motor commands
    hand: np.ndarray   #: (n, ..., 2) m
    F: np.ndarray      #: (n, ..., 8) N, muscle forces
    goal: np.ndarray   #: (..., 2) m
    #: s of the movement sequence before t = 0: the delta clock there (MODEL.md "The delta
    #: clock"); 0 for a reach from rest.
    elapsed: float = 0.0


def coupled_rate(arm: Arm, x: np.ndarray, goal: np.ndarray, t: float, w,
                 origin: np.ndarray | None = None, elapsed: float = 0.0) -> np.ndarray:
    """d/dt of the packed 25-state vector (Eq. 1, 6, 10*, 13), t s after the goal was set.

    ``origin`` (..., 3) N m is the posture network's delta origin (g - alpha)(u0), u0 the
    u of the state the goal was set in (PostureNetwork.origin); None: 0 (from rest).
    ``elapsed``: s of the movement sequence before the goal was set (the delta clock).
    """
    q, qd, a, u, v = x[..., Q], x[..., QD], x[..., A], x[..., U], x[..., V]
    y = arm.motor_command(v)
    torque = arm.muscles.torque(arm.muscles.forces(a, q, qd))
    t_fb = arm.feedback_torque(torque, y)
    grav = arm.skeleton.gravity_torque(q)
    alpha = arm.passive.alpha(q)
    qdd = arm.skeleton.forward_dynamics(q, qd, torque + alpha - arm.passive.beta(qd), grav)
    q_torque = arm.posture.held_torque(q, qd, grav - alpha)
    udot = arm.posture.rate(u, q, arm.skeleton.hand(q), t_fb, goal, t, w, q_torque, origin,
                            elapsed)
    n = np.asarray(w)[..., None] * (u - q) + q_torque                          # Eq. 11
    vdot = arm.motoneuron.rate(v, n, t_fb)
    return np.concatenate((qd, qdd, arm.muscles.activation_rate(a, y), udot, vdot), axis=-1)


def resolve_solver(solver: str) -> str:
    """Return 'compiled' or 'numpy' for a solver name of :data:`SOLVERS`."""
    if solver not in SOLVERS:
        raise ModelError(f'unknown solver {solver!r}; accepted: {", ".join(SOLVERS)}')
    if solver == 'auto':
        return 'compiled' if compiled.AVAILABLE else 'numpy'
    if solver == 'compiled' and not compiled.AVAILABLE:
        raise ModelError('the compiled solver needs numba, which is not installed '
                         "(pip install numba, or use solver 'numpy')")
    return solver


def _integrate(arm: Arm, x: np.ndarray, goal: np.ndarray, w, steps: int, stride: int,
               solver: str, clamp: np.ndarray | None = None,
               origin: np.ndarray | None = None, elapsed: float = 0.0) -> np.ndarray:
    """RK4 steps of the coupled system; the states every stride-th step, (n, ..., 25).

    ``origin``: the posture network's delta origin (..., 3) N m (None: 0); ``elapsed``: the
    delta clock at the first step, s.
    """
    if resolve_solver(solver) == 'compiled':
        batch = x.shape[:-1]
        if origin is not None:
            origin = np.broadcast_to(origin, batch + (3,)).reshape(-1, 3)
        rec = compiled.integrate(arm, x.reshape(-1, 25),
                                 np.broadcast_to(goal, batch + (2,)).reshape(-1, 2),
                                 np.broadcast_to(w, batch).reshape(-1), steps, stride, clamp,
                                 origin, elapsed)
        return rec.reshape(rec.shape[:1] + x.shape)
    dt = arm.dt
    rec = np.empty((steps // stride + 1,) + x.shape)
    rec[0] = x

    def f(tt: float, xx: np.ndarray) -> np.ndarray:
        r = coupled_rate(arm, xx, goal, tt, w, origin, elapsed)
        return r if clamp is None else r * clamp

    t = 0.0
    for k in range(1, steps + 1):
        x = rk4_step(f, t, x, dt)
        t = k * dt
        if k % stride == 0:
            rec[k // stride] = x
    return rec


def held_state(arm: Arm, q: np.ndarray, duration: float = HOLD,
               solver: str = 'auto') -> np.ndarray:
    """The packed state of the arm holding posture ``q``: the networks settled on it.

    The whole model runs with the goal at the hand, x0 = x(q), and the plant clamped at q
    (qd = 0) for ``duration`` s, so u, v and a reach what they are after holding that goal
    (delta(t), kappa(t) at their values ``duration`` s after the goal was set). u starts
    at q, so the delta origin is (g - alpha)(q). A reach from the result continues the
    movement sequence the hold began: its delta clock starts at ``duration``.
    """
    q = np.asarray(q, dtype=float)
    goal = arm.skeleton.hand(q)
    w = arm.weight(goal, goal)
    x = np.concatenate((q, np.zeros_like(q), np.zeros(q.shape[:-1] + (8,)), q,
                        np.zeros(q.shape[:-1] + (8,))), axis=-1)
    clamp = np.ones(25)
    clamp[Q] = 0.0
    clamp[QD] = 0.0
    steps = int(round(duration / arm.dt))
    return _integrate(arm, x, goal, w, steps, max(steps, 1), solver, clamp,
                      arm.posture.origin(q))[-1]


def initial_state(arm: Arm, start: Trajectory | PlantState | np.ndarray | None = None,
                  solver: str = 'auto') -> np.ndarray:
    """Packed initial state from ``start``.

    Args:
        arm: the model.
        start: None (the rest state), joint angles (3,) (a held posture, :func:`held_state`),
            a Trajectory (its final state: the next reach of its movement sequence), a
            packed 25-state vector, or a PlantState (the networks then start at u = q,
            v = 0).
        solver: for :func:`held_state`.
    """
    if isinstance(start, Trajectory):
        return final_state(start)
    if start is None:
        s = arm.rest_state()
        return np.concatenate((s.q, s.qd, s.a, s.q, np.zeros(8)))
    if isinstance(start, PlantState):
        q = np.asarray(start.q, dtype=float)
        return np.concatenate((q, start.qd, start.a, q, np.zeros(q.shape[:-1] + (8,))), axis=-1)
    start = np.asarray(start, dtype=float)
    if start.shape[-1] == 25:
        return start.copy()
    return held_state(arm, start, solver=solver)


def start_elapsed(start) -> float:
    """The delta clock (s) at the start of a reach from ``start`` (as :func:`initial_state`).

    A Trajectory's reach continues its movement sequence; joint angles have been held for
    :data:`HOLD` s; rest, a PlantState and a bare packed state begin a new sequence (0).
    """
    if isinstance(start, Trajectory):
        return float(start.elapsed + start.t[-1])
    if start is not None and not isinstance(start, PlantState) and np.shape(start)[-1] == 3:
        return HOLD
    return 0.0


def final_state(traj: Trajectory) -> np.ndarray:
    """The packed 25-state vector a trajectory ends in (to chain reaches)."""
    return np.concatenate((traj.q[-1], traj.qd[-1], traj.a[-1], traj.u[-1], traj.v[-1]),
                          axis=-1)


def scenario_start(arm: Arm, scenario, scenarios: dict, solver: str = 'auto'):
    """The ``start`` argument for :func:`simulate` of a scenario, running chained ones.

    A chained scenario starts from the Trajectory of the one before it, so it continues
    that movement sequence (:func:`start_elapsed`).
    """
    if isinstance(scenario.start, str):
        before = scenarios[scenario.start]
        return simulate(arm, before.goal, before.duration,
                        start=scenario_start(arm, before, scenarios, solver), solver=solver)
    return scenario.start


def _run(arm: Arm, x: np.ndarray, goal: np.ndarray, duration: float, stride: int,
         solver: str, elapsed: float) -> Trajectory:
    """Set ``goal`` in state x at t = 0 and integrate: w and the delta origin from x."""
    steps = int(round(duration / arm.dt))
    w = arm.weight(goal, arm.skeleton.hand(x[..., Q]))
    origin = arm.posture.origin(x[..., U])
    rec = _integrate(arm, x, goal, w, steps, stride, solver, origin=origin, elapsed=elapsed)
    times = np.arange(rec.shape[0]) * arm.dt * stride
    q, qd, a, v = rec[..., Q], rec[..., QD], rec[..., A], rec[..., V]
    return Trajectory(times, q, qd, a, rec[..., U], v, arm.motor_command(v),
                      arm.skeleton.hand(q), arm.muscles.forces(a, q, qd), np.asarray(goal),
                      float(elapsed))


def simulate(arm: Arm, goal, duration: float, start=None, stride: int = 1,
             solver: str = 'auto', elapsed: float | None = None) -> Trajectory:
    """Integrate one reach to ``goal`` (2,) m for ``duration`` s from ``start``.

    Args:
        arm: the model.
        goal: x0, m in the shoulder frame.
        duration: simulated time, s.
        start: None (the arm at rest), joint angles (3,) to start from held still, a
            Trajectory to chain from, a packed 25-state vector, or a PlantState
            (:func:`initial_state`).
        stride: record every stride-th step.
        solver: one of :data:`SOLVERS`.
        elapsed: the delta clock at the start, s; None: :func:`start_elapsed` of ``start``.
    """
    goal = np.asarray(goal, dtype=float)
    elapsed = start_elapsed(start) if elapsed is None else float(elapsed)
    return _run(arm, initial_state(arm, start, solver), goal, duration, stride, solver,
                elapsed)


def simulate_batch(arm: Arm, goals: np.ndarray, duration: float, start=None,
                   stride: int = 1, solver: str = 'auto',
                   elapsed: float | None = None) -> Trajectory:
    """Integrate many reaches at once; goals (B, 2). Arrays come back as (n, B, ...)."""
    goals = np.asarray(goals, dtype=float)
    elapsed = start_elapsed(start) if elapsed is None else float(elapsed)
    x0 = initial_state(arm, start, solver)
    x = np.broadcast_to(x0, goals.shape[:-1] + x0.shape[-1:]).copy()
    return _run(arm, x, goals, duration, stride, solver, elapsed)
