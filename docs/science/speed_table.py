# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The Pareto table of docs/MODEL.md "Reaching at human speed": candidates against misses.

Each row is a config pair (body and network files, in config/ or config/variants/) scored by
the fidelity benchmark on both goal sets at once, with the shipped loop delays set to 0, 30
and 45 ms (ticks 0,0,0; 3,1,2; 4,2,3): its departures from the paper (count and summed
|log ratio|, :func:`departure`), the misses fitted / held-out at each, and the timing rows at
30 ms in numbers. Round 5 (config/) and the efference-copy variant are always scored; each
argument adds one pair, NETWORK or NETWORK:BODY (BODY default: the network's own body, or
body.yaml). Run:

    .venv/bin/python docs/science/speed_table.py network_velocity.yaml:body_velocity.yaml \
        network_go.yaml
"""

from __future__ import annotations

import argparse
import json
import sys

import numpy as np

from neuroarm_ros.model import fidelity, load_arm
from neuroarm_ros.model.config import config_dir
from neuroarm_ros.model.delays import LoopDelays

DELAYS = {'0 ms': LoopDelays(), '30 ms': LoopDelays(3, 1, 2), '45 ms': LoopDelays(4, 2, 3)}
TIMING_ROWS = ('amplitude.mt_30cm', 'reach.held.peak_ratio', 'asymmetry.upward_peak_time',
               'asymmetry.peak_time', 'amplitude.growth', 'reach.held.speed_peaks')
#: The paper's values (Sec. 3, Table 1), for the departure measure.
PAPER = {'mu': 0.01, 'delta': 500.0, 'delta_exponent': -2.0, 'kappa': 800.0,
         'kappa_exponent': -2.0, 'w_up': 10.0, 'w_down': 4.0, 'lam': 100.0,
         'mu_prime': 0.02, 'xi': 25.0, 'kappa_prime': 5.0, 'c_shoulder': 1.6, 'c_elbow': 0.8,
         'max_velocity': 3.0}
#: Searched as they are (|difference| / 2 in the measure), not in log space.
SIGNED = ('delta_exponent', 'kappa_exponent')


def config_file(name: str):
    """A config file by name: in config/, else in config/variants/ (the overlays)."""
    path = config_dir() / name
    return path if path.exists() else config_dir() / 'variants' / name


def departure(arm) -> tuple[int, float]:
    """(coefficients changed by > 1 %, summed |log ratio|) from the paper.

    The exponents count |difference| / 2; a term the paper does not have counts as one
    departure: the velocity term adds b / 1 N m s/rad to the sum, the co-contraction term
    c / 0.3, the goal term in hand space and the GO signal 1 each, a share eta of the hand
    metric in the goal term eta.
    """
    net = arm.network
    values = {k: getattr(net, k) for k in PAPER if hasattr(net, k)}
    values.update(c_shoulder=arm.body.joints[0].c, c_elbow=arm.body.joints[1].c,
                  max_velocity=arm.body.max_velocity)
    n, s = 0, 0.0
    for k, v in values.items():
        s += abs(v - PAPER[k]) / 2.0 if k in SIGNED else abs(np.log(v / PAPER[k]))
        n += abs(v / PAPER[k] - 1.0) > 0.01
    if net.damping:
        n, s = n + 1, s + net.damping
    if net.kappa_c:
        n, s = n + 1, s + net.cocontraction / 0.3
    if net.kappa_metric != 'joint':
        n, s = n + 1, s + 1.0
    elif net.kappa_hand_share:
        n, s = n + 1, s + net.kappa_hand_share
    if net.go_time:
        n, s = n + 1, s + 1.0
    return n, float(s)


def timing(card) -> dict:
    """The timing rows of a scorecard at the default delays, as measured."""
    return {f'{r.goal_set} {r.name}': r.measured for r in card.rows
            if r.delay == 'default' and r.name in TIMING_ROWS}


def score(arm) -> dict:
    n, s = departure(arm)
    row = {'changed': n, 'departure': round(s, 2)}
    for name, d in DELAYS.items():
        with np.errstate(all='ignore'):
            card = fidelity.scorecard(arm, delays=d, goal_set='all', solver='compiled')
        for gs in fidelity.GOAL_SETS:
            row[f'misses {gs} {name}'] = sum(
                not r.passed for r in card.rows if r.goal_set == gs)
        if name == '30 ms':
            row['timing'] = timing(card)
    return row


def fmt(x) -> str:
    if isinstance(x, list):
        return '–'.join(f'{v:.2f}' for v in x)
    return f'{x:.3f}' if isinstance(x, float) else str(x)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('pairs', nargs='*', help='NETWORK[:BODY] config files')
    ap.add_argument('--json', action='store_true')
    args = ap.parse_args(argv)
    rows = {'round 5 (shipped)': ('body.yaml', 'network.yaml'),
            'efference-copy variant': ('body_predicted.yaml', 'network_predicted.yaml')}
    for item in args.pairs:
        network, _, body = item.partition(':')
        rows[network] = (body or 'body.yaml', network)
    out = {}
    for name, (body, network) in rows.items():
        out[name] = score(load_arm(config_file(body), config_file(network)))
        print(name, json.dumps(out[name]), file=sys.stderr, flush=True)
    if args.json:
        print(json.dumps(out, indent=1))
        return 0
    print('| set | changed | departure | misses 0 ms | misses 30 ms | misses 45 ms |')
    print('|---|---|---|---|---|---|')
    for name, r in out.items():
        cells = ' | '.join(f"{r[f'misses fitted {d}']} / {r[f'misses held-out {d}']}"
                           for d in DELAYS)
        print(f"| {name} | {r['changed']} | {r['departure']} | {cells} |")
    print()
    print('| set | ' + ' | '.join(TIMING_ROWS) + ' |')
    print('|---|' + '---|' * len(TIMING_ROWS))
    for name, r in out.items():
        t = r['timing']
        cells = ' | '.join(' / '.join(fmt(t.get(f'{gs} {k}')) for gs in fidelity.GOAL_SETS)
                           for k in TIMING_ROWS)
        print(f'| {name} | {cells} |')
    return 0


if __name__ == '__main__':
    sys.exit(main())
