# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The whole arm: skeleton, passive joints, muscles and the two networks, from config/.

:class:`Arm` is what nodes and solvers hold. Its ``*_step`` methods advance one
part of the model by one RK4 step with the other parts' signals held, which is
exactly what each node of the graph computes per tick. They compute with numpy, on one
sample or a batch; where one sample is stepped a tick (the nodes, the pipeline) the
caller chooses how through :mod:`neuroarm_ros.model.backend` (numpy, or the same steps
compiled).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from neuroarm_ros.model.config import (
    BodyConfig, JOINTS, load_body, load_network, NetworkConfig)
from neuroarm_ros.model.delays import LoopDelays
from neuroarm_ros.model.errors import GoalError, ModelError
from neuroarm_ros.model.integrate import rk4_step
from neuroarm_ros.model.motoneuron import MotoneuronNetwork, motor_command
from neuroarm_ros.model.muscles import MuscleSet
from neuroarm_ros.model.passive_torque import PassiveJoints
from neuroarm_ros.model.posture import PostureNetwork
from neuroarm_ros.model.skeleton import Skeleton

__all__ = ['ABLATIONS', 'Arm', 'PlantOutputs', 'PlantState', 'load_arm']

#: What an :class:`Arm` can be built without (plant and networks alike): the gravity of
#: Eq. 1, 9-11, or the passive elastic torque alpha of Eq. 1-2, 9-11 (viscosity stays).
ABLATIONS = ('gravity', 'passive')

#: Velocities above this (rad/s) mean the integration has diverged.
DIVERGED_SPEED = 200.0
#: How far inside the soft joint ranges the upper workspace's postures stay, rad.
UPPER_WORKSPACE_MARGIN = 0.1
#: Workspace rasters by (segment lengths, soft ranges, margin), shared by the arms.
_WORKSPACES: dict = {}


class PlantState(NamedTuple):
    """The plant's 14 states: joint angles q, velocities qd (rad, rad/s), activations a."""

    q: np.ndarray
    qd: np.ndarray
    a: np.ndarray


class PlantOutputs(NamedTuple):
    """What the plant reports of a state."""

    hand: np.ndarray     #: (2,) m, x forward, z up
    F: np.ndarray        #: (8,) N, muscle forces
    T: np.ndarray        #: (3,) N m, muscle torques -G^T F
    joints: np.ndarray   #: (4, 2) m, shoulder, elbow, wrist, hand points


class Arm:
    """The neuro-musculo-skeletal model of the paper, built from validated config."""

    joint_names = JOINTS

    def __init__(self, body: BodyConfig, network: NetworkConfig, ablate=()):
        """Assemble the model parts from a body and a network configuration.

        ``ablate``: names of :data:`ABLATIONS` to leave out of plant and networks alike.
        """
        self.ablate = frozenset(ablate)
        unknown = sorted(self.ablate - set(ABLATIONS))
        if unknown:
            raise ModelError(f'unknown ablation {unknown[0]!r}; accepted: {", ".join(ABLATIONS)}')
        self.body = body
        self.network = network
        self.skeleton = Skeleton(body.segments, 0.0 if 'gravity' in self.ablate else body.gravity)
        self.passive = PassiveJoints(body.joints, elastic='passive' not in self.ablate)
        self.muscles = MuscleSet(body.muscles, self.passive.neutral, body.max_velocity,
                                 body.activation_time_constant)
        self.posture = PostureNetwork(network, self.skeleton, self.passive)
        self.motoneuron = MotoneuronNetwork(network, self.muscles)
        self.muscle_names = self.muscles.names
        self.dt = network.dt
        #: The loop delays of config/network.yaml, ticks (docs/MODEL.md "Loop delays").
        self.delays = LoopDelays.from_seconds(network.dt, network.afferent_delay,
                                              network.internal_delay, network.efferent_delay)
        self.soft_range = np.stack((self.passive.k3, self.passive.k6), axis=-1)   # (3, 2)
        self._rest = None
        self._workspace: dict = {}

    # --- plant: Eq. 1-6 ---------------------------------------------------------------------
    def plant_rate(self, q: np.ndarray, qd: np.ndarray, a: np.ndarray,
                   y: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(dq/dt, d2q/dt2, da/dt) from Eq. 1 and 6 with motor command y."""
        forces = self.muscles.forces(a, q, qd)
        tau = self.muscles.torque(forces) + self.passive.alpha(q) - self.passive.beta(qd)
        return qd, self.skeleton.forward_dynamics(q, qd, tau), self.muscles.activation_rate(a, y)

    def plant_step(self, state: PlantState, y: np.ndarray, dt: float | None = None) -> PlantState:
        """One RK4 step of Eq. 1 and 6 over ``dt`` with the motor command y held."""
        dt = self.dt if dt is None else dt

        def f(_t: float, x: np.ndarray) -> np.ndarray:
            return np.concatenate(self.plant_rate(x[..., 0:3], x[..., 3:6], x[..., 6:14], y),
                                  axis=-1)

        x = np.concatenate((state.q, state.qd, state.a), axis=-1)
        x = rk4_step(f, 0.0, x, dt)
        return PlantState(x[..., 0:3], x[..., 3:6], x[..., 6:14])

    def plant_outputs(self, state: PlantState) -> PlantOutputs:
        """Hand point, muscle forces and torques, joint points of a plant state."""
        forces = self.muscles.forces(state.a, state.q, state.qd)
        return PlantOutputs(self.skeleton.hand(state.q), forces, self.muscles.torque(forces),
                            self.skeleton.joint_points(state.q))

    def plant_ok(self, state: PlantState) -> bool:
        """False if the state holds a non-finite value or the arm spins implausibly fast."""
        x = np.concatenate((state.q, state.qd, state.a), axis=-1)
        return bool(np.all(np.isfinite(x)) and np.all(np.abs(state.qd) < DIVERGED_SPEED))

    def ablated(self, *names: str) -> Arm:
        """This arm without the named parts (:data:`ABLATIONS`), same config otherwise."""
        return Arm(self.body, self.network, self.ablate | set(names))

    def rest_posture(self) -> np.ndarray:
        """The posture where gravity and passive joint torques balance, muscles silent.

        Solves g(q) - alpha(q) = 0 by Newton's method from a hanging arm. With both gravity
        and elasticity ablated every posture balances: the neutral posture is returned.
        """
        if self._rest is None and self.ablate >= set(ABLATIONS):
            self._rest = self.passive.neutral.copy()
        if self._rest is None:
            q = np.array([0.1, 0.6, 0.1])
            for _ in range(50):
                r = self.skeleton.gravity_torque(q) - self.passive.alpha(q)
                jac = np.empty((3, 3))
                for j in range(3):
                    dq = np.zeros(3)
                    dq[j] = 1e-7
                    jac[:, j] = (self.skeleton.gravity_torque(q + dq)
                                 - self.passive.alpha(q + dq) - r) / 1e-7
                step = np.linalg.solve(jac, -r)
                q = q + step
                if np.max(np.abs(step)) < 1e-13:
                    break
            else:  # pragma: no cover - the potential is convex near the hanging arm
                raise ModelError('rest posture: Newton iteration did not converge')
            self._rest = q
        return self._rest.copy()

    def rest_state(self) -> PlantState:
        """The plant at rest: rest posture, still, muscles silent."""
        return PlantState(self.rest_posture(), np.zeros(3), np.zeros(8))

    # --- goals ------------------------------------------------------------------------------
    def workspace(self, margin: float = 0.0) -> tuple[np.ndarray, float, np.ndarray]:
        """A 1 cm raster of hand points reachable with every joint in its soft range.

        Args:
            margin: how far (rad) inside each joint's soft range k3..k6 the joints must stay.

        Returns:
            (mask, cell, origin): boolean grid over (x, z), cell size m, grid origin m.
        """
        if margin not in self._workspace:
            # the raster depends on the segment lengths and the soft ranges only: arms of the
            # same geometry share it (0.05 s to build; a node process forked from one that has
            # built it does not build it again)
            key = (self.skeleton.lengths.tobytes(), self.soft_range.tobytes(), float(margin))
            if key not in _WORKSPACES:
                _WORKSPACES[key] = self._raster(margin)
            self._workspace[margin] = _WORKSPACES[key]
        return self._workspace[margin]

    def _raster(self, margin: float) -> tuple[np.ndarray, float, np.ndarray]:
        """The raster of :meth:`workspace`, built (read-only arrays)."""
        n = 64
        q1, q2, q3 = (np.linspace(lo + margin, hi - margin, n) for lo, hi in self.soft_range)
        # the hand of every grid point (Skeleton.hand) from the absolute link angles on the
        # grid's axes: sin and cos of n + n^2 + n^3 angles rather than 3 n^3
        phi1 = q1[:, None, None]
        phi2 = phi1 + q2[None, :, None]
        phi3 = phi2 + q3[None, None, :]
        length = self.skeleton.lengths
        x = length[0] * np.sin(phi1) + length[1] * np.sin(phi2) + length[2] * np.sin(phi3)
        z = -(length[0] * np.cos(phi1) + length[1] * np.cos(phi2) + length[2] * np.cos(phi3))
        pts = np.stack((x.reshape(-1), z.reshape(-1)), axis=-1)
        cell = 0.01
        origin = np.array([-self.skeleton.reach, -self.skeleton.reach]) - cell
        idx = np.floor((pts - origin) / cell).astype(int)
        size = int(math.ceil(2 * self.skeleton.reach / cell)) + 3
        mask = np.zeros((size, size), dtype=bool)
        mask[idx[:, 0], idx[:, 1]] = True
        mask.setflags(write=False)
        origin.setflags(write=False)
        return mask, cell, origin

    def reachable(self, goal: np.ndarray, margin: float = 0.0) -> bool:
        """Whether a hand point lies in the workspace of the soft joint ranges (less margin)."""
        goal = np.asarray(goal, dtype=float)
        if goal.shape != (2,) or not np.all(np.isfinite(goal)):
            return False
        mask, cell, origin = self.workspace(margin)
        i, k = np.floor((goal - origin) / cell).astype(int)
        return bool(0 <= i < mask.shape[0] and 0 <= k < mask.shape[1] and mask[i, k])

    def in_upper_workspace(self, goal: np.ndarray) -> bool:
        """Whether a goal lies in the upper workspace used for the random-goal tests.

        In front of the body (x 0.2-0.7 m, z -0.3-0.4 m), 0.35-0.68 m from the shoulder, and
        reachable with every joint at least 0.1 rad inside its soft range (docs/MODEL.md).
        """
        g = np.asarray(goal, dtype=float)
        if g.shape != (2,) or not np.all(np.isfinite(g)):
            return False
        r = float(np.hypot(g[0], g[1]))
        return bool(0.2 <= g[0] <= 0.7 and -0.3 <= g[1] <= 0.4 and 0.35 <= r <= 0.68
                    and self.reachable(g, margin=UPPER_WORKSPACE_MARGIN))

    def check_goal(self, goal) -> np.ndarray:
        """Return the goal as a (2,) array, or raise :class:`GoalError` with one line."""
        try:
            g = np.asarray(goal, dtype=float).reshape(-1)
        except (TypeError, ValueError):
            raise GoalError(f'goal must be two numbers (x, z) in metres, got {goal!r}') from None
        if g.shape != (2,):
            raise GoalError(f'goal must be two numbers (x, z) in metres, got {g.size}')
        if not np.all(np.isfinite(g)):
            raise GoalError(f'goal must be finite, got ({g[0]}, {g[1]})')
        if not self.reachable(g):
            raise GoalError(
                f'goal ({g[0]:.3f}, {g[1]:.3f}) m is outside the reachable workspace '
                f'(hand within {self.skeleton.reach:.2f} m of the shoulder, joints in their '
                'Table 1 ranges)')
        return g

    # --- networks: Eq. 9-14 -----------------------------------------------------------------
    def weight(self, goal: np.ndarray, hand: np.ndarray):
        """Return w of W = w I for a goal set while the hand is at ``hand``."""
        return self.posture.weight(goal, hand)

    def feedback_torque(self, T: np.ndarray, y: np.ndarray) -> np.ndarray:
        """The muscle torque fed back to the networks (MODEL.md Feedback).

        ``measured`` and ``predicted``: the plant's torque -G^T F (proprioceptive force
        feedback; with ``predicted`` the motoneurons add the efference copy to it,
        :meth:`motoneuron_feedback`); ``commanded``: -G^T Fbar y, the paper's notation read
        literally. ``y``: the command the plant applied over the step that ended at T's tick.
        """
        if self.network.feedback != 'commanded':
            return np.asarray(T, dtype=float)
        return self.muscles.commanded_torque(y)

    @property
    def predicts(self) -> bool:
        """Whether the motoneurons add the efference copy to the feedback (``predicted``)."""
        return self.network.feedback == 'predicted'

    def motoneuron_feedback(self, t_fb: np.ndarray, copy_then, v: np.ndarray) -> np.ndarray:
        """The muscle torque the motoneurons compare N with (Eq. 12-13; MODEL.md Feedback).

        ``predicted`` (the efference copy, MODEL.md "The efference copy"): the fed-back
        torque plus how the command has changed since it was made,
        t_fb + C(y(v)) - copy_then, C(y) = -G^T Fbar y, y(v) the network's own output now
        and ``copy_then`` = C(y_then), y_then the command that ran the plant over the step
        that ended at t_fb's tick. The other readings: ``t_fb`` as it is.
        """
        if not self.predicts:
            return t_fb
        return t_fb + (self.muscles.commanded_torque(motor_command(v)) - copy_then)

    def torque_command(self, u: np.ndarray, q: np.ndarray, w,
                       qd: np.ndarray | None = None) -> np.ndarray:
        """N of Eq. 11 (``qd`` for the damping term; None: the arm still)."""
        return self.posture.torque_command(u, q, w, qd)

    def posture_step(self, u, q, hand, t_fb, goal, t_goal: float, w,
                     dt: float | None = None, origin: np.ndarray | None = None,
                     elapsed: float = 0.0, qd: np.ndarray | None = None) -> np.ndarray:
        """One RK4 step of Eq. 10* over ``dt`` with q, hand, feedback and goal held.

        ``origin``: the delta origin (g - alpha)(u0), u0 = u when the goal was set
        (:meth:`posture_origin`); None: 0 (Eq. 10* as printed, the same from rest).
        ``elapsed``: s of the movement sequence before the goal was set (the delta clock).
        ``qd``: the joint velocities held with q (the damping term of N; None: still).
        """
        dt = self.dt if dt is None else dt
        q_torque = self.posture.held_torque(q, qd)            # q and qd are held

        def f(t: float, x: np.ndarray) -> np.ndarray:
            return self.posture.rate(x, q, hand, t_fb, goal, t, w, q_torque, origin, elapsed)
        return rk4_step(f, t_goal, np.asarray(u, dtype=float), dt)

    def posture_origin(self, u0: np.ndarray) -> np.ndarray:
        """The posture network's delta origin (g - alpha)(u0) for a goal set at u = u0, N m."""
        return self.posture.origin(u0)

    def motoneuron_step(self, v, n, t_fb, dt: float | None = None,
                        y_then: np.ndarray | None = None) -> np.ndarray:
        """One RK4 step of Eq. 13 over ``dt`` with N and the feedback held.

        ``y_then``: the command the plant applied over the step that ended at t_fb's tick;
        with the ``predicted`` feedback the network adds the efference copy
        C(y(v)) - C(y_then) to t_fb at every RK4 stage (:meth:`motoneuron_feedback`), so it
        is needed there (else ignored).
        """
        dt = self.dt if dt is None else dt
        if self.predicts:
            if y_then is None:
                raise ModelError("the 'predicted' feedback needs y_then, the command the "
                                 'fed-back torque ran on')
            copy_then = self.muscles.commanded_torque(y_then)

            def f(_t: float, x: np.ndarray) -> np.ndarray:
                return self.motoneuron.rate(x, n, self.motoneuron_feedback(t_fb, copy_then, x))
        else:
            def f(_t: float, x: np.ndarray) -> np.ndarray:
                return self.motoneuron.rate(x, n, t_fb)
        return rk4_step(f, 0.0, np.asarray(v, dtype=float), dt)

    @staticmethod
    def motor_command(v: np.ndarray) -> np.ndarray:
        """Return the motor command y of Eq. 14."""
        return motor_command(v)


def load_arm(body=None, network=None) -> Arm:
    """Build an :class:`Arm` from config files (defaults: the shipped ``config/``)."""
    return Arm(load_body(body), load_network(network))
