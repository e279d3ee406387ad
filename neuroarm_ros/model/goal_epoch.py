# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The goal epoch: what the posture network fixes when a goal takes effect (Eq. 9-11, 10*).

A goal x0 set at time t_set fixes, until the next goal:

* w, the weight of W = w I in Eq. 10* and 11, from the direction of the goal seen from the
  hand at t_set (upward or downward motion, paper Sec. 3; :meth:`Arm.weight`);
* the delta term's origin o = (g - alpha)(u at t_set) (docs/MODEL.md "The delta term");
* the clocks: kappa(t) and, with ``delta_clock: goal``, delta(t) run from t_set;
  with ``delta_clock: sequence`` delta runs from the first goal of the movement sequence,
  ``elapsed`` s before t_set (docs/MODEL.md "The delta clock").

The reference solver, the pipeline of stamped ticks, the posture network node and the
synthetic bags all begin an epoch through :meth:`GoalEpoch.begin`, so they agree on it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ['GoalEpoch']


@dataclass(frozen=True)
class GoalEpoch:
    """One goal in force: x0, w, the delta origin and its clocks."""

    goal: np.ndarray        #: x0 (2,) m, frame shoulder
    w: float                #: N m/rad, W = w I
    origin: np.ndarray      #: (3,) N m, (g - alpha)(u) when the goal took effect
    t_set: float            #: s, when the goal took effect
    elapsed: float = 0.0    #: s of the movement sequence before t_set (the delta clock)

    @classmethod
    def begin(cls, arm, goal, hand, u, t_set: float,
              previous: GoalEpoch | None = None) -> GoalEpoch:
        """The epoch of ``goal`` taking effect at ``t_set`` with the hand seen at ``hand``.

        ``u``: the posture network's state at t_set; ``previous``: the epoch in force
        before (None: the goal begins a movement sequence).
        """
        goal = np.asarray(goal, dtype=float)
        elapsed = 0.0 if previous is None else previous.elapsed + t_set - previous.t_set
        return cls(goal, arm.weight(goal, np.asarray(hand, dtype=float)),
                   arm.posture_origin(np.asarray(u, dtype=float)), float(t_set), elapsed)

    def since(self, t: float) -> float:
        """Seconds since the goal took effect: the t of kappa(t), delta(t) at time ``t``."""
        return t - self.t_set
