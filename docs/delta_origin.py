# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""Measure the delta term's origin (docs/MODEL.md "The delta term"): literal vs relative.

Usage: .venv/bin/python docs/delta_origin.py (from the repository root: it uses the criteria
of test/test_model_behaviour.py for the chained reaches).
"""

from __future__ import annotations

from pathlib import Path
import sys

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / 'test'))

from neuroarm_ros.cli.bench import random_goals  # noqa: E402
from neuroarm_ros.model import load_arm  # noqa: E402
from neuroarm_ros.model.reference import (  # noqa: E402
    _integrate, final_state, held_state, Q, simulate, U)
import test_model_behaviour as behaviour  # noqa: E402

ARM = load_arm()


def hand_drift(q, literal: bool) -> float:
    """Largest distance (m) of the hand from its start: goal at the hand of held posture q."""
    x = held_state(ARM, q)
    goal = ARM.skeleton.hand(q)
    origin = None if literal else ARM.posture.origin(x[U])
    rec = _integrate(ARM, x, goal, ARM.weight(goal, goal), 800, 1, 'auto', origin=origin)
    return float(np.linalg.norm(ARM.skeleton.hand(rec[:, Q]) - goal, axis=-1).max())


def chained(literal: bool) -> tuple[float, dict[str, int]]:
    """20 random goals (seed 1) each set at the forward reach's end: drop (m), misses."""
    start = final_state(simulate(ARM, (0.55, 0.0), 3.0))
    goals = random_goals(ARM, 20, seed=1)
    x = np.broadcast_to(start, (len(goals), 25)).copy()
    hand0 = ARM.skeleton.hand(start[Q])
    origin = None if literal else ARM.posture.origin(x[:, U])
    rec = _integrate(ARM, x, goals, ARM.weight(goals, hand0), 800, 1, 'auto', origin=origin)
    t = np.arange(rec.shape[0]) * ARM.dt
    hand = ARM.skeleton.hand(rec[..., Q])
    y = ARM.motor_command(rec[..., 17:25])
    drop, counts = 0.0, {'reaches failing': 0}
    for b, goal in enumerate(goals):
        if goal[1] > hand0[1]:             # goals above the hand: any fall is a sag
            drop = max(drop, float(hand0[1] - hand[:, b, 1].min()))
        missed = behaviour.check_reach(t, rec[:, b, Q], rec[:, b, 6:14], y[:, b], hand[:, b],
                                       goal, bool(goal[1] > hand0[1]))
        counts['reaches failing'] += bool(missed)
        for key in missed:
            counts[key] = counts.get(key, 0) + 1
    return drop, counts


def main() -> None:
    """Print the held-posture table of MODEL.md."""
    print('origin at rest (N m):', ARM.posture.origin(ARM.rest_posture()))
    for q in ([0.8, 1.3, 0.2], [1.2, 1.0, 0.0], [0.3, 1.5, -0.3], [1.6, 1.2, 0.3]):
        q = np.array(q)
        print(f'q = {q}: literal {hand_drift(q, True) * 100:.1f} cm, '
              f'relative {hand_drift(q, False) * 100:.2f} cm')
    fwd = final_state(simulate(ARM, (0.55, 0.0), 4.0))
    print("origin at the forward reach's end (N m):", ARM.posture.origin(fwd[U]).round(2))
    for literal in (True, False):
        drop, counts = chained(literal)
        print(f'chained, {"literal" if literal else "relative"}: largest drop below the '
              f'start {drop * 100:.1f} cm; misses {dict(sorted(counts.items()))}')


if __name__ == '__main__':
    main()
