# Copyright 2026 The neuroarm_ros authors
# SPDX-License-Identifier: Apache-2.0
"""Message rate statistics from receipt times, kept apart from rclpy.

The same split as ros2cli's ``ros2topic/verb/hz.py``, whose ``ROSTopicHz``
holds the arithmetic while the verb owns the subscription: here
:class:`RateStatistics` takes receipt times in nanoseconds and reports the
rate and the spread of the period over a sliding window.
"""

from __future__ import annotations

from collections import deque
import math
from typing import NamedTuple

__all__ = ['RateStats', 'RateStatistics', 'format_rate_stats']


class RateStats(NamedTuple):
    """Statistics of the inter-arrival period over the current window.

    Attributes:
        rate_hz: 1 / mean period, in Hz (as ``ros2 topic hz``'s "average rate").
        mean_s: Mean period, in seconds.
        min_s: Shortest period in the window, in seconds.
        max_s: Longest period in the window, in seconds.
        std_s: Population standard deviation of the period, in seconds.
        jitter_s: Largest absolute deviation of a period from the mean, in seconds.
        window: Number of periods the statistics are computed over.
        messages: Messages received since the start (or the last reset).
    """

    rate_hz: float
    mean_s: float
    min_s: float
    max_s: float
    std_s: float
    jitter_s: float
    window: int
    messages: int


class RateStatistics:
    """Sliding-window statistics of the period between message receipts.

    Args:
        window: Number of most recent periods kept (ros2cli's ``--window``).

    Raises:
        ValueError: If ``window`` is not a positive integer.
    """

    def __init__(self, window: int = 10000) -> None:
        """Start with no receipt time."""
        if isinstance(window, bool) or not isinstance(window, int) or window < 1:
            raise ValueError(f'window must be a positive integer, got {window!r}')
        self._periods_ns: deque[int] = deque(maxlen=window)
        self._last_ns: int | None = None
        self._messages = 0
        self._resets = 0

    @property
    def window(self) -> int:
        """Largest number of periods kept."""
        return self._periods_ns.maxlen or 0

    @property
    def messages(self) -> int:
        """Messages received since the start or the last reset."""
        return self._messages

    @property
    def resets(self) -> int:
        """How often a receipt time earlier than the previous one restarted the window."""
        return self._resets

    def reset(self) -> None:
        """Forget every receipt time."""
        self._periods_ns.clear()
        self._last_ns = None
        self._messages = 0

    def add(self, t_ns: int) -> None:
        """Record one message received at ``t_ns`` nanoseconds.

        A time earlier than the previous one (a clock that jumped back) restarts
        the statistics, as ``ROSTopicHz`` does when time resets.

        Args:
            t_ns: Receipt time, in integer nanoseconds of any steady epoch.
        """
        t_ns = int(t_ns)
        if self._last_ns is not None and t_ns < self._last_ns:
            self.reset()
            self._resets += 1
        if self._last_ns is not None:
            self._periods_ns.append(t_ns - self._last_ns)
        self._last_ns = t_ns
        self._messages += 1

    def stats(self) -> RateStats | None:
        """Return the statistics of the current window, or None below two messages."""
        n = len(self._periods_ns)
        if n == 0:
            return None
        periods = [p * 1e-9 for p in self._periods_ns]
        mean = math.fsum(periods) / n
        std = math.sqrt(math.fsum((p - mean) ** 2 for p in periods) / n)
        lo = min(periods)
        hi = max(periods)
        rate = 1.0 / mean if mean > 0.0 else math.inf
        jitter = max(hi - mean, mean - lo)
        return RateStats(rate, mean, lo, hi, std, jitter, n, self._messages)


def format_rate_stats(stats: RateStats) -> str:
    """Format statistics in the two-line layout of ``ros2 topic hz``.

    Args:
        stats: What :meth:`RateStatistics.stats` returned.

    Returns:
        Text of two lines (no trailing newline).
    """
    return (f'average rate: {stats.rate_hz:.3f}\n'
            f'\tmin: {stats.min_s:.3f}s max: {stats.max_s:.3f}s '
            f'std dev: {stats.std_s:.5f}s jitter: {stats.jitter_s:.5f}s '
            f'window: {stats.window}')
