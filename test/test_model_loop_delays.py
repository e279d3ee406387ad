# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""Loop delays (model/delays.py): the reference, the pipeline and their definition agree."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from neuroarm_ros.model import Arm, load_arm, ModelError
from neuroarm_ros.model.delays import LoopDelays
from neuroarm_ros.model.pipeline import pipeline_delays, simulate_pipeline
from neuroarm_ros.model.reference import simulate

ARM = load_arm()
#: The shipped arm with its loop closed without delays (the paper's joint integration).
ZERO = Arm(ARM.body, dataclasses.replace(ARM.network, afferent_delay=0.0, internal_delay=0.0,
                                         efferent_delay=0.0))
GOAL = np.array([0.45, 0.20])


def _all(traj) -> np.ndarray:
    return np.concatenate((traj.q, traj.qd, traj.a, traj.u, traj.v), axis=-1)


@pytest.mark.parametrize('ticks', [(1, 1, 1), (3, 1, 2), (2, 3, 1), (1, 0, 0)])
def test_pipeline_equals_the_reference_at_its_own_delays(ticks):
    delays = LoopDelays(*ticks)
    pipe = simulate_pipeline(ARM, GOAL, 0.6, delays=delays)
    if not delays.discrete:
        # Internal or efferent 0 in the pipeline is the same tick in hop order, which the
        # jointly integrated reference cannot express: the two differ, but not by much.
        ref = simulate(ARM, GOAL, 0.6, delays=pipeline_delays(delays), solver='numpy')
        assert 1e-9 < np.abs(_all(pipe) - _all(ref)).max()
        assert np.linalg.norm(pipe.hand - ref.hand, axis=-1).max() < 0.02
        return
    ref = simulate(ARM, GOAL, 0.6, delays=delays, solver='numpy')
    np.testing.assert_allclose(_all(pipe), _all(ref), rtol=0, atol=1e-9)
    assert pipe.delays == ref.delays == delays


def test_an_efferent_delay_holds_the_command_of_d_ticks_before():
    # d >= 1 ticks: over the step from t_k to t_k+1 the muscles see y of tick k+1-d, held.
    # With y held, Eq. 6 gives a_k+1 = y + (a_k - y) exp(-dt/tau) up to RK4's error.
    d = 3
    traj = simulate(ARM, GOAL, 0.3, delays=LoopDelays(efferent=d), solver='numpy')
    tau, dt = ARM.muscles.tau, ARM.dt
    for k in range(d, 40):
        y = traj.y[k + 1 - d]
        expected = y + (traj.a[k] - y) * np.exp(-dt / tau)
        np.testing.assert_allclose(traj.a[k + 1], expected, atol=1e-8)
    # Before tick 0 the command is that of the initial state (the arm was held in it).
    np.testing.assert_allclose(traj.a[1], traj.a[0], atol=1e-15)


def test_zero_delays_are_the_paper_s_joint_integration():
    plain = simulate(ZERO, GOAL, 0.5, solver='numpy')
    assert ZERO.delays == LoopDelays()
    zero = simulate(ARM, GOAL, 0.5, solver='numpy', delays=LoopDelays())
    np.testing.assert_array_equal(_all(plain), _all(zero))
    # The shipped delays (config/network.yaml, s) in ticks: afferent 15, internal 5,
    # efferent 10 ms; simulate uses them unless told otherwise.
    assert ARM.delays == LoopDelays.from_seconds(
        ARM.dt, ARM.network.afferent_delay, ARM.network.internal_delay,
        ARM.network.efferent_delay) == LoopDelays(3, 1, 2)
    shipped = simulate(ARM, GOAL, 0.5, solver='numpy', delays=LoopDelays(3, 1, 2))
    np.testing.assert_array_equal(_all(simulate(ARM, GOAL, 0.5, solver='numpy')),
                                  _all(shipped))


def test_a_delay_changes_the_reach():
    plain = simulate(ARM, GOAL, 0.5, solver='numpy', delays=LoopDelays())
    late = simulate(ARM, GOAL, 0.5, solver='numpy', delays=LoopDelays(2, 1, 2))
    assert np.abs(plain.hand - late.hand).max() > 1e-4


@pytest.mark.parametrize('bad, message', [
    ({'afferent': -1}, 'afferent delay must be a whole number of ticks'),
    ({'internal': 1.5}, 'internal delay must be a whole number of ticks'),
    ({'efferent': True}, 'efferent delay must be a whole number of ticks'),
])
def test_delays_refuse_what_is_not_a_tick_count(bad, message):
    with pytest.raises(ModelError, match=message):
        LoopDelays(**bad)


def test_delays_in_seconds():
    d = LoopDelays.from_seconds(0.005, 0.015, 0.005, 0.010)
    assert (d.afferent, d.internal, d.efferent, d.total) == (3, 1, 2, 6)
    assert d.seconds(0.005) == pytest.approx((0.015, 0.005, 0.010))
    assert d.scaled(1.5) == LoopDelays(4, 2, 3)    # round half to even: 4.5 -> 4
    assert d.describe(0.005) == 'afferent 15 ms, internal 5 ms, efferent 10 ms (loop 30 ms)'
    with pytest.raises(ModelError, match='efferent delay must be a multiple of dt = 5 ms'):
        LoopDelays.from_seconds(0.005, efferent=0.007)


def test_ablations_remove_their_part_in_plant_and_networks():
    q = np.array([0.5, 1.0, 0.1])
    flat = ARM.ablated('gravity')
    assert np.abs(flat.skeleton.gravity_torque(q)).max() == 0.0
    assert np.abs(ARM.skeleton.gravity_torque(q)).max() > 1.0
    np.testing.assert_array_equal(flat.passive.alpha(q), ARM.passive.alpha(q))
    loose = ARM.ablated('passive')
    assert np.abs(loose.passive.alpha(q)).max() == 0.0
    np.testing.assert_array_equal(loose.passive.c, ARM.passive.c)
    np.testing.assert_array_equal(loose.muscles.neutral, ARM.muscles.neutral)
    np.testing.assert_array_equal(ARM.ablated('gravity', 'passive').rest_posture(),
                                  ARM.passive.neutral)
    with pytest.raises(ModelError, match="unknown ablation 'muscles'"):
        ARM.ablated('muscles')


def test_the_goal_delta_clock_makes_a_reach_independent_of_the_wait():
    # delta_clock 'goal': delta's t starts with each goal, so the same state and goal give
    # the same reach whatever the movement sequence's elapsed time.
    arm = Arm(ARM.body, dataclasses.replace(ARM.network, delta_clock='goal'))
    a = simulate(arm, GOAL, 0.5, solver='numpy', elapsed=0.0)
    b = simulate(arm, GOAL, 0.5, solver='numpy', elapsed=7.0)
    np.testing.assert_array_equal(_all(a), _all(b))
    seq = Arm(ARM.body, dataclasses.replace(ARM.network, delta_clock='sequence'))
    c = simulate(seq, GOAL, 0.5, solver='numpy', elapsed=7.0)
    assert np.abs(_all(a) - _all(c)).max() > 1e-3
