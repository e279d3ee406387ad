# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""What ``neuroarm run`` follows of its graph: the nodes' diagnostics.

A :class:`Monitor` subscribes a node to ``diagnostics`` and keeps what the run needs of it:
the plant's last key-value pairs, the reaches done and timed out (the goal publisher's),
whether the plant reports ``finished`` and the goal sequence ``done``. It formats the status
line, hands the reporter each reach's line, and says when the run is :meth:`complete`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from neuroarm_ros.cli.reporter import Reporter
    from neuroarm_ros.cli.run_plan import RunPlan

__all__ = ['Monitor']


class Monitor:
    """Follows the graph's diagnostics: status, reach outcomes, the end of the run."""

    def __init__(self, node, plan: RunPlan, reporter: Reporter):
        """Subscribe ``node`` to ``diagnostics``."""
        from diagnostic_msgs.msg import DiagnosticArray

        from neuroarm_ros.nodes.qos import DIAGNOSTICS_QOS
        self.plan = plan
        self.reporter = reporter
        self.plant: dict[str, str] = {}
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
                self.plant = values
                if values.get('finished') == 'True':
                    self.finished = True
                if values.get('diverged') == 'True':
                    self.reporter.line(f'neuroarm run: plant: {status.message}')
                self.reporter.status(self.status_line())
            elif name == 'goal_publisher':
                count = int(values.get('reaches', '0'))
                if count > self.reaches and 'last_reach' in values:
                    self.reaches = count
                    self.failed_reaches = int(values.get('timed_out', '0'))
                    self.reporter.line(values['last_reach'])
                if values.get('done') == 'True':
                    self.done = True

    def status_line(self) -> str:
        """``t 12.34 s | goal (0.45, 0.20) | error 3.2 mm | 200.0 Hz | late 0``."""
        p = self.plant
        text = f't {float(p.get("sim_time_s", "0")):8.2f} s'
        if 'goal_x_m' in p:
            text += (f' | goal ({float(p["goal_x_m"]):.2f}, {float(p["goal_z_m"]):.2f})'
                     f' | error {float(p["hand_error_m"]) * 1e3:6.1f} mm')
        text += (f' | {float(p.get("rate_hz", "0")):6.1f} Hz'
                 f' | missed {p.get("missed_deadlines", 0)}')
        if p.get('stale') == 'True':
            text += ' | STALE'
        if p.get('paused') == 'True':
            text += ' | paused'
        return text

    def complete(self) -> bool:
        """Whether the run is over: duration reached, or a finite sequence done (no view)."""
        if self.plan.duration is not None:
            return self.finished
        return self.done and not self.plan.view
