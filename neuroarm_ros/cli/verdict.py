# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The verdict of a run: what ``neuroarm run`` prints at its end, and its exit status.

From the plant's diagnostics (a ``{key: value}`` of strings, as ``parse_status`` gives them):
missed deadlines per hop, stale events, the final hand error, joint-range breaches and the
real-time factor. A run fails its verdict when its missed deadlines exceed
:data:`MISSED_DEADLINE_LIMIT` of its ticks, or when its arm left its joint ranges
(docs/TIMING.md "Realtime"); ``neuroarm run`` then exits with :data:`EXIT_VERDICT`.
No rclpy import: the bench and the tests use it on recorded values too.
"""

from __future__ import annotations

import math
from typing import Mapping, NamedTuple

__all__ = ['EXIT_CODES', 'EXIT_STATUS_HELP', 'EXIT_VERDICT', 'MISSED_DEADLINE_LIMIT',
           'RunSummary', 'summary_from_plant', 'Verdict', 'verdict']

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


class RunSummary(NamedTuple):
    """What the plant's diagnostics say about the run since its start (or last reset)."""

    ticks: int
    missed: dict[str, int]          #: missed deadlines per hop
    stale_events: int
    hand_error_m: float             #: NaN without a goal
    range_breaches: int             #: ticks with a joint beyond its range
    range_worst_rad: float
    range_worst_joint: str
    real_time_factor: float         #: of the whole run (NaN before two steps)
    mode: str

    @property
    def missed_deadlines(self) -> int:
        """All hops together."""
        return sum(self.missed.values())


def _number(values: Mapping[str, str], key: str, default: float = math.nan) -> float:
    try:
        return float(values[key])
    except (KeyError, ValueError):
        return default


def summary_from_plant(values: Mapping[str, str]) -> RunSummary:
    """The :class:`RunSummary` of the plant's diagnostic values (strings)."""
    missed = {key[len('missed_'):]: int(_number(values, key, 0))
              for key in values if key.startswith('missed_') and key != 'missed_deadlines'}
    return RunSummary(
        ticks=int(_number(values, 'tick', 0)), missed=missed,
        stale_events=int(_number(values, 'stale_events', 0)),
        hand_error_m=_number(values, 'hand_error_m'),
        range_breaches=int(_number(values, 'joint_range_breaches', 0)),
        range_worst_rad=_number(values, 'joint_range_worst_rad', 0.0),
        range_worst_joint=values.get('joint_range_worst_joint', ''),
        real_time_factor=_number(values, 'run_real_time_factor'),
        mode=values.get('mode', ''))


class Verdict(NamedTuple):
    """The lines to print and whether the run passes."""

    ok: bool
    lines: list[str]


def verdict(summary: RunSummary, bag: str | None = None) -> Verdict:
    """Judge a run; the lines name the bag, each count, and why a failed run failed."""
    s = summary
    lines = [f'bag: {bag}' if bag else 'bag: none (not recorded)']
    share = s.missed_deadlines / s.ticks if s.ticks else 0.0
    hops = ', '.join(f'{hop} {n}' for hop, n in s.missed.items()) or 'none'
    rtf = '' if math.isnan(s.real_time_factor) else \
        f', real-time factor {s.real_time_factor:.2f}'
    lines.append(f'{s.ticks} ticks ({s.mode}{rtf}); missed deadlines {s.missed_deadlines} '
                 f'({share * 100:.2f} % of ticks: {hops}); stale events {s.stale_events}')
    error = 'no goal' if math.isnan(s.hand_error_m) else f'{s.hand_error_m * 1e3:.1f} mm'
    lines.append(f'final hand error {error}; joint-range breaches {s.range_breaches} ticks'
                 + (f' (worst {s.range_worst_joint} {math.degrees(s.range_worst_rad):.1f} '
                    'deg beyond its range)' if s.range_breaches else ''))
    failures = []
    if share > MISSED_DEADLINE_LIMIT:
        failures.append(f'{s.missed_deadlines} missed deadlines in {s.ticks} ticks exceed '
                        f'{MISSED_DEADLINE_LIMIT * 100:g} %: the graph did not keep real time')
    if s.range_breaches:
        failures.append(f'the arm left its joint ranges in {s.range_breaches} ticks')
    for failure in failures:
        lines.append(f'FAILED: {failure}')
    return Verdict(not failures, lines)
