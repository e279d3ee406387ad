# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""A held posture (reference.held_state) is an equilibrium of the free model."""

from __future__ import annotations

import numpy as np
import pytest

from neuroarm_ros.model import load_arm
from neuroarm_ros.model.delays import LoopDelays
from neuroarm_ros.model.reference import simulate

ARM = load_arm()


@pytest.mark.parametrize('q', [(0.8, 1.3, 0.2), (1.2, 1.0, 0.0), (0.3, 1.5, -0.3)])
@pytest.mark.parametrize('delays', [LoopDelays(), ARM.delays], ids=['zero', 'shipped'])
def test_a_goal_at_the_hand_of_a_held_posture_leaves_the_arm_still(q, delays):
    # Measured before the free second of the hold: 5.5 cm/s in the first 50 ms.
    q = np.array(q)
    traj = simulate(ARM, ARM.skeleton.hand(q), 0.5, start=q, solver='numpy', delays=delays)
    speed = np.linalg.norm(np.diff(traj.hand, axis=0), axis=-1) / ARM.dt
    assert speed[:10].max() < 0.005
    assert np.linalg.norm(traj.hand - traj.hand[0], axis=-1).max() < 0.002
    assert np.abs(traj.q[0] - q).max() < 0.05        # the hold's free second moves it little
