# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The verdict of a run: what ``neuroarm run`` prints at its end, and its exit status.

From the plant's last diagnostics (a :class:`~neuroarm_ros.cli.plant_status.PlantStatus`):
missed deadlines per hop, stale events, the final hand error, joint-range breaches and the
real-time factor. A run fails its verdict when its missed deadlines exceed
:data:`MISSED_DEADLINE_LIMIT` of its ticks, or when its arm left its joint ranges
(docs/TIMING.md "Realtime"); ``neuroarm run`` then exits with :data:`EXIT_VERDICT`.
No rclpy import: the bench and the tests use it on recorded values too.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from neuroarm_ros.cli.plant_status import PlantStatus

__all__ = ['EXIT_CODES', 'EXIT_STATUS_HELP', 'EXIT_VERDICT', 'MISSED_DEADLINE_LIMIT',
           'Verdict', 'verdict']

#: Missed deadlines allowed, as a fraction of the run's ticks (0.1 %).
MISSED_DEADLINE_LIMIT = 0.001

#: Exit status of a run whose verdict failed.
EXIT_VERDICT = 3

#: The exit statuses of ``neuroarm run`` (also in its --help and docs/TIMING.md).
EXIT_CODES = (
    (0, 'the run ended (duration reached or goals done) and its verdict is good'),
    (1, 'a node process exited on its own (its last output line is printed)'),
    (2, 'bad arguments or a node refused its parameters (one line)'),
    (EXIT_VERDICT, 'the verdict failed: missed deadlines above 0.1 % of the ticks, or a joint '
                   'left its range'),
    (130, 'stopped by SIGINT (Ctrl-C), 143 by SIGTERM; the verdict is printed all the same'),
)

#: The --help epilog of ``neuroarm run``.
EXIT_STATUS_HELP = 'exit status:\n' + '\n'.join(
    f'  {code:<4d}{text}' for code, text in EXIT_CODES)


class Verdict(NamedTuple):
    """The lines to print and whether the run passes."""

    ok: bool
    lines: list[str]


def verdict(status: PlantStatus, bag: str | None = None) -> Verdict:
    """Judge a run by its plant's last status; the lines name the bag, each count, any failure."""
    s = status
    missed = s.missed_total
    lines = [f'bag: {bag}' if bag else 'bag: none (not recorded)']
    share = missed / s.tick if s.tick else 0.0
    hops = ', '.join(f'{hop} {n}' for hop, n in s.missed.items()) or 'none'
    rtf = '' if math.isnan(s.run_real_time_factor) else \
        f', real-time factor {s.run_real_time_factor:.2f}'
    lines.append(f'{s.tick} ticks ({s.mode}{rtf}); missed deadlines {missed} '
                 f'({share * 100:.2f} % of ticks: {hops}); stale events {s.stale_events}')
    error = 'no goal' if math.isnan(s.hand_error_m) else f'{s.hand_error_m * 1e3:.1f} mm'
    breaches = s.joint_range_breaches
    lines.append(f'final hand error {error}; joint-range breaches {breaches} ticks'
                 + (f' (worst {s.joint_range_worst_joint} '
                    f'{math.degrees(s.joint_range_worst_rad):.1f} deg beyond its range)'
                    if breaches else ''))
    failures = []
    if share > MISSED_DEADLINE_LIMIT:
        failures.append(f'{missed} missed deadlines in {s.tick} ticks exceed '
                        f'{MISSED_DEADLINE_LIMIT * 100:g} %: the graph did not keep real time')
    if breaches:
        failures.append(f'the arm left its joint ranges in {breaches} ticks')
    for failure in failures:
        lines.append(f'FAILED: {failure}')
    return Verdict(not failures, lines)
