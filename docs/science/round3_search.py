# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""Round 3 of the coefficient fit (docs/science/round3.md): a (1+6) evolution strategy.

Run from the repository root::

    .venv/bin/python docs/science/round3_search.py [SECONDS] [SEEDS]

The objective is the number of reaches that miss a criterion (``check_reach`` of
neuroarm_ros.model.criteria) over the two Fig. 3 reaches, 20 random upper-workspace goals
of each seed (default 1,2,3,4) and the downward scenario chained from the forward reach,
with a soft penalty for how near the misses are (it breaks ties and guides the search).
Free: the coefficients in FREE, in log scale (the exponents linear); w_down, lambda and xi
stay as printed. Starts from config/network_round4.yaml (body_round4.yaml). Uses the compiled solver (~0.3 s an
evaluation). Prints every improvement as JSON; the final line is the best found.
"""

from __future__ import annotations

import dataclasses
import json
import sys
import time

import numpy as np

from neuroarm_ros.model import Arm, load_arm
from neuroarm_ros.model.config import config_dir
from neuroarm_ros.model.criteria import check_reach, DURATION, random_goals
from neuroarm_ros.model.metrics import reach_metrics, tangential_speed
from neuroarm_ros.model.reference import final_state, simulate, simulate_batch

#: Fit round 4's arm: the base of the search, and the joint ranges the criteria judge by.
ARM = load_arm(config_dir() / 'body_round4.yaml', config_dir() / 'network_round4.yaml')

FREE = ('delta', 'delta_exponent', 'kappa', 'kappa_exponent', 'kappa_max', 'w_up', 'mu',
        'mu_prime', 'kappa_prime')
LINEAR = ('delta_exponent', 'kappa_exponent')
FORWARD, DOWNWARD = np.array([0.55, 0.0]), np.array([0.40, -0.30])
#: RK4 at 5 ms: mu kappa_max |J|^2 dt below 2.5 (the limit is 2.79; |J|^2 <= 0.83 m^2).
STABILITY = 2.5


def second_lobe(t: np.ndarray, hand: np.ndarray) -> float:
    """The second-highest local maximum of the speed over the peak (0 for one bell)."""
    s = tangential_speed(t, hand)
    i = np.where((s[1:-1] > s[:-2]) & (s[1:-1] >= s[2:]) & (s[1:-1] > 0.05 * s.max()))[0] + 1
    v = np.sort(s[i])[::-1]
    return float(v[1] / s.max()) if len(v) > 1 else 0.0


def judge(t, q, a, y, hand, goal, anti_gravity: bool) -> tuple[int, float]:
    """(1 if the reach misses a criterion, how far it is from passing)."""
    missed = check_reach(ARM, t, q, a, y, hand, goal, anti_gravity)
    if 'finite' in missed:
        return 1, 10.0
    m = reach_metrics(t, hand, goal)
    pen = (max(0.0, second_lobe(t, hand) - 0.08) / 0.1 + max(0.0, m.movement_time - 1.42) / 0.3
           + max(0.0, 0.45 - m.movement_time) + max(0.0, m.peak_speed - 1.9)
           + max(0.0, 0.55 - m.peak_speed))
    if anti_gravity:
        pen += (5 * max(0.0, 0.33 - m.peak_time_rel) + 5 * max(0.0, m.peak_time_rel - 0.57)
                + 10 * max(0.0, 0.04 - m.curvature))
    pen += 3.0 * sum(k in missed for k in ('error', 'joints', 'range'))
    return int(bool(missed)), pen


def evaluate(base: Arm, goals: np.ndarray, params: dict) -> tuple[int, float]:
    """Failing reaches and penalty of the network ``params`` (plus downward, chained)."""
    arm = Arm(base.body, dataclasses.replace(base.network, **params))
    with np.errstate(all='ignore'):
        tr = simulate_batch(arm, goals, DURATION)
        down = simulate(arm, DOWNWARD, DURATION,
                        start=final_state(simulate(arm, FORWARD, 3.0)))
    fails, pen = judge(down.t, down.q, down.a, down.y, down.hand, DOWNWARD, False)
    for b, goal in enumerate(goals):
        k, p = judge(tr.t, tr.q[:, b], tr.a[:, b], tr.y[:, b], tr.hand[:, b], goal,
                     bool(goal[1] > tr.hand[0, b, 1]))
        fails, pen = fails + k, pen + p
    return fails, pen


def main(seconds: float, seeds: list[int]) -> None:
    """Run the strategy for ``seconds`` of wall time."""
    base = ARM
    goals = np.concatenate([np.array([(0.55, 0.0), (0.45, 0.25)])]
                           + [random_goals(base, 20, seed=s) for s in seeds])

    def decode(z: np.ndarray) -> dict:
        return {n: float(v if n in LINEAR else np.exp(v)) for n, v in zip(FREE, z)}

    z = np.array([getattr(base.network, n) if n in LINEAR else np.log(getattr(base.network, n))
                  for n in FREE])
    best = evaluate(base, goals, decode(z))
    print('start', best, flush=True)
    sigma = np.array([0.3 if n in LINEAR else 0.15 for n in FREE])
    rng = np.random.default_rng(3)
    end = time.time() + seconds
    n = 0
    while time.time() < end:
        tried = []
        for _ in range(6):
            zc = z + rng.normal(0.0, 1.0, len(z)) * sigma * (rng.random(len(z)) < 0.4)
            p = decode(zc)
            if p['mu'] * p['kappa_max'] * 0.83 * base.dt > STABILITY:
                continue
            tried.append((evaluate(base, goals, p), zc))
            n += 1
        if not tried:
            continue
        score, zc = min(tried, key=lambda c: c[0])
        if score <= best:
            best, z = score, zc
            sigma *= 1.1
            print(n, best, json.dumps({k: round(v, 4) for k, v in decode(z).items()}), flush=True)
        else:
            sigma *= 0.97
    print('best', n, best, json.dumps(decode(z)))


if __name__ == '__main__':
    main(float(sys.argv[1]) if len(sys.argv) > 1 else 600.0,
         [int(s) for s in sys.argv[2].split(',')] if len(sys.argv) > 2 else [1, 2, 3, 4])
