# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The 'predicted' feedback: the measured torque plus the motoneurons' efference copy.

docs/MODEL.md "The efference copy": over the RK4 step whose afferent signals are of tick
j = k+1-d_aff the motoneurons compare N with T_j + C(y(v)) - C(y_{j-d_eff}), C(y) =
-G^T Fbar y; the posture network keeps T_j. With every delay 0 that is the measured
feedback exactly. The numpy reference, the compiled kernel and the pipeline compute it
alike.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from neuroarm_ros.model import Arm, load_arm, ModelError
from neuroarm_ros.model.config import load_network
from neuroarm_ros.model.delays import LoopDelays
from neuroarm_ros.model.pipeline import simulate_pipeline
from neuroarm_ros.model.reference import simulate, simulate_batch

__all__: list[str] = []

ARM = load_arm()
PREDICTED = Arm(ARM.body, dataclasses.replace(ARM.network, feedback='predicted'))
GOAL = (0.45, 0.20)
#: (afferent, internal, efferent) ticks: each path alone, mixed zero and non-zero, all.
TRIPLES = [(1, 0, 0), (0, 0, 2), (0, 1, 2), (2, 0, 3), (3, 1, 0), (3, 1, 2), (4, 2, 3)]


def _states(traj) -> np.ndarray:
    return np.concatenate((traj.q, traj.qd, traj.a, traj.u, traj.v), axis=-1)


def test_config_accepts_predicted(tmp_path):
    text = open(load_network().path).read()
    path = tmp_path / 'network.yaml'
    path.write_text(text.replace('torque: {value: measured', 'torque: {value: predicted'))
    assert load_network(path).feedback == 'predicted'
    assert load_network().feedback == 'measured'          # the shipped default stays


def test_the_copy_of_the_command_then_cancels_the_copy_now():
    # T_fb + C(y(v)) - C(y_then): with y_then = y(v) it is T_fb itself, bit for bit.
    rng = np.random.default_rng(3)
    v = rng.normal(0.2, 0.6, 8)
    t_fb = rng.normal(0.0, 5.0, 3)
    y = PREDICTED.motor_command(v)
    copy = PREDICTED.muscles.commanded_torque(y)
    np.testing.assert_array_equal(PREDICTED.motoneuron_feedback(t_fb, copy, v), t_fb)
    other = PREDICTED.motoneuron_feedback(t_fb, np.zeros(3), v)
    np.testing.assert_allclose(other, t_fb + copy, rtol=1e-14)
    # The measured reading ignores the copy.
    assert ARM.motoneuron_feedback(t_fb, np.zeros(3), v) is t_fb


def test_the_motoneuron_step_needs_the_command_then():
    with pytest.raises(ModelError, match="'predicted' feedback needs y_then"):
        PREDICTED.motoneuron_step(np.zeros(8), np.zeros(3), np.zeros(3))


@pytest.mark.parametrize('solver', ['numpy', 'compiled'])
def test_zero_delays_predicted_is_measured_exactly(solver):
    plain = simulate(ARM, GOAL, 1.0, solver=solver, delays=LoopDelays())
    pred = simulate(PREDICTED, GOAL, 1.0, solver=solver, delays=LoopDelays())
    np.testing.assert_array_equal(_states(pred), _states(plain))


@pytest.mark.parametrize('triple', TRIPLES, ids=str)
def test_compiled_equals_numpy_with_delays(triple):
    delays = LoopDelays(*triple)
    fast = simulate(PREDICTED, GOAL, 1.0, solver='compiled', delays=delays)
    slow = simulate(PREDICTED, GOAL, 1.0, solver='numpy', delays=delays)
    assert np.all(np.isfinite(_states(slow)))
    assert np.max(np.abs(_states(fast) - _states(slow))) < 1e-9
    measured = simulate(ARM, GOAL, 1.0, solver='compiled', delays=delays)
    assert np.max(np.abs(_states(fast) - _states(measured))) > 1e-3    # the copy acts


def test_batch_equals_numpy_with_delays():
    # 34 reaches: one block of compiled.LANES lanes, then two one-lane blocks (or a padded
    # block), from a held posture, so the history and the copy both matter.
    goals = np.array([[0.30 + 0.35 * (i % 6) / 5, -0.25 + 0.6 * (i // 6) / 5]
                      for i in range(34)])
    start = np.array([0.6, 1.4, 0.2])
    delays = LoopDelays(3, 1, 2)
    fast = simulate_batch(PREDICTED, goals, 0.4, start=start, stride=4, solver='compiled',
                          delays=delays)
    slow = simulate_batch(PREDICTED, goals, 0.4, start=start, stride=4, solver='numpy',
                          delays=delays)
    assert np.max(np.abs(_states(fast) - _states(slow))) < 1e-9


@pytest.mark.parametrize('triple', [(1, 1, 1), (3, 1, 2), (2, 3, 1), (4, 2, 3)], ids=str)
def test_pipeline_equals_the_reference(triple):
    delays = LoopDelays(*triple)
    pipe = simulate_pipeline(PREDICTED, GOAL, 0.6, delays=delays)
    ref = simulate(PREDICTED, GOAL, 0.6, delays=delays, solver='numpy')
    np.testing.assert_allclose(_states(pipe), _states(ref), rtol=0, atol=1e-9)
