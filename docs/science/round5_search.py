# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""Fit round 5: the coefficients under physiological loop delays, by CMA-ES (docs/MODEL.md).

The objective is the fidelity scorecard of the fitted goal set only
(``neuroarm_ros.model.fidelity.scorecard(..., goal_set='fitted')``, every delay level:
zero, the loop delays of ``--delays`` and 1.5 times them): its shortfall, a continuous
count of the rows missed, plus ``--departure`` times the summed |log(value / paper)| of the
searched coefficients (a Pareto sweep over that weight trades fidelity for faithfulness).
The delta clock is per goal ('goal'). The searched coefficients, in log space except the
exponents: mu, delta, its exponent, kappa, its exponent, w_up, w_down, lambda, mu', xi,
kappa' and the viscosity c of shoulder and elbow, from :data:`START`. Run (about 1.5 s a
candidate here; the shipped config/network.yaml and body.yaml are this run's best, rounded
to 3 digits, with kappa and xi set back to the paper's):

    .venv/bin/python docs/science/round5_search.py --generations 50 --popsize 14 --out best.json

It prints each generation and writes the best set, with its scorecard misses on the
fitted and the held-out sets, as JSON (``--evaluate best.json`` re-scores a set).
``--feedback`` chooses the muscle-torque feedback of config/network.yaml (default the
shipped ``measured``; ``predicted``: the efference copy, docs/MODEL.md "The efference
copy"), for the fit and the report alike; ``--start`` takes a JSON whose "params" replace
those of :data:`START` (the efference-copy fit started from round 5's shipped set).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import multiprocessing
import sys

import cma
import numpy as np

from neuroarm_ros.model import Arm, load_arm
from neuroarm_ros.model import fidelity
from neuroarm_ros.model.config import FEEDBACKS
from neuroarm_ros.model.delays import LoopDelays

NETWORK = ('mu', 'delta', 'delta_exponent', 'kappa', 'kappa_exponent', 'w_up', 'w_down',
           'lam', 'mu_prime', 'xi', 'kappa_prime')
BODY = ('c_shoulder', 'c_elbow')
NAMES = NETWORK + BODY
SIGNED = ('delta_exponent', 'kappa_exponent')     # searched as they are, not in log space
#: The paper's values (Sec. 3, Table 1), for the departure measure.
PAPER = {'mu': 0.01, 'delta': 500.0, 'delta_exponent': -2.0, 'kappa': 800.0,
         'kappa_exponent': -2.0, 'w_up': 10.0, 'w_down': 4.0, 'lam': 100.0,
         'mu_prime': 0.02, 'xi': 25.0, 'kappa_prime': 5.0, 'c_shoulder': 1.6, 'c_elbow': 0.8}
BASE = load_arm()
#: Where the search starts: the result of two earlier runs of this search on a hand-made
#: objective (the reach criteria of model/criteria.py at 0, 1 and 1.5 times the delays,
#: plus the timing of 30 cm vertical reaches), with lambda, xi and kappa as printed.
START = {'mu': 0.00659491,
         'delta': 3718.96,
         'delta_exponent': -5.82267,
         'kappa_exponent': 6.17868,
         'w_up': 11.4914,
         'w_down': 5.8216,
         'mu_prime': 0.000322464,
         'kappa_prime': 42.5051,
         'c_shoulder': 3.20884,
         'c_elbow': 3.29083,
         'lam': 100.0,
         'xi': 25.0,
         'kappa': 800.0}


def build(params: dict, delays: LoopDelays, feedback: str = 'measured') -> Arm:
    """The shipped arm with ``params``, the per-goal delta clock and ``delays`` as its own.

    ``feedback``: the reading of the muscle-torque feedback (config/network.yaml
    ``feedback.torque``: measured, commanded or predicted).
    """
    aff, internal, eff = delays.seconds(BASE.dt)
    net = dataclasses.replace(BASE.network, delta_clock='goal', afferent_delay=aff,
                              internal_delay=internal, efferent_delay=eff, feedback=feedback,
                              **{k: params[k] for k in NETWORK})
    joints = list(BASE.body.joints)
    for i, key in ((0, 'c_shoulder'), (1, 'c_elbow')):
        joints[i] = dataclasses.replace(joints[i], c=params[key])
    return Arm(dataclasses.replace(BASE.body, joints=tuple(joints)), net)


def departure(params: dict) -> float:
    """Summed distance from the paper: |log ratio|, or |difference| / 2 for the exponents."""
    return float(sum(abs(params[k] - PAPER[k]) / 2.0 if k in SIGNED
                     else abs(np.log(params[k] / PAPER[k])) for k in NAMES))


def score(params: dict, delays: LoopDelays, goal_set: str = 'fitted',
          feedback: str = 'measured'):
    """(shortfall, misses) of the scorecard of ``goal_set``."""
    with np.errstate(all='ignore'):
        card = fidelity.scorecard(build(params, delays, feedback), delays=delays,
                                  goal_set=goal_set, solver='compiled')
    return fidelity.shortfall(card), fidelity.misses(card)


def decode(z: np.ndarray, start: dict) -> dict:
    return {k: (start[k] + zi if k in SIGNED else start[k] * float(np.exp(zi)))
            for k, zi in zip(NAMES, z)}


def _job(args) -> float:
    z, start, delays, weight, feedback = args
    params = decode(z, start)
    try:
        value = score(params, delays, feedback=feedback)[0]
    except Exception:                    # a coefficient set outside the model's domain
        return 1e3
    return value + weight * departure(params) if np.isfinite(value) else 1e3


def report(params: dict, delays: LoopDelays, feedback: str = 'measured') -> dict:
    fit, miss_fit = score(params, delays, 'fitted', feedback)
    held, miss_held = score(params, delays, 'held-out', feedback)
    return {'shortfall fitted': round(fit, 3), 'misses fitted': miss_fit,
            'shortfall held-out': round(held, 3), 'misses held-out': miss_held,
            'departure': round(departure(params), 3)}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--delays', default='3,1,2', help='ticks: afferent,internal,efferent')
    ap.add_argument('--generations', type=int, default=40)
    ap.add_argument('--popsize', type=int, default=14)
    ap.add_argument('--sigma', type=float, default=0.3)
    ap.add_argument('--seed', type=int, default=1)
    ap.add_argument('--departure', type=float, default=0.0,
                    help='weight of the distance from the paper in the objective')
    ap.add_argument('--start', help='JSON with "params" to start from (default: START)')
    ap.add_argument('--evaluate', help='score the "params" of this JSON and exit')
    ap.add_argument('--out', default='round5_best.json')
    ap.add_argument('--workers', type=int, default=2)
    ap.add_argument('--feedback', default='measured', choices=FEEDBACKS,
                    help='the muscle-torque feedback (config/network.yaml feedback.torque)')
    args = ap.parse_args(argv)
    fb = args.feedback
    delays = LoopDelays(*(int(x) for x in args.delays.split(',')))
    if args.evaluate:
        params = json.load(open(args.evaluate))['params']
        print(json.dumps(report(params, delays, fb)))
        return 0
    start = dict(START)
    if args.start:
        start.update(json.load(open(args.start))['params'])
    f0 = score(start, delays, feedback=fb)[0] + args.departure * departure(start)
    print('start', round(f0, 3), report(start, delays, fb), flush=True)
    es = cma.CMAEvolutionStrategy(np.zeros(len(NAMES)), args.sigma,
                                  {'popsize': args.popsize, 'seed': args.seed, 'verbose': -9})
    best = (f0, start)
    with multiprocessing.get_context('spawn').Pool(args.workers) as pool:   # numba threads
        for gen in range(args.generations):
            zs = es.ask()
            fs = pool.map(_job, [(z, start, delays, args.departure, fb) for z in zs])
            es.tell(zs, fs)
            i = int(np.argmin(fs))
            if fs[i] < best[0]:
                best = (fs[i], decode(zs[i], start))
                json.dump({'objective': best[0], 'params': best[1],
                           'report': report(best[1], delays, fb), 'delays': args.delays,
                           'feedback': fb, 'departure_weight': args.departure},
                          open(args.out, 'w'), indent=1)
            print(f'gen {gen} best {fs[i]:.3f} overall {best[0]:.3f}', flush=True)
    print('best', json.dumps(best[1]), flush=True)
    return 0


if __name__ == '__main__':
    sys.exit(main())
