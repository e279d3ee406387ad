# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""Eight muscles with constant moment arms: Eq. 4-6.

G (8x3) is dL/dq, so a muscle's length is ``L = L_opt + G (q - q_neutral)``
(xi = 1 at the neutral posture, docs/MODEL.md) and its lengthening velocity
``dL/dt = G qd``; by virtual work the joint torque is ``T = -G^T F`` (Eq. 4).
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from neuroarm_ros.model.config import MuscleConfig

__all__ = ['MuscleSet', 'force_length', 'force_velocity']


def force_length(xi: np.ndarray) -> np.ndarray:
    """Force-length relation k(xi) of Eq. 5, clipped at 0 (a muscle cannot push)."""
    k = 0.32 + 0.71 * np.exp(-1.11 * (xi - 1.0)) * np.sin(3.72 * (xi - 0.66))
    return np.maximum(k, 0.0)


def force_velocity(eta: np.ndarray) -> np.ndarray:
    """Force-velocity relation h(eta) of Eq. 5 (eta > 0 lengthening)."""
    return 1.0 + np.tanh(3.0 * eta)


class MuscleSet:
    """The muscle layer: lengths, forces, joint torques and activation dynamics."""

    def __init__(self, muscles: Sequence[MuscleConfig], neutral: np.ndarray,
                 max_velocity: float, time_constant: float):
        """Collect the muscle parameters.

        Args:
            muscles: the 8 muscles (moment-arm row, maximum force, optimal length).
            neutral: the posture (3,) rad at which every muscle is at its optimal length.
            max_velocity: maximum muscle velocity of Eq. 5, m/s.
            time_constant: activation time constant tau of Eq. 6, s.
        """
        self.names = tuple(m.name for m in muscles)
        self.G = np.array([m.moment_arm for m in muscles], dtype=float)     # (8, 3)
        self.max_force = np.array([m.max_force for m in muscles], dtype=float)
        self.optimal_length = np.array([m.optimal_length for m in muscles], dtype=float)
        self.neutral = np.asarray(neutral, dtype=float)
        self.max_velocity = float(max_velocity)
        self.tau = float(time_constant)
        #: G^T Fbar (3, 8): torque per unit of motor command, as the networks use it.
        self.GtFbar = self.G.T * self.max_force
        #: L(0) (8,), m: the muscle lengths at q = 0, so that L(q) = L(0) + G q.
        self.length_at_zero = self.optimal_length - self.G @ self.neutral

    def lengths(self, q: np.ndarray) -> np.ndarray:
        """Muscle lengths L(q), (..., 8) m."""
        return self.length_at_zero + np.asarray(q) @ self.G.T

    def velocities(self, qd: np.ndarray) -> np.ndarray:
        """Lengthening velocities dL/dt = G qd, (..., 8) m/s."""
        return np.asarray(qd) @ self.G.T

    def forces(self, a: np.ndarray, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """Muscle forces f = fbar k(xi) h(eta) a of Eq. 5, (..., 8) N."""
        xi = self.lengths(q) / self.optimal_length
        eta = self.velocities(qd) / self.max_velocity
        return self.max_force * force_length(xi) * force_velocity(eta) * a

    def torque(self, forces: np.ndarray) -> np.ndarray:
        """Joint torques T = -G^T F of Eq. 4, (..., 3) N m."""
        return -np.asarray(forces) @ self.G

    def commanded_torque(self, y: np.ndarray) -> np.ndarray:
        """The torque -G^T Fbar y that Eq. 12-13 assume the command y produces, N m."""
        return -np.asarray(y) @ self.GtFbar.T

    def activation_rate(self, a: np.ndarray, y: np.ndarray) -> np.ndarray:
        """da/dt of Eq. 6: tau da/dt = -a + y."""
        return (y - a) / self.tau
