# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""What a velocity term in the neural torque buys: a departure, measured, not the default.

Run from the repository root::

    .venv/bin/python docs/science/damped_torque.py            # evaluate the two files
    .venv/bin/python docs/science/damped_torque.py SECONDS    # search again from the file

The paper's N (Eq. 11) has no velocity term: it relies on the joints' viscosity for stability
(Sec. 2.2.1, "stable because of the viscous property of the joints"), and the final approach
is then a spring with damping ratio 0.44-0.53 (final_modes.py). config/network_damped.yaml
sets the coefficient ``damping`` b of N = W (u - q) - alpha(q) + g(q) - b qd (the model,
both solvers and the nodes implement it). The search is a (1+1) evolution strategy over b
and the coefficients in FREE (w_down kept at most w_up, as the paper orders them) on the
Fig. 3 reaches, 20 random goals of each of seeds 1-4 and the downward scenario chained from
the forward reach (83 reaches, the objective of round3_search.judge); seeds 5-8 are held
out. Uses the compiled solver.
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path
import sys
import time

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / 'test'))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from neuroarm_ros.model import Arm, load_arm  # noqa: E402
from neuroarm_ros.model.config import config_dir  # noqa: E402
from neuroarm_ros.model.reference import simulate, simulate_batch  # noqa: E402
import round3_search  # noqa: E402
import test_model_behaviour as behaviour  # noqa: E402

FREE = ('damping', 'mu', 'delta', 'kappa', 'kappa_exponent', 'kappa_max', 'w_up', 'w_down',
        'kappa_prime')
LINEAR = ('kappa_exponent',)
DOWNWARD = behaviour.SCENARIOS['downward']


def goal_set(arm: Arm, seeds) -> np.ndarray:
    """The Fig. 3 goals and 20 random upper-workspace goals of each seed."""
    return np.concatenate([np.array([(0.55, 0.0), (0.45, 0.25)])]
                          + [behaviour.random_goals(arm, 20, seed=s) for s in seeds])


def evaluate(arm: Arm, goals: np.ndarray) -> tuple[int, float, dict]:
    """(reaches missing a criterion, penalty, misses by criterion), the downward one too."""
    with np.errstate(all='ignore'):
        tr = simulate_batch(arm, goals, behaviour.DURATION)
        down = simulate(arm, DOWNWARD.goal, behaviour.DURATION,
                        start=simulate(arm, (0.55, 0.0), 3.0))
    reaches = [(down.t, down.q, down.a, down.y, down.hand, DOWNWARD.goal, False)]
    reaches += [(tr.t, tr.q[:, b], tr.a[:, b], tr.y[:, b], tr.hand[:, b], goal,
                 bool(goal[1] > tr.hand[0, b, 1])) for b, goal in enumerate(goals)]
    fails, pen, by = 0, 0.0, {}
    for args in reaches:
        k, p = round3_search.judge(*args)
        fails, pen = fails + k, pen + p
        for key in behaviour.check_reach(*args):
            by[key] = by.get(key, 0) + 1
    return fails, pen, dict(sorted(by.items()))


def chained(arm: Arm) -> tuple[int, dict]:
    """Misses of 20 random goals (seed 1) each set at the forward reach's end (3 s)."""
    goals = behaviour.random_goals(arm, 20, seed=1)
    before = simulate(arm, (0.55, 0.0), 3.0)
    with np.errstate(all='ignore'):
        tr = simulate_batch(arm, goals, behaviour.DURATION, start=before)
    by = behaviour.tally_misses(tr, goals[:, 1] > before.hand[-1, 1])
    return by.pop('reaches failing'), by


def search(base: Arm, seconds: float) -> dict:
    """(1+1) evolution strategy from ``base``'s coefficients; print each improvement."""
    goals = goal_set(base, (1, 2, 3, 4))
    z = np.array([getattr(base.network, n) if n in LINEAR else np.log(getattr(base.network, n))
                  for n in FREE])

    def decode(zz):
        return {n: float(v if n in LINEAR else np.exp(v)) for n, v in zip(FREE, zz)}

    def score(zz):
        p = decode(zz)
        if (p['mu'] * p['kappa_max'] * 0.83 * base.dt > round3_search.STABILITY
                or p['w_down'] > p['w_up']):
            return None
        return evaluate(Arm(base.body, dataclasses.replace(base.network, **p)), goals)[:2]
    best = score(z)
    sigma = np.array([0.3 if n in LINEAR else 0.1 for n in FREE])
    rng = np.random.default_rng(5)
    end = time.time() + seconds
    while time.time() < end:
        zc = z + rng.normal(0.0, 1.0, len(z)) * sigma * (rng.random(len(z)) < 0.5)
        s = score(zc)
        if s is not None and s <= best:
            best, z = s, zc
            sigma *= 1.1
            print(best, json.dumps({k: round(v, 4) for k, v in decode(z).items()}), flush=True)
        elif s is not None:
            sigma *= 0.98
    return decode(z)


def main() -> None:
    """Evaluate config/network.yaml and network_damped.yaml (or a new search's result)."""
    damped = load_arm(network=config_dir() / 'network_damped.yaml')
    if len(sys.argv) > 1:
        found = search(damped, float(sys.argv[1]))
        print('found', json.dumps(found))
        damped = Arm(damped.body, dataclasses.replace(damped.network, **found))
    for name, arm in (('network.yaml (b = 0)', load_arm()), ('network_damped.yaml', damped)):
        for label, seeds in (('seeds 1-4', (1, 2, 3, 4)), ('seeds 5-8', (5, 6, 7, 8)),
                             ('seed 1 (the test)', (1,))):
            fails, _, by = evaluate(arm, goal_set(arm, seeds))
            print(f'{name}, {label} and downward: {fails} miss; {by}')
        fails, by = chained(arm)
        print(f'{name}, 20 goals chained from the forward reach: {fails} miss; {by}')


if __name__ == '__main__':
    main()
