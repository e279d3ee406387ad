# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The targets of ``neuroarm bench graph``, and its table or JSON object."""

from __future__ import annotations

import json

__all__ = ['arm_line', 'one_arm', 'report', 'TARGETS', 'targets_met']

TARGETS = {'rate_hz': (199.0, 201.0), 'jitter_p99_ms': 1.0, 'latency_p99_ms': 2.5,
           'latency_posture_p99_ms': 2.5,
           'missed_deadlines': 0, 'cpu_percent_arm': 50.0, 'lockstep_rtf': 3.0}


def targets_met(result: dict) -> dict:
    """Each target of :data:`TARGETS` that ``result`` has a figure for: met or not."""
    lo, hi = TARGETS['rate_hz']
    meets = {}
    if 'rate_hz' in result:
        meets.update(
            rate_hz=lo <= result['rate_hz'] <= hi,
            jitter_p99_ms=result['jitter_p99_ms'] <= TARGETS['jitter_p99_ms'],
            latency_p99_ms=result['latency_p99_ms'] <= TARGETS['latency_p99_ms'],
            latency_posture_p99_ms=(result['latency_posture_p99_ms']
                                    <= TARGETS['latency_posture_p99_ms']),
            missed_deadlines=result['missed_deadlines'] <= TARGETS['missed_deadlines'],
            cpu_percent_arm=result['cpu_percent_arm'] <= TARGETS['cpu_percent_arm'])
    if 'lockstep_rtf' in result:
        meets['lockstep_rtf'] = result['lockstep_rtf'] >= TARGETS['lockstep_rtf']
    return meets


def one_arm(realtime: dict) -> dict:
    """With one arm its figures are also at the top level, as before there were arms."""
    if len(realtime['arms']) != 1:
        return realtime
    return {**realtime['arms'][0], **realtime}


def arm_line(arm: dict) -> str:
    """One arm in one line: rate, jitter, latency, missed deadlines, stale, CPU."""
    hops = ', '.join(f'{hop.replace("_network", "")} {n}'
                     for hop, n in arm['missed_deadlines_per_hop'].items())
    cpu = ', '.join(f'{name} {pct:.0f}' for name, pct in arm['cpu_percent'].items())
    return (f'arm {arm["namespace"]:6s} {arm["rate_hz"]:6.1f} Hz | jitter p99 '
            f'{arm["jitter_p99_ms"]:.2f} ms | latency p99 {arm["latency_p99_ms"]:.2f} ms | '
            f'missed {arm["missed_deadlines"]} ({hops}) | caught up {arm["catch_up_steps"]} | '
            f'stale {arm["stale_events"]} | '
            f'CPU {arm["cpu_percent_arm"]:.0f} % of a core ({cpu})')


def report(args, result: dict) -> int:
    """Print the table (or JSON) of ``result``; 0."""
    arms = result.get('arms', [])
    for arm in arms:
        arm['meets_targets'] = targets_met(arm)
    meets = {key: all(arm['meets_targets'][key] for arm in arms)
             for key in (arms[0]['meets_targets'] if arms else ())}
    meets.update(targets_met({k: v for k, v in result.items() if k.startswith('lockstep_')}))
    result['meets_targets'] = meets
    if args.json:
        print(json.dumps(result, sort_keys=True))
        return 0
    per_arm = set(arms[0]) if arms else set()
    skip = per_arm | {'arms', 'totals', 'meets_targets', 'load', 'missed_deadlines_per_hop'}
    for key, value in result.items():
        if key in skip:
            continue
        print(f'{key:26s} {value:.4g}' if isinstance(value, float) else f'{key:26s} {value}')
    load = result.get('load', {})
    if load.get('on'):
        where = 'any CPU' if load['cpu'] is None else f'CPU {load["cpu"]}'
        print(f'{"load":26s} a CPU-bound process on {where} (nice {load["niceness"]}, '
              f'{load["cpu_percent"]:.0f} % of a core) during the realtime measurement')
    for arm in arms:
        print(arm_line(arm))
    totals = result.get('totals')
    if totals and len(arms) > 1:
        print(f'{"total":10s} missed {totals["missed_deadlines"]} | stale '
              f'{totals["stale_events"]} | CPU {totals["cpu_percent"]:.0f} % of a core')
    missed = [k for k, ok in result['meets_targets'].items() if not ok]
    print('targets met' if not missed else f'targets missed: {", ".join(missed)}')
    return 0
