# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The one-tick-per-hop pipeline: what the node graph computes in lockstep, in one process.

Each part advances by one RK4 step per tick with the other parts' signals held at
the values of the latest message it has (docs/MODEL.md
"Loop delay"). Tick k, time t_k = k dt:

1. posture:    u_{k+1} = posture_step(u_k, q_k, hand_k, T_fb, goal, t_k - t_set, w, o, e),
               N_k = torque_command(u_{k+1}, q_k, w, qd_k),  T_fb = feedback_torque(T_k, y_k);
2. motoneuron: v_{k+1} = motoneuron_step(v_k, N_k, T_fb),  y_{k+1} = motor_command(v_{k+1});
3. plant:      s_{k+1} = plant_step(s_k, y_{k+1}).

o = (g - alpha)(u at t_set) is the delta origin, fixed when the goal is set (docs/MODEL.md
"The delta term"); e the delta clock at t_set, s of the movement sequence before it
("The delta clock").

The node graph in lockstep must equal :func:`simulate_pipeline` to 1e-9.
"""

from __future__ import annotations

import numpy as np

from neuroarm_ros.model.arm import Arm, PlantState
from neuroarm_ros.model.reference import (
    A, initial_state, Q, QD, start_elapsed, Trajectory, U, V)

__all__ = ['PipelineState', 'pipeline_tick', 'simulate_pipeline']


class PipelineState:
    """The state the three hops carry between ticks (mutable, advanced by pipeline_tick)."""

    def __init__(self, plant: PlantState, u: np.ndarray, v: np.ndarray, y: np.ndarray):
        """Hold the plant state, u, v and the last motor command y."""
        self.plant = plant
        self.u = u
        self.v = v
        self.y = y


def pipeline_tick(arm: Arm, s: PipelineState, goal, t_goal: float, w,
                  origin: np.ndarray | None = None, elapsed: float = 0.0) -> np.ndarray:
    """Advance the pipeline by one tick in place; return N_k (for inspection).

    ``origin``: the posture network's delta origin, :meth:`Arm.posture_origin` of u when
    the goal was set (None: 0); ``elapsed``: the delta clock when it was set, s.
    """
    out = arm.plant_outputs(s.plant)
    t_fb = arm.feedback_torque(out.T, s.y)
    s.u = arm.posture_step(s.u, s.plant.q, out.hand, t_fb, goal, t_goal, w, origin=origin,
                           elapsed=elapsed, qd=s.plant.qd)
    n = arm.torque_command(s.u, s.plant.q, w, s.plant.qd)
    s.v = arm.motoneuron_step(s.v, n, t_fb)
    s.y = arm.motor_command(s.v)
    s.plant = arm.plant_step(s.plant, s.y)
    return n


def simulate_pipeline(arm: Arm, goal, duration: float, start=None) -> Trajectory:
    """Simulate one reach with the one-tick-per-hop pipeline; same record as the reference.

    Args:
        arm: the model.
        goal: x0 (2,) m, set at t = 0.
        duration: simulated time, s.
        start: as for :func:`neuroarm_ros.model.reference.simulate`.
    """
    goal = np.asarray(goal, dtype=float)
    x0 = initial_state(arm, start)
    elapsed = start_elapsed(start)
    s = PipelineState(PlantState(x0[Q], x0[QD], x0[A]), x0[U], x0[V],
                      arm.motor_command(x0[V]))
    w = arm.weight(goal, arm.skeleton.hand(s.plant.q))
    origin = arm.posture_origin(s.u)
    steps = int(round(duration / arm.dt))
    rec = np.empty((steps + 1, 25))
    rec[0] = x0
    for k in range(steps):
        pipeline_tick(arm, s, goal, k * arm.dt, w, origin, elapsed)
        rec[k + 1] = np.concatenate((s.plant.q, s.plant.qd, s.plant.a, s.u, s.v))
    q, qd, a, v = rec[:, Q], rec[:, QD], rec[:, A], rec[:, V]
    return Trajectory(np.arange(steps + 1) * arm.dt, q, qd, a, rec[:, U], v,
                      arm.motor_command(v), arm.skeleton.hand(q), arm.muscles.forces(a, q, qd),
                      goal, elapsed)
