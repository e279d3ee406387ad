# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The two networks descend their pseudo-potentials: I_u (Eq. 9-10) and I_v (Eq. 12-13)."""

from __future__ import annotations

import numpy as np
import pytest

from neuroarm_ros.model import load_arm
from neuroarm_ros.model.integrate import rk4_step
from neuroarm_ros.model.motoneuron import motor_command

__all__: list[str] = []

ARM = load_arm()
#: A mid-workspace posture (hand about 0.5 m in front, below the shoulder) and goals 8 cm
#: away from its hand, where J(u)(u - q) = x0 - x, linearised at u, describes the reach.
POSTURE = np.array([0.9, 1.2, 0.1])
GOALS = [ARM.skeleton.hand(POSTURE) + 0.08 * np.array([np.cos(a), np.sin(a)])
         for a in (0.0, 2.0, 4.0)]


def _trace_iu(goal, delta, kappa, dt=0.005, steps=None, offset=(0.0, 0.0, 0.0)):
    p = ARM.posture
    if steps is None:      # the same stretch of Eq. 10's path whatever mu: mu t = 0.1 s
        steps = int(round(0.1 / (p.p.mu * dt)))
    q = POSTURE
    hand = ARM.skeleton.hand(q)
    u = q + np.array(offset)
    values = [p.potential(u, q, hand, goal, delta, kappa)]
    for _ in range(steps):
        u = rk4_step(lambda _t, x: p.rate_eq10(x, q, hand, goal, delta, kappa), 0.0, u, dt)
        values.append(p.potential(u, q, hand, goal, delta, kappa))
    return np.array(values), u


@pytest.mark.parametrize('goal', GOALS)
def test_iu_descends_along_eq10_delta_term(goal):
    # The delta term of Eq. 10 is the exact gradient of Eq. 9's energy: strict descent.
    values, _ = _trace_iu(goal, delta=500.0, kappa=0.0, offset=(0.5, 0.3, -0.2))
    assert np.diff(values).max() <= 1e-9
    assert values[-1] < values[0]


@pytest.mark.parametrize('goal', GOALS)
@pytest.mark.parametrize('delta, kappa', [(500.0, 800.0), (5.0, 800.0), (0.0, 800.0)])
def test_iu_does_not_increase_along_eq10(goal, delta, kappa):
    # Eq. 10 writes the kappa gradient as J(u)^T r, leaving out the dJ/du (u - q) part of the
    # exact gradient of Eq. 9. Pinned: I_u falls, and the rises this allows add up to at most
    # 1 % of the fall (measured up to 0.8 %: a slow drift along the constraint manifold).
    values, _ = _trace_iu(goal, delta, kappa)
    steps = np.diff(values)
    fall = values[0] - values.min()
    assert fall > 0
    assert steps[steps > 0].sum() <= 0.01 * fall


def test_iu_kappa_term_reduces_the_constraint_residual():
    goal = GOALS[0]
    q = POSTURE
    hand = ARM.skeleton.hand(q)
    r0 = np.linalg.norm(ARM.posture.constraint(q, q, hand, goal))
    _, u = _trace_iu(goal, delta=0.0, kappa=800.0)
    r = np.linalg.norm(ARM.posture.constraint(u, q, hand, goal))
    assert r0 == pytest.approx(0.08)
    assert r < 0.25 * r0


def _achievable_command(seed):
    rng = np.random.default_rng(seed)
    return rng.uniform(0.05, 0.5, 8), rng.normal(0.0, 0.5, 8)


def _trace_iv(n, v, steps=4000, dt=0.0005):
    mn, mus = ARM.motoneuron, ARM.muscles

    def torque(x):
        return mus.commanded_torque(motor_command(x))
    values = [mn.potential(v, n, torque(v))]
    for _ in range(steps):
        v = rk4_step(lambda _t, x: mn.rate(x, n, torque(x)), 0.0, v, dt)
        values.append(mn.potential(v, n, torque(v)))
    return np.array(values), v


@pytest.mark.parametrize('seed', range(10))
def test_iv_descends_along_eq13_for_achievable_torques(seed):
    # Eq. 13 drops y'(v) from the gradient of Eq. 12 (and y is clipped at 0), so it is not an
    # exact gradient flow. With N inside what the muscles can produce, I_v still falls: the
    # rises the dropped factor allows add up to at most 1 % of the fall (measured: 0 in 9 of
    # 10 seeds, 0.1 % in one).
    y_star, v0 = _achievable_command(seed)
    n = ARM.muscles.commanded_torque(y_star)
    values, _ = _trace_iv(n, v0)
    steps = np.diff(values)
    fall = values[0] - values[-1]
    assert fall > 0
    assert steps[steps > 0].sum() <= 0.01 * fall


def test_iv_grows_when_the_torque_is_out_of_reach():
    # The other side of the dropped y': with N beyond the muscles' strength, y saturates,
    # y' -> 0, and Eq. 13 keeps driving v up, so xi v^T v and with it I_v rise without bound.
    n = ARM.muscles.commanded_torque(np.ones(8)) * 0.0
    n[0] = 2.0 * ARM.muscles.GtFbar[0].clip(min=0).sum()       # twice the flexors' maximum
    values, v = _trace_iv(n, np.zeros(8), steps=4000)
    assert values[-1] > values.min() + 1.0
    assert motor_command(v).max() > 0.99


def test_iv_gradient_matches_eq13_when_y_prime_is_one():
    # Eq. 13 is -mu' (dI_v/dv) with y'(v) replaced by 1: check against finite differences of
    # the potential whose torque is linear in v.
    mn, mus = ARM.motoneuron, ARM.muscles
    rng = np.random.default_rng(0)
    v = rng.uniform(0.1, 0.5, 8)
    n = rng.normal(0.0, 5.0, 3)

    def potential(x):
        return mn.potential(x, n, mus.commanded_torque(x))
    grad = np.array([(potential(v + e) - potential(v - e)) / 2e-7 for e in np.eye(8) * 1e-7])
    np.testing.assert_allclose(mn.rate(v, n, mus.commanded_torque(v)),
                               -ARM.network.mu_prime * grad, rtol=1e-5, atol=1e-6)


def test_motor_command_range_and_shape():
    v = np.linspace(-5, 5, 101)
    y = motor_command(v)
    assert y.min() == 0.0 and y.max() < 1.0
    assert np.all(np.diff(y) >= 0)
    np.testing.assert_array_equal(y[v <= 0], 0.0)
    assert motor_command(np.array(1.0)) == pytest.approx(2 / (1 + np.exp(-3)) - 1)


def test_torque_command_eq11():
    q = ARM.rest_posture()
    u = q + np.array([0.1, -0.2, 0.05])
    n = ARM.torque_command(u, q, 10.0)
    expect = 10.0 * (u - q) - ARM.passive.alpha(q) + ARM.skeleton.gravity_torque(q)
    np.testing.assert_allclose(n, expect)


def test_schedules_and_weight():
    p = ARM.posture
    net = ARM.network
    assert p.delta(0.0) == pytest.approx(net.delta)
    assert p.delta(1.0) == pytest.approx(net.delta * 2.0 ** net.delta_exponent)
    assert p.kappa(3.0) == pytest.approx(min(net.kappa * 4.0 ** net.kappa_exponent,
                                             net.kappa_max))
    hand = np.array([0.5, 0.0])
    assert ARM.weight(np.array([0.4, 0.2]), hand) == net.w_up
    assert ARM.weight(np.array([0.4, -0.2]), hand) == net.w_down


def test_network_rest_is_an_equilibrium():
    # At rest with the goal at the hand, u = q and v = 0 do not move.
    q = ARM.rest_posture()
    hand = ARM.skeleton.hand(q)
    t_fb = np.zeros(3)
    du = ARM.posture.rate(q, q, hand, t_fb, hand, 0.0, 10.0)
    dv = ARM.motoneuron.rate(np.zeros(8), ARM.torque_command(q, q, 10.0), t_fb)
    np.testing.assert_allclose(du, 0.0, atol=1e-9)
    np.testing.assert_allclose(dv, 0.0, atol=1e-9)
