# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""Three rigid links in the sagittal plane: the skeleton of Eq. 1.

Angles (docs/MODEL.md): ``q[0]`` is the upper arm's angle from the downward
vertical, forward positive; ``q[1]`` and ``q[2]`` are the elbow and wrist angles
relative to the proximal link, in the same sense. The absolute angle of link k
is ``phi_k = q_0 + ... + q_k``; link k points along ``(sin phi_k, -cos phi_k)``
in the (x forward, z up) frame at the shoulder.

With ``f_ik`` the distance along link k that leads to the centre of mass of
link i (the full length for k < i, the CoM offset for k = i), the constant
matrix ``P_kn = sum_{i >= max(k, n)} m_i f_ik f_in`` gives M(q), h(q, qd) and,
with ``G_k = sum_{i >= k} m_i f_ik``, g(q) in closed form. All functions accept
leading batch dimensions.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from neuroarm_ros.model.config import SegmentConfig

__all__ = ['Skeleton']

#: q @ _CUMULATIVE = cumulative sums (absolute link angles), faster than cumsum on 3 entries.
_CUMULATIVE = np.triu(np.ones((3, 3)))


class Skeleton:
    """Rigid-body dynamics and kinematics of the three-link arm (Eq. 1)."""

    def __init__(self, segments: Sequence[SegmentConfig], gravity: float):
        """Build the constant matrices from the segment parameters.

        Args:
            segments: upper arm, forearm, hand (lengths m, masses kg, CoM m, inertia kg m^2).
            gravity: gravitational acceleration, m/s^2.
        """
        if len(segments) != 3:
            raise ValueError(f'the skeleton has 3 segments, got {len(segments)}')
        self.lengths = np.array([s.length for s in segments])
        self.masses = np.array([s.mass for s in segments])
        self.coms = np.array([s.com for s in segments])
        self.inertias = np.array([s.inertia for s in segments])
        self.gravity = float(gravity)
        f = np.zeros((3, 3))  # f[i, k]
        for i in range(3):
            f[i, :i] = self.lengths[:i]
            f[i, i] = self.coms[i]
        self._f = f
        p = np.zeros((3, 3))
        for k in range(3):
            for n in range(3):
                p[k, n] = sum(self.masses[i] * f[i, k] * f[i, n] for i in range(max(k, n), 3))
        self.P = p
        self.Gk = np.array([sum(self.masses[i] * f[i, k] for i in range(k, 3))
                            for k in range(3)])
        #: Suffix sums of the inertias (3,), kg m^2: the rotational inertia seen from joint j.
        self.suffix_inertias = np.cumsum(self.inertias[::-1])[::-1]
        self.reach = float(self.lengths.sum())
        #: _suffix[k, j] = L_k for k >= j: (row of per-link terms) @ _suffix = suffix sums.
        self._suffix = np.tril(np.ones((3, 3))) * self.lengths[:, None]

    # --- kinematics -----------------------------------------------------------------------
    @staticmethod
    def absolute_angles(q: np.ndarray) -> np.ndarray:
        """Absolute link angles phi from the downward vertical."""
        return q @ _CUMULATIVE

    def joint_points(self, q: np.ndarray) -> np.ndarray:
        """Positions (..., 4, 2) of shoulder, elbow, wrist and hand point, m (x, z)."""
        phi = self.absolute_angles(np.asarray(q, dtype=float))
        steps = np.stack((np.sin(phi), -np.cos(phi)), axis=-1) * self.lengths[:, None]
        pts = np.cumsum(steps, axis=-2)
        zero = np.zeros(pts.shape[:-2] + (1, 2))
        return np.concatenate((zero, pts), axis=-2)

    def hand(self, q: np.ndarray) -> np.ndarray:
        """Hand point x(q), (..., 2) m: the distal end of the hand link."""
        phi = self.absolute_angles(np.asarray(q, dtype=float))
        return np.stack(((self.lengths * np.sin(phi)).sum(-1),
                         -(self.lengths * np.cos(phi)).sum(-1)), axis=-1)

    def com_points(self, q: np.ndarray) -> np.ndarray:
        """Centres of mass (..., 3, 2) of the three links, m."""
        phi = self.absolute_angles(np.asarray(q, dtype=float))
        e = np.stack((np.sin(phi), -np.cos(phi)), axis=-1)   # (..., 3 k, 2)
        return np.einsum('ik,...kd->...id', self._f, e)

    def jacobian(self, q: np.ndarray) -> np.ndarray:
        """Hand Jacobian J(q) = dx/dq, (..., 2, 3)."""
        phi = self.absolute_angles(np.asarray(q, dtype=float))
        return np.stack((np.cos(phi) @ self._suffix, np.sin(phi) @ self._suffix), axis=-2)

    # --- dynamics (Eq. 1) -------------------------------------------------------------------
    # Only relative angles enter M and h: cos/sin of phi_k - phi_n are those of q_1, q_2 and
    # q_1 + q_2. The entries are the suffix sums over k >= j, n >= l of P_kn cos(phi_k - phi_n).
    def _mass_entries(self, q: np.ndarray) -> tuple:
        """The six distinct entries m00, m01, m02, m11, m12, m22 of M(q)."""
        p = self.P
        ib = self.suffix_inertias
        c1 = np.cos(q[..., 1])
        q01 = p[0, 1] * c1
        q12 = p[1, 2] * np.cos(q[..., 2])
        q02 = p[0, 2] * np.cos(q[..., 1] + q[..., 2])
        m22 = np.full_like(c1, p[2, 2] + ib[2])
        m12 = q12 + (p[2, 2] + ib[2])
        m11 = 2.0 * q12 + (p[1, 1] + p[2, 2] + ib[1])
        m02 = q02 + m12
        m01 = q01 + q02 + m11
        m00 = 2.0 * (q01 + q02 + q12) + (p[0, 0] + p[1, 1] + p[2, 2] + ib[0])
        return m00, m01, m02, m11, m12, m22

    def mass_matrix(self, q: np.ndarray) -> np.ndarray:
        """Inertia matrix M(q) of Eq. 1, (..., 3, 3), kg m^2."""
        m00, m01, m02, m11, m12, m22 = self._mass_entries(np.asarray(q, dtype=float))
        return np.stack((np.stack((m00, m01, m02), -1),
                         np.stack((m01, m11, m12), -1),
                         np.stack((m02, m12, m22), -1)), -2)

    def coriolis(self, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """Coriolis and centrifugal torque h(qd, q) of Eq. 1, (..., 3), N m."""
        q = np.asarray(q, dtype=float)
        qd = np.asarray(qd, dtype=float)
        p = self.P
        s1 = np.sin(q[..., 1])
        s2 = np.sin(q[..., 2])
        s12 = np.sin(q[..., 1] + q[..., 2])
        w0 = qd[..., 0]
        w1 = w0 + qd[..., 1]
        w2 = w1 + qd[..., 2]
        w0, w1, w2 = w0 * w0, w1 * w1, w2 * w2
        # r_n = sum_k P_nk sin(phi_k - phi_n) phid_k^2; h_j = -sum_{n >= j} r_n.
        r0 = p[0, 1] * s1 * w1 + p[0, 2] * s12 * w2
        r1 = p[1, 2] * s2 * w2 - p[0, 1] * s1 * w0
        r2 = -p[0, 2] * s12 * w0 - p[1, 2] * s2 * w1
        h2 = -r2
        h1 = h2 - r1
        return np.stack((h1 - r0, h1, h2), axis=-1)

    def gravity_torque(self, q: np.ndarray) -> np.ndarray:
        """Gravity torque g(q) of Eq. 1 (= dV/dq), (..., 3), N m."""
        q = np.asarray(q, dtype=float)
        gk = self.gravity * self.Gk
        p0 = q[..., 0]
        p1 = p0 + q[..., 1]
        p2 = p1 + q[..., 2]
        g2 = gk[2] * np.sin(p2)
        g1 = g2 + gk[1] * np.sin(p1)
        return np.stack((g1 + gk[0] * np.sin(p0), g1, g2), axis=-1)

    def potential_energy(self, q: np.ndarray) -> np.ndarray:
        """Gravitational potential energy V(q), J (zero at the shoulder's height)."""
        phi = self.absolute_angles(np.asarray(q, dtype=float))
        return -(self.gravity * self.Gk * np.cos(phi)).sum(-1)

    def kinetic_energy(self, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """Kinetic energy 1/2 qd^T M qd, J."""
        qd = np.asarray(qd, dtype=float)
        return 0.5 * np.einsum('...i,...ij,...j->...', qd, self.mass_matrix(q), qd)

    def forward_dynamics(self, q: np.ndarray, qd: np.ndarray, tau: np.ndarray,
                         gravity: np.ndarray | None = None) -> np.ndarray:
        """Joint accelerations from Eq. 1: M qdd = tau - h - g, with tau every other torque.

        Args:
            q: joint angles (..., 3) rad.
            qd: joint velocities (..., 3) rad/s.
            tau: the sum of the other torques of Eq. 1, T + alpha - beta (..., 3), N m.
            gravity: g(q) if the caller has it already.
        """
        q = np.asarray(q, dtype=float)
        g = self.gravity_torque(q) if gravity is None else gravity
        rhs = tau - self.coriolis(q, qd) - g
        m00, m01, m02, m11, m12, m22 = self._mass_entries(q)
        # Symmetric 3x3 solve by cofactors.
        c00 = m11 * m22 - m12 * m12
        c01 = m12 * m02 - m01 * m22
        c02 = m01 * m12 - m11 * m02
        c11 = m00 * m22 - m02 * m02
        c12 = m02 * m01 - m00 * m12
        c22 = m00 * m11 - m01 * m01
        inv_det = 1.0 / (m00 * c00 + m01 * c01 + m02 * c02)
        b0, b1, b2 = rhs[..., 0], rhs[..., 1], rhs[..., 2]
        return np.stack(((c00 * b0 + c01 * b1 + c02 * b2) * inv_det,
                         (c01 * b0 + c11 * b1 + c12 * b2) * inv_det,
                         (c02 * b0 + c12 * b1 + c22 * b2) * inv_det), axis=-1)
