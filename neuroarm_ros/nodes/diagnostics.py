# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""Diagnostics of a node: counters, interval statistics and a DiagnosticArray publisher.

Each node publishes one DiagnosticStatus named ``<node name>`` on the relative topic
``diagnostics`` once a second (wall time) and whenever something notable happens. Values are
strings, as diagnostic_msgs requires; numbers are formatted with units in the key names
(``_ms``, ``_hz``, ``_s``, ``_m``).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
import numpy as np

from neuroarm_ros.nodes.qos import DIAGNOSTICS_QOS
from neuroarm_ros.nodes.simtime import set_stamp

__all__ = ['Diagnostics', 'ERROR', 'OK', 'RingStats', 'WARN', 'parse_status']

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


def _fmt(value: Any) -> str:
    if isinstance(value, float):
        return f'{value:.6g}'
    return str(value)


class Diagnostics:
    """Publishes a node's DiagnosticStatus on ``diagnostics``."""

    def __init__(self, node, name: str | None = None):
        """Create the publisher on ``node``; the status is named after the node."""
        self._node = node
        self._pub = node.create_publisher(DiagnosticArray, 'diagnostics', DIAGNOSTICS_QOS)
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
