# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""Why a goal is refused, in words a user can act on (no rclpy).

The posture network refuses a goal that :meth:`Arm.check_goal` refuses. That check names
both limits at once (the reach and the joint ranges); :func:`goal_refusal` tells which
one holds the goal back.
"""

from __future__ import annotations

import math

__all__ = ['goal_refusal']


def goal_refusal(arm, x: float, z: float) -> str | None:
    """The reason the arm refuses goal (x, z) m, or None when it accepts it."""
    if not (math.isfinite(x) and math.isfinite(z)):
        return f'goal ({x}, {z}) is not finite'
    try:
        arm.check_goal((x, z))
    except ValueError:
        pass
    else:
        return None
    reach = float(arm.skeleton.reach)
    distance = math.hypot(x, z)
    if distance > reach:
        return (f'goal ({x:.3f}, {z:.3f}) m is {distance:.2f} m from the shoulder, beyond '
                f'the reach of the arm, {reach:.2f} m')
    return (f'goal ({x:.3f}, {z:.3f}) m is within reach ({distance:.2f} of {reach:.2f} m) but '
            'no posture with every joint in its range puts the hand there')
