# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""An outage of the motoneuron network mid-reach, with and without the goal applied anew.

Run from the repository root: ``.venv/bin/python docs/science/outages.py`` (docs/MODEL.md
"Outages"). The one-tick-per-hop pipeline (model/pipeline.py, what the node graph computes)
runs a reach from rest; at 0.7 s the motoneurons stop: the plant holds the last command for
50 ms (its command_timeout), then y = 0 for GAP s; then a new motoneuron network starts at
v = 0. Printed: the hand's distance from the goal after 10 s, as the node graph behaved before
(the goal kept) and as the posture_network node does now (the goal applied anew when the
commands return: kappa(t) restarts, the delta clock goes on, w and the origin taken anew).
The arm is fit round 4's (config/variants/*_round4.yaml), whose evidence this is.
"""

from __future__ import annotations

import numpy as np

from neuroarm_ros.model import load_arm
from neuroarm_ros.model.backend import steps_for
from neuroarm_ros.model.config import config_dir
from neuroarm_ros.model.goal_epoch import GoalEpoch
from neuroarm_ros.model.pipeline import pipeline_tick, PipelineState

ARM = load_arm(config_dir() / 'variants' / 'body_round4.yaml',
               config_dir() / 'variants' / 'network_round4.yaml')
STEPS = steps_for(ARM)     # the single-sample steps, with the nodes' default backend
HOLD = 0.05          # s: the plant's command_timeout


def outage(goal, gap: float, anew: bool, kill: float = 0.7, total: float = 10.0) -> float:
    """Distance (m) of the hand from ``goal`` after ``total`` s with an outage of ``gap`` s."""
    goal = np.asarray(goal, dtype=float)
    rest = ARM.rest_state()
    s = PipelineState(rest, rest.q.copy(), np.zeros(8), np.zeros(8))
    dt = ARM.dt
    k_kill, k_back = int(kill / dt), int((kill + HOLD + gap) / dt)
    w, origin = ARM.weight(goal, ARM.skeleton.hand(rest.q)), ARM.posture_origin(s.u)
    k_set, elapsed = 0, 0.0
    for k in range(int(total / dt)):
        if k_kill <= k < k_back:             # no motoneurons: the posture network goes on
            out = STEPS.plant_outputs(s.plant)
            t_fb = ARM.feedback_torque(out.T, s.y)
            s.u = STEPS.posture_step(s.u, s.plant.q, out.hand, t_fb, goal, (k - k_set) * dt, w,
                                     origin=origin, elapsed=elapsed)
            if k >= k_kill + int(HOLD / dt):
                s.y = np.zeros(8)
            s.plant = STEPS.plant_step(s.plant, s.y)
            continue
        if k == k_back:
            s.v = np.zeros(8)                # a new motoneuron network
            if anew:
                k_set, elapsed = k, k * dt
                w = ARM.weight(goal, STEPS.plant_outputs(s.plant).hand)
                origin = ARM.posture_origin(s.u)
        pipeline_tick(ARM, STEPS, s, GoalEpoch(goal, w, origin, k_set * dt, elapsed))
    return float(np.linalg.norm(ARM.skeleton.hand(s.plant.q) - goal))


def main() -> None:
    """Print one line a goal and outage length."""
    for goal in ((0.45, 0.20), (0.55, 0.0), (0.35, 0.30)):
        for gap in (0.3, 0.38, 0.42, 0.5, 1.0, 3.0):
            print(f'goal {goal}, y = 0 for {gap} s: goal kept '
                  f'{outage(goal, gap, False) * 100:.2f} cm, applied anew '
                  f'{outage(goal, gap, True) * 100:.2f} cm')


if __name__ == '__main__':
    main()
