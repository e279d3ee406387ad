# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""Fit round 4: the joints' viscosity c (Table 1) with the network coefficients.

Run from the repository root::

    .venv/bin/python docs/science/round4_search.py            # evaluate round 4 vs round 3
    .venv/bin/python docs/science/round4_search.py SECONDS    # search again from round 4

With Table 1's c the final approach is a spring with damping ratio 0.44-0.53
(final_modes.py): the last misses of round 3 were overshoot lobes and slow finishes that no
network coefficient could trade away. The paper says what damps it: the system "is stable
because of the viscous property of the joints" (Sec. 2.2.1). This search frees c of the
shoulder and the elbow (the wrist's, 0.5, is kept: its mode is fast and raising it makes RK4
at 5 ms stiff) with the network coefficients in FREE (w_down kept at most w_up, as the paper
orders them). A (1+1) evolution strategy on the objective of round3_search.judge over the
Fig. 3 reaches, 20 random goals of each of seeds 1-4 and the downward scenario chained from
the forward reach (83 reaches); seeds 5-8 and 9-12 are held out. Uses the compiled solver.
"""

from __future__ import annotations

import dataclasses
import json
import sys
import time

import numpy as np
import round3_search

from neuroarm_ros.model import Arm, load_arm
from neuroarm_ros.model.config import config_dir, load_scenarios
from neuroarm_ros.model.criteria import check_reach, DURATION, random_goals, tally_misses
from neuroarm_ros.model.reference import simulate, simulate_batch

VISCOUS = ('c_shoulder', 'c_elbow')
FREE = VISCOUS + ('mu', 'delta', 'kappa', 'kappa_exponent', 'kappa_max', 'w_up', 'w_down',
                  'kappa_prime')
LINEAR = ('kappa_exponent',)
DOWNWARD = load_scenarios()['downward']
#: Table 1's c (N m s/rad) and the network of round 3 (docs/science/round3.md), shipped before.
TABLE1_C = (1.6, 0.8, 0.5)
ROUND3 = dict(mu=0.0175, delta=2280.0, kappa=1283.0, kappa_exponent=3.956, kappa_max=32500.0,
              w_up=7.0, w_down=4.0, kappa_prime=10.3)
SEED_SETS = (('seeds 1-4 (fitted)', (1, 2, 3, 4)), ('seeds 5-8 (held out)', (5, 6, 7, 8)),
             ('seeds 9-12 (held out)', (9, 10, 11, 12)), ('seed 1 (the test)', (1,)))


def with_viscosity(arm: Arm, c, **network) -> Arm:
    """``arm`` with the joints' viscosity c (shoulder, elbow, wrist) and network changes."""
    joints = tuple(dataclasses.replace(j, c=float(cj)) for j, cj in zip(arm.body.joints, c))
    return Arm(dataclasses.replace(arm.body, joints=joints),
               dataclasses.replace(arm.network, **network))


def round4_arm() -> Arm:
    """Fit round 4's model (config/*_round4.yaml): the result of this search."""
    return load_arm(config_dir() / 'body_round4.yaml', config_dir() / 'network_round4.yaml')


def round3_arm() -> Arm:
    """The model shipped before this round: Table 1's c, round 3's network."""
    return with_viscosity(round4_arm(), TABLE1_C, **ROUND3)


def goal_set(arm: Arm, seeds) -> np.ndarray:
    """The Fig. 3 goals and 20 random upper-workspace goals of each seed."""
    return np.concatenate([np.array([(0.55, 0.0), (0.45, 0.25)])]
                          + [random_goals(arm, 20, seed=s) for s in seeds])


def evaluate(arm: Arm, goals: np.ndarray) -> tuple[int, float, dict]:
    """(reaches missing a criterion, penalty, misses by criterion), the downward one too."""
    with np.errstate(all='ignore'):
        tr = simulate_batch(arm, goals, DURATION)
        down = simulate(arm, DOWNWARD.goal, DURATION,
                        start=simulate(arm, (0.55, 0.0), 3.0))
    reaches = [(down.t, down.q, down.a, down.y, down.hand, DOWNWARD.goal, False)]
    reaches += [(tr.t, tr.q[:, b], tr.a[:, b], tr.y[:, b], tr.hand[:, b], goal,
                 bool(goal[1] > tr.hand[0, b, 1])) for b, goal in enumerate(goals)]
    fails, pen, by = 0, 0.0, {}
    for args in reaches:
        k, p = round3_search.judge(*args)
        fails, pen = fails + k, pen + p
        for key in check_reach(arm, *args):
            by[key] = by.get(key, 0) + 1
    return fails, pen, dict(sorted(by.items()))


def chained(arm: Arm) -> tuple[int, dict]:
    """Misses of 20 random goals (seed 1) each set at the forward reach's end (3 s)."""
    goals = random_goals(arm, 20, seed=1)
    before = simulate(arm, (0.55, 0.0), 3.0)
    with np.errstate(all='ignore'):
        tr = simulate_batch(arm, goals, DURATION, start=before)
    by = tally_misses(arm, tr, goals[:, 1] > before.hand[-1, 1])
    return by.pop('reaches failing'), by


def search(base: Arm, seconds: float) -> dict:
    """(1+1) evolution strategy from ``base``'s coefficients; print each improvement."""
    goals = goal_set(base, (1, 2, 3, 4))
    start = dict(c_shoulder=base.body.joints[0].c, c_elbow=base.body.joints[1].c,
                 **{n: getattr(base.network, n) for n in FREE if n not in VISCOUS})
    z = np.array([start[n] if n in LINEAR else np.log(start[n]) for n in FREE])

    def decode(zz):
        return {n: float(v if n in LINEAR else np.exp(v)) for n, v in zip(FREE, zz)}

    def build(p):
        net = {k: v for k, v in p.items() if k not in VISCOUS}
        return with_viscosity(base, (p['c_shoulder'], p['c_elbow'], base.body.joints[2].c),
                              **net)

    def score(zz):
        p = decode(zz)
        if (p['mu'] * p['kappa_max'] * 0.83 * base.dt > round3_search.STABILITY
                or p['w_down'] > p['w_up']):
            return None
        return evaluate(build(p), goals)[:2]
    best = score(z)
    sigma = np.array([0.3 if n in LINEAR else 0.1 for n in FREE])
    rng = np.random.default_rng(11)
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
    """Evaluate round 4's model and round 3's (or a new search's result)."""
    arms = {'round 4': round4_arm(), 'round 3 (Table 1 c)': round3_arm()}
    if len(sys.argv) > 1:
        found = search(arms['round 4'], float(sys.argv[1]))
        print('found', json.dumps(found))
        return
    for name, arm in arms.items():
        for label, seeds in SEED_SETS:
            fails, _, by = evaluate(arm, goal_set(arm, seeds))
            print(f'{name}, {label} and downward: {fails} miss; {by}')
        fails, by = chained(arm)
        print(f'{name}, 20 goals chained from the forward reach: {fails} miss; {by}')


if __name__ == '__main__':
    main()
