# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The Pareto table of docs/MODEL.md "Fit round 5": departures from the paper against misses.

Each row is a coefficient set scored by the fidelity benchmark (``neuroarm fidelity``) on
the fitted and the held-out goal sets at every delay level, with the loop delays given:
the paper as printed (Sec. 3, Table 1; no kappa cap is needed there, kappa decays), the
one-character reading kappa(t) = 800 (t+1)^+2 with everything else as printed, round 4 (the
coefficients fitted without loop delays) and the shipped set. Departures: how many of the
searched coefficients differ from the paper by more than 1 %, and their summed |log ratio|.
Run: ``.venv/bin/python docs/science/pareto.py [--delays 3,1,2] [--json]``.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import numpy as np  # noqa: E402

from round5_search import BASE, build, departure, NAMES, PAPER, score  # noqa: E402

from neuroarm_ros.model.delays import LoopDelays  # noqa: E402

#: Round 4 (fitted with no loop delay; config/network.yaml before round 5).
ROUND4 = {'mu': 0.0064, 'delta': 3093.0, 'delta_exponent': -5.07, 'kappa': 800.0,
          'kappa_exponent': 5.918, 'w_up': 10.0, 'w_down': 7.93, 'lam': 100.0,
          'mu_prime': 0.02, 'xi': 25.0, 'kappa_prime': 27.2, 'c_shoulder': 2.58,
          'c_elbow': 2.58}


def shipped() -> dict:
    """The coefficients of config/ as shipped."""
    p = {k: getattr(BASE.network, k) for k in NAMES if hasattr(BASE.network, k)}
    p.update(c_shoulder=BASE.body.joints[0].c, c_elbow=BASE.body.joints[1].c)
    return p


def changed(params: dict) -> int:
    return sum(abs(params[k] / PAPER[k] - 1.0) > 0.01 for k in NAMES)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--delays', default=None,
                    help='ticks afferent,internal,efferent (default: the shipped delays)')
    ap.add_argument('--json', action='store_true')
    args = ap.parse_args(argv)
    delays = (BASE.delays if args.delays is None
              else LoopDelays(*(int(x) for x in args.delays.split(','))))
    rows = {'paper as printed': dict(PAPER),
            'paper, kappa (t+1)^+2': dict(PAPER, kappa_exponent=2.0),
            'round 4 (no delay)': dict(ROUND4), 'shipped': shipped()}
    out = []
    for name, params in rows.items():
        fit, miss_fit = score(params, delays, 'fitted')
        held, miss_held = score(params, delays, 'held-out')
        out.append({'set': name, 'changed': changed(params),
                    'departure': round(departure(params), 2),
                    'misses fitted': miss_fit, 'misses held-out': miss_held,
                    'shortfall fitted': round(fit, 2), 'shortfall held-out': round(held, 2)})
    if args.json:
        print(json.dumps({'delays': delays.describe(BASE.dt), 'rows': out}, indent=1))
        return 0
    print(f'loop delays: {delays.describe(BASE.dt)}')
    print('| set | coefficients changed | departure | misses fitted | misses held-out '
          '| shortfall fitted | shortfall held-out |')
    print('|---|---|---|---|---|---|---|')
    for r in out:
        print(f"| {r['set']} | {r['changed']} | {r['departure']} | {r['misses fitted']} "
              f"| {r['misses held-out']} | {r['shortfall fitted']} | {r['shortfall held-out']} |")
    return 0


if __name__ == '__main__':
    with np.errstate(all='ignore'):
        sys.exit(main())
