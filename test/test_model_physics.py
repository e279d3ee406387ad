# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The body: skeleton dynamics (Eq. 1), passive joints (Eq. 2-3), muscles (Eq. 4-6)."""

from __future__ import annotations

import numpy as np
import pytest

from neuroarm_ros.model import load_arm, PlantState
from neuroarm_ros.model.integrate import rk4_step
from neuroarm_ros.model.muscles import force_length, force_velocity

__all__: list[str] = []

ARM = load_arm()
RNG = np.random.default_rng(7)
POSTURES = [RNG.uniform(ARM.soft_range[:, 0], ARM.soft_range[:, 1]) for _ in range(6)]
VELOCITIES = [RNG.normal(0.0, 2.0, 3) for _ in range(6)]
EPS = 1e-6


def numeric_gradient(f, x: np.ndarray) -> np.ndarray:
    """Central differences of f at x along each coordinate (last axis of the result)."""
    cols = []
    for j in range(len(x)):
        dx = np.zeros_like(x)
        dx[j] = EPS
        cols.append((np.asarray(f(x + dx)) - np.asarray(f(x - dx))) / (2 * EPS))
    return np.stack(cols, axis=-1)


@pytest.mark.parametrize('q', POSTURES)
def test_mass_matrix_symmetric_positive_definite(q):
    m = ARM.skeleton.mass_matrix(q)
    np.testing.assert_allclose(m, m.T, atol=1e-14)
    assert np.linalg.eigvalsh(m).min() > 1e-4


@pytest.mark.parametrize('q', POSTURES)
def test_mass_matrix_matches_segment_sum(q):
    # M = sum_i m_i Jc_i^T Jc_i + I_i Jw_i^T Jw_i, Jc_i by finite differences of the CoM.
    sk = ARM.skeleton
    m = np.zeros((3, 3))
    for i in range(3):
        jc = numeric_gradient(lambda x: sk.com_points(x)[i], q)
        jw = np.array([1.0 if j <= i else 0.0 for j in range(3)])
        m += sk.masses[i] * jc.T @ jc + sk.inertias[i] * np.outer(jw, jw)
    np.testing.assert_allclose(sk.mass_matrix(q), m, rtol=1e-7, atol=1e-9)


@pytest.mark.parametrize('q, qd', list(zip(POSTURES, VELOCITIES)))
def test_coriolis_from_kinetic_energy(q, qd):
    # Lagrange: h = dM/dt qd - 1/2 d(qd^T M qd)/dq.
    sk = ARM.skeleton
    dm = numeric_gradient(sk.mass_matrix, q)             # (3, 3, 3): dM/dq_k on the last axis
    mdot = dm @ qd
    dke = numeric_gradient(lambda x: sk.kinetic_energy(x, qd), q)
    np.testing.assert_allclose(sk.coriolis(q, qd), mdot @ qd - dke, rtol=1e-6, atol=1e-8)


@pytest.mark.parametrize('q', POSTURES)
def test_gravity_torque_is_gradient_of_potential(q):
    sk = ARM.skeleton
    np.testing.assert_allclose(sk.gravity_torque(q), numeric_gradient(sk.potential_energy, q),
                               rtol=1e-7, atol=1e-9)


@pytest.mark.parametrize('q', POSTURES)
def test_jacobian_is_derivative_of_hand(q):
    sk = ARM.skeleton
    np.testing.assert_allclose(sk.jacobian(q), numeric_gradient(sk.hand, q), atol=1e-9)


def test_hand_point_is_end_of_chain():
    sk = ARM.skeleton
    q = POSTURES[0]
    pts = sk.joint_points(q)
    np.testing.assert_allclose(pts[-1], sk.hand(q), atol=1e-15)
    np.testing.assert_allclose(np.linalg.norm(np.diff(pts, axis=0), axis=1), sk.lengths)
    # Straight arm hanging down: hand at -reach on z.
    np.testing.assert_allclose(sk.hand(np.zeros(3)), [0.0, -sk.reach], atol=1e-15)
    # Forward positive: shoulder at +90 deg puts the straight arm along +x.
    np.testing.assert_allclose(sk.hand([np.pi / 2, 0, 0]), [sk.reach, 0.0], atol=1e-12)


def test_batched_calls_equal_single_calls():
    sk = ARM.skeleton
    q = np.array(POSTURES)
    qd = np.array(VELOCITIES)
    for i in range(len(q)):
        np.testing.assert_allclose(sk.mass_matrix(q)[i], sk.mass_matrix(q[i]), atol=1e-14)
        np.testing.assert_allclose(sk.coriolis(q, qd)[i], sk.coriolis(q[i], qd[i]), atol=1e-13)
        np.testing.assert_allclose(sk.jacobian(q)[i], sk.jacobian(q[i]), atol=1e-14)


def test_rk4_conserves_energy_without_muscles_and_passive_joints():
    # Muscles silent, alpha = beta = 0: a triple pendulum. Energy measured from its minimum.
    sk = ARM.skeleton
    x = np.array([1.0, 0.5, 0.3, 2.0, -1.0, 1.5])

    def f(_t, s):
        return np.concatenate((s[3:], sk.forward_dynamics(s[:3], s[3:], np.zeros(3))))

    def energy(s):
        return sk.kinetic_energy(s[:3], s[3:]) + sk.potential_energy(s[:3])

    floor = -sk.gravity * sk.Gk.sum()
    e0 = energy(x) - floor
    worst = 0.0
    for _ in range(int(2.0 / ARM.dt)):
        x = rk4_step(f, 0.0, x, ARM.dt)
        worst = max(worst, abs(energy(x) - floor - e0))
    assert worst / e0 < 1e-6


def test_neutral_posture_zeroes_elastic_torque():
    np.testing.assert_allclose(ARM.passive.alpha(ARM.passive.neutral), 0.0, atol=1e-12)
    # The neutral posture lies inside each joint's soft range.
    assert np.all(ARM.passive.neutral > ARM.soft_range[:, 0])
    assert np.all(ARM.passive.neutral < ARM.soft_range[:, 1])


def test_passive_torque_restores_toward_range_and_damps():
    lo, hi = ARM.soft_range[:, 0], ARM.soft_range[:, 1]
    assert np.all(ARM.passive.alpha(lo - 0.2) > 1.0)      # pushes up below the range
    assert np.all(ARM.passive.alpha(hi + 0.2) < -1.0)     # pushes down above it
    # Eq. 3 with c of config/body.yaml (Table 1's, shoulder and elbow refitted: fit round 5,
    # MODEL.md).
    np.testing.assert_allclose(ARM.passive.beta(np.ones(3)), [4.76, 4.04, 0.5])
    np.testing.assert_allclose(ARM.passive.beta(np.array([-2.0, 0.0, 3.0])), [-9.52, 0.0, 1.5])


def test_elastic_energy_is_integral_of_minus_alpha():
    q = POSTURES[1]
    np.testing.assert_allclose(numeric_gradient(ARM.passive.elastic_energy, q),
                               -ARM.passive.alpha(q), rtol=1e-7)
    assert ARM.passive.elastic_energy(ARM.passive.neutral) == pytest.approx(0.0, abs=1e-12)


def test_rest_posture_is_a_stable_equilibrium():
    q = ARM.rest_posture()
    np.testing.assert_allclose(ARM.skeleton.gravity_torque(q) - ARM.passive.alpha(q), 0.0,
                               atol=1e-10)
    s = ARM.rest_state()
    kicked = PlantState(s.q + 0.05, s.qd, s.a)
    for _ in range(int(3.0 / ARM.dt)):
        kicked = ARM.plant_step(kicked, np.zeros(8))
    np.testing.assert_allclose(kicked.q, q, atol=2e-3)


@pytest.mark.parametrize('m', range(8))
def test_muscle_torque_acts_on_crossed_joints_only(m):
    g = ARM.muscles.G[m]
    forces = np.zeros(8)
    forces[m] = 100.0
    torque = ARM.muscles.torque(forces)
    crossed = g != 0
    np.testing.assert_array_equal(torque[~crossed], 0.0)
    # A flexor (G < 0: shortens when the joint flexes) flexes every joint it crosses.
    np.testing.assert_array_equal(np.sign(torque[crossed]), -np.sign(g[crossed]))


def test_every_joint_has_a_flexor_and_an_extensor_and_two_biarticulars():
    g = ARM.muscles.G
    assert np.all((g < 0).any(axis=0)) and np.all((g > 0).any(axis=0))
    assert int(((g != 0).sum(axis=1) == 2).sum()) == 2


def test_muscle_length_and_velocity_consistent_with_moment_arms():
    q, qd = POSTURES[2], VELOCITIES[2]
    np.testing.assert_allclose(numeric_gradient(ARM.muscles.lengths, q), ARM.muscles.G,
                               atol=1e-9)
    np.testing.assert_allclose(ARM.muscles.velocities(qd), ARM.muscles.G @ qd)
    # Optimal length at the neutral posture.
    np.testing.assert_allclose(ARM.muscles.lengths(ARM.passive.neutral),
                               ARM.muscles.optimal_length)


def test_muscle_model_curves():
    assert force_length(np.array(1.0)) == pytest.approx(1.0, abs=0.01)
    assert force_length(np.array(0.3)) == 0.0                    # clipped: no pushing
    assert force_velocity(np.array(0.0)) == 1.0
    assert force_velocity(np.array(-1.0)) < 0.01                  # fast shortening
    assert force_velocity(np.array(1.0)) > 1.99                   # eccentric
    # Over the soft joint ranges every muscle stays on k(xi)'s working part, except that the
    # shoulder extensors, short at the end of the 2.1 rad shoulder range, fall to the k = 0
    # floor there (docs/MODEL.md Muscles).
    lo, hi = ARM.soft_range[:, 0], ARM.soft_range[:, 1]
    grid = np.stack(np.meshgrid(*[np.linspace(a, b, 9) for a, b in zip(lo, hi)]),
                    -1).reshape(-1, 3)
    xi = ARM.muscles.lengths(grid) / ARM.muscles.optimal_length
    assert xi.min() > 0.55 and xi.max() < 1.5
    others = [i for i, n in enumerate(ARM.muscle_names)
              if n not in ('shoulder_extensor', 'triceps_long')]
    assert force_length(xi[:, others]).min() > 0.1
    inner = np.stack(np.meshgrid(*[np.linspace(a + 0.2, b - 0.2, 9) for a, b in zip(lo, hi)]),
                     -1).reshape(-1, 3)
    assert force_length(ARM.muscles.lengths(inner) / ARM.muscles.optimal_length).min() > 0.1


def test_activation_dynamics_first_order_lag():
    a = np.zeros(8)
    y = np.full(8, 0.8)
    np.testing.assert_allclose(ARM.muscles.activation_rate(a, y), 0.8 / 0.07)
    s = PlantState(ARM.rest_posture(), np.zeros(3), a)
    for _ in range(int(0.07 / ARM.dt)):
        s = ARM.plant_step(s, y)
    np.testing.assert_allclose(s.a, 0.8 * (1 - np.exp(-1)), rtol=1e-4)


def test_plant_ok_flags_divergence():
    s = ARM.rest_state()
    assert ARM.plant_ok(s)
    assert not ARM.plant_ok(PlantState(s.q, np.array([np.nan, 0, 0]), s.a))
    assert not ARM.plant_ok(PlantState(s.q, np.array([1e4, 0, 0]), s.a))


@pytest.mark.parametrize('margin', [0.0, 0.1])
def test_workspace_raster_holds_the_hand_of_every_grid_posture(margin):
    mask, cell, origin = ARM._raster(margin)
    axes = [np.linspace(lo + margin, hi - margin, 64) for lo, hi in ARM.soft_range]
    grid = np.stack(np.meshgrid(*axes, indexing='ij'), axis=-1).reshape(-1, 3)
    idx = np.floor((ARM.skeleton.hand(grid) - origin) / cell).astype(int)
    expected = np.zeros_like(mask)
    expected[idx[:, 0], idx[:, 1]] = True
    np.testing.assert_array_equal(mask, expected)
    assert ARM.reachable(ARM.skeleton.hand(grid[12345])) and not ARM.reachable((0.0, 0.0))
