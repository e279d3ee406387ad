# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""Passive joint torques: the double-exponential elasticity (Eq. 2) and damping (Eq. 3)."""

from __future__ import annotations

from typing import Sequence

import numpy as np

from neuroarm_ros.model.config import JointConfig

__all__ = ['PassiveJoints']


class PassiveJoints:
    """alpha(q) and beta(qd) of the three joints, Table 1 coefficients."""

    def __init__(self, joints: Sequence[JointConfig], elastic: bool = True):
        """Collect the coefficients of Table 1 as arrays (one entry a joint).

        ``elastic`` False: the ablation without the elastic torque alpha (k1 = k4 = 0); the
        viscosity c, the ranges k3..k6 and the neutral posture of Table 1 stay.
        """
        k = np.array([j.k for j in joints], dtype=float)
        self.k1, self.k2, self.k3, self.k4, self.k5, self.k6 = k.T
        self.c = np.array([j.c for j in joints], dtype=float)
        self.names = tuple(j.name for j in joints)
        self.neutral = self.neutral_posture()
        if not elastic:
            self.k1 = np.zeros_like(self.k1)
            self.k4 = np.zeros_like(self.k4)

    def alpha(self, q: np.ndarray) -> np.ndarray:
        """Elastic torque of Eq. 2, N m (positive pushes the joint toward flexion)."""
        return (self.k1 * np.exp(-self.k2 * (q - self.k3))
                - self.k4 * np.exp(-self.k5 * (self.k6 - q)))

    def beta(self, qd: np.ndarray) -> np.ndarray:
        """Viscous torque of Eq. 3, N m (enters Eq. 1 with + sign, resisting motion)."""
        return self.c * qd

    def neutral_posture(self) -> np.ndarray:
        """The angles q_bar where alpha = 0, solved in closed form from Eq. 2."""
        return ((np.log(self.k1) - np.log(self.k4) + self.k2 * self.k3 + self.k5 * self.k6)
                / (self.k2 + self.k5))

    def elastic_energy(self, q: np.ndarray) -> np.ndarray:
        """Stored elastic energy sum_j int_{q_bar_j}^{q_j} -alpha_j, J (first term of Eq. 9)."""
        def prim(x: np.ndarray) -> np.ndarray:
            # -int alpha dq
            return (self.k1 / self.k2 * np.exp(-self.k2 * (x - self.k3))
                    + self.k4 / self.k5 * np.exp(-self.k5 * (self.k6 - x)))
        return (prim(np.asarray(q, dtype=float)) - prim(self.neutral)).sum(-1)
