# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""What ``neuroarm run`` follows of its graph: the nodes' diagnostics.

A :class:`Monitor` subscribes a node to ``diagnostics`` and keeps what the run needs of it:
the plant's last status, typed (:func:`~neuroarm_ros.cli.plant_status.parse_plant_status`)
and when it came, the reaches done and timed out (the goal publisher's), whether the plant
reports ``finished`` and the goal sequence ``done``. It formats the status line, hands the
reporter each reach's line, and says when the run is :meth:`complete`. A value that does
not parse is logged once a key and otherwise ignored: diagnostics never stop a run.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
import time
from typing import TYPE_CHECKING

from neuroarm_ros.cli.plant_status import parse_plant_status, PlantStatus

if TYPE_CHECKING:
    from neuroarm_ros.cli.reporter import Reporter
    from neuroarm_ros.cli.run_plan import RunPlan

__all__ = ['Monitor']


def _count(values: Mapping[str, str], key: str, default: int) -> int | None:
    """The integer value of ``key`` (``default`` if absent), None if it does not parse."""
    try:
        return int(values.get(key, default))
    except ValueError:
        return None


class Monitor:
    """Follows the graph's diagnostics: status, reach outcomes, the end of the run."""

    def __init__(self, node, plan: RunPlan, reporter: Reporter,
                 clock: Callable[[], float] = time.monotonic):
        """Subscribe ``node`` to ``diagnostics``; ``clock`` stamps what comes (seconds)."""
        from diagnostic_msgs.msg import DiagnosticArray

        from neuroarm_ros.nodes.qos import DIAGNOSTICS_QOS
        self.plan = plan
        self.reporter = reporter
        self._logger = node.get_logger()
        self._clock = clock
        self._malformed: set[str] = set()
        #: the plant's last status, None until one came
        self.plant: PlantStatus | None = None
        #: when (``clock``) the last status of the plant came, 0.0 before
        self.plant_time = 0.0
        #: when the plant first reported ``finished``, 0.0 before
        self.finished_time = 0.0
        self.reaches = 0
        self.failed_reaches = 0
        self.finished = False
        self.done = False
        node.create_subscription(DiagnosticArray, 'diagnostics', self._on_diagnostics,
                                 DIAGNOSTICS_QOS)

    def _on_diagnostics(self, msg) -> None:
        for status in msg.status:
            values = {kv.key: kv.value for kv in status.values}
            name = status.name.rsplit('/', 1)[-1]
            if name == 'plant':
                self._on_plant(values, status.message)
            elif name == 'goal_publisher':
                self._on_goal_publisher(values)

    def _on_plant(self, values: Mapping[str, str], message: str) -> None:
        plant = parse_plant_status(values)
        for key in plant.malformed:
            self._warn(f'plant.{key}', values[key])
        self.plant = plant
        self.plant_time = self._clock()
        if plant.finished:
            if not self.finished:
                self.finished_time = self.plant_time
            self.finished = True
        if plant.diverged:
            self.reporter.line(f'neuroarm run: plant: {message}')
        self.reporter.status(self.status_line())

    def _on_goal_publisher(self, values: Mapping[str, str]) -> None:
        count = _count(values, 'reaches', 0)
        failed = _count(values, 'timed_out', 0)
        if count is None or failed is None:
            bad = 'reaches' if count is None else 'timed_out'
            self._warn(f'goal_publisher.{bad}', values[bad])
        elif count > self.reaches and 'last_reach' in values:
            self.reaches = count
            self.failed_reaches = failed
            self.reporter.line(values['last_reach'])
        if values.get('done') == 'True':
            self.done = True

    def _warn(self, key: str, value: str) -> None:
        """Log a value that did not parse, once a key."""
        if key not in self._malformed:
            self._malformed.add(key)
            self._logger.warning(f'diagnostics: ignoring {key}={value!r} (does not parse)')

    def status_line(self) -> str:
        """``t 12.34 s | goal (0.45, 0.20) | error 3.2 mm | 200.0 Hz | late 0``."""
        p = self.plant if self.plant is not None else PlantStatus()
        text = f't {p.sim_time_s:8.2f} s'
        goal = p.goal
        if goal is not None:
            text += (f' | goal ({goal[0]:.2f}, {goal[1]:.2f})'
                     f' | error {p.hand_error_m * 1e3:6.1f} mm')
        text += f' | {p.rate_hz:6.1f} Hz | missed {p.missed_deadlines}'
        if p.stale:
            text += ' | STALE'
        if p.paused:
            text += ' | paused'
        return text

    def complete(self) -> bool:
        """Whether the run is over: duration reached, or a finite sequence done (no view)."""
        if self.plan.duration is not None:
            return self.finished
        return self.done and not self.plan.view
