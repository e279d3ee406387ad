# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The classical fourth-order Runge-Kutta step (Sec. 3: RK4 at 5 ms)."""

from __future__ import annotations

from typing import Callable

import numpy as np

__all__ = ['rk4_step']


def rk4_step(f: Callable[[float, np.ndarray], np.ndarray], t: float, x: np.ndarray,
             dt: float) -> np.ndarray:
    """Advance ``dx/dt = f(t, x)`` by one RK4 step of ``dt``."""
    k1 = f(t, x)
    k2 = f(t + 0.5 * dt, x + 0.5 * dt * k1)
    k3 = f(t + 0.5 * dt, x + 0.5 * dt * k2)
    k4 = f(t + dt, x + dt * k3)
    return x + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
