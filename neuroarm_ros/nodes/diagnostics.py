# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""Diagnostics of a node: counters, interval statistics and a DiagnosticArray publisher.

Each node publishes one DiagnosticStatus named ``<node name>`` on the relative topic
``diagnostics`` once a second (wall time) and whenever something notable happens. Values are
strings, as diagnostic_msgs requires; numbers are formatted with units in the key names
(``_ms``, ``_hz``, ``_s``, ``_m``).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any, TypeVar

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
import numpy as np

from neuroarm_ros.nodes.convert import MessageRejected
from neuroarm_ros.nodes.qos import topic_qos
from neuroarm_ros.nodes.simtime import set_stamp, wall_ns

__all__ = ['Diagnostics', 'ERROR', 'InputCounters', 'OK', 'RingStats', 'WARN', 'parse_status']

_T = TypeVar('_T')

OK = DiagnosticStatus.OK
WARN = DiagnosticStatus.WARN
ERROR = DiagnosticStatus.ERROR


class RingStats:
    """The last ``size`` samples of a quantity, preallocated; O(1) per sample."""

    def __init__(self, size: int = 2000):
        """Keep up to ``size`` samples."""
        self._buf = np.zeros(size)
        self._n = 0

    def add(self, value: float) -> None:
        """Record one sample."""
        self._buf[self._n % self._buf.shape[0]] = value
        self._n += 1

    def clear(self) -> None:
        """Forget all samples."""
        self._n = 0

    @property
    def count(self) -> int:
        """Samples recorded since the last clear (not capped by size)."""
        return self._n

    def values(self) -> np.ndarray:
        """The retained samples (unordered)."""
        return self._buf[:min(self._n, self._buf.shape[0])]

    def percentiles(self, *qs: float) -> list[float]:
        """Percentiles of the retained samples (NaN if none)."""
        values = self.values()
        if values.size == 0:
            return [float('nan')] * len(qs)
        return [float(v) for v in np.percentile(values, qs)]


class InputCounters:
    """Ticks processed and inputs refused by a network node, for its diagnostics.

    ``rejected`` maps each input topic to how many of its messages were refused;
    ``last_reject`` is the latest reason. The rate is counted over the wall-time window
    since the last periodic status.
    """

    def __init__(self, topics: tuple[str, ...], logger=None):
        """Start counting for the given input topics; refusals are logged on ``logger``."""
        self._logger = logger
        self.rejected = dict.fromkeys(topics, 0)
        self.last_reject = ''
        self.processed = 0
        self._window_processed = 0
        self._window_rejected = 0
        self._window_wall = wall_ns()

    def tick(self) -> None:
        """Count one processed tick."""
        self.processed += 1
        self._window_processed += 1

    def reject(self, topic: str, reason: str) -> None:
        """Count one refused message of ``topic`` and log why (at most once a second)."""
        self.rejected[topic] += 1
        self.last_reject = reason
        if self._logger is not None:
            self._logger.warning(f'rejected: {reason}', throttle_duration_sec=1.0)

    def read(self, topic: str, convert: Callable[[], _T]) -> _T | None:
        """Return ``convert()``, or None after counting its MessageRejected against ``topic``."""
        try:
            return convert()
        except MessageRejected as exc:
            self.reject(topic, str(exc))
            return None

    def status(self, periodic: bool) -> tuple[bytes, str, dict[str, Any]]:
        """Level, message and the counting values; WARN while inputs are being refused.

        Args:
            periodic: the once-a-second status, which closes the counting window.
        """
        now = wall_ns()
        span = max(now - self._window_wall, 1) * 1e-9
        values: dict[str, Any] = {'rate_hz': self._window_processed / span,
                                  'ticks': self.processed}
        values.update({f'rejected_{k}': v for k, v in self.rejected.items()})
        if self.last_reject:
            values['last_rejected'] = self.last_reject
        level, message = OK, 'running'
        rejected = sum(self.rejected.values())
        if rejected > self._window_rejected:
            level, message = WARN, f'rejected inputs: {self.last_reject}'
        if periodic:
            self._window_processed = 0
            self._window_wall = now
            self._window_rejected = rejected
        return level, message, values


def _fmt(value: Any) -> str:
    if isinstance(value, float):
        return f'{value:.6g}'
    return str(value)


class Diagnostics:
    """Publishes a node's DiagnosticStatus on ``diagnostics``."""

    def __init__(self, node, name: str | None = None):
        """Create the publisher on ``node``; the status is named after the node."""
        self._node = node
        self._pub = node.create_publisher(DiagnosticArray, 'diagnostics',
                                          topic_qos('diagnostics'))
        self.name = name or node.get_fully_qualified_name().lstrip('/')
        self.hardware_id = node.get_namespace()

    def publish(self, stamp_ns: int, level: bytes, message: str,
                values: Mapping[str, Any]) -> DiagnosticArray:
        """Publish one status with ``values`` (formatted as strings)."""
        status = DiagnosticStatus(level=level, name=self.name, message=message,
                                  hardware_id=self.hardware_id)
        status.values = [KeyValue(key=k, value=_fmt(v)) for k, v in values.items()]
        msg = DiagnosticArray(status=[status])
        set_stamp(msg.header.stamp, stamp_ns)
        self._pub.publish(msg)
        return msg


def parse_status(status: DiagnosticStatus) -> dict[str, str]:
    """The key-value pairs of a status as a dict."""
    return {kv.key: kv.value for kv in status.values}
