# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""Fit round 5: the coefficients under physiological loop delays, by CMA-ES (docs/MODEL.md).

Searches, in log space, mu, delta, the delta exponent, the kappa exponent, w_up, w_down,
mu', kappa' and the viscosity c of shoulder and elbow, with the delta clock per goal, the
loop delays of ``--delays`` (ticks: afferent, internal, efferent) and everything else as
shipped. The objective counts, on the fitted goals only, the reach criteria missed from
rest at 0, 1x and 1.5x the delays, plus hinge penalties for the human timing of 30 cm
vertical reaches from held postures (movement time 0.5-0.9 s, relative time to peak speed
upward 0.38-0.47, downward - upward >= 0.05, |MT up - MT down| <= 0.1 s) and movement
time growing with amplitude. Prints each generation's best and writes the best set as
JSON. Run: ``.venv/bin/python docs/science/round5_search.py --generations 30``.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
from multiprocessing import Pool
import sys

import cma
import numpy as np

from neuroarm_ros.model import Arm, load_arm
from neuroarm_ros.model.delays import LoopDelays
from neuroarm_ros.model.metrics import reach_metrics
from neuroarm_ros.model.reference import held_state, simulate_batch

NETWORK = ('mu', 'delta', 'delta_exponent', 'kappa_exponent', 'w_up', 'w_down', 'mu_prime',
           'kappa_prime')
BODY = ('c_shoulder', 'c_elbow')
NAMES = NETWORK + BODY
SIGNED = ('delta_exponent', 'kappa_exponent')     # searched as they are, not in log space
BASE = load_arm()
DURATION = 3.5
SETTLED = 2.5


def ik(arm: Arm, hand: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Shoulder and elbow angles putting the hand at ``hand``, the wrist as in q (Newton)."""
    q = np.array(q, dtype=float)
    for _ in range(50):
        r = arm.skeleton.hand(q) - hand
        jac = arm.skeleton.jacobian(q)[:, :2]
        q[:2] -= np.linalg.solve(jac, r)
        if np.abs(r).max() < 1e-12:
            break
    return q


def goal_sets(seed: int, n: int):
    """(goals from rest, held starts q (H,3), their goals (H,2), labels) of one goal set."""
    from neuroarm_ros.cli.bench import random_goals
    rest_goals = random_goals(BASE, n, seed=seed)
    starts, goals, labels = [], [], []
    rng = np.random.default_rng(seed)
    for x in rng.uniform(0.38, 0.52, size=2):
        lo, hi = np.array([x, -0.15]), np.array([x, 0.15])
        q_lo = ik(BASE, lo, [0.6, 1.2, 0.0])
        q_hi = ik(BASE, hi, [1.2, 1.2, 0.0])
        for start, goal, label in ((q_lo, hi, 'up30'), (q_hi, lo, 'down30'),
                                   (q_lo, lo + [0, 0.10], 'up10'),
                                   (q_lo, lo + [0, 0.45], 'up45')):
            starts.append(start)
            goals.append(goal)
            labels.append(label)
    return rest_goals, np.array(starts), np.array(goals), labels


def build(params: dict) -> Arm:
    """The shipped arm with the searched coefficients and the per-goal delta clock."""
    net = dataclasses.replace(BASE.network, delta_clock='goal',
                              **{k: params[k] for k in NETWORK})
    joints = list(BASE.body.joints)
    for i, key in ((0, 'c_shoulder'), (1, 'c_elbow')):
        joints[i] = dataclasses.replace(joints[i], c=params[key])
    return Arm(dataclasses.replace(BASE.body, joints=tuple(joints)), net)


def misses(t, q, a, y, hand, goal, low, high) -> int:
    """The criteria of test_model_behaviour.check_reach a reach from rest misses (count)."""
    if not (np.all(np.isfinite(q)) and np.all(np.isfinite(hand))):
        return 8
    m = reach_metrics(t, hand, goal)
    err = np.linalg.norm(hand[t >= SETTLED - 1e-9] - goal, axis=-1).max()
    anti = goal[1] > hand[0, 1]
    out = [err > 0.01, np.any(q < low) or np.any(q > high), m.speed_peaks != 1,
           not 0.4 <= m.movement_time <= 1.5, not 0.5 <= m.peak_speed <= 2.0]
    if anti:
        out += [m.curvature < 0.03, not 0.3 <= m.peak_time_rel <= 0.6]
    return int(sum(out)) + min(err, 0.5) * 10 * (err > 0.01)


def hinge(x: float) -> float:
    return max(0.0, x)


def evaluate(arm: Arm, sets, delays: LoopDelays, timing: float = 1.0):
    """The objective of one coefficient set on one goal set (lower is better).

    ``timing`` weighs the human-timing penalties against the reach criteria.
    """
    rest_goals, starts, goals, labels = sets
    low, high = arm.soft_range[:, 0] - 0.1, arm.soft_range[:, 1] + 0.1
    total = 0.0
    report = {}
    with np.errstate(all='ignore'):
        for name, d in (('0', LoopDelays()), ('1x', delays), ('1.5x', delays.scaled(1.5))):
            tr = simulate_batch(arm, rest_goals, DURATION, delays=d, solver='numpy')
            n = sum(misses(tr.t, tr.q[:, b], tr.a[:, b], tr.y[:, b], tr.hand[:, b], g, low,
                           high) for b, g in enumerate(rest_goals))
            report[f'rest misses {name}'] = n
            total += n
        x0 = held_state(arm, starts, delays=delays)
        tr = simulate_batch(arm, goals, DURATION, start=x0, delays=delays, solver='numpy')
    mt, tpr = {}, {}
    for b, label in enumerate(labels):
        if not np.all(np.isfinite(tr.hand[:, b])):
            return 1e3, report
        m = reach_metrics(tr.t, tr.hand[:, b], goals[b])
        err = np.linalg.norm(tr.hand[-1, b] - goals[b])
        total += 10 * hinge(err - 0.01) + (m.speed_peaks != 1)
        mt.setdefault(label, []).append(m.movement_time)
        tpr.setdefault(label, []).append(m.peak_time_rel)
    mt = {k: float(np.mean(v)) for k, v in mt.items()}
    tpr = {k: float(np.mean(v)) for k, v in tpr.items()}
    criteria = total
    for k in ('up30', 'down30'):
        total += hinge(mt[k] - 0.9) / 0.1 + hinge(0.5 - mt[k]) / 0.1
    total += hinge(0.05 - (tpr['down30'] - tpr['up30'])) / 0.05
    total += hinge(0.38 - tpr['up30']) / 0.05 + hinge(tpr['up30'] - 0.47) / 0.05
    total += hinge(abs(mt['up30'] - mt['down30']) - 0.1) / 0.1
    total += hinge(mt['up10'] - mt['up30'] + 0.02) / 0.1 + hinge(mt['up30'] - mt['up45'] + 0.02) / 0.1
    total = criteria + timing * (total - criteria)
    report['criteria'] = round(criteria, 3)
    report.update({f'MT {k}': round(v, 3) for k, v in mt.items()})
    report.update({f'tpr {k}': round(v, 3) for k, v in tpr.items()})
    return float(total), report


def decode(z: np.ndarray, start: dict) -> dict:
    return {k: (start[k] + zi if k in SIGNED else start[k] * float(np.exp(zi)))
            for k, zi in zip(NAMES, z)}


def _job(args):
    z, start, sets, delays, timing = args
    try:
        return evaluate(build(decode(z, start)), sets, delays, timing)[0]
    except Exception:                      # a coefficient set outside the model's domain
        return 1e3


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--delays', default='3,1,2', help='ticks: afferent,internal,efferent')
    ap.add_argument('--generations', type=int, default=30)
    ap.add_argument('--popsize', type=int, default=10)
    ap.add_argument('--seed', type=int, default=1, help='the fitted goal set')
    ap.add_argument('--goals', type=int, default=10)
    ap.add_argument('--start', help='JSON of a coefficient set to start from')
    ap.add_argument('--out', default='round5_best.json')
    ap.add_argument('--workers', type=int, default=2)
    ap.add_argument('--timing', type=float, default=1.0,
                    help='weight of the human-timing penalties (0: reach criteria only)')
    args = ap.parse_args(argv)
    delays = LoopDelays(*(int(x) for x in args.delays.split(',')))
    start = {k: getattr(BASE.network, k) for k in NETWORK}
    start.update(c_shoulder=BASE.body.joints[0].c, c_elbow=BASE.body.joints[1].c,
                 mu_prime=0.0005)
    if args.start:
        start.update(json.load(open(args.start))['params'])
    sets = goal_sets(args.seed, args.goals)
    f0, rep0 = evaluate(build(start), sets, delays, args.timing)
    print('start', round(f0, 3), rep0, flush=True)
    es = cma.CMAEvolutionStrategy(np.zeros(len(NAMES)), 0.3,
                                  {'popsize': args.popsize, 'seed': args.seed, 'verbose': -9})
    best = (f0, start)
    with Pool(args.workers) as pool:
        for gen in range(args.generations):
            zs = es.ask()
            fs = pool.map(_job, [(z, start, sets, delays, args.timing) for z in zs])
            es.tell(zs, fs)
            i = int(np.argmin(fs))
            if fs[i] < best[0]:
                best = (fs[i], decode(zs[i], start))
                _, rep = evaluate(build(best[1]), sets, delays, args.timing)
                json.dump({'objective': best[0], 'params': best[1], 'report': rep,
                           'delays': args.delays, 'seed': args.seed},
                          open(args.out, 'w'), indent=1)
            print(f'gen {gen} best {min(fs):.3f} overall {best[0]:.3f}', flush=True)
    print('best', best, flush=True)
    return 0


if __name__ == '__main__':
    sys.exit(main())
