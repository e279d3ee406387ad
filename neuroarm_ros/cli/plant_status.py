# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""The plant's diagnostics as a typed record: one parser, used by every reader of them.

The plant publishes its status as ``diagnostic_msgs`` key-value pairs of strings
(:meth:`neuroarm_ros.nodes.plant.Plant.status`). :func:`parse_plant_status` turns them into
a :class:`PlantStatus`, what the monitor of ``neuroarm run`` keeps, its verdict judges, its
reporter prints and ``neuroarm bench graph`` measures. The parser is lenient: a key it
does not know is kept as text in :attr:`PlantStatus.extra`, a missing key leaves its
field's default, and a value that does not parse leaves the default too and is named in
:attr:`PlantStatus.malformed`; it never raises. No rclpy import.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, fields
import math
from typing import Any

__all__ = ['PlantStatus', 'parse_plant_status']

_NAN = math.nan
#: The prefix of the missed deadlines of one hop (``missed_posture_network``, ...).
_MISSED_HOP = 'missed_'


@dataclass(frozen=True)
class PlantStatus:
    """What one diagnostics status of the plant says; a field per key the plant sends.

    Missing keys keep these defaults: NaN for a measurement (``hand_error_m`` NaN means no
    goal), 0 for a count, False for a flag, ``''`` for text.
    """

    mode: str = ''
    sim_time_s: float = 0.0
    tick: int = 0
    rate_hz: float = 0.0                    #: ticks a second over the last window
    real_time_factor: float = _NAN          #: of the last window
    run_real_time_factor: float = _NAN      #: since the first step (NaN before two steps)
    wall_since_first_step_s: float = _NAN
    jitter_p50_ms: float = _NAN             #: realtime only
    jitter_p99_ms: float = _NAN
    jitter_max_ms: float = _NAN
    latency_p50_ms: float = _NAN
    latency_p99_ms: float = _NAN
    latency_posture_p50_ms: float = _NAN
    latency_posture_p99_ms: float = _NAN
    missed_deadlines: int = 0               #: as reported, with the miss being waited out
    late_commands: int = 0
    catch_up_steps: int = 0                 #: realtime: steps of a held-up plant, caught up
    stale: bool = False
    stale_events: int = 0
    stale_steps: int = 0
    joint_range_breaches: int = 0           #: ticks with a joint beyond its range
    joint_range_worst_rad: float = 0.0
    joint_range_worst_joint: str = ''
    rejected_commands: int = 0
    rejected_goals: int = 0
    resends: int = 0
    resets: int = 0
    paused: bool = False
    diverged: bool = False
    finished: bool = False
    hand_x_m: float = _NAN
    hand_z_m: float = _NAN
    goal_x_m: float | None = None           #: None without a goal
    goal_z_m: float | None = None
    hand_error_m: float = _NAN              #: NaN without a goal
    last_rejected: str = ''
    #: missed deadlines per hop (``missed_<hop>``), in the order the plant sent them
    missed: Mapping[str, int] = field(default_factory=dict)
    #: keys this parser does not know (added to the plant since), their values as sent
    extra: Mapping[str, str] = field(default_factory=dict)
    #: keys whose value did not parse (their field kept its default)
    malformed: tuple[str, ...] = ()

    @property
    def missed_total(self) -> int:
        """The missed deadlines of all hops together (those whose hop is known)."""
        return sum(self.missed.values())

    @property
    def goal(self) -> tuple[float, float] | None:
        """The goal ``(x, z)`` in metres, or None."""
        if self.goal_x_m is None or self.goal_z_m is None:
            return None
        return self.goal_x_m, self.goal_z_m


def _int(text: str) -> int:
    try:
        return int(text)
    except ValueError:
        return int(float(text))     # '12.0'; NaN and inf raise


def _bool(text: str) -> bool:
    lowered = text.strip().lower()
    if lowered in ('true', '1'):
        return True
    if lowered in ('false', '0'):
        return False
    raise ValueError(f'not a boolean: {text!r}')


#: How a field's value is parsed, by its annotation.
_PARSERS: dict[str, Callable[[str], Any]] = {
    'str': str, 'int': _int, 'float': float, 'bool': _bool, 'float | None': float}
#: diagnostics key -> parser, for the fields that are one key each.
_KEYS: dict[str, Callable[[str], Any]] = {
    f.name: _PARSERS[f.type] for f in fields(PlantStatus) if f.type in _PARSERS}


def parse_plant_status(values: Mapping[str, str]) -> PlantStatus:
    """The :class:`PlantStatus` of the plant's diagnostic key-value pairs; never raises.

    Args:
        values: the pairs of one status (``{kv.key: kv.value for kv in status.values}``).

    Returns:
        The typed status: unknown keys in ``extra``, unparsable ones in ``malformed``.
    """
    parsed: dict[str, Any] = {}
    missed: dict[str, int] = {}
    extra: dict[str, str] = {}
    malformed: list[str] = []
    for key, text in values.items():
        parse = _KEYS.get(key)
        try:
            if parse is not None:
                parsed[key] = parse(text)
            elif key.startswith(_MISSED_HOP):
                missed[key[len(_MISSED_HOP):]] = _int(text)
            else:
                extra[key] = str(text)
        except (TypeError, ValueError, OverflowError):
            malformed.append(key)
    return PlantStatus(**parsed, missed=missed, extra=extra, malformed=tuple(malformed))
