# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""Measure the delta term's origin (docs/MODEL.md "The delta term"): literal vs relative.

Usage: .venv/bin/python docs/delta_origin.py
"""

from __future__ import annotations

import numpy as np

from neuroarm_ros.model import load_arm
from neuroarm_ros.model.reference import _integrate, final_state, held_state, Q, simulate, U

ARM = load_arm()


def hand_drift(q, literal: bool) -> float:
    """Largest distance (m) of the hand from its start: goal at the hand of held posture q."""
    x = held_state(ARM, q)
    goal = ARM.skeleton.hand(q)
    origin = None if literal else ARM.posture.origin(x[U])
    rec = _integrate(ARM, x, goal, ARM.weight(goal, goal), 800, 1, 'auto', origin=origin)
    return float(np.linalg.norm(ARM.skeleton.hand(rec[:, Q]) - goal, axis=-1).max())


def main() -> None:
    """Print the held-posture table of MODEL.md."""
    print('origin at rest (N m):', ARM.posture.origin(ARM.rest_posture()))
    for q in ([0.8, 1.3, 0.2], [1.2, 1.0, 0.0], [0.3, 1.5, -0.3], [1.6, 1.2, 0.3]):
        q = np.array(q)
        print(f'q = {q}: literal {hand_drift(q, True) * 100:.1f} cm, '
              f'relative {hand_drift(q, False) * 100:.2f} cm')
    fwd = final_state(simulate(ARM, (0.55, 0.0), 4.0))
    print("origin at the forward reach's end (N m):", ARM.posture.origin(fwd[U]).round(2))


if __name__ == '__main__':
    main()
