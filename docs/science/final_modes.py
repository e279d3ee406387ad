# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The least damped slow mode of the whole model at a goal (docs/MODEL.md "Joint viscosity").

Run from the repository root: ``.venv/bin/python docs/science/final_modes.py``. For a goal,
the reach from rest runs for 6 s to its end state x*; the 25 x 25 Jacobian of the coupled
rate (reference.coupled_rate, central differences) at x* with delta and kappa at their late
values gives the linear modes of the final approach. Printed: the slow oscillatory mode
(|lambda| < 20 rad/s) -- its natural frequency |lambda| and damping ratio zeta = -Re/|lambda|
-- and the overshoot of a second-order step with that zeta, exp(-pi zeta / sqrt(1 - zeta^2)).
The base is fit round 4 (config/*_round4.yaml, printed 'shipped'), whose evidence this is.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import round4_search

from neuroarm_ros.model import Arm, load_arm
from neuroarm_ros.model.config import config_dir
from neuroarm_ros.model.reference import coupled_rate, final_state, simulate

BASE = load_arm(config_dir() / 'body_round4.yaml', config_dir() / 'network_round4.yaml')
GOALS = [(0.46, -0.257), (0.55, 0.0), (0.45, 0.25), (0.35, 0.30), (0.554, 0.385)]


def slow_mode(arm: Arm, goal, t_late: float = 3.0) -> tuple[float, float] | None:
    """(natural frequency rad/s, damping ratio) of the slow oscillatory mode at the goal."""
    goal = np.asarray(goal, dtype=float)
    traj = simulate(arm, goal, 6.0)
    x = final_state(traj)
    w = arm.weight(goal, traj.hand[0])
    origin = arm.posture.origin(traj.u[0])
    jac = np.empty((25, 25))
    for i in range(25):
        e = np.zeros(25)
        e[i] = 1e-6
        jac[:, i] = (coupled_rate(arm, x + e, goal, t_late, w, origin)
                     - coupled_rate(arm, x - e, goal, t_late, w, origin)) / 2e-6
    ev = np.linalg.eigvals(jac)
    slow = ev[(np.abs(ev.imag) > 1e-6) & (np.abs(ev) < 20.0)]
    if not len(slow):
        return None
    lam = slow[np.argmin(-slow.real / np.abs(slow))]
    return float(np.abs(lam)), float(-lam.real / np.abs(lam))


def describe(mode) -> str:
    """One cell: 'omega rad/s, zeta, overshoot %' (or: no slow oscillatory mode)."""
    if mode is None:
        return 'no slow oscillatory mode'
    omega, zeta = mode
    over = np.exp(-np.pi * zeta / np.sqrt(1.0 - zeta ** 2)) * 100
    return f'{omega:.2f} rad/s, zeta {zeta:.3f}, step overshoot {over:.1f} %'


def main() -> None:
    """Print the slow mode at each goal: round 3 (Table 1's c) and its variants, shipped."""
    before = round4_search.round3_arm()
    for goal in GOALS:
        print(f'round 3, goal {goal}: {describe(slow_mode(before, goal))}')
    for change in ({'w_up': 3.0}, {'w_up': 4.0}, {'w_up': 5.0}, {'w_up': 10.0},
                   {'lam': 18.0}, {'lam': 300.0}, {'kappa_prime': 5.0}, {'mu': 0.01},
                   {'mu_prime': 0.04}, {'kappa_max': 16000.0}):
        arm = Arm(before.body, dataclasses.replace(before.network, **change))
        print(f'round 3, goal (0.46, -0.257), {change}: {describe(slow_mode(arm, GOALS[0]))}')
    for goal in GOALS:
        print(f'shipped (c 2.58, 2.58, 0.5), goal {goal}: {describe(slow_mode(BASE, goal))}')


if __name__ == '__main__':
    main()
