# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The pipeline of stamped ticks: what the node graph computes, in one process.

Each part advances by one RK4 step per tick with the other parts' signals held at the
values of the message of the tick its path's delay names: the delay rule,
:meth:`LoopDelays.read_tick <neuroarm_ros.model.delays.LoopDelays.read_tick>`, whose
module says what a delay means (docs/MODEL.md "Loop delays"). Tick k, time t_k = k dt,
delays (a, i, e) in ticks; P_j, N_j, y_j are the plant state, torque command and motor
command of tick j:

1. posture:    u_{k+1} = posture_step(u_k, P_{k+1-a}, T_fb, goal, t_k - t_set, w, o, e),
               N_{k+1} = torque_command(u_{k+1}, q of P_{k+1-a}, w);
               T_fb = feedback_torque(T of P_{k+1-a}, y_{k+1-a-e}), the command it ran on;
2. motoneuron: v_{k+1} = motoneuron_step(v_k, N_{k+1-i}, T_fb, y_{k+1-a-e}),
               y_{k+1} = motor_command(v_{k+1}) (y_{k+1-a-e} for the efference copy of the
               ``predicted`` feedback: T_fb + C(y(v)) - C(y_{k+1-a-e}) at every RK4 stage);
3. plant:      P_{k+1} = plant_step(P_k, y_{k+1-e}).

An afferent 0 runs as 1 tick here, an internal or efferent 0 reads the same tick
(:func:`~neuroarm_ros.model.delays.pipeline_delays`). With every delay >= 1 tick this is
:func:`neuroarm_ros.model.reference.simulate` at the same delays, to round-off.

The goal in force is a :class:`GoalEpoch`: w, o = (g - alpha)(u at t_set), the delta
origin (docs/MODEL.md "The delta term"), and e, the delta clock at t_set ("The delta clock").

The node graph computes exactly this, message for message (every message stamped with the
tick of its content, neuroarm_ros/nodes/tickjoin.py): in lockstep, and in realtime however
many deadlines it misses, it equals :func:`simulate_pipeline` to 1e-9. Both step the plant
and the posture network through the same backend, :mod:`neuroarm_ros.model.backend`'s
default (numpy or compiled, one :class:`~neuroarm_ros.model.backend.Steps` protocol).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from neuroarm_ros.model.arm import Arm, PlantState
from neuroarm_ros.model.backend import Steps, steps_for
from neuroarm_ros.model.delays import LoopDelays, pipeline_delays
from neuroarm_ros.model.goal_epoch import GoalEpoch
from neuroarm_ros.model.reference import initial_state, start_elapsed, Trajectory
from neuroarm_ros.model.state import A, Q, QD, SIZE, U, V

__all__ = ['PipelineState', 'pipeline_delays', 'pipeline_tick', 'simulate_pipeline']


class PipelineState:
    """The state the three hops carry between ticks (mutable, advanced by pipeline_tick).

    Besides the current plant state, u, v and y it keeps the messages of the last ticks
    that the delayed paths still need.
    """

    def __init__(self, plant: PlantState, u: np.ndarray, v: np.ndarray, y: np.ndarray,
                 delays: LoopDelays | None = None):
        """Hold the plant state, u, v and the last motor command y at tick 0."""
        self.plant = plant
        self.u = u
        self.v = v
        self.y = y
        self.delays = pipeline_delays(LoopDelays() if delays is None else delays)
        self.k = 0
        self._plants = {0: plant}
        self._commands = {0: y}
        self._torques: dict[int, np.ndarray] = {}

    def plant_at(self, j: int) -> PlantState:
        """The plant state of tick j (tick 0 before it)."""
        return self._plants[max(j, 0)]

    def command_at(self, j: int) -> np.ndarray:
        """The motor command y_j (tick 0's before it)."""
        return self._commands[max(j, 0)]

    def torque_at(self, arm: Arm, j: int, w) -> np.ndarray:
        """The torque command N_j; N_0 is that of the initial u and plant state."""
        j = max(j, 0)
        if j not in self._torques:     # only N_0 is ever computed here
            p = self.plant_at(0)
            self._torques[j] = arm.torque_command(self.u, p.q, w, p.qd)
        return self._torques[j]

    def _record(self, n: np.ndarray) -> None:
        """Keep tick k+1's messages; forget those no path can reach any more."""
        self.k += 1
        k = self.k
        self._plants[k] = self.plant
        self._commands[k] = self.y
        self._torques[k] = n
        oldest = k + 1 - self.delays.total
        for store in (self._plants, self._commands, self._torques):
            for j in [j for j in store if 0 < j < oldest]:
                del store[j]


def pipeline_tick(arm: Arm, steps: Steps, s: PipelineState, epoch: GoalEpoch) -> np.ndarray:
    """Advance the pipeline by one tick in place under the goal ``epoch``; return N_{k+1}.

    ``steps``: the arm's single-sample plant and posture steps
    (:func:`~neuroarm_ros.model.backend.steps_for`), as the plant and posture network nodes
    hold them.
    """
    d, k = s.delays, s.k
    s.torque_at(arm, 0, epoch.w)        # N_0 from the initial u, before u moves
    seen = s.plant_at(d.read_tick(k, 'afferent'))
    out = steps.plant_outputs(seen)
    y_then = s.command_at(d.read_tick(k, 'afferent', 'efferent'))   # the command T_fb ran on
    t_fb = arm.feedback_torque(out.T, y_then)
    s.u = steps.posture_step(s.u, seen.q, out.hand, t_fb, epoch.goal,
                             epoch.since(k * arm.dt), epoch.w, origin=epoch.origin,
                             elapsed=epoch.elapsed, qd=seen.qd)
    n = arm.torque_command(s.u, seen.q, epoch.w, seen.qd)
    n_seen = n if d.internal == 0 else s.torque_at(arm, d.read_tick(k, 'internal'), epoch.w)
    s.v = arm.motoneuron_step(s.v, n_seen, t_fb, y_then=y_then)
    s.y = arm.motor_command(s.v)
    y_seen = s.y if d.efferent == 0 else s.command_at(d.read_tick(k, 'efferent'))
    s.plant = steps.plant_step(s.plant, y_seen)
    s._record(n)
    return n


def simulate_pipeline(arm: Arm, goal, duration: float, start=None,
                      delays: LoopDelays | None = None, switches=(),
                      backend: str | None = None) -> Trajectory:
    """Simulate a reach (or a goal sequence) with the pipeline of stamped ticks.

    The record is that of the reference (:class:`Trajectory`, ``goal`` the first goal).

    Args:
        arm: the model.
        goal: x0 (2,) m, set at t = 0.
        duration: simulated time, s.
        start: as for :func:`neuroarm_ros.model.reference.simulate`.
        delays: the loop delays (None: the arm's); an afferent 0 runs as 1 tick.
        switches: ``(tick, goal)`` pairs, ticks increasing: the goal takes effect at that
            tick as the posture network node applies a goal stamped with its time: the
            step from it is the first with the new goal, w from the hand the network sees
            then, the origin from u then, the delta clock continuing the sequence
            (:class:`GoalEpoch`).
        backend: the backend of the single-sample steps (:func:`steps_for
            <neuroarm_ros.model.backend.steps_for>`); None: the default, which the plant
            and posture network nodes step with, so that lockstep computes what the
            pipeline does.
    """
    steps = steps_for(arm, backend)
    goal = np.asarray(goal, dtype=float)
    delays = arm.delays if delays is None else delays
    x0 = initial_state(arm, start, delays=delays)    # a held posture: the model's delays
    delays = pipeline_delays(delays)
    s = PipelineState(PlantState(x0[Q], x0[QD], x0[A]), x0[U], x0[V],
                      arm.motor_command(x0[V]), delays)
    elapsed = start_elapsed(start)
    epoch = replace(GoalEpoch.begin(arm, goal, arm.skeleton.hand(s.plant.q), s.u, 0.0),
                    elapsed=elapsed)
    pending = {int(tick): np.asarray(g, dtype=float) for tick, g in switches}
    ticks = int(round(duration / arm.dt))
    rec = np.empty((ticks + 1, SIZE))
    rec[0] = x0
    for k in range(ticks):
        if k in pending and k > 0:
            seen = s.plant_at(delays.read_tick(k, 'afferent'))
            epoch = GoalEpoch.begin(arm, pending[k], arm.skeleton.hand(seen.q), s.u,
                                    k * arm.dt, epoch)
        pipeline_tick(arm, steps, s, epoch)
        rec[k + 1] = np.concatenate((s.plant.q, s.plant.qd, s.plant.a, s.u, s.v))
    q, qd, a, v = rec[:, Q], rec[:, QD], rec[:, A], rec[:, V]
    return Trajectory(np.arange(ticks + 1) * arm.dt, q, qd, a, rec[:, U], v,
                      arm.motor_command(v), arm.skeleton.hand(q), arm.muscles.forces(a, q, qd),
                      goal, elapsed, delays)
